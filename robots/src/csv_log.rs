//! `csv_log`: a robot that replays a CSV log recorded on a real robot, so the
//! indicators can run on real data.
//!
//! # Columns
//!
//! A header row names the columns; order is free, extra columns are ignored.
//!
//! | column | unit | required |
//! | --- | --- | --- |
//! | `t` | s, strictly increasing | yes |
//! | `accel_x`, `accel_y` | specific force in the trunk frame (x forward, y left), m/s² or g (`accel_units`) | yes |
//! | `accel_z` | specific force along trunk z (up; +1 g when upright) | no |
//! | `gyro_roll`, `gyro_pitch` | rates about trunk x and y, rad/s or deg/s (`gyro_units`) | yes |
//! | `gyro_yaw` | rate about trunk z | no |
//! | `gait_phase` | gait phase Θ, rad, in [-π, π) (Θ = ±π left single support, 0 right) | yes |
//! | `gait_v_x`, `gait_v_y`, `gait_v_theta` | gait speed actually commanded, normalised to [-1, 1] | yes |
//! | `walking` | 1 while the gait steps, 0 when standing | no (default 1) |
//! | `left_force`, `left_cop_x`, `left_cop_y`, `right_force`, `right_cop_x`, `right_cop_y` | foot force sensors: N, and m in the sole frame | no (all six or none) |
//! | `truth_roll`, `truth_pitch` | a reference attitude (e.g. motion capture), rad, for judging | no |
//!
//! Time starts at the first sample: the run's `t = 0` is the log's first `t`. Each
//! control tick takes the log's values at the tick's time, interpolated linearly
//! between the two surrounding samples (the gait phase is interpolated across its
//! wrap). A log sampled at the control rate is replayed sample for sample. The replay
//! itself is the shared core in [`crate::log_replay`]; this module parses the CSV.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use upright_core::angle::wrap_angle as wrap_phase;

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate};
use upright_core::{
    BuildContext, Disturbance, FieldError, FootForceReading, GroundTruth, ImuReading,
    MotionCommand, PluginFactory, PluginRegistration, RawReadings, Robot, RobotError, RobotInfo,
};

pub use crate::log_replay::LogSample;
use crate::log_replay::{ReplayLog, ReplayRobot, ReplaySource};

/// Units of the accelerometer columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AccelUnits {
    /// m/s².
    MetersPerSecondSquared,
    /// Multiples of standard gravity, 9.80665 m/s².
    G,
}

/// Units of the gyro columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GyroUnits {
    /// rad/s.
    RadiansPerSecond,
    /// deg/s.
    DegreesPerSecond,
}

/// Config of the `csv_log` robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CsvLogConfig {
    /// Path of the CSV file, relative to the scenario's directory. Required.
    pub path: PathBuf,
    /// Units of `accel_*` (default m/s²).
    pub accel_units: AccelUnits,
    /// Units of `gyro_*` (default rad/s).
    pub gyro_units: GyroUnits,
    /// Name of the robot the log comes from; learned models are checked against
    /// `model_key` (default "jupp-v2", i.e. a log of the Jupp robot's gait).
    pub model_key: String,
    /// Nominal gait frequency of the logged robot, Hz (default 1.75).
    pub gait_frequency: f64,
}

impl Default for CsvLogConfig {
    fn default() -> Self {
        Self {
            path: PathBuf::new(),
            accel_units: AccelUnits::MetersPerSecondSquared,
            gyro_units: GyroUnits::RadiansPerSecond,
            model_key: "jupp-v2".into(),
            gait_frequency: 1.75,
        }
    }
}

impl Validate for CsvLogConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if self.path.as_os_str().is_empty() {
            return Err(FieldError::new(
                "path",
                "",
                "give the CSV log's path, relative to the scenario file",
            ));
        }
        upright_core::config::check::positive("gait_frequency", self.gait_frequency)
    }
}

