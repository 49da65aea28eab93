//! The gravity-aligned *ground frame* of the estimators, and gravity removal from the
//! IMU's specific force.
//!
//! Frame H: origin at the trunk frame's origin (the IMU), z up along gravity, x the
//! trunk's forward axis projected onto the horizontal plane (the trunk's yaw, which no
//! attitude sensor observes and which the estimators do not need: every quantity they
//! compare — centre of pressure, centre of mass, capture point, support polygon — is
//! expressed in the same H at the same tick). The rotation from the trunk frame to H
//! is `R = R_y(pitch) · R_x(roll)` with the attitude of [`AttitudeEstimate`]; with the
//! sign conventions of `upright_core::readings` this is exactly the rotation whose
//! up-vector in the trunk frame, `Rᵀ·ẑ = (−sin p, sin r cos p, cos r cos p)`, is what a
//! resting accelerometer measures.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use upright_core::{AttitudeEstimate, ImuReading, Observation};

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Where the attitude of a [`GroundFrame`] came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttitudeSource {
    /// `Observation::attitude`, from an attitude-fusion sensor.
    Fusion,
    /// No (finite) fusion estimate: the accelerometer's tilt alone, which is
    /// disturbed by every linear acceleration. Put an attitude-fusion sensor first.
    Accelerometer,
    /// Neither was usable (non-finite readings): the trunk is assumed upright.
    Assumed,
}

impl AttitudeSource {
    /// Code published as a signal: 0 fusion, 1 accelerometer, 2 assumed upright.
    pub fn code(self) -> f64 {
        match self {
            Self::Fusion => 0.0,
            Self::Accelerometer => 1.0,
            Self::Assumed => 2.0,
        }
    }
}

/// The trunk's attitude relative to gravity as a rotation from the trunk frame to the
/// ground frame H.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundFrame {
    /// Trunk frame → H.
    pub rotation: UnitQuaternion<f64>,
    /// Trunk roll used, rad (positive leaning right).
    pub roll: f64,
    /// Trunk pitch used, rad (positive leaning forward).
    pub pitch: f64,
    /// Where the attitude came from.
    pub source: AttitudeSource,
}

impl GroundFrame {
    /// The frame of a trunk with this roll and pitch (rad).
    pub fn from_roll_pitch(roll: f64, pitch: f64, source: AttitudeSource) -> Self {
        Self {
            rotation: UnitQuaternion::from_euler_angles(roll, pitch, 0.0),
            roll,
            pitch,
            source,
        }
    }

    /// From an attitude estimate if it is finite, else from the accelerometer (see
    /// [`accelerometer_attitude`]), else upright.
    pub fn from_observation(obs: &Observation) -> Self {
        match obs.attitude {
            Some(AttitudeEstimate { roll, pitch, .. }) if roll.is_finite() && pitch.is_finite() => {
                Self::from_roll_pitch(roll, pitch, AttitudeSource::Fusion)
            }
            _ => match accelerometer_attitude(&obs.raw.imu, STANDARD_GRAVITY) {
                Some((r, p)) => Self::from_roll_pitch(r, p, AttitudeSource::Accelerometer),
                None => Self::from_roll_pitch(0.0, 0.0, AttitudeSource::Assumed),
            },
        }
    }

    /// A point given in the trunk frame, in H.
    pub fn point(&self, p: [f64; 3]) -> Vector3<f64> {
        self.rotation * Vector3::new(p[0], p[1], p[2])
    }

    /// A pose given in the trunk frame, in H.
    pub fn pose(&self, p: &Isometry3<f64>) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::identity(), self.rotation) * p
    }

    /// Acceleration of the IMU (the trunk origin) in H with gravity removed, m/s²,
    /// from the specific force `f` it measures: `a = R·f − g·ẑ`. A dual-axis
    /// accelerometer (no `accel_z`) does not see the trunk-z part of `f`: it is then
    /// solved for from the assumption that the vertical acceleration is zero,
    /// `(R·f)_z = g`, which holds on average while walking and keeps the horizontal
    /// components (the ones the capture point needs) exact up to the vertical
    /// acceleration times the tilt. `None` for non-finite readings or a trunk tilted
    /// more than 60° (where that assumption no longer helps).
    pub fn linear_acceleration(&self, imu: &ImuReading, gravity: f64) -> Option<Vector3<f64>> {
        let m = self.rotation.to_rotation_matrix();
        let m = m.matrix();
        let (fx, fy) = (imu.accel_x, imu.accel_y);
        let fz = match imu.accel_z {
            Some(z) => z,
            None => {
                if m[(2, 2)] < 0.5 {
                    return None;
                }
                (gravity - m[(2, 0)] * fx - m[(2, 1)] * fy) / m[(2, 2)]
            }
        };
        let a = m * Vector3::new(fx, fy, fz) - Vector3::new(0.0, 0.0, gravity);
        a.iter().all(|v| v.is_finite()).then_some(a)
    }
}

