//! How well `capture_point` estimates the CoM, its velocity, the capture point and the
//! dynamic stability, measured against ground truth ([`crate::capture_point_oracle`]):
//! a driver that walks any [`Robot`], pushes it, and accumulates the errors while
//! walking undisturbed and in a window after each push.
//!
//! The estimates live in the ground frame H (origin at the trunk, heading of the
//! trunk), ground truth in the world. Quantities that do not depend on the frame (CoM
//! height, speed, dynamic stability) are always compared; positions and velocity
//! components need the trunk's true position and heading, which `GroundTruth` does
//! not carry: the caller supplies them through a closure when the concrete robot
//! knows them (e.g. `JuppRobot::trunk_pose`), else those rows stay empty.

use nalgebra::{Rotation2, Vector2};
use thiserror::Error;
use upright_core::{
    AttitudeEstimate, Disturbance, GaitTarget, InitContext, InstabilityIndicator, MotionCommand,
    Observation, PluginError, Push, Robot, RobotError, Sensor, SignalLayout,
};

use crate::capture_point::{CapturePointConfig, CapturePointEstimate, CapturePointIndicator};
use crate::capture_point_oracle::{OracleCapture, capture_point_oracle};

/// The trunk's true horizontal position (world, m) and heading (rad, yaw of the
/// trunk's x axis), i.e. where H is in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthFrame {
    /// Trunk frame origin, world, m.
    pub trunk_position: [f64; 3],
    /// Heading of the trunk's x axis, rad.
    pub heading: f64,
}

/// Running mean and RMS of one error.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rms {
    /// Number of samples.
    pub n: usize,
    sum: f64,
    sum_sq: f64,
}

impl Rms {
    /// Adds one error sample (non-finite samples are skipped).
    pub fn add(&mut self, e: f64) {
        if e.is_finite() {
            self.n += 1;
            self.sum += e;
            self.sum_sq += e * e;
        }
    }

    /// Root mean square (NaN without samples).
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    /// Mean, i.e. the bias (NaN without samples).
    pub fn mean(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.sum / self.n as f64
        }
    }
}

/// Errors (estimate − truth) of one window.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuantityErrors {
    /// Ticks compared.
    pub ticks: usize,
    /// CoM height above the ground, m.
    pub com_height: Rms,
    /// Horizontal CoM speed `|v_xy|`, m/s.
    pub speed: Rms,
    /// Dynamic stability (capture point's signed distance to the support polygon), m.
    pub dynamic_stability: Rms,
    /// Length of the horizontal CoM position error, m (needs a [`TruthFrame`]).
    pub com_xy: Rms,
    /// CoM velocity along the trunk's heading (forward), m/s (needs a [`TruthFrame`]).
    pub velocity_forward: Rms,
    /// CoM velocity across the heading (left), m/s (needs a [`TruthFrame`]).
    pub velocity_lateral: Rms,
    /// Length of the capture-point position error, m (needs a [`TruthFrame`]).
    pub capture_point_xy: Rms,
    /// The true horizontal speed (not an error: its RMS, for scale), m/s.
    pub true_speed: Rms,
    /// The true dynamic stability (its mean and RMS, for scale), m.
    pub true_dynamic_stability: Rms,
}

