//! `ros2_bag`: a robot that replays a ROS 2 bag (MCAP storage, CDR messages) recorded
//! on a real robot, so the indicators can run on real data.
//!
//! # What the bag must contain
//!
//! | topic (config) | type | read |
//! | --- | --- | --- |
//! | `imu_topic` (`/imu/data`) | `sensor_msgs/msg/Imu` | `header.stamp`, `angular_velocity`, `linear_acceleration` |
//! | `gait.topic` (`/gait/state`) | `std_msgs/msg/Float64MultiArray` | `data[gait.phase]` (Θ, rad, in [-π, π]), `data[gait.v_x]`, `data[gait.v_y]`, `data[gait.v_theta]` (normalised commanded speed), `data[gait.walking]` (non-zero: stepping); its time is the message's publish time |
//! | `joint_states_topic` (`/joint_states`), only if `joint_names` is set | `sensor_msgs/msg/JointState` | `header.stamp`, `position` of each joint of `joint_names` |
//!
//! Every channel read must have message encoding `cdr`, schema encoding `ros2msg` and
//! the schema name above. Other topics are ignored. Compressed chunks may be zstd or
//! lz4.
//!
//! # Replay
//!
//! The IMU drives: one replay sample per IMU message, at its header stamp; time 0 is
//! the first IMU stamp. The gait state and joint positions are interpolated at each
//! IMU stamp from their own stamped streams ([`align`]); each control tick then
//! interpolates the samples as the `csv_log` robot does ([`crate::log_replay`]). IMU
//! axes and units are converted in one place, [`frames::imu_to_trunk`] (the identity
//! for REP 103 frames). Gaps, rate changes and stretches of the IMU not covered by
//! the other streams are reported ([`Ros2BagRobot::report`]), not errors.
//!
//! # Errors
//!
//! [`BagError`], each naming the file and, where there is one, the topic, the
//! message's index on its topic and the field: an unreadable file, a truncated or
//! corrupt MCAP (chunk CRCs are checked), an unsupported compression, a missing topic,
//! a wrong encoding or schema, header stamps that do not increase, non-finite values,
//! a joint missing from a `JointState`, a gait array shorter than its mapping.

pub mod align;
pub mod config;
pub mod error;
pub mod frames;
pub mod msgs;
pub mod report;
pub mod robot;
pub mod streams;
#[cfg(test)]
mod test_bag;
#[cfg(test)]
mod tests;

pub use config::{GaitMapping, ImuAxes, Ros2BagConfig};
pub use error::BagError;
pub use report::{BagReport, Gap, RateChange, StreamReport};
pub use robot::{Ros2BagRobot, read_bag};

use upright_core::config::ConfigError;
use upright_core::{BuildContext, PluginFactory, PluginRegistration, Robot};

/// Factory of the `ros2_bag` robot.
pub struct Ros2BagFactory;

impl PluginFactory for Ros2BagFactory {
    const NAME: &'static str = "ros2_bag";
    const DESCRIPTION: &'static str = "replays a ROS 2 bag (MCAP: sensor_msgs/Imu, gait state, joint states) recorded on a real robot";
    type Config = Ros2BagConfig;
    type Output = Box<dyn Robot>;

    fn build(config: Ros2BagConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        let path = ctx.base_dir.join(&config.path);
        let robot = Ros2BagRobot::open(&path, &config, ctx.control_dt)
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        Ok(Box::new(robot))
    }
}

inventory::submit!(PluginRegistration::of::<Ros2BagFactory>());
