//! The ROS 2 message types the bag robot reads, as serde structs in the field order of
//! their `.msg` definitions (CDR is positional), and their CDR decoding.
//!
//! A ROS 2 CDR payload is a 4-byte encapsulation header (representation id `00 01`
//! little-endian or `00 00` big-endian classic CDR, then 2 option bytes) followed by
//! the CDR data, aligned relative to the byte after the header.

use byteorder::{BigEndian, LittleEndian};
use serde::{Deserialize, Serialize};

/// Message encoding of ROS 2 channels in MCAP.
pub const MESSAGE_ENCODING: &str = "cdr";
/// Schema encoding of ROS 2 channels in MCAP (`.msg` text with its dependencies).
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// Schema name of [`Imu`].
pub const IMU: &str = "sensor_msgs/msg/Imu";
/// Schema name of [`JointState`].
pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";
/// Schema name of [`Float64MultiArray`].
pub const FLOAT64_MULTI_ARRAY: &str = "std_msgs/msg/Float64MultiArray";

/// `builtin_interfaces/msg/Time`: ROS time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds (since the Unix epoch for wall-clock time).
    pub sec: i32,
    /// Nanoseconds within the second, [0, 10⁹).
    pub nanosec: u32,
}

impl Time {
    /// The time in nanoseconds.
    pub fn nanos(self) -> i128 {
        i128::from(self.sec) * 1_000_000_000 + i128::from(self.nanosec)
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was measured.
    pub stamp: Time,
    /// Frame the data is expressed in.
    pub frame_id: String,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `sensor_msgs/msg/Imu` (REP 145: rates in rad/s, accelerations in m/s² including
/// gravity, both in the frame `header.frame_id`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and sensor frame.
    pub header: Header,
    /// Orientation estimate (not read).
    pub orientation: Quaternion,
    /// Row-major covariance; element 0 = -1: no orientation estimate.
    pub orientation_covariance: [f64; 9],
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3,
    /// Row-major covariance.
    pub angular_velocity_covariance: [f64; 9],
    /// Linear acceleration (specific force), m/s².
    pub linear_acceleration: Vector3,
    /// Row-major covariance.
    pub linear_acceleration_covariance: [f64; 9],
}

/// `sensor_msgs/msg/JointState`: per joint name, position (rad or m), velocity, effort;
/// the arrays are empty or as long as `name`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions, rad for revolute joints.
    pub position: Vec<f64>,
    /// Velocities (not read).
    pub velocity: Vec<f64>,
    /// Efforts (not read).
    pub effort: Vec<f64>,
}

/// `std_msgs/msg/MultiArrayDimension`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayDimension {
    /// Label.
    pub label: String,
    /// Size of the dimension.
    pub size: u32,
    /// Stride.
    pub stride: u32,
}

/// `std_msgs/msg/MultiArrayLayout`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiArrayLayout {
    /// Dimensions (not read).
    pub dim: Vec<MultiArrayDimension>,
    /// Padding elements at the front of `data` (not read).
    pub data_offset: u32,
}

/// `std_msgs/msg/Float64MultiArray`. It has no header: its time is the MCAP
/// message's publish time (see [`super::streams`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Float64MultiArray {
    /// Layout (not read).
    pub layout: MultiArrayLayout,
    /// The values.
    pub data: Vec<f64>,
}

/// Decodes a ROS 2 CDR payload (encapsulation header, then classic CDR).
///
/// # Errors
/// A message saying what is wrong: too short, an unsupported representation, or the
/// CDR decoder's error.
pub fn decode<'de, T: Deserialize<'de>>(data: &'de [u8]) -> Result<T, String> {
    let Some((header, body)) = data.split_first_chunk::<4>() else {
        return Err(format!(
            "{} bytes, shorter than the 4-byte CDR encapsulation header",
            data.len()
        ));
    };
    let decoded = match [header[0], header[1]] {
        [0, 1] => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        [0, 0] => cdr_encoding::from_bytes::<T, BigEndian>(body),
        id => {
            return Err(format!(
                "encapsulation {:02x}{:02x} is not classic CDR (00 00 or 00 01)",
                id[0], id[1]
            ));
        }
    };
    decoded.map(|(v, _)| v).map_err(|e| e.to_string())
}
