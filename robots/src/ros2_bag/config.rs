//! Config of the `ros2_bag` robot: which file, which topics, which fields.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::config::Validate;
use upright_core::config::check;

/// Config of the `ros2_bag` robot. The control period is the scenario's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ros2BagConfig {
    /// Path of the MCAP file (`ros2 bag record -s mcap`), relative to the scenario's
    /// directory. Required.
    pub path: PathBuf,
    /// Topic of the trunk IMU, `sensor_msgs/msg/Imu` (default `/imu/data`). Its
    /// messages drive the replay: one sample per message, at its header stamp.
    pub imu_topic: String,
    /// Which IMU axes the robot's sensor really has (a dual-axis accelerometer or a
    /// roll/pitch gyro publishes 0 on the others); default: all.
    pub imu_axes: ImuAxes,
    /// How the IMU is mounted: the orientation of the IMU message's frame in the
    /// trunk frame, as roll, pitch, yaw in rad (the URDF `rpy` convention: about the
    /// trunk's x, then y, then z; a board turned 90° to the left is `(0, 0, 1.5708)`).
    /// Default `(0, 0, 0)`: the IMU frame is the trunk frame (REP 103 axes). With a
    /// missing axis (`imu_axes`) only a turn about z is possible.
    pub imu_mount_rpy: [f64; 3],
    /// Read the IMU's own orientation estimate, in the messages that carry one, as
    /// the reference attitude of the replay (the `truth.roll` and `truth.pitch`
    /// columns, for the fusion's error against it; a recording's reference, never
    /// shown to plugins). Default true; REP 145's `orientation_covariance[0] = -1`
    /// marks a message without one.
    pub imu_orientation: bool,
    /// Topic of the joint encoders, `sensor_msgs/msg/JointState` (default
    /// `/joint_states`); read only when `joint_names` is not empty.
    pub joint_states_topic: String,
    /// The robot's joints, in the order of `RobotInfo::joint_names` and
    /// `RawReadings::joint_positions`, as named in the `JointState` messages. Empty
    /// (the default): joint states are not read.
    pub joint_names: Vec<String>,
    /// Where the gait phase and speed are published.
    pub gait: GaitMapping,
    /// The robot the bag was recorded on, for its kinematics (the `zmp` and
    /// `capture_point` indicators need them): its joints are read from the
    /// `JointState` messages by their URDF names. Default: none (no kinematics;
    /// `joint_names` alone reads joint positions without a body).
    pub body: Option<BagBody>,
    /// Name of the robot the bag comes from; learned models are checked against
    /// `model_key` (default "jupp-v2", a recording of the Jupp robot's gait).
    pub model_key: String,
    /// Nominal gait frequency of the recorded robot, Hz (default 1.75).
    pub gait_frequency: f64,
}

impl Default for Ros2BagConfig {
    fn default() -> Self {
        Self {
            path: PathBuf::new(),
            imu_topic: "/imu/data".into(),
            imu_axes: ImuAxes::default(),
            joint_states_topic: "/joint_states".into(),
            joint_names: Vec::new(),
            gait: GaitMapping::default(),
            imu_mount_rpy: [0.0; 3],
            imu_orientation: true,
            body: None,
            model_key: "jupp-v2".into(),
            gait_frequency: 1.75,
        }
    }
}

/// The robot description a bag was recorded on: a shipped robot, or a team's own
/// URDF and description (as the `humanoid` robot type takes them).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BagBody {
    /// A shipped robot (`jupp`, `op3`), whose files are used where `description` and
    /// `urdf` give none (default `jupp`).
    pub robot: String,
    /// The RON description file, relative to the scenario's directory.
    pub description: Option<String>,
    /// The URDF file, relative to the scenario's directory.
    pub urdf: Option<String>,
}

impl Default for BagBody {
    fn default() -> Self {
        Self {
            robot: "jupp".into(),
            description: None,
            urdf: None,
        }
    }
}

/// The optional IMU axes (upright's `ImuReading::accel_z` and `gyro_yaw`): `false`
/// ignores the bag's value and replays the axis as absent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuAxes {
    /// The accelerometer measures along trunk z (default true).
    pub accel_z: bool,
    /// The gyro measures the yaw rate (default true).
    pub gyro_yaw: bool,
}

impl Default for ImuAxes {
    fn default() -> Self {
        Self {
            accel_z: true,
            gyro_yaw: true,
        }
    }
}

/// The gait state as a `std_msgs/msg/Float64MultiArray`: the index of each value in
/// its `data`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitMapping {
    /// Topic (default `/gait/state`).
    pub topic: String,
    /// Index of the gait phase Θ, rad in [-π, π] (Θ = ±π left single support, 0
    /// right); default 0.
    pub phase: usize,
    /// Index of the commanded forward speed, normalised to [-1, 1]; default 1.
    pub v_x: usize,
    /// Index of the commanded sideways speed (left positive), normalised; default 2.
    pub v_y: usize,
    /// Index of the commanded turning speed (left positive), normalised; default 3.
    pub v_theta: usize,
    /// Index of the walking flag (non-zero while the gait steps); default 4.
    pub walking: usize,
}

