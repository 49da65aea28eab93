//! Quality of the attitude estimate and of the `attitude` indicator during undisturbed
//! walking at a constant speed: the measurement behind `examples/attitude_quality.rs`
//! and the shipped-model tests.
//!
//! One measurement walks the robot from standstill (command 0 for `start_s`, then a
//! linear ramp to the speed until `ramp_end_s`), discards everything before
//! `settle_s`, and then for `measure_s` seconds compares per control tick
//!
//! - the `attitude_fusion` estimate with the simulator's ground truth of the same
//!   instant (the readings the pipeline used in a tick are those of the robot state
//!   before that tick's physics step, so the truth is taken before the step);
//! - the `attitude` indicator's τ with the alarm threshold (default 0.5): the
//!   false-alarm rate is the share of ticks with τ > threshold (docs/method.md §6);
//! - the indicator's signed deviations δ per sensor, whose means show an offset of
//!   the model from what the robot does.
//!
//! The robot's IMU hardware (biases) is drawn from `hardware_seed`, the scenario seed
//! (default 1, the seed the shipped model was learned with: a model belongs to one
//! robot and its sensors); the sensor noise is then re-seeded per measurement with
//! `noise_seed` ([`upright_core::Robot::reseed`]), so that every speed sees a
//! different noise realisation of the same robot. A measurement depends only on its
//! arguments, not on which thread runs it.

use std::path::{Path, PathBuf};
use upright_core::angle::wrap_angle;

use upright_core::{Run, Scenario};

use crate::error::AppError;

/// Which attitude model the indicator uses.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelChoice {
    /// The robot's shipped default (the indicator's config names no model).
    Default,
    /// A model file.
    File(PathBuf),
    /// No indicator: only the fusion is measured.
    None,
}

/// Settings of a measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct QualityOptions {
    /// The indicator's model.
    pub model: ModelChoice,
    /// Robot type (default `jupp`; `op3` for the OP3).
    pub robot_type: String,
    /// RON config of the robot (empty: defaults).
    pub robot_config: String,
    /// RON config of `attitude_fusion` (empty: defaults).
    pub fusion_config: String,
    /// RON config of `attitude` besides `model` (fields of
    /// `AttitudeIndicatorConfig`, without the parentheses, e.g. `a: 3.5`; empty:
    /// defaults).
    pub indicator_fields: String,
    /// Scenario seed: the robot's IMU biases (default 1).
    pub hardware_seed: u64,
    /// Standing (command 0) before the ramp, s (default 6: the gyro-bias
    /// calibration of `attitude_fusion` needs two 2.4 s windows, as on a robot that
    /// boots standing).
    pub start_s: f64,
    /// End of the linear command ramp, s (default 9).
    pub ramp_end_s: f64,
    /// Time discarded from the start, s (default 20).
    pub settle_s: f64,
    /// Time measured after `settle_s`, s (default 60).
    pub measure_s: f64,
    /// Alarm threshold on τ (default 0.5).
    pub threshold: f64,
}

impl Default for QualityOptions {
    fn default() -> Self {
        Self {
            model: ModelChoice::Default,
            robot_type: "jupp".into(),
            robot_config: String::new(),
            fusion_config: String::new(),
            indicator_fields: String::new(),
            hardware_seed: 1,
            start_s: 6.0,
            ramp_end_s: 9.0,
            settle_s: 20.0,
            measure_s: 60.0,
            threshold: 0.5,
        }
    }
}

/// The result at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedQuality {
    /// Commanded speed `[v_x, v_y, v_θ]`, normalised.
    pub speed: [f64; 3],
    /// Noise seed of this measurement.
    pub noise_seed: u64,
    /// Ticks measured.
    pub ticks: u64,
    /// Time of a fall, s, if the robot fell (the measurement stops there).
    pub fell_at: Option<f64>,
    /// Ticks with τ > threshold (0 without an indicator).
    pub alarm_ticks: u64,
    /// Mean τ (NaN without an indicator).
    pub mean_tau: f64,
    /// Largest τ (NaN without an indicator).
    pub max_tau: f64,
    /// RMS of (estimate − truth) of roll and pitch, rad.
    pub rms_error: [f64; 2],
    /// Mean of (estimate − truth) of roll and pitch, rad.
    pub mean_error: [f64; 2],
    /// Mean of the signed deviations δ `[φ_l, φ̇_l, φ_s, φ̇_s]`, σ (NaN without an
    /// indicator).
    pub mean_delta: [f64; 4],
    /// RMS of δ per sensor, σ (NaN without an indicator).
    pub rms_delta: [f64; 4],
    /// Mean true yaw rate of the trunk, rad/s (turning left positive).
    pub true_yaw_rate: f64,
    /// Mean true roll and pitch, rad.
    pub mean_truth: [f64; 2],
    /// Mean of (accelerometer tilt − truth) of roll and pitch, rad: what the
    /// complementary filter's low-frequency part converges to.
    pub mean_accel_error: [f64; 2],
    /// Mean gyro-bias estimate of the fusion, roll and pitch, rad/s.
    pub mean_bias: [f64; 2],
    /// Share of measured ticks in which the indicator applied the model mirrored
    /// (symmetric case s2), NaN without an indicator.
    pub mirrored_share: f64,
}

