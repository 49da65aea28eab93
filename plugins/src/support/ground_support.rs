//! The ground frame H of one tick, the soles in it and the support polygon estimated
//! from them, computed once per tick for the ZMP and capture-point indicators.
//!
//! Both indicators need the same three things every control tick: the trunk's
//! attitude as a rotation into H ([`GroundFrame::from_observation`]), the sole poses
//! turned into H, and the support they span ([`estimate_support`]). They are a pure
//! function of the observation's attitude and accelerometer, the sole poses in the
//! trunk frame, the sole size, the foot force readings and the support config, so
//! [`with_ground_support`] remembers the last answer on each thread and gives it to
//! the second indicator when those arguments are the same bit for bit: the numbers
//! are always those of [`GroundSupport::compute`].

use std::cell::RefCell;

use nalgebra::Isometry3;
use upright_core::{FootForceReading, Observation, SoleGeometry};

use crate::ground_frame::GroundFrame;
use crate::support_estimate::{SupportConfig, SupportEstimate, estimate_support};

/// The ground frame of one tick, the soles in it and their support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundSupport {
    /// Trunk frame → H, from the observation's attitude (see
    /// [`GroundFrame::from_observation`]).
    pub frame: GroundFrame,
    /// Left and right sole poses in H.
    pub soles: [Isometry3<f64>; 2],
    /// The estimated support in H; `None` if a pose or reading it needs is not finite.
    pub support: Option<SupportEstimate>,
}

impl GroundSupport {
    /// Computes the frame from `obs`, turns `soles_trunk` (`[left, right]`, trunk
    /// frame) into it and estimates the support with the sole size `sole`, the foot
    /// force readings `feet` (if used) and `cfg`. Allocation-free.
    pub fn compute(
        obs: &Observation,
        soles_trunk: &[Isometry3<f64>; 2],
        sole: SoleGeometry,
        feet: Option<&[FootForceReading; 2]>,
        cfg: &SupportConfig,
    ) -> Self {
        let frame = GroundFrame::from_observation(obs);
        let soles = soles_trunk.map(|s| frame.pose(&s));
        let support = estimate_support(&soles, sole, feet, cfg);
        Self {
            frame,
            soles,
            support,
        }
    }
}

/// Calls `f` with [`GroundSupport::compute`]`(obs, soles_trunk, sole, feet, cfg)`,
/// remembered for the last arguments seen on this thread (compared bit for bit), so
/// that the second indicator of a tick reads the first one's result instead of
/// recomputing it. The result is lent rather than copied out (it is ~0.4 kB).
pub fn with_ground_support<R>(
    obs: &Observation,
    soles_trunk: &[Isometry3<f64>; 2],
    sole: SoleGeometry,
    feet: Option<&[FootForceReading; 2]>,
    cfg: &SupportConfig,
    f: impl FnOnce(&GroundSupport) -> R,
) -> R {
    let key = MemoKey::new(obs, soles_trunk, sole, feet, cfg);
    LAST.with(|cell| {
        // Compared and written in place; `f` runs while the memo is borrowed, so a
        // nested call (none in this crate) computes afresh instead of panicking.
        let Ok(mut last) = cell.try_borrow_mut() else {
            return f(&GroundSupport::compute(obs, soles_trunk, sole, feet, cfg));
        };
        match &mut *last {
            Some((k, g)) if *k == key => f(g),
            slot => {
                let g = GroundSupport::compute(obs, soles_trunk, sole, feet, cfg);
                f(&slot.insert((key, g)).1)
            }
        }
    })
}

thread_local! {
    static LAST: RefCell<Option<(MemoKey, GroundSupport)>> = const { RefCell::new(None) };
}

/// The bits of every input of [`GroundSupport::compute`].
#[derive(Clone, Copy, PartialEq, Eq)]
struct MemoKey([u64; KEY_LEN]);

/// Attitude 2, accelerometer 3, soles 2 × 7, sole 2, feet 2 × 3, config 3, flags 1.
const KEY_LEN: usize = 31;

