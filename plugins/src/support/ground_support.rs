//! The ground frame H of one tick, the soles in it and the support polygon estimated
//! from them, computed once per tick for the ZMP and capture-point indicators.
//!
//! Both indicators need the same three things every control tick: the trunk's
//! attitude as a rotation into H ([`GroundFrame::from_observation`]), the sole poses
//! turned into H, and the support they span ([`estimate_support`]). They are a pure
//! function of the observation's attitude and accelerometer, the sole poses in the
//! trunk frame, the sole size, the foot force readings and the support config, so
//! [`with_ground_support`] shares it through the tick's [`upright_core::TickShared`]:
//! the second indicator of a tick that asks with the same sole poses, sole size,
//! readings and config reads the first one's result. The numbers are always those
//! of [`GroundSupport::compute`].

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
/// computed once per tick for equal arguments ([`Observation::shared`]), so that the
/// second indicator of a tick reads the first one's result instead of recomputing
/// it. The result is lent rather than copied out (it is ~0.4 kB).
pub fn with_ground_support<R>(
    obs: &Observation,
    soles_trunk: &[Isometry3<f64>; 2],
    sole: SoleGeometry,
    feet: Option<&[FootForceReading; 2]>,
    cfg: &SupportConfig,
    f: impl FnOnce(&GroundSupport) -> R,
) -> R {
    let key = SupportKey {
        soles_trunk: *soles_trunk,
        sole,
        feet: feet.copied(),
        cfg: cfg.clone(),
    };
    obs.shared.with(
        &key,
        || GroundSupport::compute(obs, soles_trunk, sole, feet, cfg),
        f,
    )
}

/// What a tick's [`GroundSupport`] depends on besides the observation: the
/// arguments of [`GroundSupport::compute`].
#[derive(Clone, Debug, PartialEq)]
struct SupportKey {
    soles_trunk: [Isometry3<f64>; 2],
    sole: SoleGeometry,
    feet: Option<[FootForceReading; 2]>,
    cfg: SupportConfig,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::support_estimate::tests::{SOLE, sole_at};
    use upright_core::AttitudeEstimate;

    /// The shared answer is always the computed one: in a pipeline's observation
    /// (sharing, a new generation whenever the observation changes) whatever the
    /// order of calls within a tick (configs, force readings changing between them),
    /// and in one built by hand (attitudes, accelerometer readings and poses
    /// changing between calls, no generation).
    #[test]
    fn shared_answer_is_the_computed_one() {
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
        for step in 0..80 {
            // The first half as a pipeline's observation, the second as one by hand.
            if step == 0 {
                obs.shared = upright_core::TickShared::sharing();
            } else if step == 40 {
                obs.shared = upright_core::TickShared::default();
            }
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
            obs.shared.next_generation();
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
        assert_eq!(calls, 80 * 4 * 4 * 2);
    }

    /// A nested call while the shared value is lent computes afresh (and agrees).
    #[test]
    fn nested_calls_compute_afresh() {
        let obs = Observation {
            shared: upright_core::TickShared::sharing(),
            ..Observation::default()
        };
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
