//! `upright learn`: walk the gait test sequence on a robot, learn the attitude model
//! (docs/method.md §3.1) and write it atomically.
//!
//! The learning scenario is an ordinary scenario (robot, attitude sensor, seed) with
//! an optional `learn` section:
//!
//! ```ron
//! learn: (
//!     sequence_s: 1200.0,     // length of the gait test sequence, s
//!     passes: 1,              // passes over the waypoints, alternately reversed
//!     learner: (bins: 64),    // upright_plugins::LearnerConfig: grid, orders, ...
//! )
//! ```
//!
//! If the scenario gives no `command`, the robot walks the standard gait test
//! sequence (single, paired, then all three speed components, continuously) over
//! the learner's support grid, for `sequence_s` seconds.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check, parse_config};
use upright_core::{FieldError, Run, Scenario};
use upright_plugins::{AttitudeLearner, AttitudeModel, LearnReport, LearnerConfig};

use crate::error::AppError;

/// Shortest gait test sequence, s (under two gait periods of Jupp; a bound against
/// a zero, negative or mistyped length, not a length that learns a usable model).
pub const MIN_SEQUENCE_S: f64 = 1.0;

/// Longest gait test sequence, s (about 11.6 days of simulated walking).
pub const MAX_SEQUENCE_S: f64 = 1e6;

/// Most passes over the gait test sequence (each waypoint then gets 1/100 of the
/// one-pass share: a bound against a mistyped count, not a useful setting).
pub const MAX_PASSES: usize = 100;

/// The `learn` section of a learning scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnSpec {
    /// Length of the gait test sequence, s (default 1200: the 20-minute sequence).
    pub sequence_s: f64,
    /// Passes of the standard sequence over its waypoints, alternately forward and
    /// reversed, sharing `sequence_s` (default 1; see
    /// `upright_robots::test_sequence::waypoints_passes`; at most [`MAX_PASSES`]).
    /// Unused when the scenario gives its own `command`.
    pub passes: usize,
    /// Learner settings (support grid, Fourier orders, bins, symmetry elimination).
    pub learner: LearnerConfig,
}

impl Default for LearnSpec {
    fn default() -> Self {
        Self {
            sequence_s: 1200.0,
            passes: 1,
            learner: LearnerConfig::default(),
        }
    }
}

impl Validate for LearnSpec {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_range(
            "sequence_s",
            self.sequence_s,
            MIN_SEQUENCE_S,
            MAX_SEQUENCE_S,
        )?;
        if !(1..=MAX_PASSES).contains(&self.passes) {
            return Err(FieldError::new(
                "passes",
                self.passes,
                format!("the passes over the gait test sequence must be 1 to {MAX_PASSES}"),
            ));
        }
        self.learner.validate()
    }
}

/// The built-in learning scenario for Jupp (`scenarios/learn_jupp.ron`).
pub const DEFAULT_LEARN_SCENARIO: &str = include_str!("../scenarios/learn_jupp.ron");

/// The built-in learning scenario of each shipped robot that has its own, by robot
/// type, with the path it is known by: what `upright learn --robot TYPE` walks
/// without a scenario file, so that it learns the model the robot ships with.
pub const SHIPPED_LEARN_SCENARIOS: [(&str, &str, &str); 2] = [
    ("jupp", "scenarios/learn_jupp.ron", DEFAULT_LEARN_SCENARIO),
    (
        "op3",
        "scenarios/learn_op3.ron",
        include_str!("../scenarios/learn_op3.ron"),
    ),
];

/// Options of `upright learn`.
#[derive(Clone, Debug, Default)]
pub struct LearnOptions {
    /// Robot plugin replacing the scenario's (e.g. "jupp").
    pub robot: Option<String>,
    /// Output model file (default `out/<scenario name>/attitude_model.ron`).
    pub out: Option<PathBuf>,
    /// Seed overriding the scenario's.
    pub seed: Option<u64>,
    /// Sequence length overriding `learn.sequence_s`, s.
    pub sequence_s: Option<f64>,
    /// Show a progress bar.
    pub progress: bool,
}

/// What `upright learn` produced.
pub struct LearnOutput {
    /// The model.
    pub model: AttitudeModel,
    /// Per-support-model data report.
    pub report: LearnReport,
    /// Where it was written.
    pub path: PathBuf,
    /// Learner memory, bytes (constant over the sequence).
    pub learner_bytes: usize,
    /// Simulated seconds.
    pub simulated_s: f64,
    /// Wall time, s.
    pub wall_s: f64,
}

/// Loads the learning scenario: the file `path`, or without one the built-in scenario
/// of the robot type `robot` if it ships one ([`SHIPPED_LEARN_SCENARIOS`]), else
/// Jupp's.
///
/// # Errors
/// A located scenario error.
pub fn load_learn_scenario(path: Option<&Path>, robot: Option<&str>) -> Result<Scenario, AppError> {
    if let Some(p) = path {
        return Ok(Scenario::from_file(p)?);
    }
    let (_, name, text) = SHIPPED_LEARN_SCENARIOS
        .iter()
        .find(|(r, _, _)| Some(*r) == robot)
        .unwrap_or(&SHIPPED_LEARN_SCENARIOS[0]);
    Ok(Scenario::from_str_at(text, Path::new(name))?)
}

