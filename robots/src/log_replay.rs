//! The log-replay core shared by the robots that replay recordings (`csv_log`,
//! `ros2_bag`): a [`ReplayLog`] of time-stamped samples, already in upright's units and
//! frames, and a [`ReplayRobot`] that plays it back at the control rate.
//!
//! Time starts at the first sample (`t = 0`). Each control tick takes the log's values
//! at the tick's time `tick × control_dt`, interpolated linearly between the two
//! surrounding samples; the gait phase is interpolated across its wrap at ±π, and
//! `walking` is taken from the nearer sample. A log sampled at the control rate is
//! replayed sample for sample. The run ends ([`RobotError::EndOfData`]) at the first
//! tick past the last sample.

use std::f64::consts::PI;
use std::sync::Arc;

use upright_core::angle::wrap_angle as wrap_phase;
use upright_core::{
    Disturbance, FootForceReading, GaitReading, GroundTruth, ImuReading, MotionCommand,
    RawReadings, Robot, RobotError, RobotInfo,
};

/// One log sample, in SI units and upright's trunk frame (see `ImuReading`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LogSample {
    /// Time since the first sample, s.
    pub t: f64,
    /// IMU values.
    pub imu: ImuReading,
    /// Gait phase, rad, in [-π, π).
    pub phase: f64,
    /// Normalised gait speed `[v_x, v_y, v_θ]`, each in [-1, 1].
    pub speed: [f64; 3],
    /// Stepping or not.
    pub walking: bool,
    /// Foot force sensors `[left, right]`, if logged.
    pub feet: Option<[FootForceReading; 2]>,
    /// Reference attitude `[roll, pitch]`, rad, if logged.
    pub truth: Option<[f64; 2]>,
    /// Joint positions, rad, in the order of [`ReplayLog::joint_names`]; empty when
    /// the log has no joint positions.
    pub joints: Vec<f64>,
}

/// A log to replay: samples in strictly increasing time, starting at `t = 0`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReplayLog {
    /// Samples in time order.
    pub samples: Vec<LogSample>,
    /// Whether the samples carry foot force readings.
    pub has_feet: bool,
    /// Names of the joints of [`LogSample::joints`], in order (the replaying robot's
    /// `RobotInfo::joint_names`); empty when no joint positions are logged.
    pub joint_names: Vec<String>,
}

impl ReplayLog {
    /// Duration of the log (time of the last sample), s; 0 for an empty log.
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }
}

/// Who the replayed log comes from: the fields of [`RobotInfo`] a log cannot tell.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySource {
    /// Robot (plugin) name, e.g. `"csv_log"`; used in `RobotInfo::name` and messages.
    pub robot: String,
    /// Key learned models are checked against (e.g. `"jupp-v2"`).
    pub model_key: String,
    /// Nominal gait frequency of the logged robot, Hz.
    pub gait_frequency: f64,
}

fn lerp(a: f64, b: f64, u: f64) -> f64 {
    a + u * (b - a)
}

fn lerp_opt(a: Option<f64>, b: Option<f64>, u: f64) -> Option<f64> {
    Some(lerp(a?, b?, u))
}

/// A robot replaying a [`ReplayLog`] at the control rate.
#[derive(Clone, Debug)]
pub struct ReplayRobot {
    log: Arc<ReplayLog>,
    info: RobotInfo,
    dt: f64,
    tick: u64,
    cursor: usize,
    period: u64,
    readings: RawReadings,
    truth: Option<[f64; 2]>,
}

impl ReplayRobot {
    /// A robot replaying `log` at control period `control_dt`, s. The log must have at
    /// least one sample (the parsers refuse empty logs).
    pub fn new(log: ReplayLog, source: &ReplaySource, control_dt: f64) -> Self {
        let info = RobotInfo {
            name: source.robot.clone(),
            model_key: source.model_key.clone(),
            joint_names: log.joint_names.clone(),
            push_points: Vec::new(),
            has_foot_forces: log.has_feet,
            sole: None,
            kinematics: None,
            max_speed: [f64::NAN; 3],
            gait_frequency: source.gait_frequency,
            com_height: f64::NAN,
            stepping: None,
            protective: None,
            imu: None,
        };
        let mut r = Self {
            log: Arc::new(log),
            info,
            dt: control_dt,
            tick: 0,
            cursor: 0,
            period: 0,
            readings: RawReadings::default(),
            truth: None,
        };
        r.sample_at(0.0);
        r
    }

    /// Duration of the log, s.
    pub fn duration(&self) -> f64 {
        self.log.duration()
    }

    /// Takes the body of the logged robot from its description's `body` info: the
    /// kinematics (from the logged joint positions, which must be in the order of
    /// `body.joint_names`), the sole, the centre-of-mass height and the speed limits.
    /// The log's own fields (name, model key, gait frequency, joint names) stay.
    pub fn set_body(&mut self, body: &RobotInfo) {
        self.info.kinematics.clone_from(&body.kinematics);
        self.info.sole.clone_from(&body.sole);
        self.info.com_height = body.com_height;
        self.info.max_speed = body.max_speed;
    }

    /// The log being replayed.
    pub fn log(&self) -> &ReplayLog {
        &self.log
    }