impl QuantityErrors {
    /// Adds one tick's comparison.
    pub fn add(
        &mut self,
        est: &CapturePointEstimate,
        truth: &OracleCapture,
        frame: Option<TruthFrame>,
    ) {
        if !est.valid {
            return;
        }
        self.ticks += 1;
        let c = est.com;
        self.com_height.add(c.height - truth.com[2]);
        let v_true = Vector2::new(truth.com_velocity[0], truth.com_velocity[1]);
        let v_est = Vector2::new(c.velocity.x, c.velocity.y);
        self.speed.add(v_est.norm() - v_true.norm());
        self.true_speed.add(v_true.norm());
        let (d_est, d_true) = (
            est.capture.dynamic_stability,
            truth.capture.dynamic_stability,
        );
        if d_est.is_finite() && d_true.is_finite() {
            self.dynamic_stability.add(d_est - d_true);
            self.true_dynamic_stability.add(d_true);
        }
        if let Some(f) = frame {
            let rot = Rotation2::new(f.heading);
            let origin = Vector2::new(f.trunk_position[0], f.trunk_position[1]);
            let com_w = origin + rot * Vector2::new(c.com.x, c.com.y);
            self.com_xy
                .add((com_w - Vector2::new(truth.com[0], truth.com[1])).norm());
            let v_true_h = rot.inverse() * v_true;
            self.velocity_forward.add(v_est.x - v_true_h.x);
            self.velocity_lateral.add(v_est.y - v_true_h.y);
            let cp = est.capture.capture_point;
            let cp_w = origin + rot * Vector2::new(cp[0], cp[1]);
            let cp_t = truth.capture.capture_point;
            self.capture_point_xy
                .add((cp_w - Vector2::new(cp_t[0], cp_t[1])).norm());
        }
    }

    /// A table row per quantity: name, unit, RMS, mean.
    pub fn rows(&self) -> Vec<(&'static str, &'static str, f64, f64)> {
        let r = |name, unit, x: &Rms| (name, unit, x.rms(), x.mean());
        vec![
            r("CoM height", "m", &self.com_height),
            r("CoM position (horizontal)", "m", &self.com_xy),
            r("CoM velocity forward", "m/s", &self.velocity_forward),
            r("CoM velocity lateral", "m/s", &self.velocity_lateral),
            r("CoM speed", "m/s", &self.speed),
            r("capture point (horizontal)", "m", &self.capture_point_xy),
            r("dynamic stability", "m", &self.dynamic_stability),
            r("(true speed)", "m/s", &self.true_speed),
            r(
                "(true dynamic stability)",
                "m",
                &self.true_dynamic_stability,
            ),
        ]
    }
}

/// Where the capture-point check gets its attitude from.
pub enum AttitudeFeed {
    /// The true roll, pitch and rates (an ideal attitude sensor): isolates the errors
    /// of kinematics, IMU and the estimator itself.
    Truth,
    /// A real attitude-fusion sensor plugin, run on the raw readings.
    Sensor(Box<dyn Sensor>),
}

/// What to do in a measurement run.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorPlan {
    /// Length of the run, s.
    pub duration: f64,
    /// Gait target, reached by a linear ramp.
    pub target: GaitTarget,
    /// Ramp time of the target, s.
    pub ramp: f64,
    /// Time before errors are counted, s.
    pub warmup: f64,
    /// Pushes: time (s) and push.
    pub pushes: Vec<(f64, Push)>,
    /// How long after a push its errors count as "after push" (not "walking"), s.
    pub after_push: f64,
}

/// The result of a measurement run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorSummary {
    /// Undisturbed walking (after the warm-up, outside every push window).
    pub walking: QuantityErrors,
    /// Within `after_push` of a push, until a fall.
    pub after_push: QuantityErrors,
    /// When the robot fell, s (ground truth), if it did.
    pub fell_at: Option<f64>,
    /// Ticks run.
    pub ticks: u64,
}

