//! # upright-robots
//!
//! Robots for upright: the simulated Jupp KidSize humanoid on rapier3d and a robot
//! that replays a CSV log recorded on real hardware.

pub mod csv_log;

pub use csv_log::{CsvLog, CsvLogConfig, CsvLogRobot};
