//! The `ros2_bag` robot: a [`ReplayRobot`] over a bag's aligned streams, with the
//! report on their timing.

use std::path::Path;
use std::sync::Arc;

use upright_core::{
    Disturbance, GroundTruth, MotionCommand, RawReadings, Robot, RobotError, RobotInfo,
};

use super::align::align;
use super::config::Ros2BagConfig;
use super::error::BagError;
use super::report::BagReport;
use super::streams::read_streams;
use crate::log_replay::{ReplayLog, ReplayRobot, ReplaySource};

/// A robot replaying a ROS 2 bag at the control rate.
#[derive(Clone, Debug)]
pub struct Ros2BagRobot {
    inner: ReplayRobot,
    report: Arc<BagReport>,
}

/// Reads a bag held in memory into a replay log; `path` is used in messages.
///
/// # Errors
/// A [`BagError`] naming the file and, where there is one, topic, message and field.
pub fn read_bag(
    bytes: &[u8],
    path: &Path,
    cfg: &Ros2BagConfig,
) -> Result<(ReplayLog, BagReport), BagError> {
    let streams = read_streams(bytes, path, cfg)?;
    Ok(align(
        &streams,
        &cfg.joint_names,
        [&cfg.imu_topic, &cfg.gait.topic, &cfg.joint_states_topic],
        path,
    ))
}

impl Ros2BagRobot {
    /// Reads the bag at `path` (the whole file, into memory) and replays it at control
    /// period `control_dt`, s.
    ///
    /// # Errors
    /// [`BagError::Io`] if the file cannot be read, else as [`read_bag`].
    pub fn open(path: &Path, cfg: &Ros2BagConfig, control_dt: f64) -> Result<Self, BagError> {
        let bytes = std::fs::read(path).map_err(|e| BagError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_bytes(&bytes, path, cfg, control_dt)
    }

    /// Replays the bag `bytes`; `path` is used in messages.
    ///
    /// # Errors
    /// As [`read_bag`].
    pub fn from_bytes(
        bytes: &[u8],
        path: &Path,
        cfg: &Ros2BagConfig,
        control_dt: f64,
    ) -> Result<Self, BagError> {
        let (log, report) = read_bag(bytes, path, cfg)?;
        let source = ReplaySource {
            robot: "ros2_bag".into(),
            model_key: cfg.model_key.clone(),
            gait_frequency: cfg.gait_frequency,
        };
        Ok(Self {
            inner: ReplayRobot::new(log, &source, control_dt),
            report: Arc::new(report),
        })
    }

    /// Timing of the bag's streams: gaps, rate changes, coverage.
    pub fn report(&self) -> &BagReport {
        &self.report
    }

    /// The replay log (one sample per IMU message).
    pub fn log(&self) -> &ReplayLog {
        self.inner.log()
    }

    /// Gives the replay the body of the robot the bag was recorded on: its
    /// kinematics, sole, centre-of-mass height and speed limits (`body`, the
    /// description's [`RobotInfo`]); the bag's joint positions must be read in the
    /// order of `body.joint_names`.
    pub fn set_body(&mut self, body: &RobotInfo) {
        self.inner.set_body(body);
    }

    /// Duration of the bag (last IMU stamp − first), s.
    pub fn duration(&self) -> f64 {
        self.inner.duration()
    }
}

impl Robot for Ros2BagRobot {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }

    fn readings(&self) -> &RawReadings {
        self.inner.readings()
    }

    fn ground_truth(&self) -> GroundTruth {
        self.inner.ground_truth()
    }

    fn support_polygon(&self) -> Vec<[f64; 2]> {
        self.inner.support_polygon()
    }

    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        self.inner.step(cmd)
    }

    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError> {
        self.inner.apply(disturbance)
    }

    fn source_notes(&self) -> Vec<String> {
        self.report.notes()
    }
    fn data_end_s(&self) -> Option<f64> {
        self.inner.data_end_s()
    }
}
