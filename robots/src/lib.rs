//! # upright-robots
//!
//! Robots for upright: the simulated Jupp KidSize humanoid on rapier3d and a robot
//! that replays a CSV log recorded on real hardware.
//!
//! ## Jupp (plugin `jupp`)
//!
//! - **Body** (`data/jupp.urdf`, primitive shapes, loaded with `rapier3d-urdf` as one
//!   multibody): 2.30 kg, about 0.59 m tall standing, 19 revolute joints (per leg hip
//!   yaw/roll/pitch, knee, ankle pitch/roll; per arm shoulder pitch/roll, elbow; a trunk
//!   pitch joint between trunk and pelvis). Soles 10 cm × 6 cm, friction 0.9. The trunk
//!   is the multibody root and carries the IMU. Self-contacts are off (legs may pass
//!   through each other); every link collides with the ground and walls.
//! - **Framework data** (`data/jupp.ron`): joint roles and order, servo gains and
//!   limits, IMU mount, push points, gait and IMU parameters. Both files are embedded;
//!   the plugin config may name other files relative to the scenario directory.
//! - **Servos** ([`servo`]): rapier `MotorModel::ForceBased` PD, legs 60 N·m/rad,
//!   0.6 N·m·s/rad, 4 N·m; arms 30, 0.3, 2 N·m; set points rate-limited to 7 rad/s;
//!   encoders 4096 counts/turn; torque estimate from the PD law.
//! - **Gait** ([`gait_engine`], [`leg_ik`]): Behnke's leg interface and motion
//!   primitives, closed-form leg IK, 1.75 Hz (3.5 steps/s), acceleration limits, 3 s
//!   start ramp, stop with a longer last step and crouch.
//! - **Sensors** ([`imu_model`], [`foot_sensors`]): dual-axis accelerometer and
//!   roll/pitch gyros with bandwidth, noise, bias, drift, range and quantisation; foot
//!   force sensors from contact impulses.
//! - **Physics**: dt 1 ms, 1 solver iteration, 8 internal PGS iterations, no default
//!   damping on the free root or the joints.
//!
//! ## Measured
//!
//! What Jupp does with these parameters (speeds, trunk sway, push curves, fall times,
//! run time, rapier's behaviour on this model) is measured in docs/jupp.md.

pub mod error;
pub mod fk_pass;
pub mod foot_sensors;
pub mod gait_engine;
pub mod ground_truth;
mod impact_meter;
pub mod imu_model;
mod jupp_build;
pub mod jupp_description;
pub mod jupp_robot;
pub mod kinematics;
pub mod leg_ik;
pub mod physics_world;
pub mod push;
pub mod robot_summary;
mod scene_shapes;
pub mod servo;
pub mod urdf_prepare;

pub use error::RobotBuildError;
/// The error type under its former name.
#[deprecated(
    note = "renamed `RobotBuildError` (beside core's `RobotError`, the error of a running robot)"
)]
pub type RobotsError = RobotBuildError;
pub use gait_engine::{GaitEngine, GaitOutput, GaitParams, StepGeometry, StopParams};
pub use jupp_description::JuppDescription;
pub use jupp_robot::{JuppOptions, JuppRobot};
pub use kinematics::{HalfAngleTable, JuppKinematics, KinematicTree};
pub use leg_ik::{LegInterface, LegKinematics};
pub mod jupp_plugin;
pub mod test_sequence;
pub mod walk_stats;

pub mod csv_log;
pub mod log_replay;
pub mod ros2_bag;

pub use csv_log::{CsvLog, CsvLogConfig, CsvLogRobot};
