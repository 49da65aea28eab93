//! `ros2_bag`: a robot that replays a ROS 2 bag (MCAP storage, CDR messages) recorded
//! on a real robot, so the indicators can run on real data.
//!
//! # What the bag must contain
//!
//! | topic (config) | type | read |
//! | --- | --- | --- |
//! | `imu_topic` (`/imu/data`) | `sensor_msgs/msg/Imu` | `header.stamp`, `angular_velocity`, `linear_acceleration`; `orientation` if present (REP 145) and `imu_orientation`, as the reference attitude |
//! | `gait.topic` (`/gait/state`) | `std_msgs/msg/Float64MultiArray` | `data[gait.phase]` (Θ, rad, in [-π, π]), `data[gait.v_x]`, `data[gait.v_y]`, `data[gait.v_theta]` (normalised commanded speed), `data[gait.walking]` (non-zero: stepping); its time is the message's publish time |
//! | `joint_states_topic` (`/joint_states`), only if `joint_names` is set | `sensor_msgs/msg/JointState` | `header.stamp`, `position` of each joint of `joint_names` |
//!
//! Every channel read must have message encoding `cdr`, schema encoding `ros2msg`,
//! the schema name above and, in its schema text, the field layout of that type
//! ([`msg_definition`]; an empty schema text is accepted and reported). Other topics are ignored. Compressed chunks may be zstd or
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
pub mod msg_definition;
pub mod msgs;
pub mod report;
pub mod robot;
pub mod streams;
pub mod test_bag;
#[cfg(test)]
mod tests;

pub use config::{BagBody, GaitMapping, ImuAxes, Ros2BagConfig};
pub use error::BagError;
pub use report::{BagReport, Gap, RateChange, StreamReport};
pub use robot::{Ros2BagRobot, read_bag};

use upright_core::config::ConfigError;
use upright_core::{BuildContext, PluginFactory, PluginRegistration, Robot, RobotInfo};

/// Factory of the `ros2_bag` robot.
pub struct Ros2BagFactory;

impl PluginFactory for Ros2BagFactory {
    const NAME: &'static str = "ros2_bag";
    const DESCRIPTION: &'static str = "replays a ROS 2 bag (MCAP: sensor_msgs/Imu, gait state, joint states) recorded on a real robot";
    type Config = Ros2BagConfig;
    type Output = Box<dyn Robot>;

    fn build(config: Ros2BagConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        let mut config = config;
        let body = match &config.body {
            Some(b) => Some(body_info(b, &mut config.joint_names, ctx)?),
            None => None,
        };
        let path = ctx.base_dir.join(&config.path);
        let mut robot = Ros2BagRobot::open(&path, &config, ctx.control_dt)
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        if let Some(info) = &body {
            robot.set_body(info);
        }
        Ok(Box::new(robot))
    }
}

/// The description of the robot a bag was recorded on (its [`RobotInfo`], from the
/// simulated robot built from it), with `joint_names` made its joints: filled in
/// when empty, else checked to be the same joints in the same order (the
/// kinematics take the positions in that order).
fn body_info(
    body: &BagBody,
    joint_names: &mut Vec<String>,
    ctx: &BuildContext<'_>,
) -> Result<RobotInfo, ConfigError> {
    let preset = crate::jupp_plugin::PRESETS
        .iter()
        .find(|(n, _)| *n == body.robot)
        .map(|p| p.1)
        .ok_or_else(|| {
            ConfigError::Other(format!("body.robot: no shipped robot {:?}", body.robot))
        })?;
    let cfg = crate::jupp_plugin::JuppConfig {
        description: body.description.clone(),
        urdf: body.urdf.clone(),
        noise: false,
        ..Default::default()
    };
    let sim = cfg
        .build_preset(ctx, preset)
        .map_err(|e| ConfigError::Other(format!("body: {e}")))?;
    let info = sim.info().clone();
    if joint_names.is_empty() {
        joint_names.clone_from(&info.joint_names);
    } else if *joint_names != info.joint_names {
        let at = joint_names
            .iter()
            .zip(&info.joint_names)
            .position(|(a, b)| a != b)
            .unwrap_or(joint_names.len().min(info.joint_names.len()));
        return Err(ConfigError::Other(format!(
            "joint_names: with a body, the body's joints in its order ({}); joint_names[{at}] \
             is {:?}, the body's joint {at} {:?} (leave joint_names out to read the body's)",
            info.joint_names.join(", "),
            joint_names.get(at).map_or("(none)", String::as_str),
            info.joint_names.get(at).map_or("(none)", String::as_str),
        )));
    }
    Ok(info)
}

inventory::submit!(PluginRegistration::of::<Ros2BagFactory>());
