//! Reading an MCAP file into the stamped streams the replay needs: the IMU, the gait
//! state and (optionally) the joint positions, each checked message by message.
//!
//! Time of a message: `header.stamp` for `Imu` and `JointState`. A
//! `Float64MultiArray` has no header; its time is the MCAP message's `publish_time`
//! (rosbag2 records the publisher's send time there), or its `log_time` (the
//! recorder's receive time) when `publish_time` is 0. All are ROS time in ns.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

use mcap::{Channel, MessageStream, read::Options};
use nalgebra::UnitQuaternion;
use upright_core::ImuReading;

use super::config::Ros2BagConfig;
use super::error::BagError;
use super::frames::imu_to_trunk;
use super::msg_definition;
use super::msgs::{self, Float64MultiArray, Imu, JointState};

/// A value with its time, ns of ROS time.
#[derive(Clone, Debug, PartialEq)]
pub struct Stamped<T> {
    /// Stamp, ns.
    pub ns: i128,
    /// The value.
    pub value: T,
}

/// The gait state read from one message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitValues {
    /// Gait phase, rad, in [-π, π].
    pub phase: f64,
    /// Normalised commanded speed `[v_x, v_y, v_θ]`.
    pub speed: [f64; 3],
    /// Stepping or not.
    pub walking: bool,
}

/// The streams of one bag, each in file order with strictly increasing stamps.
#[derive(Clone, Debug, PartialEq)]
pub struct BagStreams {
    /// IMU readings in upright's trunk frame (at least one).
    pub imu: Vec<Stamped<ImuReading>>,
    /// The IMU's own attitude estimate of each IMU message, as the trunk's roll and
    /// pitch relative to gravity (rad, the signs of `GroundTruth`), where the message
    /// carries one and `imu_orientation` asks for it; one per `imu` entry.
    pub imu_attitude: Vec<Option<[f64; 2]>>,
    /// Gait state (at least one).
    pub gait: Vec<Stamped<GaitValues>>,
    /// Joint positions in the order of `joint_names`; empty if `joint_names` is.
    pub joints: Vec<Stamped<Vec<f64>>>,
    /// Topics read whose schema text was empty, so that their field layout could not
    /// be checked.
    pub unchecked_definitions: Vec<String>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Imu,
    Gait,
    Joints,
}

impl Role {
    fn schema(self) -> &'static str {
        match self {
            Role::Imu => msgs::IMU,
            Role::Gait => msgs::FLOAT64_MULTI_ARRAY,
            Role::Joints => msgs::JOINT_STATE,
        }
    }
}

/// Context for the errors of one message.
struct At<'a> {
    path: &'a Path,
    topic: &'a str,
    index: usize,
}

impl At<'_> {
    fn field(&self, field: impl Into<String>, message: impl Into<String>) -> BagError {
        BagError::Field {
            path: self.path.to_path_buf(),
            topic: self.topic.to_string(),
            index: self.index,
            field: field.into(),
            message: message.into(),
        }
    }

    fn finite(&self, field: &str, v: f64) -> Result<f64, BagError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.field(field, format!("{v} is not finite")))
        }
    }

    fn decode<'d, T: serde::Deserialize<'d>>(&self, data: &'d [u8]) -> Result<T, BagError> {
        msgs::decode(data).map_err(|message| BagError::Decode {
            path: self.path.to_path_buf(),
            topic: self.topic.to_string(),
            index: self.index,
            type_name: std::any::type_name::<T>()
                .rsplit("::")
                .next()
                .unwrap_or("message")
                .to_string(),
            message,
        })
    }
}

/// Checks a channel's encodings, schema name and schema text (its field layout,
/// [`msg_definition::check_definition`]); `Ok(false)` if the schema text is empty,
/// so that the layout could not be checked.
fn check_channel(path: &Path, channel: &Channel<'_>, role: Role) -> Result<bool, BagError> {
    let err = |expected: String, found: String| BagError::Schema {
        path: path.to_path_buf(),
        topic: channel.topic.clone(),
        expected,
        found,
    };
    if channel.message_encoding != msgs::MESSAGE_ENCODING {
        return Err(err(
            format!("message encoding {:?}", msgs::MESSAGE_ENCODING),
            format!("{:?}", channel.message_encoding),
        ));
    }
    let Some(schema) = &channel.schema else {
        return Err(err(
            format!("schema {:?}", role.schema()),
            "no schema".into(),
        ));
    };
    if schema.encoding != msgs::SCHEMA_ENCODING {
        return Err(err(
            format!("schema encoding {:?}", msgs::SCHEMA_ENCODING),
            format!("{:?}", schema.encoding),
        ));
    }
    if schema.name != role.schema() {
        return Err(err(
            format!("schema {:?}", role.schema()),
            format!("{:?}", schema.name),
        ));
    }
    let Ok(text) = std::str::from_utf8(&schema.data) else {
        return Err(err(
            format!("{} definition text", role.schema()),
            "schema data that is not UTF-8".into(),
        ));
    };
    msg_definition::check_definition(role.schema(), text).map_err(|found| {
        err(
            format!("the {} field layout upright decodes", role.schema()),
            format!("a definition that differs: {found}"),
        )
    })
}

