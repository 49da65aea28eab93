//! `synthetic`: a robot double without physics, for testing the control loop and the
//! plugins quickly. Its trunk sways periodically with the gait phase; a push kicks a
//! damped pendulum that falls over when kicked hard enough.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::command::MotionCommand;
use crate::config::{ConfigError, Validate, check};
use crate::disturbance::Disturbance;
use crate::error::{FieldError, RobotError};
use crate::ground_truth::GroundTruth;
use crate::readings::{GaitReading, ImuReading, RawReadings};
use crate::registry::{BuildContext, PluginFactory, PluginRegistration};
use crate::robot::{Robot, RobotInfo};

const G: f64 = 9.81;

/// Config of the `synthetic` robot double.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SyntheticConfig {
    /// Gait frequency, Hz (default 1.75).
    pub gait_frequency: f64,
    /// Roll sway amplitude at the gait frequency, rad (default 0.045).
    pub roll_amplitude: f64,
    /// Pitch sway amplitude at twice the gait frequency, rad (default 0.012).
    pub pitch_amplitude: f64,
    /// Pendulum length, m (default 0.3).
    pub length: f64,
    /// Robot mass, kg (default 2.3).
    pub mass: f64,
    /// Restoring stiffness of the stance relative to gravity (> 1 stable for small
    /// tilts), default 1.6.
    pub stiffness: f64,
    /// Damping ratio of the pendulum, default 0.3.
    pub damping: f64,
    /// Tilt beyond which the stance can no longer restore, rad (default 0.35).
    pub capture_limit: f64,
}

impl Default for SyntheticConfig {
    fn default() -> Self {
        Self {
            gait_frequency: 1.75,
            roll_amplitude: 0.045,
            pitch_amplitude: 0.012,
            length: 0.3,
            mass: 2.3,
            stiffness: 1.6,
            damping: 0.3,
            capture_limit: 0.35,
        }
    }
}

impl Validate for SyntheticConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("gait_frequency", self.gait_frequency)?;
        check::non_negative("roll_amplitude", self.roll_amplitude)?;
        check::non_negative("pitch_amplitude", self.pitch_amplitude)?;
        check::positive("length", self.length)?;
        check::positive("mass", self.mass)?;
        check::positive("stiffness", self.stiffness)?;
        check::non_negative("damping", self.damping)?;
        check::positive("capture_limit", self.capture_limit)
    }
}

/// The robot double. Two independent pendulum planes (roll, pitch) carry the push
/// response; the gait sway is added on top.
#[derive(Clone, Debug)]
pub struct SyntheticRobot {
    cfg: SyntheticConfig,
    info: RobotInfo,
    dt: f64,
    t: f64,
    tick: u64,
    phase: f64,
    period: u64,
    /// Push-response tilt `[roll, pitch]`, rad, and rates.
    tilt: [f64; 2],
    rate: [f64; 2],
    /// Remaining push: force direction (unit, [y, x]) and ticks.
    push_rate_kick: [f64; 2],
    speed: [f64; 3],
    walking: bool,
    readings: RawReadings,
}

impl SyntheticRobot {
    /// A new double stepping every `control_dt` seconds.
    pub fn new(cfg: SyntheticConfig, control_dt: f64) -> Self {
        let info = RobotInfo {
            name: "synthetic".into(),
            model_key: "synthetic-v1".into(),
            joint_names: Vec::new(),
            push_points: ["trunk_front", "trunk_rear", "trunk_left", "trunk_right"]
                .map(String::from)
                .to_vec(),
            has_foot_forces: false,
            sole: None,
            kinematics: None,
            max_speed: [0.3, 0.15, 1.0],
            gait_frequency: cfg.gait_frequency,
            com_height: cfg.length,
            stepping: None,
            protective: None,
            imu: None,
        };
        let mut r = Self {
            cfg,
            info,
            dt: control_dt,
            t: 0.0,
            tick: 0,
            phase: -PI,
            period: 0,
            tilt: [0.0; 2],
            rate: [0.0; 2],
            push_rate_kick: [0.0; 2],
            speed: [0.0; 3],
            walking: false,
            readings: RawReadings::default(),
        };
        r.update_readings();
        r
    }

    fn sway(&self) -> ([f64; 2], [f64; 2]) {
        let w = TAU * self.cfg.gait_frequency;
        let a = if self.walking { 1.0 } else { 0.0 };
        let roll = a * self.cfg.roll_amplitude * self.phase.sin();
        let roll_rate = a * self.cfg.roll_amplitude * w * self.phase.cos();
        let pitch = a * self.cfg.pitch_amplitude * (2.0 * self.phase).cos();
        let pitch_rate = -a * self.cfg.pitch_amplitude * 2.0 * w * (2.0 * self.phase).sin();
        ([roll, pitch], [roll_rate, pitch_rate])
    }