impl SpeedQuality {
    /// False-alarm rate: share of measured ticks with τ > threshold.
    pub fn false_alarm_rate(&self) -> f64 {
        if self.ticks == 0 {
            f64::NAN
        } else {
            self.alarm_ticks as f64 / self.ticks as f64
        }
    }
}

/// The scenario text of one measurement.
pub fn scenario_text(speed: [f64; 3], opts: &QualityOptions) -> String {
    let cfg = |c: &str| {
        if c.trim().is_empty() {
            String::new()
        } else {
            format!(", config: {c}")
        }
    };
    let indicator = match &opts.model {
        ModelChoice::None => String::new(),
        ModelChoice::Default => format!(
            "indicators: [(id: \"attitude\", type: \"attitude\", config: ({}))],",
            opts.indicator_fields
        ),
        ModelChoice::File(p) => {
            let sep = if opts.indicator_fields.trim().is_empty() {
                ""
            } else {
                ", "
            };
            format!(
                "indicators: [(id: \"attitude\", type: \"attitude\", config: (model: {:?}{sep}{}))],",
                p.display().to_string(),
                opts.indicator_fields
            )
        }
    };
    let [x, y, t] = speed;
    let total = opts.settle_s + opts.measure_s;
    format!(
        "Scenario(\n    name: \"attitude_quality\",\n    robot: (type: {robot_type:?}{robot}),\n    \
         sensors: [(id: \"fusion\", type: \"attitude_fusion\"{fusion})],\n    {indicator}\n    \
         command: [\n        (t: 0.0, target: (0.0, 0.0, 0.0)),\n        \
         (t: {start:?}, target: (0.0, 0.0, 0.0)),\n        \
         (t: {ramp:?}, target: ({x:?}, {y:?}, {t:?})),\n    ],\n    \
         duration: {total:?},\n    seed: {seed},\n)\n",
        robot_type = opts.robot_type,
        robot = cfg(&opts.robot_config),
        fusion = cfg(&opts.fusion_config),
        start = opts.start_s,
        ramp = opts.ramp_end_s.max(opts.start_s),
        seed = opts.hardware_seed,
    )
}

