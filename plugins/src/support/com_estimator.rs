//! Centre-of-mass position and velocity from what the robot measures: forward
//! kinematics of the measured joint angles, the attitude estimate, the IMU and (when
//! present) the foot force sensors. Everything is in the ground frame H of
//! [`crate::ground_frame`] (origin at the trunk, z up, heading of the trunk).
//!
//! **Position.** `c = R·c_trunk(q)`: the kinematic CoM rotated by the attitude.
//!
//! **Velocity**, a complementary blend of two estimates of the *trunk* velocity `v_T`
//! (the CoM velocity is then `v_T + ċ`, with `ċ` the rate of `c` seen from H):
//!
//! - *kinematic* (low frequencies): a sole in contact stands still on the ground, so
//!   the trunk's velocity is the rate of the trunk's position relative to that sole.
//!   Per sole, the trunk position is taken in the sole's own heading frame (which does
//!   not turn while the sole stands), differentiated over one tick and turned back
//!   into H; the soles in contact are weighted by their share of the load
//!   ([`crate::support_estimate::SupportEstimate::weights`]). This is exact for a
//!   flat, non-slipping stance sole and needs no yaw sensor; it is wrong while the
//!   stance foot rolls over an edge or slips, and it jumps at touchdown.
//! - *inertial* (high frequencies): the IMU's linear acceleration with gravity removed
//!   through the attitude ([`GroundFrame::linear_acceleration`]), integrated.
//!
//! Both kinematic rates are differences over the last tick, i.e. velocities at the
//! middle of the tick, `t − dt/2`; the inertial path is kept at the same instant by
//! the midpoint rule, adding the *previous* tick's acceleration (sampled at
//! `t − dt`, the middle of `[t − 3dt/2, t − dt/2]`). Mixing an end-of-tick inertial
//! velocity with mid-tick kinematic rates costs more than the half-tick delay: with
//! the ±7 m/s² of a swaying trunk, dt/2 · a ≈ 0.04 m/s.
//!
//! ```text
//! v̂_T(t) = α·Rz(−Δψ)·(v̂_T(t−1) + a(t−1)·dt) + (1 − α)·v_T,kin(t),   α = exp(−dt / T)
//! ```
//!
//! The estimate is therefore the CoM velocity averaged over the last tick (6 ms old at
//! the paper's 12 ms tick), the CoM position the current one.
//!
//! `T` is `blend_time_constant`: 0 uses the kinematics alone; larger values trust
//! the IMU longer (it drifts with the accelerometer bias and the attitude error: an
//! attitude error ε puts g·ε of gravity into the horizontal acceleration). `Δψ` is the
//! yaw of H over the tick, from the stance sole's heading change. The yaw of H and the
//! CoM's motion relative to the trunk are taken into account in `ċ` as well.

use nalgebra::{Isometry3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::angle::wrap_angle as wrap;
use upright_core::config::check;

use crate::ground_frame::{GroundFrame, heading};
use crate::support_estimate::SupportEstimate;

/// Config of the CoM estimator (`estimator: (...)` in the `capture_point` config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ComEstimatorConfig {
    /// Time constant T of the complementary blend, s (default 0.05): below it the
    /// integrated IMU acceleration dominates, above it the kinematic velocity. 0 uses
    /// the kinematics alone.
    pub blend_time_constant: f64,
    /// Time constant of a final low-pass on the CoM velocity, s (default 0: none).
    pub velocity_time_constant: f64,
    /// Use the IMU (default true); false is the same as `blend_time_constant: 0`.
    pub use_imu: bool,
    /// Gravity, m/s² (default 9.81).
    pub gravity: f64,
}

impl Default for ComEstimatorConfig {
    fn default() -> Self {
        Self {
            blend_time_constant: 0.05,
            velocity_time_constant: 0.0,
            use_imu: true,
            gravity: 9.81,
        }
    }
}

impl ComEstimatorConfig {
    /// Range checks; `prefix` is prepended to field names.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate_with_prefix(&self, prefix: &str) -> Result<(), FieldError> {
        check::in_range(
            &format!("{prefix}blend_time_constant"),
            self.blend_time_constant,
            0.0,
            10.0,
        )?;
        check::in_range(
            &format!("{prefix}velocity_time_constant"),
            self.velocity_time_constant,
            0.0,
            10.0,
        )?;
        check::in_range(&format!("{prefix}gravity"), self.gravity, 0.1, 100.0)
    }
}

/// The estimate of one tick, in H.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ComEstimate {
    /// CoM position in H, m (origin at the trunk; z is negative, below the trunk).
    pub com: Vector3<f64>,
    /// CoM velocity, world-frame velocity expressed in H's axes, m/s.
    pub velocity: Vector3<f64>,
    /// Height of the CoM above the ground plane of the support estimate, m.
    pub height: f64,
    /// Whether the kinematic velocity was available this tick (a previous tick and
    /// a sole in contact).
    pub kinematic: bool,
}

/// Per-sole memory: the trunk position in the sole's heading frame and the heading.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SoleMemory {
    trunk_in_sole: Vector3<f64>,
    heading: f64,
}