/// Maps `joint_names` to positions in a `JointState`, reusing the last message's map
/// while the names do not change.
#[derive(Default)]
struct JointMap {
    names: Vec<String>,
    index: Vec<usize>,
}

impl JointMap {
    fn positions(
        &mut self,
        wanted: &[String],
        msg: &JointState,
        at: &At<'_>,
    ) -> Result<Vec<f64>, BagError> {
        if self.names != msg.name {
            self.index.clear();
            for joint in wanted {
                let Some(i) = msg.name.iter().position(|n| n == joint) else {
                    self.names.clear();
                    return Err(BagError::MissingJoint {
                        path: at.path.to_path_buf(),
                        topic: at.topic.to_string(),
                        index: at.index,
                        joint: joint.clone(),
                        names: msg.name.clone(),
                    });
                };
                self.index.push(i);
            }
            self.names.clone_from(&msg.name);
        }
        if msg.position.len() != msg.name.len() {
            return Err(at.field(
                "position",
                format!(
                    "{} positions for {} names",
                    msg.position.len(),
                    msg.name.len()
                ),
            ));
        }
        wanted
            .iter()
            .zip(&self.index)
            .map(|(joint, &i)| {
                at.finite(&format!("position[{i}] (joint `{joint}`)"), msg.position[i])
            })
            .collect()
    }
}

fn gait_values(
    msg: &Float64MultiArray,
    cfg: &Ros2BagConfig,
    at: &At<'_>,
) -> Result<GaitValues, BagError> {
    let fields = cfg.gait.fields();
    let needed = fields.iter().map(|f| f.1).max().unwrap_or(0);
    if msg.data.len() <= needed {
        return Err(BagError::ShortArray {
            path: at.path.to_path_buf(),
            topic: at.topic.to_string(),
            index: at.index,
            len: msg.data.len(),
            needed,
        });
    }
    let [phase, v_x, v_y, v_theta, walking] =
        fields.map(|(name, i)| at.finite(&format!("data[{i}] (gait.{name})"), msg.data[i]));
    let phase = phase?;
    if !(-PI - 1e-9..=PI + 1e-9).contains(&phase) {
        return Err(at.field(
            format!("data[{}] (gait.phase)", cfg.gait.phase),
            format!("{phase} is outside [-π, π]"),
        ));
    }
    Ok(GaitValues {
        phase,
        speed: [v_x?, v_y?, v_theta?],
        walking: walking? != 0.0,
    })
}

/// The trunk's roll and pitch (rad) from the IMU's orientation estimate, if the
/// message has one: REP 145's `orientation_covariance[0] = -1` says it has none, and
/// so does an all-zero quaternion (drivers without a filter publish it). The
/// orientation is the IMU frame's in a z-up world; the trunk's is that turned back
/// by the mount.
fn imu_attitude(
    msg: &Imu,
    mount: Option<&UnitQuaternion<f64>>,
    at: &At<'_>,
) -> Result<Option<[f64; 2]>, BagError> {
    if msg.orientation_covariance[0] == -1.0 {
        return Ok(None);
    }
    let o = msg.orientation;
    let q = [
        at.finite("orientation.w", o.w)?,
        at.finite("orientation.x", o.x)?,
        at.finite("orientation.y", o.y)?,
        at.finite("orientation.z", o.z)?,
    ];
    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    if norm < 0.5 {
        return Ok(None);
    }
    let world_imu =
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    let world_trunk = match mount {
        Some(mount) => world_imu * mount.inverse(),
        None => world_imu,
    };
    let (roll, pitch, _) = crate::ground_truth::attitude(&world_trunk);
    Ok(Some([roll, pitch]))
}

fn imu_reading(
    msg: &Imu,
    cfg: &Ros2BagConfig,
    mount: Option<&UnitQuaternion<f64>>,
    at: &At<'_>,
) -> Result<ImuReading, BagError> {
    let w = msg.angular_velocity;
    let a = msg.linear_acceleration;
    let mut used = vec![
        ("angular_velocity.x", w.x),
        ("angular_velocity.y", w.y),
        ("linear_acceleration.x", a.x),
        ("linear_acceleration.y", a.y),
    ];
    if cfg.imu_axes.gyro_yaw {
        used.push(("angular_velocity.z", w.z));
    }
    if cfg.imu_axes.accel_z {
        used.push(("linear_acceleration.z", a.z));
    }
    for (field, v) in used {
        at.finite(field, v)?;
    }
    Ok(imu_to_trunk(w, a, cfg.imu_axes, mount))
}