/// Why a measurement run could not be done.
#[derive(Debug, Error)]
pub enum EstimationRunError {
    /// The capture-point check or the attitude sensor refused the robot.
    #[error("wiring the plugins: {0}")]
    Plugin(#[from] PluginError),
    /// The robot failed.
    #[error("robot: {0}")]
    Robot(#[from] RobotError),
}

/// Walks `robot` through `plan` with a `capture_point` check of config `cfg` and
/// compares its estimates with the oracle's each tick. `frame` gives the trunk's true
/// position and heading if the robot can tell (see the module docs). Stops early when
/// the robot falls. Control period: `dt` (s).
///
/// # Errors
/// If the plugins cannot be wired to the robot, or the robot fails.
pub fn measure_estimation_error<R: Robot>(
    robot: &mut R,
    cfg: CapturePointConfig,
    mut attitude: AttitudeFeed,
    plan: &ErrorPlan,
    dt: f64,
    frame: impl Fn(&R) -> Option<TruthFrame>,
) -> Result<ErrorSummary, EstimationRunError> {
    let info = robot.info().clone();
    let layout = SignalLayout::default();
    let ids = vec!["cp".to_string()];
    let base = std::path::PathBuf::from(".");
    let mut sensor_out = Vec::new();
    if let AttitudeFeed::Sensor(s) = &mut attitude {
        let ctx = InitContext {
            plugin_id: "attitude",
            robot: &info,
            control_dt: dt,
            layout: &layout,
            indicator_ids: &ids,
            base_dir: &base,
        };
        s.init(&ctx)?;
        sensor_out = vec![0.0; s.signal_names().len()];
    }
    let mut cp = CapturePointIndicator::new(cfg);
    let ctx = InitContext {
        plugin_id: "cp",
        robot: &info,
        control_dt: dt,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: &base,
    };
    cp.init(&ctx)?;
    let mut out = vec![0.0; cp.signal_names().len()];
    let mut obs = Observation {
        dt,
        tau: vec![0.0],
        ..Observation::default()
    };
    let mut summary = ErrorSummary::default();
    let mut pushes = plan.pushes.clone();
    pushes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut next_push = 0;
    let mut last_push: Option<f64> = None;
    let ticks = (plan.duration / dt).round() as u64;
    for tick in 0..ticks {
        let t = tick as f64 * dt;
        obs.tick = tick;
        obs.t = t;
        obs.raw.clone_from(robot.readings());
        let truth = robot.ground_truth();
        obs.attitude = None;
        match &mut attitude {
            AttitudeFeed::Truth => {
                obs.attitude = Some(AttitudeEstimate {
                    roll: truth.roll,
                    roll_rate: truth.roll_rate,
                    pitch: truth.pitch,
                    pitch_rate: truth.pitch_rate,
                });
            }
            AttitudeFeed::Sensor(s) => s.update(&mut obs, &mut sensor_out),
        }
        cp.update(&obs, &mut out);
        if summary.fell_at.is_none() && truth.fallen {
            summary.fell_at = Some(t);
        }
        if summary.fell_at.is_some() {
            break;
        }
        let oracle = capture_point_oracle(&truth, &robot.support_polygon(), 9.81);
        if t >= plan.warmup {
            let f = frame(robot);
            match last_push {
                Some(p) if t - p <= plan.after_push => {
                    summary.after_push.add(cp.estimate(), &oracle, f);
                }
                _ => summary.walking.add(cp.estimate(), &oracle, f),
            }
        }
        while next_push < pushes.len() && pushes[next_push].0 <= t {
            robot.apply(&Disturbance::Push(pushes[next_push].1.clone()))?;
            last_push = Some(t);
            next_push += 1;
        }
        let ramp = if plan.ramp > 0.0 {
            (t / plan.ramp).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let cmd = MotionCommand::walk(plan.target.map(|v| v * ramp));
        robot.step(&cmd)?;
        summary.ticks = tick + 1;
    }
    Ok(summary)
}

/// The summary as a plain-text table (RMS and mean per quantity and window).
pub fn format_summary(title: &str, s: &ErrorSummary) -> String {
    let mut text = format!(
        "{title}\n  fell: {}\n  {:<30} {:>6} {:>12} {:>12} {:>12} {:>12}\n",
        s.fell_at
            .map_or("no".to_string(), |t| format!("at {t:.2} s")),
        "quantity",
        "unit",
        "RMS walking",
        "mean walking",
        "RMS push",
        "mean push"
    );
    for (w, p) in s.walking.rows().iter().zip(s.after_push.rows()) {
        text.push_str(&format!(
            "  {:<30} {:>6} {:>12.4} {:>12.4} {:>12.4} {:>12.4}\n",
            w.0, w.1, w.2, w.3, p.2, p.3
        ));
    }
    text.push_str(&format!(
        "  ticks compared: walking {}, after pushes {}\n",
        s.walking.ticks, s.after_push.ticks
    ));
    text
}
