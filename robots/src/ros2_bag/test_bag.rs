//! Writes ROS 2 bags (MCAP, CDR) in memory with `mcap::Writer`, encoding the
//! messages with the serde structs of [`super::msgs`] and the canonical definitions
//! of [`super::msg_definition`]: for tests and benchmarks (`benches/bag_replay.rs`).
//! Not an API for recordings: it panics where writing into memory fails, which only
//! a bug can make it do. Real fixtures come from an independent writer
//! (`tests/fixtures/ros2_bag/write_bag.py`).

use std::collections::BTreeMap;
use std::io::Cursor;

use byteorder::{BigEndian, LittleEndian};
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;

use super::msgs::{
    Float64MultiArray, Header, Imu, JointState, MultiArrayDimension, MultiArrayLayout, Quaternion,
    Time, Vector3,
};

/// 1 s of ROS time, ns.
pub const SEC: i128 = 1_000_000_000;
/// The stamp the test bags start at, ns (a wall-clock time, as on a robot).
pub const START: i128 = 1_766_000_000 * SEC + 250_000_000;

/// Little-endian ROS 2 CDR: the encapsulation header `00 01 00 00`, then the data.
pub fn cdr<T: Serialize>(v: &T) -> Vec<u8> {
    let mut out = vec![0, 1, 0, 0];
    out.extend(cdr_encoding::to_vec::<T, LittleEndian>(v).expect("CDR encodes"));
    out
}

/// Big-endian ROS 2 CDR (`00 00 00 00`).
pub fn cdr_be<T: Serialize>(v: &T) -> Vec<u8> {
    let mut out = vec![0, 0, 0, 0];
    out.extend(cdr_encoding::to_vec::<T, BigEndian>(v).expect("CDR encodes"));
    out
}

/// ROS time of `ns`.
pub fn time(ns: i128) -> Time {
    Time {
        sec: i32::try_from(ns.div_euclid(SEC)).expect("stamp within i32 seconds"),
        nanosec: u32::try_from(ns.rem_euclid(SEC)).expect("below 1 s"),
    }
}

fn header(ns: i128) -> Header {
    Header {
        stamp: time(ns),
        frame_id: "imu_link".into(),
    }
}

/// An `Imu` stamped `ns` with rates `gyro` (rad/s) and accelerations `accel` (m/s²).
pub fn imu(ns: i128, gyro: [f64; 3], accel: [f64; 3]) -> Imu {
    let v = |a: [f64; 3]| Vector3 {
        x: a[0],
        y: a[1],
        z: a[2],
    };
    Imu {
        header: header(ns),
        orientation: Quaternion {
            w: 1.0,
            ..Quaternion::default()
        },
        orientation_covariance: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        angular_velocity: v(gyro),
        angular_velocity_covariance: [0.0; 9],
        linear_acceleration: v(accel),
        linear_acceleration_covariance: [0.0; 9],
    }
}

/// A `Float64MultiArray` with `data`.
pub fn array(data: Vec<f64>) -> Float64MultiArray {
    Float64MultiArray {
        layout: MultiArrayLayout {
            dim: vec![MultiArrayDimension {
                label: "gait".into(),
                size: u32::try_from(data.len()).expect("short"),
                stride: u32::try_from(data.len()).expect("short"),
            }],
            data_offset: 0,
        },
        data,
    }
}

/// A `JointState` stamped `ns` with positions by name.
pub fn joints(ns: i128, names: &[&str], positions: &[f64]) -> JointState {
    JointState {
        header: header(ns),
        name: names.iter().map(|n| n.to_string()).collect(),
        position: positions.to_vec(),
        velocity: Vec::new(),
        effort: Vec::new(),
    }
}

/// A bag being written.
pub struct TestBag {
    writer: Writer<Cursor<Vec<u8>>>,
    sequence: u32,
}

impl TestBag {
    /// An empty bag whose chunks use `compression`.
    pub fn new(compression: Option<Compression>) -> Self {
        let writer = WriteOptions::new()
            .compression(compression)
            .profile("ros2")
            .chunk_size(Some(4096))
            .create(Cursor::new(Vec::new()))
            .expect("MCAP writer");
        Self {
            writer,
            sequence: 0,
        }
    }

    /// Adds a channel on `topic` with schema `schema` (encoding `schema_encoding`,
    /// its canonical definition text, empty for types the robot does not decode) and
    /// message encoding `message_encoding`; returns its id.
    pub fn channel_as(
        &mut self,
        topic: &str,
        schema: &str,
        schema_encoding: &str,
        message_encoding: &str,
    ) -> u16 {
        let text = super::msg_definition::canonical_definition(schema);
        self.channel_with_text(topic, schema, schema_encoding, message_encoding, &text)
    }

    /// As [`Self::channel_as`] with the schema text `text`.
    pub fn channel_with_text(
        &mut self,
        topic: &str,
        schema: &str,
        schema_encoding: &str,
        message_encoding: &str,
        text: &str,
    ) -> u16 {
        let schema_id = self
            .writer
            .add_schema(schema, schema_encoding, text.as_bytes())
            .expect("schema");
        self.writer
            .add_channel(schema_id, topic, message_encoding, &BTreeMap::new())
            .expect("channel")
    }

    /// Adds a ROS 2 channel (`ros2msg` schema, `cdr` messages).
    pub fn channel(&mut self, topic: &str, schema: &str) -> u16 {
        self.channel_as(topic, schema, "ros2msg", "cdr")
    }

    /// Writes `data` on `channel`, logged (and published) at `ns`.
    pub fn write(&mut self, channel: u16, ns: i128, data: &[u8]) {
        let t = u64::try_from(ns).expect("non-negative time");
        self.sequence += 1;
        self.writer
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: channel,
                    sequence: self.sequence,
                    log_time: t,
                    publish_time: t,
                },
                data,
            )
            .expect("message");
    }

    /// Finishes the file and returns its bytes.
    pub fn finish(mut self) -> Vec<u8> {
        self.writer.finish().expect("finish");
        self.writer.into_inner().into_inner()
    }
}
