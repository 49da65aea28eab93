//! # upright-robots
//!
//! Robots for upright: the simulated Jupp KidSize humanoid on rapier3d and a robot
//! that replays a CSV log recorded on real hardware.

pub mod error;
pub mod foot_sensors;
pub mod gait_engine;
pub mod ground_truth;
pub mod imu_model;
pub mod jupp_description;
pub mod jupp_robot;
pub mod kinematics;
pub mod leg_ik;
pub mod physics_world;
pub mod push;
pub mod servo;

pub use error::RobotsError;
pub use gait_engine::{GaitEngine, GaitOutput, GaitParams, StopParams};
pub use jupp_description::JuppDescription;
pub use jupp_robot::{JuppOptions, JuppRobot};
pub use kinematics::{JuppKinematics, KinematicTree};
pub use leg_ik::{LegInterface, LegKinematics};
pub mod jupp_plugin;
pub mod test_sequence;
pub mod walk_stats;

pub mod csv_log;

pub use csv_log::{CsvLog, CsvLogConfig, CsvLogRobot};