impl MemoKey {
    fn new(
        obs: &Observation,
        soles_trunk: &[Isometry3<f64>; 2],
        sole: SoleGeometry,
        feet: Option<&[FootForceReading; 2]>,
        cfg: &SupportConfig,
    ) -> Self {
        // Destructured, so that a new field cannot be forgotten here.
        let SoleGeometry { length, width } = sole;
        let SupportConfig {
            contact_force,
            contact_fraction,
            ground_tolerance,
            use_foot_sensors,
        } = *cfg;
        let imu = &obs.raw.imu;
        let mut k = [0u64; KEY_LEN];
        let mut i = 0;
        let mut put = |v: f64| {
            k[i] = v.to_bits();
            i += 1;
        };
        // What `GroundFrame::from_observation` reads.
        let attitude = obs.attitude.map(|a| (a.roll, a.pitch));
        let (roll, pitch) = attitude.unwrap_or((0.0, 0.0));
        put(roll);
        put(pitch);
        put(imu.accel_x);
        put(imu.accel_y);
        put(imu.accel_z.unwrap_or(0.0));
        for s in soles_trunk {
            s.translation.vector.iter().for_each(|&v| put(v));
            s.rotation.coords.iter().for_each(|&v| put(v));
        }
        put(length);
        put(width);
        for f in feet.map_or([FootForceReading::default(); 2], |f| *f) {
            let FootForceReading {
                normal_force,
                cop_x,
                cop_y,
            } = f;
            put(normal_force);
            put(cop_x);
            put(cop_y);
        }
        put(contact_force);
        put(contact_fraction);
        put(ground_tolerance);
        debug_assert_eq!(i, KEY_LEN - 1);
        k[KEY_LEN - 1] = u64::from(feet.is_some())
            | (u64::from(use_foot_sensors) << 1)
            | (u64::from(attitude.is_some()) << 2)
            | (u64::from(imu.accel_z.is_some()) << 3);
        Self(k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support_estimate::tests::{SOLE, sole_at};
    use upright_core::AttitudeEstimate;

    /// The remembered answer is always the computed one, whatever the order of calls
    /// (attitudes, accelerometer readings, configs, force readings and poses changing
    /// between them).
    #[test]
    fn memo_gives_the_computed_answer() {
        let feet_a = [
            FootForceReading {
                normal_force: 12.0,
                cop_x: 0.01,
                cop_y: 0.0,
            },
            FootForceReading {
                normal_force: 0.5,
                ..FootForceReading::default()
            },
        ];
        let feet_b = [feet_a[1], feet_a[0]];
        let cfg_a = SupportConfig::default();
        let cfg_b = SupportConfig {
            use_foot_sensors: false,
            ..SupportConfig::default()
        };
        let cfg_c = SupportConfig {
            ground_tolerance: 0.02,
            ..SupportConfig::default()
        };
        let mut obs = Observation::default();
        obs.raw.imu.accel_z = Some(9.81);
        let attitudes = [
            Some(AttitudeEstimate {
                roll: 0.05,
                pitch: -0.1,
                ..AttitudeEstimate::default()
            }),
            None,
            Some(AttitudeEstimate {
                roll: f64::NAN,
                ..AttitudeEstimate::default()
            }),
            Some(AttitudeEstimate {
                roll: 0.05,
                pitch: 0.2,
                ..AttitudeEstimate::default()
            }),
        ];
        let mut calls = 0;
        for step in 0..40 {
            let z = -0.3 + 0.001 * f64::from(step % 7);
            let soles = [
                sole_at(0.0, 0.05, -0.3, 0.0),
                sole_at(
                    0.02 * f64::from(step % 3),
                    -0.05,
                    z,
                    0.05 * f64::from(step % 5),
                ),
            ];
            obs.attitude = attitudes[step as usize % attitudes.len()];
            obs.raw.imu.accel_x = 0.3 * f64::from(step % 2);
            obs.raw.imu.accel_z = (step % 3 != 0).then_some(9.81);
            for cfg in [&cfg_a, &cfg_b, &cfg_a, &cfg_c] {
                for feet in [Some(&feet_a), Some(&feet_b), None, Some(&feet_a)] {
                    for _ in 0..2 {
                        let fresh = GroundSupport::compute(&obs, &soles, SOLE, feet, cfg);
                        with_ground_support(&obs, &soles, SOLE, feet, cfg, |memo| {
                            assert_eq!(*memo, fresh, "step {step} cfg {cfg:?} feet {feet:?}");
                        });
                        calls += 1;
                    }
                }
            }
        }
        assert_eq!(calls, 40 * 4 * 4 * 2);
    }

    /// A nested call while the memo is lent computes afresh (and agrees).
    #[test]
    fn nested_calls_compute_afresh() {
        let obs = Observation::default();
        let soles = [
            sole_at(0.0, 0.05, -0.3, 0.0),
            sole_at(0.0, -0.05, -0.3, 0.0),
        ];
        let cfg = SupportConfig::default();
        let outer = with_ground_support(&obs, &soles, SOLE, None, &cfg, |a| {
            let inner = with_ground_support(&obs, &soles, SOLE, None, &cfg, |b| *b);
            assert_eq!(*a, inner);
            *a
        });
        assert!(outer.support.is_some());
    }
}