    fn sample_at(&mut self, t: f64) {
        let s = &self.log.samples;
        while self.cursor + 1 < s.len() && s[self.cursor + 1].t <= t {
            self.cursor += 1;
        }
        let a = &s[self.cursor];
        let b = s.get(self.cursor + 1).unwrap_or(a);
        let u = if b.t > a.t {
            ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let prev_phase = self.readings.gait.phase;
        let dphase = wrap_phase(b.phase - a.phase);
        let phase = wrap_phase(a.phase + u * dphase);
        if self.tick > 0 && phase < prev_phase - PI {
            self.period += 1;
        }
        self.readings.t = t;
        self.readings.imu = ImuReading {
            accel_x: lerp(a.imu.accel_x, b.imu.accel_x, u),
            accel_y: lerp(a.imu.accel_y, b.imu.accel_y, u),
            accel_z: lerp_opt(a.imu.accel_z, b.imu.accel_z, u),
            gyro_roll: lerp(a.imu.gyro_roll, b.imu.gyro_roll, u),
            gyro_pitch: lerp(a.imu.gyro_pitch, b.imu.gyro_pitch, u),
            gyro_yaw: lerp_opt(a.imu.gyro_yaw, b.imu.gyro_yaw, u),
        };
        self.readings.gait = GaitReading {
            phase,
            speed: std::array::from_fn(|i| lerp(a.speed[i], b.speed[i], u)),
            walking: if u < 0.5 { a.walking } else { b.walking },
            period: self.period,
        };
        self.readings.feet = match (a.feet, b.feet) {
            (Some(fa), Some(fb)) => Some(std::array::from_fn(|k| FootForceReading {
                normal_force: lerp(fa[k].normal_force, fb[k].normal_force, u),
                cop_x: lerp(fa[k].cop_x, fb[k].cop_x, u),
                cop_y: lerp(fa[k].cop_y, fb[k].cop_y, u),
            })),
            _ => None,
        };
        self.readings.joint_positions.clear();
        if a.joints.len() == b.joints.len() {
            self.readings.joint_positions.extend(
                a.joints
                    .iter()
                    .zip(&b.joints)
                    .map(|(&ja, &jb)| lerp(ja, jb, u)),
            );
        }
        self.truth = match (a.truth, b.truth) {
            (Some(x), Some(y)) => Some([lerp(x[0], y[0], u), lerp(x[1], y[1], u)]),
            _ => None,
        };
    }
}

impl Robot for ReplayRobot {
    fn info(&self) -> &RobotInfo {
        &self.info
    }

    fn data_end_s(&self) -> Option<f64> {
        Some(self.duration())
    }

    fn readings(&self) -> &RawReadings {
        &self.readings
    }

    fn ground_truth(&self) -> GroundTruth {
        let [roll, pitch] = self.truth.unwrap_or([f64::NAN; 2]);
        GroundTruth {
            t: self.readings.t,
            roll,
            pitch,
            tilt: (roll.cos() * pitch.cos()).clamp(-1.0, 1.0).acos(),
            roll_rate: f64::NAN,
            pitch_rate: f64::NAN,
            com: [f64::NAN; 3],
            com_velocity: [f64::NAN; 3],
            cop: None,
            trunk_height: f64::NAN,
            trunk_position: [f64::NAN; 3],
            trunk_yaw: f64::NAN,
            fallen: false,
            body_contact: false,
            legs_distance: f64::INFINITY,
            gyro_bias: [f64::NAN; 2],
        }
    }

    fn step(&mut self, _cmd: &MotionCommand) -> Result<(), RobotError> {
        let t = (self.tick + 1) as f64 * self.dt;
        if t > self.duration() + 1e-9 {
            return Err(RobotError::EndOfData { t: self.readings.t });
        }
        self.tick += 1;
        self.sample_at(t);
        Ok(())
    }

    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError> {
        let what = match disturbance {
            Disturbance::Push(_) => "pushes (a log cannot be pushed)",
            Disturbance::Wall(_) => "walls (a log cannot be changed)",
        };
        Err(RobotError::Unsupported {
            robot: self.info.name.clone(),
            what: what.into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, phase: f64, joints: Vec<f64>) -> LogSample {
        LogSample {
            t,
            phase,
            walking: true,
            joints,
            ..LogSample::default()
        }
    }

    fn source() -> ReplaySource {
        ReplaySource {
            robot: "test_log".into(),
            model_key: "k".into(),
            gait_frequency: 1.75,
        }
    }

    #[test]
    fn interpolates_joint_positions_and_names_the_robot() {
        let log = ReplayLog {
            samples: vec![
                sample(0.0, 0.0, vec![0.0, 1.0]),
                sample(0.02, 0.1, vec![0.2, 3.0]),
            ],
            has_feet: false,
            joint_names: vec!["a".into(), "b".into()],
        };
        let mut r = ReplayRobot::new(log, &source(), 0.01);
        assert_eq!(r.info().joint_names, ["a", "b"]);
        assert_eq!(r.readings().joint_positions, [0.0, 1.0]);
        r.step(&MotionCommand::default()).expect("tick");
        let j = &r.readings().joint_positions;
        assert!(
            (j[0] - 0.1).abs() < 1e-12 && (j[1] - 2.0).abs() < 1e-12,
            "{j:?}"
        );
        let e = r
            .apply(&Disturbance::Push(upright_core::Push {
                point: "trunk_left".into(),
                impulse: 0.4,
                duration: 0.01,
            }))
            .expect_err("a log cannot be pushed");
        assert!(e.to_string().contains("test_log"), "{e}");
    }
}