/// Walks at `speed` and measures; see the module documentation.
///
/// # Errors
/// Scenario and plugin errors (a bad config, a model for another robot, no default
/// model), or a run that became invalid.
pub fn measure_speed(
    speed: [f64; 3],
    noise_seed: u64,
    opts: &QualityOptions,
) -> Result<SpeedQuality, AppError> {
    let text = scenario_text(speed, opts);
    let scenario = Scenario::from_str_at(&text, Path::new("<attitude_quality>"))?;
    let mut run = Run::from_scenario(&scenario, crate::registry()?)?;
    run.robot_mut().reseed(noise_seed);
    let layout = run.pipeline().layout().clone();
    let find = |name: &str| layout.names().iter().position(|n| n == name);
    let has_indicator = opts.model != ModelChoice::None;
    let delta_ids: Option<[usize; 4]> = has_indicator
        .then(|| {
            let ids = [
                find("attitude.delta_roll"),
                find("attitude.delta_roll_rate"),
                find("attitude.delta_pitch"),
                find("attitude.delta_pitch_rate"),
            ];
            if ids.iter().all(Option::is_some) {
                Some(ids.map(|i| i.unwrap_or(0)))
            } else {
                None
            }
        })
        .flatten();
    let dt = run.control_dt();
    let settle_ticks = (opts.settle_s / dt).round() as u64;
    let mut q = SpeedQuality {
        speed,
        noise_seed,
        ticks: 0,
        fell_at: None,
        alarm_ticks: 0,
        mean_tau: f64::NAN,
        max_tau: f64::NAN,
        rms_error: [0.0; 2],
        mean_error: [0.0; 2],
        mean_delta: [f64::NAN; 4],
        rms_delta: [f64::NAN; 4],
        true_yaw_rate: 0.0,
        mean_truth: [0.0; 2],
        mean_accel_error: [0.0; 2],
        mean_bias: [0.0; 2],
        mirrored_share: f64::NAN,
    };
    let case_id = find("attitude.case");
    let mut mirrored_ticks = 0u64;
    let fusion_ids = [
        find("fusion.accel_roll"),
        find("fusion.accel_pitch"),
        find("fusion.roll_bias"),
        find("fusion.pitch_bias"),
    ];
    let (mut sa, mut sb) = ([0.0f64; 2], [0.0f64; 2]);
    let (mut sum_tau, mut max_tau) = (0.0, 0.0f64);
    let (mut se, mut sm) = ([0.0f64; 2], [0.0f64; 2]);
    let (mut sd, mut sd2) = ([0.0f64; 4], [0.0f64; 4]);
    let mut st = [0.0f64; 2];
    let mut yaw0: Option<f64> = None;
    let mut yaw_unwrapped = 0.0;
    let mut last_yaw = 0.0;
    loop {
        let truth = run.robot().ground_truth();
        if truth.fallen {
            q.fell_at = Some(truth.t);
            break;
        }
        let tick = run.ticks();
        if !run.step() {
            break;
        }
        if tick < settle_ticks {
            continue;
        }
        let obs = run.pipeline().observation();
        let Some(est) = obs.attitude else {
            return Err(AppError::Message(
                "attitude_fusion wrote no estimate".into(),
            ));
        };
        q.ticks += 1;
        let err = [est.roll - truth.roll, est.pitch - truth.pitch];
        for k in 0..2 {
            se[k] += err[k] * err[k];
            sm[k] += err[k];
        }
        st[0] += truth.roll;
        st[1] += truth.pitch;
        {
            let s = run.pipeline().signals();
            let get = |i: Option<usize>| i.map_or(f64::NAN, |i| s[i]);
            sa[0] += get(fusion_ids[0]) - truth.roll;
            sa[1] += get(fusion_ids[1]) - truth.pitch;
            sb[0] += get(fusion_ids[2]);
            sb[1] += get(fusion_ids[3]);
        }
        match yaw0 {
            None => {
                yaw0 = Some(truth.trunk_yaw);
                last_yaw = truth.trunk_yaw;
            }
            Some(_) => {
                let d = wrap_angle(truth.trunk_yaw - last_yaw);
                yaw_unwrapped += d;
                last_yaw = truth.trunk_yaw;
            }
        }
        if has_indicator {
            let tau = run.pipeline().tau().first().copied().unwrap_or(f64::NAN);
            sum_tau += tau;
            max_tau = max_tau.max(tau);
            if tau > opts.threshold {
                q.alarm_ticks += 1;
            }
            if case_id.is_some_and(|i| run.pipeline().signals()[i] > 0.5) {
                mirrored_ticks += 1;
            }
            if let Some(ids) = delta_ids {
                let s = run.pipeline().signals();
                for (k, &i) in ids.iter().enumerate() {
                    let d = s[i];
                    if d.is_finite() {
                        sd[k] += d;
                        sd2[k] += d * d;
                    }
                }
            }
        }
    }
    if let Some(reason) = run.summary().invalid_reason {
        return Err(AppError::Message(format!(
            "speed {speed:?}: the run became invalid: {reason}"
        )));
    }
    if q.fell_at.is_none() && run.summary().fell {
        q.fell_at = run.summary().fall_time_s;
    }
    let n = q.ticks.max(1) as f64;
    q.rms_error = se.map(|s| (s / n).sqrt());
    q.mean_error = sm.map(|s| s / n);
    q.mean_truth = st.map(|s| s / n);
    q.mean_accel_error = sa.map(|s| s / n);
    q.mean_bias = sb.map(|s| s / n);
    q.true_yaw_rate = if q.ticks > 1 {
        yaw_unwrapped / ((q.ticks - 1) as f64 * dt)
    } else {
        0.0
    };
    if has_indicator {
        q.mean_tau = sum_tau / n;
        q.mirrored_share = mirrored_ticks as f64 / n;
        q.max_tau = max_tau;
        if delta_ids.is_some() {
            q.mean_delta = sd.map(|s| s / n);
            q.rms_delta = sd2.map(|s| (s / n).sqrt());
        }
    }
    Ok(q)
}

/// The paper's 60 support speeds (the learner's default grid), `[v_x, v_y, v_θ]`,
/// v_θ fastest.
pub fn support_speeds() -> Vec<[f64; 3]> {
    let grid = upright_plugins::speed_grid::SpeedGrid::default();
    (0..grid.len()).map(|j| grid.speed(j)).collect()
}

/// Speeds between the support speeds (on no grid line in at least one axis), spread
/// over the grid: single axes, pairs and all three components.
pub fn between_speeds() -> Vec<[f64; 3]> {
    vec![
        [0.125, 0.0, 0.0],
        [0.375, 0.0, 0.0],
        [-0.15, 0.0, 0.0],
        [0.0, 0.125, 0.0],
        [0.0, -0.125, 0.0],
        [0.0, 0.0, 0.25],
        [0.0, 0.0, -0.25],
        [0.0, 0.0, 0.75],
        [0.0, 0.0, -0.75],
        [0.1, 0.1, 0.3],
        [0.375, -0.125, -0.75],
        [-0.15, 0.2, 0.25],
        [0.25, 0.125, -0.75],
        [-0.15, -0.125, -0.5],
        [0.4, 0.2, 0.9],
        [0.125, -0.2, 0.6],
    ]
}