/// Appends `value` at `ns` after checking the stamp increases.
fn push_stamped<T>(
    stream: &mut Vec<Stamped<T>>,
    ns: i128,
    value: T,
    at: &At<'_>,
) -> Result<(), BagError> {
    if let Some(last) = stream.last()
        && ns <= last.ns
    {
        return Err(BagError::Stamp {
            path: at.path.to_path_buf(),
            topic: at.topic.to_string(),
            index: at.index,
            stamp: ns as f64 * 1e-9,
            previous: last.ns as f64 * 1e-9,
        });
    }
    stream.push(Stamped { ns, value });
    Ok(())
}

/// Reads the streams of an MCAP file held in memory; `path` is used in messages.
///
/// Chunk CRCs are checked; messages on other topics are skipped undecoded.
///
/// # Errors
/// A [`BagError`] naming the file and, where there is one, topic, message and field.
pub fn read_streams(
    bytes: &[u8],
    path: &Path,
    cfg: &Ros2BagConfig,
) -> Result<BagStreams, BagError> {
    let mcap_err = |e: mcap::McapError| BagError::Mcap {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let stream = MessageStream::new_with_options(bytes, Options::ValidateChunkCrcs.into())
        .map_err(mcap_err)?;
    let read_joints = !cfg.joint_names.is_empty();
    let mut found: BTreeMap<u16, String> = BTreeMap::new();
    let mut checked: Vec<u16> = Vec::new();
    let mut streams = BagStreams {
        imu: Vec::new(),
        imu_attitude: Vec::new(),
        gait: Vec::new(),
        joints: Vec::new(),
        unchecked_definitions: Vec::new(),
    };
    let mut counts = [0usize; 3];
    let mut joint_map = JointMap::default();
    // The IMU mount, turned into a rotation once for the whole bag.
    let mount = cfg.imu_mount();
    for msg in stream {
        let msg = msg.map_err(mcap_err)?;
        let channel = &msg.channel;
        found.entry(channel.id).or_insert_with(|| {
            let schema = channel
                .schema
                .as_ref()
                .map_or("no schema", |s| s.name.as_str());
            format!("{} [{schema}]", channel.topic)
        });
        let role = if channel.topic == cfg.imu_topic {
            Role::Imu
        } else if channel.topic == cfg.gait.topic {
            Role::Gait
        } else if read_joints && channel.topic == cfg.joint_states_topic {
            Role::Joints
        } else {
            continue;
        };
        if !checked.contains(&channel.id) {
            if !check_channel(path, channel, role)? {
                streams.unchecked_definitions.push(channel.topic.clone());
            }
            checked.push(channel.id);
        }
        let count = &mut counts[role as usize];
        let at = At {
            path,
            topic: &channel.topic,
            index: *count,
        };
        *count += 1;
        match role {
            Role::Imu => {
                let m: Imu = at.decode(&msg.data)?;
                let reading = imu_reading(&m, cfg, mount.as_ref(), &at)?;
                let attitude = if cfg.imu_orientation {
                    imu_attitude(&m, mount.as_ref(), &at)?
                } else {
                    None
                };
                push_stamped(&mut streams.imu, m.header.stamp.nanos(), reading, &at)?;
                streams.imu_attitude.push(attitude);
            }
            Role::Gait => {
                let m: Float64MultiArray = at.decode(&msg.data)?;
                let values = gait_values(&m, cfg, &at)?;
                let ns = if msg.publish_time != 0 {
                    msg.publish_time
                } else {
                    msg.log_time
                };
                push_stamped(&mut streams.gait, i128::from(ns), values, &at)?;
            }
            Role::Joints => {
                let m: JointState = at.decode(&msg.data)?;
                let q = joint_map.positions(&cfg.joint_names, &m, &at)?;
                push_stamped(&mut streams.joints, m.header.stamp.nanos(), q, &at)?;
            }
        }
    }
    let missing = |topic: &str, what: &str| BagError::MissingTopic {
        path: path.to_path_buf(),
        topic: topic.to_string(),
        what: what.to_string(),
        found: found.values().cloned().collect(),
    };
    if streams.imu.is_empty() {
        return Err(missing(&cfg.imu_topic, "imu_topic, sensor_msgs/msg/Imu"));
    }
    if streams.gait.is_empty() {
        return Err(missing(
            &cfg.gait.topic,
            "gait.topic, std_msgs/msg/Float64MultiArray",
        ));
    }
    if read_joints && streams.joints.is_empty() {
        return Err(missing(
            &cfg.joint_states_topic,
            "joint_states_topic, sensor_msgs/msg/JointState",
        ));
    }
    Ok(streams)
}
