//! Errors reading a ROS 2 bag: each names the file, and the topic, message and field
//! where there is one.

use std::path::PathBuf;

/// Errors reading a ROS 2 bag.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BagError {
    /// The file cannot be read.
    #[error("{}: cannot read: {message}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// OS message.
        message: String,
    },
    /// The MCAP container is truncated, corrupt or uses an unsupported compression
    /// (the `mcap` crate's message).
    #[error("{}: not a readable MCAP file: {message}", path.display())]
    Mcap {
        /// File.
        path: PathBuf,
        /// What the MCAP reader reported.
        message: String,
    },
    /// A topic the config names has no channel (or no message) in the file.
    #[error("{}: no messages on topic `{topic}` ({what}); the file has: {}", path.display(), if found.is_empty() { "no topics".to_string() } else { found.join(", ") })]
    MissingTopic {
        /// File.
        path: PathBuf,
        /// Topic looked for.
        topic: String,
        /// What the topic is for, e.g. `imu_topic`.
        what: String,
        /// Topics present, `topic [type]`.
        found: Vec<String>,
    },
    /// A channel's message encoding, schema encoding or schema name is not the
    /// expected one.
    #[error("{}: topic `{topic}`: expected {expected}, found {found}", path.display())]
    Schema {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// What was expected, e.g. `schema "sensor_msgs/msg/Imu"`.
        expected: String,
        /// What the channel has.
        found: String,
    },
    /// A message cannot be decoded as CDR of its type.
    #[error("{}: topic `{topic}`, message {index}: cannot decode {type_name}: {message}", path.display())]
    Decode {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// 0-based index of the message on its topic, in file order.
        index: usize,
        /// Message type.
        type_name: String,
        /// Decoder message.
        message: String,
    },
    /// A message's header stamp is not after the previous one on its topic.
    #[error("{}: topic `{topic}`, message {index}: header stamp {stamp} s is not after the previous message's {previous} s", path.display())]
    Stamp {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// 0-based index of the message on its topic, in file order.
        index: usize,
        /// This message's stamp, s (ROS time).
        stamp: f64,
        /// The previous message's stamp, s.
        previous: f64,
    },
    /// A field that is read is NaN or infinite, or out of its range.
    #[error("{}: topic `{topic}`, message {index}, field `{field}`: {message}", path.display())]
    Field {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// 0-based index of the message on its topic, in file order.
        index: usize,
        /// Field, e.g. `linear_acceleration.x`, `data[3] (gait.v_theta)`.
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// A joint of `joint_names` is not in a `JointState` message.
    #[error("{}: topic `{topic}`, message {index}: no position of joint `{joint}` (the message names: {})", path.display(), names.join(", "))]
    MissingJoint {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// 0-based index of the message on its topic, in file order.
        index: usize,
        /// The joint missing.
        joint: String,
        /// Joints the message has positions for.
        names: Vec<String>,
    },
    /// A `Float64MultiArray` is shorter than the largest index of the gait mapping.
    #[error("{}: topic `{topic}`, message {index}: `data` has {len} values, the gait mapping reads index {needed}", path.display())]
    ShortArray {
        /// File.
        path: PathBuf,
        /// Topic.
        topic: String,
        /// 0-based index of the message on its topic, in file order.
        index: usize,
        /// Length of `data`.
        len: usize,
        /// Largest index the mapping reads.
        needed: usize,
    },
}