/// Errors reading a CSV log.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsvLogError {
    /// The file cannot be read.
    #[error("{}: cannot read: {message}", path.display())]
    Io {
        /// File.
        path: PathBuf,
        /// OS message.
        message: String,
    },
    /// Required columns are missing.
    #[error("{}: missing column(s) {}; the header has: {}", path.display(), missing.join(", "), found.join(", "))]
    MissingColumns {
        /// File.
        path: PathBuf,
        /// Required columns not found.
        missing: Vec<String>,
        /// Columns found.
        found: Vec<String>,
    },
    /// A cell is not a finite number, or a row is malformed.
    #[error("{}: row {row}, column `{column}`: {message}", path.display())]
    Cell {
        /// File.
        path: PathBuf,
        /// 1-based line number in the file (the header is line 1).
        row: usize,
        /// Column name.
        column: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The file has no data rows.
    #[error("{}: no data rows", path.display())]
    Empty {
        /// File.
        path: PathBuf,
    },
}

const REQUIRED: [&str; 9] = [
    "t",
    "accel_x",
    "accel_y",
    "gyro_roll",
    "gyro_pitch",
    "gait_phase",
    "gait_v_x",
    "gait_v_y",
    "gait_v_theta",
];
const FEET: [&str; 6] = [
    "left_force",
    "left_cop_x",
    "left_cop_y",
    "right_force",
    "right_cop_x",
    "right_cop_y",
];

/// A parsed CSV log: a [`ReplayLog`] (its fields are reached through `Deref`) without
/// joint positions.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvLog {
    log: ReplayLog,
}

impl std::ops::Deref for CsvLog {
    type Target = ReplayLog;

    fn deref(&self) -> &ReplayLog {
        &self.log
    }
}

impl From<CsvLog> for ReplayLog {
    fn from(log: CsvLog) -> Self {
        log.log
    }
}