/// Roll and pitch (rad) of the trunk from the accelerometer alone, as if at rest:
/// `pitch = asin(−f_x/|f|)`, `roll = atan2(f_y, f_z)`. Without a z axis, `f_z` is
/// taken as `sqrt(g² − f_x² − f_y²)` (upright side). `None` for non-finite or zero
/// readings.
pub fn accelerometer_attitude(imu: &ImuReading, gravity: f64) -> Option<(f64, f64)> {
    let (fx, fy) = (imu.accel_x, imu.accel_y);
    let fz = match imu.accel_z {
        Some(z) => z,
        None => (gravity * gravity - fx * fx - fy * fy).max(0.0).sqrt(),
    };
    let n = (fx * fx + fy * fy + fz * fz).sqrt();
    if !(n.is_finite() && n > 1e-6) {
        return None;
    }
    let pitch = (-fx / n).clamp(-1.0, 1.0).asin();
    let roll = fy.atan2(fz);
    Some((roll, pitch))
}

/// Yaw (rad) of a pose's x axis projected onto the horizontal plane of its frame.
pub fn heading(pose: &Isometry3<f64>) -> f64 {
    let x = pose.rotation * Vector3::x();
    x.y.atan2(x.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_matches_the_accelerometer_convention() {
        for (roll, pitch) in [(0.1, 0.0), (0.0, 0.2), (-0.15, 0.25), (0.3, -0.1)] {
            let f = GroundFrame::from_roll_pitch(roll, pitch, AttitudeSource::Fusion);
            // Up in the trunk frame = what a resting accelerometer reads / g.
            let up = f.rotation.inverse() * Vector3::z();
            let imu = ImuReading {
                accel_x: STANDARD_GRAVITY * up.x,
                accel_y: STANDARD_GRAVITY * up.y,
                accel_z: Some(STANDARD_GRAVITY * up.z),
                ..ImuReading::default()
            };
            let (r, p) = accelerometer_attitude(&imu, STANDARD_GRAVITY).expect("finite");
            assert!((r - roll).abs() < 1e-12 && (p - pitch).abs() < 1e-12);
            // Same without the z axis.
            let imu2 = ImuReading {
                accel_z: None,
                ..imu
            };
            let (r2, p2) = accelerometer_attitude(&imu2, STANDARD_GRAVITY).expect("finite");
            assert!((r2 - roll).abs() < 1e-9 && (p2 - pitch).abs() < 1e-9);
            // At rest the linear acceleration is zero, with and without accel_z.
            for i in [imu, imu2] {
                let a = f.linear_acceleration(&i, STANDARD_GRAVITY).expect("finite");
                assert!(a.norm() < 1e-9, "{a:?}");
            }
            // Leaning forward: trunk x points partly down.
            if pitch > 0.0 && roll == 0.0 {
                assert!((f.rotation * Vector3::x()).z < 0.0);
            }
            // Leaning right (positive roll): trunk y (left) points partly up.
            if roll > 0.0 && pitch == 0.0 {
                assert!((f.rotation * Vector3::y()).z > 0.0);
            }
        }
    }

    #[test]
    fn horizontal_acceleration_is_recovered_from_two_axes() {
        // Trunk tilted, accelerating 2 m/s² forward and 1 m/s² left (world), no
        // vertical acceleration: a dual-axis accelerometer suffices.
        let f = GroundFrame::from_roll_pitch(0.1, -0.2, AttitudeSource::Fusion);
        let a_world = Vector3::new(2.0, 1.0, 0.0);
        let spec = f.rotation.inverse() * (a_world + Vector3::new(0.0, 0.0, STANDARD_GRAVITY));
        let imu = ImuReading {
            accel_x: spec.x,
            accel_y: spec.y,
            accel_z: None,
            ..ImuReading::default()
        };
        let a = f
            .linear_acceleration(&imu, STANDARD_GRAVITY)
            .expect("finite");
        assert!((a - a_world).norm() < 1e-9, "{a:?}");
        let bad = ImuReading {
            accel_x: f64::NAN,
            ..imu
        };
        assert!(f.linear_acceleration(&bad, STANDARD_GRAVITY).is_none());
        let flat = GroundFrame::from_roll_pitch(0.0, 1.2, AttitudeSource::Fusion);
        assert!(flat.linear_acceleration(&imu, STANDARD_GRAVITY).is_none());
    }

    #[test]
    fn observation_falls_back_to_the_accelerometer_then_upright() {
        let mut obs = Observation::default();
        obs.raw.imu.accel_z = Some(STANDARD_GRAVITY);
        assert_eq!(
            GroundFrame::from_observation(&obs).source,
            AttitudeSource::Accelerometer
        );
        obs.attitude = Some(AttitudeEstimate {
            roll: f64::NAN,
            ..AttitudeEstimate::default()
        });
        assert_eq!(
            GroundFrame::from_observation(&obs).source,
            AttitudeSource::Accelerometer
        );
        obs.raw.imu.accel_x = f64::NAN;
        let f = GroundFrame::from_observation(&obs);
        assert_eq!(f.source, AttitudeSource::Assumed);
        assert_eq!(f.rotation, UnitQuaternion::identity());
        obs.attitude = Some(AttitudeEstimate {
            roll: 0.1,
            ..AttitudeEstimate::default()
        });
        assert_eq!(
            GroundFrame::from_observation(&obs).source,
            AttitudeSource::Fusion
        );
    }
}