/// Runs the gait test sequence and learns the model.
///
/// # Errors
/// Scenario, plugin and learner errors; writing the model.
pub fn learn(scenario: &Scenario, opts: &LearnOptions) -> Result<LearnOutput, AppError> {
    let started = std::time::Instant::now();
    let mut s = scenario.clone();
    let mut spec: LearnSpec = match &s.learn {
        Some(src) => parse_config(src).map_err(|e| locate(&s, src, e))?,
        None => LearnSpec::default(),
    };
    if let Some(r) = &opts.robot {
        s.replace_robot(r);
    }
    if let Some(seed) = opts.seed {
        s.seed = seed;
    }
    if let Some(d) = opts.sequence_s {
        if !(MIN_SEQUENCE_S..=MAX_SEQUENCE_S).contains(&d) {
            return Err(AppError::Message(format!(
                "--duration = {d}: the gait test sequence's length must be a number of \
                 seconds in [{MIN_SEQUENCE_S}, {MAX_SEQUENCE_S:.0e}]"
            )));
        }
        spec.sequence_s = d;
    }
    if s.command.is_empty() {
        let g = &spec.learner.grid;
        s.command = upright_robots::test_sequence::gait_test_sequence_passes(
            spec.sequence_s,
            [&g.v_x, &g.v_y, &g.v_theta],
            spec.passes,
        );
        s.duration = spec.sequence_s;
    }
    s.disturbances.clear();
    s.indicators.clear();
    s.reflexes.clear();
    spec.learner.seed = Some(s.seed);
    if spec.learner.note.is_empty() {
        // The pass count only when not 1, so that a one-pass model's note reads as before.
        let passes = if spec.passes > 1 && scenario.command.is_empty() {
            format!(" in {} passes", spec.passes)
        } else {
            String::new()
        };
        spec.learner.note = format!(
            "upright learn: scenario {:?}, robot {:?}, {} s gait test sequence{passes}, seed {}",
            s.name, s.robot.type_name, spec.sequence_s, s.seed
        );
    }
    let registry = crate::registry()?;
    let mut run = Run::from_scenario(&s, registry)?;
    let model_key = run.robot().info().model_key.clone();
    let mut learner = AttitudeLearner::new(model_key, spec.learner.clone(), s.control_dt)
        .map_err(|e| AppError::Message(e.to_string()))?;
    let ticks = s.ticks();
    let bar = if opts.progress {
        ProgressBar::new(ticks)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "learning [{bar:40}] {pos}/{len} ticks ({elapsed}, eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    while run.step() {
        learner.observe_observation(run.pipeline().observation());
        if run.ticks() % 256 == 0 {
            bar.set_position(run.ticks());
        }
    }
    bar.finish_and_clear();
    if let Some(reason) = run.summary().invalid_reason {
        return Err(AppError::Message(format!(
            "the learning run became invalid: {reason}"
        )));
    }
    if run.summary().fell {
        return Err(AppError::Message(format!(
            "the robot fell during the gait test sequence at t = {:.1} s; a model learned from a fall is useless",
            run.summary().fall_time_s.unwrap_or(f64::NAN)
        )));
    }
    let report = learner.report();
    let model = learner
        .finish()
        .map_err(|e| AppError::Message(e.to_string()))?;
    let path = opts
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(&s.name).join("attitude_model.ron"));
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).map_err(|e| AppError::Io {
            path: dir.to_path_buf(),
            source: e,
        })?;
    }
    model
        .save_atomic(&path)
        .map_err(|e| AppError::Message(e.to_string()))?;
    Ok(LearnOutput {
        model,
        report,
        path,
        learner_bytes: learner.state_bytes(),
        simulated_s: run.time(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

fn locate(s: &Scenario, src: &upright_core::ConfigSource, e: ConfigError) -> AppError {
    let (location, message) = match e {
        ConfigError::Parse { location, message } => (src.absolute(location), message),
        ConfigError::Field(f) => (src.locate_field(&f.field), f.to_string()),
        ConfigError::Other(m) => (src.origin, m),
    };
    AppError::from(upright_core::ScenarioError {
        file: s.file.clone(),
        location,
        context: "learn: ".into(),
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shipped_robot_learns_from_its_own_scenario_by_default() {
        let op3 = load_learn_scenario(None, Some("op3")).expect("op3's scenario");
        assert_eq!(op3.name, "learn_op3");
        assert_eq!(op3.robot.type_name, "op3");
        let jupp = load_learn_scenario(None, Some("jupp")).expect("Jupp's scenario");
        assert_eq!(jupp.name, "learn_jupp");
        // Another robot type, or none, walks Jupp's scenario (with the robot replaced).
        for robot in [None, Some("humanoid")] {
            let s = load_learn_scenario(None, robot).expect("Jupp's scenario");
            assert_eq!(s.name, "learn_jupp");
        }
    }
}