impl Default for GaitMapping {
    fn default() -> Self {
        Self {
            topic: "/gait/state".into(),
            phase: 0,
            v_x: 1,
            v_y: 2,
            v_theta: 3,
            walking: 4,
        }
    }
}

impl GaitMapping {
    /// The indices as `(field name, index)`, in the order phase, v_x, v_y, v_theta,
    /// walking.
    pub fn fields(&self) -> [(&'static str, usize); 5] {
        [
            ("phase", self.phase),
            ("v_x", self.v_x),
            ("v_y", self.v_y),
            ("v_theta", self.v_theta),
            ("walking", self.walking),
        ]
    }
}

impl Validate for Ros2BagConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if self.path.as_os_str().is_empty() {
            return Err(FieldError::new(
                "path",
                "",
                "give the MCAP file's path, relative to the scenario file",
            ));
        }
        for (field, topic) in [
            ("imu_topic", &self.imu_topic),
            ("joint_states_topic", &self.joint_states_topic),
            ("gait.topic", &self.gait.topic),
        ] {
            if topic.is_empty() {
                return Err(FieldError::new(field, topic, "give a topic name"));
            }
        }
        if let Some(i) = self.joint_names.iter().position(String::is_empty) {
            return Err(FieldError::new(
                format!("joint_names[{i}]"),
                "",
                "give the joint's name as in the JointState messages",
            ));
        }
        if let Some((i, j)) = check::first_repeat(&self.joint_names, |n| n) {
            return Err(FieldError::new(
                format!("joint_names[{i}]"),
                &self.joint_names[i],
                format!("repeats joint_names[{j}]"),
            ));
        }
        let fields = self.gait.fields();
        if let Some((i, j)) = check::first_repeat(&fields, |f| f.1) {
            return Err(FieldError::new(
                format!("gait.{}", fields[i].0),
                fields[i].1,
                format!("is also the index of gait.{}", fields[j].0),
            ));
        }
        for (i, v) in self.imu_mount_rpy.iter().enumerate() {
            check::in_range(&format!("imu_mount_rpy[{i}]"), *v, -7.0, 7.0)?;
        }
        let tilted = self.imu_mount_rpy[0] != 0.0 || self.imu_mount_rpy[1] != 0.0;
        if tilted && !(self.imu_axes.accel_z && self.imu_axes.gyro_yaw) {
            return Err(FieldError::new(
                "imu_mount_rpy",
                format!("{:?}", self.imu_mount_rpy),
                "a mount tilted in roll or pitch mixes the z axes into x and y: it needs \
                 imu_axes (accel_z: true, gyro_yaw: true); a turn about z alone needs no z axis",
            ));
        }
        if let Some(b) = &self.body
            && !crate::jupp_plugin::PRESETS
                .iter()
                .any(|(n, _)| *n == b.robot)
        {
            let names: Vec<&str> = crate::jupp_plugin::PRESETS.iter().map(|p| p.0).collect();
            return Err(FieldError::new(
                "body.robot",
                &b.robot,
                format!("not a shipped robot; one of {}", names.join(", ")),
            ));
        }
        check::positive("gait_frequency", self.gait_frequency)
    }
}

impl Ros2BagConfig {
    /// The IMU mount as the rotation from the IMU frame into the trunk frame;
    /// `None` for the identity (the default), which is then not applied at all.
    pub fn imu_mount(&self) -> Option<nalgebra::UnitQuaternion<f64>> {
        let [r, p, y] = self.imu_mount_rpy;
        (self.imu_mount_rpy != [0.0; 3])
            .then(|| nalgebra::UnitQuaternion::from_euler_angles(r, p, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_ros_topics_and_need_a_path() {
        let cfg = Ros2BagConfig::default();
        assert_eq!(cfg.imu_topic, "/imu/data");
        assert_eq!(cfg.joint_states_topic, "/joint_states");
        assert_eq!(cfg.gait.topic, "/gait/state");
        let e = cfg.validate().expect_err("no path");
        assert_eq!(e.field, "path");
        let cfg = Ros2BagConfig {
            path: "walk.mcap".into(),
            ..Ros2BagConfig::default()
        };
        cfg.validate().expect("valid");
    }

    #[test]
    fn repeated_indices_and_joints_are_refused() {
        let mut cfg = Ros2BagConfig {
            path: "walk.mcap".into(),
            ..Ros2BagConfig::default()
        };
        cfg.gait.walking = 1;
        let e = cfg.validate().expect_err("v_x and walking share index 1");
        assert_eq!(e.field, "gait.walking");
        cfg.gait.walking = 4;
        cfg.joint_names = vec!["knee".into(), "knee".into()];
        let e = cfg.validate().expect_err("knee twice");
        assert_eq!(e.field, "joint_names[1]");
    }

    #[test]
    fn unknown_fields_are_refused() {
        let e = ron::from_str::<Ros2BagConfig>(r#"(path: "a.mcap", imu: "/imu")"#)
            .expect_err("unknown field");
        assert!(e.to_string().contains("imu"), "{e}");
        let cfg: Ros2BagConfig =
            ron::from_str(r#"(path: "a.mcap", gait: (topic: "/walk", phase: 2, v_x: 0))"#)
                .expect("valid");
        assert_eq!(cfg.gait.phase, 2);
        assert_eq!(cfg.gait.v_y, 2, "the others keep their defaults");
    }
}
