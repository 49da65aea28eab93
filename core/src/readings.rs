//! Raw readings: what a robot's own sensors deliver each control tick.
//!
//! Frames: the *trunk frame* is fixed to the trunk at the IMU, x forward, y left, z up
//! when the robot stands upright. Angles are in radians, rates in rad/s, accelerations
//! in m/s², forces in N, positions in m. Roll is about x (positive: left side up, i.e.
//! the trunk leans to the right), pitch is about y (positive: the trunk leans forward).

use serde::{Deserialize, Serialize};

/// One sample of the trunk inertial measurement unit.
///
/// The accelerometer measures *specific force* (acceleration minus gravity) in the trunk
/// frame: a robot standing upright reads `(0, 0, +9.81)`. A dual-axis sensor such as the
/// paper's ADXL203 has no z axis: `accel_z` is then `None`. Likewise the paper's robot
/// has gyros only for roll and pitch, so `gyro_z` (yaw rate) is optional.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ImuReading {
    /// Specific force along trunk x (forward), m/s².
    pub accel_x: f64,
    /// Specific force along trunk y (left), m/s².
    pub accel_y: f64,
    /// Specific force along trunk z (up), m/s², if the sensor has that axis.
    pub accel_z: Option<f64>,
    /// Roll rate, rotation about trunk x, rad/s (positive: left side moving up).
    pub gyro_roll: f64,
    /// Pitch rate, rotation about trunk y, rad/s (positive: leaning forward faster).
    pub gyro_pitch: f64,
    /// Yaw rate about trunk z, rad/s (positive: turning left), if measured.
    pub gyro_yaw: Option<f64>,
}

/// Force measured under one sole, in that sole's frame (x forward, y left, origin at the
/// sole centre on its bottom face).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FootForceReading {
    /// Total normal force pressing the sole onto the ground, N (≥ 0).
    pub normal_force: f64,
    /// Centre of pressure in the sole frame, m; meaningless when `normal_force` is ~0.
    pub cop_x: f64,
    /// Centre of pressure in the sole frame, m.
    pub cop_y: f64,
}

/// State of the gait engine as the robot's own controller knows it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaitReading {
    /// Gait phase Θ in [-π, π). Θ = ±π: left single support; Θ = 0: right single
    /// support; Θ = ±π/2: double support (docs/method.md §2).
    pub phase: f64,
    /// The gait speed actually commanded now, normalised, `[v_x, v_y, v_θ]` in
    /// [-1, 1]³ (x forward, y left, θ turning left); after speed-change limits.
    pub speed: [f64; 3],
    /// True while the gait engine is stepping; false when standing or stopped.
    pub walking: bool,
    /// Number of completed gait periods since the start (wraps of Θ from +π to -π).
    pub period: u64,
}

/// Everything the robot's sensors report in one control tick. Plugins see only this
/// (plus what sensor plugins derive from it), never the simulator's ground truth.
///
/// `clone_from` reuses the vectors' buffers, so the pipeline's per-tick copy does not
/// allocate.
#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RawReadings {
    /// Robot time of the sample, s since the start of the run.
    pub t: f64,
    /// Trunk IMU.
    pub imu: ImuReading,
    /// Joint encoder angles, rad, in the order of `RobotInfo::joint_names`.
    pub joint_positions: Vec<f64>,
    /// Estimated joint torques (from the servo control law), N·m; empty if unknown.
    pub joint_torques: Vec<f64>,
    /// Foot force sensors `[left, right]`, if the robot has them.
    pub feet: Option<[FootForceReading; 2]>,
    /// Gait engine state.
    pub gait: GaitReading,
}

impl Clone for RawReadings {
    fn clone(&self) -> Self {
        Self {
            t: self.t,
            imu: self.imu,
            joint_positions: self.joint_positions.clone(),
            joint_torques: self.joint_torques.clone(),
            feet: self.feet,
            gait: self.gait,
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.t = source.t;
        self.imu = source.imu;
        self.joint_positions.clone_from(&source.joint_positions);
        self.joint_torques.clone_from(&source.joint_torques);
        self.feet = source.feet;
        self.gait = source.gait;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(n: usize, k: f64) -> RawReadings {
        RawReadings {
            t: k,
            imu: ImuReading {
                accel_x: k,
                ..ImuReading::default()
            },
            joint_positions: (0..n).map(|i| k + i as f64).collect(),
            joint_torques: (0..n).map(|i| k - i as f64).collect(),
            feet: Some([FootForceReading::default(); 2]),
            gait: GaitReading {
                phase: k,
                ..GaitReading::default()
            },
        }
    }

    #[test]
    fn clone_from_copies_every_field_and_keeps_the_buffers() {
        let src = sample(19, 2.0);
        let mut dst = sample(19, 1.0);
        let buffer = dst.joint_positions.as_ptr();
        dst.clone_from(&src);
        assert_eq!(dst, src);
        assert_eq!(dst.joint_positions.as_ptr(), buffer);
        assert_eq!(src.clone(), src);
        // Shorter and longer sources too.
        dst.clone_from(&sample(3, 4.0));
        assert_eq!(dst, sample(3, 4.0));
        dst.clone_from(&sample(25, 5.0));
        assert_eq!(dst, sample(25, 5.0));
    }
}