    fn update_readings(&mut self) {
        let (s, sr) = self.sway();
        let roll = s[0] + self.tilt[0];
        let pitch = s[1] + self.tilt[1];
        self.readings.t = self.t;
        self.readings.imu = ImuReading {
            accel_x: -G * pitch.sin(),
            accel_y: G * roll.sin() * pitch.cos(),
            accel_z: Some(G * roll.cos() * pitch.cos()),
            gyro_roll: sr[0] + self.rate[0],
            gyro_pitch: sr[1] + self.rate[1],
            gyro_yaw: None,
        };
        self.readings.gait = GaitReading {
            phase: self.phase,
            speed: self.speed,
            walking: self.walking,
            period: self.period,
        };
    }
}

impl Robot for SyntheticRobot {
    fn info(&self) -> &RobotInfo {
        &self.info
    }

    fn readings(&self) -> &RawReadings {
        &self.readings
    }

    fn ground_truth(&self) -> GroundTruth {
        let (s, sr) = self.sway();
        let roll = s[0] + self.tilt[0];
        let pitch = s[1] + self.tilt[1];
        let tilt = (roll.cos() * pitch.cos()).clamp(-1.0, 1.0).acos();
        GroundTruth {
            t: self.t,
            roll,
            pitch,
            tilt,
            roll_rate: sr[0] + self.rate[0],
            pitch_rate: sr[1] + self.rate[1],
            com: [
                self.cfg.length * pitch.sin(),
                -self.cfg.length * roll.sin(),
                self.cfg.length * tilt.cos(),
            ],
            com_velocity: [0.0; 3],
            cop: Some([0.0, 0.0]),
            trunk_height: self.cfg.length * tilt.cos(),
            trunk_position: [0.0, 0.0, self.cfg.length * tilt.cos()],
            trunk_yaw: 0.0,
            fallen: tilt > 1.2,
            body_contact: tilt > 1.2,
            legs_distance: f64::INFINITY,
            gyro_bias: [f64::NAN; 2],
        }
    }

    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        let cmd = cmd.sanitized();
        let want = cmd.scaled_target();
        let fallen = self.ground_truth().fallen;
        self.walking = !cmd.stop && !fallen && want.iter().any(|v| v.abs() > 1e-6);
        self.speed = if self.walking { want } else { [0.0; 3] };
        if self.walking {
            let next = self.phase + TAU * self.cfg.gait_frequency * self.dt;
            if next >= PI {
                self.period += 1;
            }
            self.phase = crate::angle::wrap_angle(next);
        }
        // Pendulum per plane, integrated in 10 substeps (semi-implicit Euler).
        let w2 = G / self.cfg.length;
        let n = 10;
        let h = self.dt / f64::from(n);
        for _ in 0..n {
            for k in 0..2 {
                let x = self.tilt[k];
                let restoring = if x.abs() < self.cfg.capture_limit {
                    self.cfg.stiffness * x
                } else {
                    0.0
                };
                let acc =
                    w2 * (x.sin() - restoring) - 2.0 * self.cfg.damping * w2.sqrt() * self.rate[k];
                self.rate[k] += h * acc + self.push_rate_kick[k] / f64::from(n);
                self.tilt[k] = (self.tilt[k] + h * self.rate[k]).clamp(-1.6, 1.6);
            }
        }
        self.push_rate_kick = [0.0; 2];
        self.tick += 1;
        self.t = self.tick as f64 * self.dt;
        self.update_readings();
        Ok(())
    }

    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError> {
        match disturbance {
            Disturbance::Push(p) => {
                // Angular impulse about the feet: J·L / (m·L²).
                let kick = p.impulse / (self.cfg.mass * self.cfg.length);
                let (k, sign) = match p.point.as_str() {
                    "trunk_front" => (1, -1.0),
                    "trunk_rear" => (1, 1.0),
                    "trunk_left" => (0, 1.0),
                    "trunk_right" => (0, -1.0),
                    other => {
                        return Err(RobotError::UnknownPushPoint {
                            point: other.to_string(),
                            known: self.info.push_points.clone(),
                        });
                    }
                };
                self.push_rate_kick[k] += sign * kick;
                Ok(())
            }
            Disturbance::Wall(_) => Err(RobotError::Unsupported {
                robot: "synthetic".into(),
                what: "walls".into(),
            }),
        }
    }
}

/// Factory of the `synthetic` robot.
pub struct SyntheticFactory;

impl PluginFactory for SyntheticFactory {
    const NAME: &'static str = "synthetic";
    const DESCRIPTION: &'static str =
        "robot double without physics: periodic sway plus a push-driven pendulum (for tests)";
    type Config = SyntheticConfig;
    type Output = Box<dyn Robot>;

    fn build(config: SyntheticConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(SyntheticRobot::new(config, ctx.control_dt)))
    }
}

inventory::submit!(PluginRegistration::of::<SyntheticFactory>());