impl CsvLog {
    /// Reads and checks a log file.
    ///
    /// # Errors
    /// [`CsvLogError`] naming file, row, column and value.
    pub fn read(path: &Path, accel: AccelUnits, gyro: GyroUnits) -> Result<Self, CsvLogError> {
        let text = std::fs::read_to_string(path).map_err(|e| CsvLogError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::parse(&text, path, accel, gyro)
    }

    /// Parses log text; `path` is used in messages.
    ///
    /// # Errors
    /// As [`CsvLog::read`].
    pub fn parse(
        text: &str,
        path: &Path,
        accel: AccelUnits,
        gyro: GyroUnits,
    ) -> Result<Self, CsvLogError> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(false)
            .from_reader(text.as_bytes());
        let headers: Vec<String> = reader
            .headers()
            .map_err(|e| CsvLogError::Cell {
                path: path.to_path_buf(),
                row: 1,
                column: String::new(),
                message: e.to_string(),
            })?
            .iter()
            .map(str::to_string)
            .collect();
        let col = |name: &str| headers.iter().position(|h| h == name);
        let missing: Vec<String> = REQUIRED
            .iter()
            .filter(|n| col(n).is_none())
            .map(|n| n.to_string())
            .collect();
        let feet_present: Vec<bool> = FEET.iter().map(|n| col(n).is_some()).collect();
        let has_feet = feet_present.iter().all(|&b| b);
        let mut missing = missing;
        if !has_feet && feet_present.iter().any(|&b| b) {
            missing.extend(
                FEET.iter()
                    .zip(&feet_present)
                    .filter(|(_, p)| !**p)
                    .map(|(n, _)| format!("{n} (foot columns come as all six or none)")),
            );
        }
        if !missing.is_empty() {
            return Err(CsvLogError::MissingColumns {
                path: path.to_path_buf(),
                missing,
                found: headers,
            });
        }
        let idx = |name: &str| col(name).unwrap_or(usize::MAX);
        let a_scale = match accel {
            AccelUnits::MetersPerSecondSquared => 1.0,
            AccelUnits::G => 9.80665,
        };
        let g_scale = match gyro {
            GyroUnits::RadiansPerSecond => 1.0,
            GyroUnits::DegreesPerSecond => PI / 180.0,
        };
        let mut samples = Vec::new();
        let mut t0 = None;
        let mut last_t = f64::NEG_INFINITY;
        for (i, rec) in reader.records().enumerate() {
            let row = i + 2;
            let rec = rec.map_err(|e| CsvLogError::Cell {
                path: path.to_path_buf(),
                row,
                column: String::new(),
                message: e.to_string(),
            })?;
            let get = |name: &str| -> Result<Option<f64>, CsvLogError> {
                let Some(c) = col(name) else { return Ok(None) };
                let cell = rec.get(c).unwrap_or("");
                let v: f64 = cell.parse().map_err(|_| CsvLogError::Cell {
                    path: path.to_path_buf(),
                    row,
                    column: name.to_string(),
                    message: format!("{cell:?} is not a number"),
                })?;
                if !v.is_finite() {
                    return Err(CsvLogError::Cell {
                        path: path.to_path_buf(),
                        row,
                        column: name.to_string(),
                        message: format!("{cell:?} is not finite"),
                    });
                }
                Ok(Some(v))
            };
            let req = |name: &str| -> Result<f64, CsvLogError> {
                debug_assert!(idx(name) != usize::MAX);
                Ok(get(name)?.unwrap_or(0.0))
            };
            let t_abs = req("t")?;
            if t_abs <= last_t {
                return Err(CsvLogError::Cell {
                    path: path.to_path_buf(),
                    row,
                    column: "t".into(),
                    message: format!("time {t_abs} does not increase (previous row has {last_t})"),
                });
            }
            last_t = t_abs;
            let t0 = *t0.get_or_insert(t_abs);
            let phase = req("gait_phase")?;
            if !(-PI - 1e-9..=PI + 1e-9).contains(&phase) {
                return Err(CsvLogError::Cell {
                    path: path.to_path_buf(),
                    row,
                    column: "gait_phase".into(),
                    message: format!("{phase} is outside [-π, π]"),
                });
            }
            let feet = if has_feet {
                Some([
                    FootForceReading {
                        normal_force: req("left_force")?,
                        cop_x: req("left_cop_x")?,
                        cop_y: req("left_cop_y")?,
                    },
                    FootForceReading {
                        normal_force: req("right_force")?,
                        cop_x: req("right_cop_x")?,
                        cop_y: req("right_cop_y")?,
                    },
                ])
            } else {
                None
            };
            let truth = match (get("truth_roll")?, get("truth_pitch")?) {
                (Some(r), Some(p)) => Some([r, p]),
                _ => None,
            };
            samples.push(LogSample {
                t: t_abs - t0,
                imu: ImuReading {
                    accel_x: req("accel_x")? * a_scale,
                    accel_y: req("accel_y")? * a_scale,
                    accel_z: get("accel_z")?.map(|v| v * a_scale),
                    gyro_roll: req("gyro_roll")? * g_scale,
                    gyro_pitch: req("gyro_pitch")? * g_scale,
                    gyro_yaw: get("gyro_yaw")?.map(|v| v * g_scale),
                },
                phase: wrap_phase(phase),
                speed: [req("gait_v_x")?, req("gait_v_y")?, req("gait_v_theta")?],
                walking: get("walking")?.is_none_or(|w| w != 0.0),
                feet,
                truth,
                joints: Vec::new(),
            });
        }
        if samples.is_empty() {
            return Err(CsvLogError::Empty {
                path: path.to_path_buf(),
            });
        }
        Ok(Self {
            log: ReplayLog {
                samples,
                has_feet,
                joint_names: Vec::new(),
            },
        })
    }
}

/// The replaying robot: the shared [`ReplayRobot`] named `csv_log`.
#[derive(Clone, Debug)]
pub struct CsvLogRobot {
    inner: ReplayRobot,
}

impl CsvLogRobot {
    /// A robot replaying `log` at control period `control_dt`.
    pub fn new(log: CsvLog, cfg: &CsvLogConfig, control_dt: f64) -> Self {
        let source = ReplaySource {
            robot: "csv_log".into(),
            model_key: cfg.model_key.clone(),
            gait_frequency: cfg.gait_frequency,
        };
        Self {
            inner: ReplayRobot::new(log.into(), &source, control_dt),
        }
    }

    /// Duration of the log, s.
    pub fn duration(&self) -> f64 {
        self.inner.duration()
    }
}

impl Robot for CsvLogRobot {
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
    fn data_end_s(&self) -> Option<f64> {
        self.inner.data_end_s()
    }
}

/// Factory of the `csv_log` robot.
pub struct CsvLogFactory;

impl PluginFactory for CsvLogFactory {
    const NAME: &'static str = "csv_log";
    const DESCRIPTION: &'static str =
        "replays a CSV log (time, IMU, gait phase and speed) recorded on a real robot";
    type Config = CsvLogConfig;
    type Output = Box<dyn Robot>;