/// The estimator (state of the filters). Allocation-free.
#[derive(Clone, Debug, PartialEq)]
pub struct ComEstimator {
    cfg: ComEstimatorConfig,
    dt: f64,
    alpha: f64,
    beta: f64,
    soles: Option<[SoleMemory; 2]>,
    prev_com: Option<Vector3<f64>>,
    v_trunk: Option<Vector3<f64>>,
    prev_accel: Option<Vector3<f64>>,
    v_out: Option<Vector3<f64>>,
    estimate: ComEstimate,
}

fn rot_z(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), a)
}

impl ComEstimator {
    /// An estimator for control period `dt` (s).
    pub fn new(cfg: ComEstimatorConfig, dt: f64) -> Self {
        let t = if cfg.use_imu {
            cfg.blend_time_constant
        } else {
            0.0
        };
        let alpha = if t > 0.0 { (-dt / t).exp() } else { 0.0 };
        let beta = if cfg.velocity_time_constant > 0.0 {
            (-dt / cfg.velocity_time_constant).exp()
        } else {
            0.0
        };
        Self {
            cfg,
            dt,
            alpha,
            beta,
            soles: None,
            prev_com: None,
            v_trunk: None,
            prev_accel: None,
            v_out: None,
            estimate: ComEstimate::default(),
        }
    }

    /// Forgets the history (the next tick starts afresh).
    pub fn reset(&mut self) {
        *self = Self::new(self.cfg.clone(), self.dt);
    }

    /// The last estimate.
    pub fn estimate(&self) -> &ComEstimate {
        &self.estimate
    }

    /// One tick. `com_trunk`: CoM in the trunk frame (m); `soles`: sole poses in H;
    /// `support`: this tick's support estimate; `accel`: the IMU's linear acceleration
    /// in H (m/s²) if usable. Non-finite inputs leave the state untouched and return
    /// `None`.
    pub fn update(
        &mut self,
        frame: &GroundFrame,
        com_trunk: [f64; 3],
        soles: &[Isometry3<f64>; 2],
        support: &SupportEstimate,
        accel: Option<Vector3<f64>>,
    ) -> Option<ComEstimate> {
        let com = frame.point(com_trunk);
        if !com.iter().all(|v| v.is_finite()) {
            return None;
        }
        let now = soles.map(|s| {
            let h = heading(&s);
            SoleMemory {
                trunk_in_sole: rot_z(-h) * -s.translation.vector,
                heading: h,
            }
        });
        if !now
            .iter()
            .all(|m| m.heading.is_finite() && m.trunk_in_sole.iter().all(|v| v.is_finite()))
        {
            return None;
        }
        let accel = accel.filter(|a| a.iter().all(|v| v.is_finite()));

        // Kinematic trunk velocity and the yaw of H over the tick, from the stance soles.
        let mut v_kin = Vector3::zeros();
        let mut dpsi = 0.0;
        let mut kinematic = false;
        if let Some(prev) = &self.soles {
            let mut wsum = 0.0;
            for i in 0..2 {
                let w = support.weights[i];
                if !(support.contact[i] && w > 0.0) {
                    continue;
                }
                let d = (now[i].trunk_in_sole - prev[i].trunk_in_sole) / self.dt;
                v_kin += w * (rot_z(now[i].heading) * d);
                // The sole stands still: H turned by minus its heading change.
                dpsi -= w * wrap(now[i].heading - prev[i].heading);
                wsum += w;
            }
            if wsum > 0.0 {
                v_kin /= wsum;
                dpsi /= wsum;
                kinematic = true;
            }
        }
        let turn = rot_z(-dpsi);

        // Complementary blend of the trunk velocity; the inertial prediction
        // integrates the acceleration with the midpoint rule (see the module docs).
        let inertial = |v: Vector3<f64>| match (self.prev_accel, accel) {
            (Some(pa), _) => Some(turn * (v + pa * self.dt)),
            (None, Some(a)) => Some(turn * v + a * self.dt),
            (None, None) => None,
        };
        let v_trunk = match (self.v_trunk, kinematic) {
            (Some(v), true) => match inertial(v) {
                Some(pred) => self.alpha * pred + (1.0 - self.alpha) * v_kin,
                None => v_kin,
            },
            (Some(v), false) => inertial(v).unwrap_or(turn * v),
            (None, true) => v_kin,
            (None, false) => Vector3::zeros(),
        };

        // The CoM's own motion relative to the trunk, as seen from the world.
        let c_dot = match self.prev_com {
            Some(p) => (com - turn * p) / self.dt,
            None => Vector3::zeros(),
        };
        let v_com = v_trunk + c_dot;
        let v_com = match self.v_out {
            Some(p) if self.beta > 0.0 => self.beta * (turn * p) + (1.0 - self.beta) * v_com,
            _ => v_com,
        };
        if !v_com.iter().all(|v| v.is_finite()) {
            self.reset();
            return None;
        }
        self.soles = Some(now);
        self.prev_com = Some(com);
        self.v_trunk = Some(v_trunk);
        self.prev_accel = accel;
        self.v_out = Some(v_com);
        self.estimate = ComEstimate {
            com,
            velocity: v_com,
            height: com.z - support.ground_z,
            kinematic,
        };
        Some(self.estimate)
    }
}