    fn build(config: CsvLogConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        let path = ctx.base_dir.join(&config.path);
        let log = CsvLog::read(&path, config.accel_units, config.gyro_units)
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        Ok(Box::new(CsvLogRobot::new(log, &config, ctx.control_dt)))
    }
}

inventory::submit!(PluginRegistration::of::<CsvLogFactory>());

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str =
        "t,accel_x,accel_y,gyro_roll,gyro_pitch,gait_phase,gait_v_x,gait_v_y,gait_v_theta";

    fn parse(text: &str) -> Result<CsvLog, CsvLogError> {
        CsvLog::parse(
            text,
            Path::new("log.csv"),
            AccelUnits::MetersPerSecondSquared,
            GyroUnits::DegreesPerSecond,
        )
    }

    #[test]
    fn parses_and_converts_units() {
        let log = parse(&format!(
            "{HEADER}\n10.0,0.1,0.2,180,0,0,0.5,0,0\n10.012,0,0,0,0,0.1,0.5,0,0\n"
        ))
        .expect("valid");
        assert_eq!(log.samples.len(), 2);
        assert_eq!(log.samples[0].t, 0.0);
        assert!((log.samples[0].imu.gyro_roll - PI).abs() < 1e-12);
        assert!(!log.has_feet);
    }

    #[test]
    fn missing_columns_are_named() {
        let e = parse("t,accel_x\n0,0\n").expect_err("must be an error");
        let msg = e.to_string();
        assert!(
            msg.contains("gyro_roll") && msg.contains("gait_phase"),
            "{msg}"
        );
        assert!(msg.starts_with("log.csv:"), "{msg}");
    }

    #[test]
    fn bad_cells_name_row_and_column() {
        let e = parse(&format!(
            "{HEADER}\n0,0,0,0,0,0,0,0,0\n0.1,0,abc,0,0,0,0,0,0\n"
        ))
        .expect_err("must be an error");
        assert_eq!(
            e,
            CsvLogError::Cell {
                path: "log.csv".into(),
                row: 3,
                column: "accel_y".into(),
                message: "\"abc\" is not a number".into()
            }
        );
        let e = parse(&format!(
            "{HEADER}\n0,0,0,0,0,0,0,0,0\n0.1,0,0,NaN,0,0,0,0,0\n"
        ))
        .expect_err("must be an error");
        assert!(e.to_string().contains("row 3, column `gyro_roll`"), "{e}");
        let e = parse(&format!(
            "{HEADER}\n0,0,0,0,0,0,0,0,0\n0.1,0,0,inf,0,0,0,0,0\n"
        ))
        .expect_err("must be an error");
        assert!(e.to_string().contains("not finite"), "{e}");
    }

    #[test]
    fn time_must_increase() {
        let e = parse(&format!(
            "{HEADER}\n1,0,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0,0\n"
        ))
        .expect_err("must be an error");
        assert!(
            e.to_string().contains("row 3, column `t`") && e.to_string().contains("0.5"),
            "{e}"
        );
    }

    #[test]
    fn replays_at_control_rate_and_interpolates_phase_across_wrap() {
        let log = parse(&format!(
            "{HEADER}\n0,0,0,0,0,3.0,0,0,0\n0.02,0,0,0,0,-3.0,0,0,0\n0.04,0,0,0,0,-2.9,0,0,0\n"
        ))
        .expect("valid");
        let mut r = CsvLogRobot::new(log, &CsvLogConfig::default(), 0.01);
        assert_eq!(r.readings().gait.phase, 3.0);
        r.step(&MotionCommand::default()).expect("tick");
        let p = r.readings().gait.phase;
        // Halfway from 3.0 to -3.0 going forward through π.
        assert!((p.abs() - PI).abs() < 1e-9, "{p}");
        r.step(&MotionCommand::default()).expect("tick");
        r.step(&MotionCommand::default()).expect("tick");
        r.step(&MotionCommand::default()).expect("tick");
        assert!(matches!(
            r.step(&MotionCommand::default()),
            Err(RobotError::EndOfData { .. })
        ));
        assert_eq!(r.readings().gait.period, 1);
    }
}
