//! The scenario file: which robot, which plugins, what gait command, which
//! disturbances, how long, at which rates, and what to write out.
//!
//! A scenario is a RON file:
//!
//! ```ron
//! Scenario(
//!     name: "walk_push",
//!     robot: (type: "jupp"),
//!     sensors: [(id: "fusion", type: "attitude_fusion")],
//!     indicators: [(id: "attitude", type: "attitude", config: (a: 3.0))],
//!     reflexes: [(id: "slow", type: "slow_down")],
//!     command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 3.0, target: (0.5, 0.0, 0.0))],
//!     disturbances: [Push(at: 8.0, point: "trunk_front", impulse: 0.4)],
//!     duration: 15.0,
//!     seed: 1,
//! )
//! ```
//!
//! Every plugin entry has a `type` (the registered plugin name), an `id` (defaults to
//! the type; unique in the scenario) and an optional `config` checked against the
//! plugin's typed config. Errors name the file, line, column, plugin id, field and
//! value.

use std::path::{Path, PathBuf};

use ron::value::RawValue;
use serde::{Deserialize, Serialize};

use crate::command::GaitTarget;
use crate::config::{ConfigError, ConfigSource, Validate, check, location_of_offset, ron_options};
use crate::disturbance::{Push, Wall};
use crate::error::{FieldError, Location, ScenarioError};
use crate::registry::{BuildContext, Built, PluginKind, Registry};

/// Default control period, s: 12 ms, the rate the paper's per-tick constants belong
/// to (docs/method.md §0).
pub const DEFAULT_CONTROL_DT: f64 = 0.012;
/// Default physics step, s (1 kHz; push thresholds converge at ≤ 1 ms).
pub const DEFAULT_PHYSICS_DT: f64 = 0.001;

/// One keyframe of the gait target schedule. Between keyframes the target is
/// interpolated linearly; after the last one it is held; before the first it is 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandKey {
    /// Time, s.
    pub t: f64,
    /// Normalised gait target `(v_x, v_y, v_θ)` ∈ [-1, 1]³, x forward, y left.
    pub target: GaitTarget,
}

/// When a push happens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushSpec {
    /// Push at this time, s. Either `at`, or `after` with `phase`.
    #[serde(default)]
    pub at: Option<f64>,
    /// Push at the first control tick after `after` (s) at which the gait phase
    /// crosses `phase` (rad, in [-π, π)).
    #[serde(default)]
    pub after: Option<f64>,
    /// Gait phase of the push, rad (with `after`).
    #[serde(default)]
    pub phase: Option<f64>,
    /// Push point name.
    pub point: String,
    /// Impulse, N·s.
    pub impulse: f64,
    /// Duration the force is held, s (default 0.01).
    #[serde(default = "Push::default_duration")]
    pub duration: f64,
}

impl PushSpec {
    /// The push itself.
    pub fn push(&self) -> Push {
        Push {
            point: self.point.clone(),
            impulse: self.impulse,
            duration: self.duration,
        }
    }
}

/// A disturbance and when it happens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum DisturbanceSpec {
    /// A push at a time or gait phase.
    Push(PushSpec),
    /// A wall, present from the start.
    Wall(Wall),
}

/// Forces a reflex to start a fixed time before every push (the paper's
/// "stop walk forced 96 ms before the disturbance").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcedReflex {
    /// Id of the reflex to force.
    pub reflex: String,
    /// How long before each push, s (default 0.096 = 8 ticks of 12 ms).
    #[serde(default = "ForcedReflex::default_before")]
    pub before: f64,
}

impl ForcedReflex {
    /// The paper's 96 ms.
    pub fn default_before() -> f64 {
        0.096
    }
}

/// How a run is judged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Judge {
    /// The robot has fallen when its trunk tilts more than this from upright, degrees
    /// (default 45).
    pub fall_tilt_deg: f64,
    /// Forewarn time is measured to the moment the tilt first exceeds this, degrees
    /// (default 25, as in the paper).
    pub forewarn_tilt_deg: f64,
    /// An indicator raises an alarm when τ exceeds this (default 0.5).
    pub alarm_threshold: f64,
    /// After a push, ticks within this window (s) count as disturbed rather than as
    /// undisturbed walking for false alarms (default 3 s; till the end if it fell).
    pub disturbed_window: f64,
    /// Ticks before this time (s) are not counted for false alarms (default 3 s: the
    /// gait ramps in and the attitude fusion calibrates).
    pub settle_time: f64,
    /// Stop the run this long after a fall, s (default 1).
    pub stop_after_fall: f64,
    /// Legs whose collision shapes overlap deeper than this after a push count as a
    /// fall, m (default `None`: not judged). The simulated Jupp has no leg-to-leg
    /// contact, so a step could pass one leg through the other, which a real robot
    /// cannot (it trips over its own legs); scenarios with step-placing reflexes set
    /// it (`scenarios/lateral.ron`: 0.01). Not the default yet, because Jupp's own
    /// gait lets the feet pass into each other by up to 7 mm turning on the spot at
    /// command 1, and by more when pushed there (22 trials of `forewarn.ron` at that
    /// speed would fall earlier); that is left to the gait.
    pub legs_overlap_m: Option<f64>,
}

impl Default for Judge {
    fn default() -> Self {
        Self {
            fall_tilt_deg: 45.0,
            forewarn_tilt_deg: 25.0,
            alarm_threshold: 0.5,
            disturbed_window: 3.0,
            settle_time: 3.0,
            stop_after_fall: 1.0,
            legs_overlap_m: None,
        }
    }
}

impl Validate for Judge {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_open_range("judge.fall_tilt_deg", self.fall_tilt_deg, 0.0, 180.0)?;
        check::in_open_range(
            "judge.forewarn_tilt_deg",
            self.forewarn_tilt_deg,
            0.0,
            180.0,
        )?;
        check::in_open_range("judge.alarm_threshold", self.alarm_threshold, 0.0, 1.0)?;
        check::non_negative("judge.disturbed_window", self.disturbed_window)?;
        check::non_negative("judge.settle_time", self.settle_time)?;
        if let Some(d) = self.legs_overlap_m {
            check::in_range("judge.legs_overlap_m", d, 0.0, 1.0)?;
        }
        check::non_negative("judge.stop_after_fall", self.stop_after_fall)
    }
}

/// What `upright run` writes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Outputs {
    /// Every recorded signal per control tick, `signals.csv` (default true).
    pub signals_csv: bool,
    /// The headline figures, `summary.json` (default true).
    pub summary: bool,
    /// A picture of the run, `run.png` (default true).
    pub plot: bool,
    /// The run as MCAP for Foxglove and Lichtblick, `run.mcap`: every signal, the
    /// link poses and the 3D scene (docs/mcap_output.md; default false, and
    /// `upright run --mcap` turns it on). For an experiment: each condition's
    /// example trial, `example/<k>/run.mcap`.
    pub mcap: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            signals_csv: true,
            summary: true,
            plot: true,
            mcap: false,
        }
    }
}

/// A plugin entry of a scenario, with its place in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct PluginSpec {
    /// Id, unique in the scenario.
    pub id: String,
    /// Registered plugin name (`type` in the file).
    pub type_name: String,
    /// The config text and its place.
    pub config: ConfigSource,
    /// Section and index, e.g. `indicators[0]`.
    pub section: String,
    /// Where the entry starts in the file.
    pub location: Location,
}

impl PluginSpec {
    /// A plugin entry built in code (no file position).
    pub fn inline(section: &str, id: &str, type_name: &str, config: &str) -> Self {
        Self {
            id: id.to_string(),
            type_name: type_name.to_string(),
            config: ConfigSource::inline(config),
            section: section.to_string(),
            location: Location { line: 1, col: 1 },
        }
    }

    fn context(&self) -> String {
        format!(
            "{} (id \"{}\", type \"{}\"): ",
            self.section, self.id, self.type_name
        )
    }
}

/// A parsed and checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file it was read from (`<string>` if parsed from text).
    pub file: PathBuf,
    /// Scenario name; default output directory `out/<name>/`.
    pub name: String,
    /// The robot.
    pub robot: PluginSpec,
    /// Sensors, run in order.
    pub sensors: Vec<PluginSpec>,
    /// Indicators, run in order.
    pub indicators: Vec<PluginSpec>,
    /// Reflexes, combined by [`crate::ReflexOutput::combine`].
    pub reflexes: Vec<PluginSpec>,
    /// Gait target schedule.
    pub command: Vec<CommandKey>,
    /// Disturbances.
    pub disturbances: Vec<DisturbanceSpec>,
    /// A reflex forced before each push, if any.
    pub forced_reflex: Option<ForcedReflex>,
    /// Simulated duration, s.
    pub duration: f64,
    /// Seed of every random choice (sensor noise...).
    pub seed: u64,
    /// Control period, s.
    pub control_dt: f64,
    /// Physics step, s; must divide `control_dt`.
    pub physics_dt: f64,
    /// How the run is judged.
    pub judge: Judge,
    /// What to write.
    pub outputs: Outputs,
    /// The experiment section, as RON text, for the experiment runner (`None` for a
    /// single run).
    pub experiment: Option<ConfigSource>,
    /// The learning section, as RON text, for `upright learn` (`None`: defaults).
    pub learn: Option<ConfigSource>,
}

#[derive(Deserialize)]
#[serde(rename = "Scenario", deny_unknown_fields)]
struct RawScenario<'a> {
    name: String,
    #[serde(borrow)]
    robot: &'a RawValue,
    #[serde(default, borrow)]
    sensors: Vec<&'a RawValue>,
    #[serde(default, borrow)]
    indicators: Vec<&'a RawValue>,
    #[serde(default, borrow)]
    reflexes: Vec<&'a RawValue>,
    #[serde(default)]
    command: Vec<CommandKey>,
    #[serde(default)]
    disturbances: Vec<DisturbanceSpec>,
    #[serde(default)]
    forced_reflex: Option<ForcedReflex>,
    duration: f64,
    #[serde(default)]
    seed: u64,
    #[serde(default = "default_control_dt")]
    control_dt: f64,
    #[serde(default = "default_physics_dt")]
    physics_dt: f64,
    #[serde(default)]
    judge: Judge,
    #[serde(default)]
    outputs: Outputs,
    #[serde(default, borrow)]
    experiment: Option<&'a RawValue>,
    #[serde(default, borrow)]
    learn: Option<&'a RawValue>,
}

fn default_control_dt() -> f64 {
    DEFAULT_CONTROL_DT
}
fn default_physics_dt() -> f64 {
    DEFAULT_PHYSICS_DT
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlugin<'a> {
    #[serde(default)]
    id: Option<String>,
    #[serde(rename = "type")]
    type_name: String,
    #[serde(default, borrow)]
    config: Option<&'a RawValue>,
}

impl Scenario {
    /// Puts robot type `type_name` with its default config in place of the
    /// scenario's robot (`--robot` on the command line: the same pushes, speeds and
    /// plugins on another body), and appends `_<type_name>` to the name, so that the
    /// default output directory is the robot's own. The robot's config in the file is
    /// dropped with it: it was written for the file's robot.
    pub fn replace_robot(&mut self, type_name: &str) {
        self.robot.type_name = type_name.to_string();
        self.robot.id = type_name.to_string();
        self.robot.config = ConfigSource::default();
        self.name = format!("{}_{type_name}", self.name);
    }

    /// Reads and parses a scenario file.
    ///
    /// # Errors
    /// A [`ScenarioError`] with file, line and column for unreadable files, RON syntax
    /// errors, unknown or missing fields and out-of-range values.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.to_path_buf(),
            location: Location::default(),
            context: String::new(),
            message: format!("cannot read scenario: {e}"),
        })?;
        Self::from_str_at(&text, path)
    }

    /// Parses scenario text; `file` is used in messages and to resolve relative
    /// paths.
    ///
    /// # Errors
    /// As [`Scenario::from_file`].
    pub fn from_str_at(text: &str, file: &Path) -> Result<Self, ScenarioError> {
        let err = |location: Location, context: String, message: String| ScenarioError {
            file: file.to_path_buf(),
            location,
            context,
            message,
        };
        let raw: RawScenario<'_> = ron_options().from_str(text).map_err(|e| {
            err(
                Location {
                    line: e.span.start.line,
                    col: e.span.start.col,
                },
                String::new(),
                crate::config::ron_error_message(text, &e),
            )
        })?;

        let whole = ConfigSource::inline(text);
        let whole_src = SourceRef {
            text,
            origin: Location { line: 1, col: 1 },
        };
        let source_of = |raw: Option<&RawValue>| sub_source(&whole_src, raw);
        let spec_of =
            |section: String, entry: &RawValue| plugin_spec(file, &whole_src, section, entry);
        let list = |section: &str, entries: Vec<&RawValue>| {
            plugin_specs(file, &whole_src, section, &entries)
        };

        let scenario = Scenario {
            file: file.to_path_buf(),
            name: raw.name,
            robot: spec_of("robot".to_string(), raw.robot)?,
            sensors: list("sensors", raw.sensors)?,
            indicators: list("indicators", raw.indicators)?,
            reflexes: list("reflexes", raw.reflexes)?,
            command: raw.command,
            disturbances: raw.disturbances,
            forced_reflex: raw.forced_reflex,
            duration: raw.duration,
            seed: raw.seed,
            control_dt: raw.control_dt,
            physics_dt: raw.physics_dt,
            judge: raw.judge,
            outputs: raw.outputs,
            experiment: raw.experiment.map(|r| source_of(Some(r))),
            learn: raw.learn.map(|r| source_of(Some(r))),
        };
        scenario
            .validate()
            .map_err(|f| err(whole.locate_field(&f.field), String::new(), f.to_string()))?;
        scenario
            .check_ids(&whole)
            .map_err(|(loc, msg)| err(loc, String::new(), msg))?;
        Ok(scenario)
    }

    /// Directory relative paths in the scenario are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.file.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// Number of physics steps per control tick.
    pub fn physics_steps_per_tick(&self) -> usize {
        (self.control_dt / self.physics_dt).round() as usize
    }

    /// Number of control ticks in the run.
    pub fn ticks(&self) -> u64 {
        (self.duration / self.control_dt).round() as u64
    }

    fn check_ids(&self, whole: &ConfigSource) -> Result<(), (Location, String)> {
        for a in self.plugins() {
            if a.id.is_empty()
                || !a
                    .id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err((
                    a.location,
                    format!(
                        "{}: id {:?} must be non-empty and use only letters, digits, `_` and `-`",
                        a.section, a.id
                    ),
                ));
            }
        }
        if let Some((a, why)) = self.first_id_clash() {
            return Err((a.location, why));
        }
        if let Some(why) = self.unknown_forced_reflex() {
            return Err((whole.locate_field("reflex"), format!("forced_reflex.{why}")));
        }
        Ok(())
    }

    /// Why `forced_reflex` names no reflex of this scenario (`None` if it does, or
    /// there is none): checked when a file is parsed and again when a run is built,
    /// since an experiment's conditions assemble their scenarios from parts.
    pub fn unknown_forced_reflex(&self) -> Option<String> {
        let f = self.forced_reflex.as_ref()?;
        let ids: Vec<&str> = self.reflexes.iter().map(|r| r.id.as_str()).collect();
        (!ids.contains(&f.reflex.as_str())).then(|| {
            format!(
                "reflex = {:?}: no reflex with that id; reflexes: [{}]",
                f.reflex,
                ids.join(", ")
            )
        })
    }

    /// Two plugins of this scenario with one id (`None` if every id is unique): a
    /// message naming both. Checked when a file is parsed (with its place) and
    /// again where an experiment assembles a condition's scenario from parts (its
    /// reflexes, its indicators and the sweep variants, `<id>-<k>`), since the ids
    /// key the signals and the results.
    pub fn id_clash(&self) -> Option<String> {
        self.first_id_clash().map(|(_, why)| why)
    }

    /// Every plugin entry: the robot, then sensors, indicators and reflexes.
    fn plugins(&self) -> impl Iterator<Item = &PluginSpec> {
        std::iter::once(&self.robot)
            .chain(&self.sensors)
            .chain(&self.indicators)
            .chain(&self.reflexes)
    }

    /// The first plugin whose id an earlier one has, and the message naming both.
    fn first_id_clash(&self) -> Option<(&PluginSpec, String)> {
        let all: Vec<&PluginSpec> = self.plugins().collect();
        all.iter().enumerate().find_map(|(i, a)| {
            all[..i].iter().find(|b| b.id == a.id).map(|b| {
                let why = format!(
                    "{}: id \"{}\" is already used by {}; give one of them another `id`",
                    a.section, a.id, b.section
                );
                (*a, why)
            })
        })
    }

    /// The gait target at time `t` (see [`CommandKey`]).
    pub fn target_at(&self, t: f64) -> GaitTarget {
        target_at(&self.command, t)
    }

    /// Builds one plugin of `kind` from its entry.
    ///
    /// # Errors
    /// A [`ScenarioError`] at the entry's place for an unknown type, and at the
    /// field's place for config errors.
    pub fn build_plugin(
        &self,
        registry: &Registry,
        kind: PluginKind,
        spec: &PluginSpec,
        ctx: &BuildContext<'_>,
    ) -> Result<Built, ScenarioError> {
        let reg = registry
            .find(kind, &spec.type_name)
            .map_err(|e| ScenarioError {
                file: self.file.clone(),
                location: spec.location,
                context: spec.context(),
                message: e.to_string(),
            })?;
        (reg.build)(&spec.config, ctx).map_err(|e| self.config_error(spec, e))
    }

    /// Converts a plugin's config error to a located scenario error.
    pub fn config_error(&self, spec: &PluginSpec, e: ConfigError) -> ScenarioError {
        let (location, message) = match e {
            ConfigError::Parse { location, message } => {
                (spec.config.absolute(location), format!("config: {message}"))
            }
            ConfigError::Field(f) => (spec.config.locate_field(&f.field), f.to_string()),
            ConfigError::Other(m) => (spec.location, m),
        };
        ScenarioError {
            file: self.file.clone(),
            location,
            context: spec.context(),
            message,
        }
    }

    /// A located error about a plugin entry.
    pub fn plugin_error(&self, spec: &PluginSpec, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.file.clone(),
            location: spec.location,
            context: spec.context(),
            message: message.into(),
        }
    }
}

/// The gait target of a keyframe schedule at time `t` (see [`CommandKey`]).
pub fn target_at(keys: &[CommandKey], t: f64) -> GaitTarget {
    let Some(first) = keys.first() else {
        return [0.0; 3];
    };
    if t < first.t {
        return [0.0; 3];
    }
    for w in keys.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if t < b.t {
            let span = b.t - a.t;
            let u = if span > 0.0 { (t - a.t) / span } else { 1.0 };
            return std::array::from_fn(|i| a.target[i] + u * (b.target[i] - a.target[i]));
        }
    }
    keys[keys.len() - 1].target
}

/// Borrowed text of a file (or part of one) with its place in the file.
#[derive(Clone, Copy, Debug)]
pub struct SourceRef<'a> {
    /// The text.
    pub text: &'a str,
    /// Where it starts in the file.
    pub origin: Location,
}

impl<'a> SourceRef<'a> {
    /// Borrows a config source.
    pub fn of(src: &'a ConfigSource) -> Self {
        Self {
            text: &src.text,
            origin: src.origin,
        }
    }

    fn absolute(&self, inner: Location) -> Location {
        ConfigSource {
            text: String::new(),
            origin: self.origin,
        }
        .absolute(inner)
    }
}

/// The part of `parent` that `raw` (borrowed from `parent.text`) covers, with its
/// place in the file. `None` gives an empty source.
pub fn sub_source(parent: &SourceRef<'_>, raw: Option<&RawValue>) -> ConfigSource {
    let Some(r) = raw else {
        return ConfigSource::default();
    };
    let s = r.trim().get_ron();
    let offset = (s.as_ptr() as usize).wrapping_sub(parent.text.as_ptr() as usize);
    let origin = if offset <= parent.text.len() {
        parent.absolute(location_of_offset(parent.text, offset))
    } else {
        parent.origin
    };
    ConfigSource {
        text: s.to_string(),
        origin,
    }
}

/// Parses one plugin entry `(id: "...", type: "...", config: (...))` borrowed from
/// `parent.text`, named `section` (e.g. `reflexes[1]`) in messages.
///
/// # Errors
/// A located [`ScenarioError`] for a malformed entry.
pub fn plugin_spec(
    file: &Path,
    parent: &SourceRef<'_>,
    section: String,
    entry: &RawValue,
) -> Result<PluginSpec, ScenarioError> {
    let entry_src = sub_source(parent, Some(entry));
    let p: RawPlugin<'_> = ron_options()
        .from_str(entry.get_ron())
        .map_err(|e| ScenarioError {
            file: file.to_path_buf(),
            location: entry_src.absolute(Location {
                line: e.span.start.line,
                col: e.span.start.col,
            }),
            context: format!("{section}: "),
            message: crate::config::ron_error_message(entry.get_ron(), &e),
        })?;
    Ok(PluginSpec {
        id: p.id.unwrap_or_else(|| p.type_name.clone()),
        type_name: p.type_name,
        config: sub_source(parent, p.config),
        section,
        location: entry_src.origin,
    })
}

/// Parses a list of plugin entries (see [`plugin_spec`]), named `section[i]`.
///
/// # Errors
/// The first malformed entry's located error.
pub fn plugin_specs(
    file: &Path,
    parent: &SourceRef<'_>,
    section: &str,
    entries: &[&RawValue],
) -> Result<Vec<PluginSpec>, ScenarioError> {
    entries
        .iter()
        .enumerate()
        .map(|(i, e)| plugin_spec(file, parent, format!("{section}[{i}]"), e))
        .collect()
}

impl Validate for Scenario {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("duration", self.duration)?;
        check::in_range("control_dt", self.control_dt, MIN_CONTROL_DT, 1.0)?;
        check::in_range("physics_dt", self.physics_dt, MIN_PHYSICS_DT, 1.0)?;
        let ticks = self.duration / self.control_dt;
        if ticks > MAX_TICKS {
            return Err(FieldError::new(
                "duration",
                self.duration,
                format!(
                    "{ticks:.3e} control ticks of {} s; at most {MAX_TICKS:.0e}",
                    self.control_dt
                ),
            ));
        }
        let ratio = self.control_dt / self.physics_dt;
        if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-6 {
            return Err(FieldError::new(
                "physics_dt",
                self.physics_dt,
                format!(
                    "must divide control_dt = {} into a whole number of steps (ratio {ratio:.4})",
                    self.control_dt
                ),
            ));
        }
        let mut last_t = f64::NEG_INFINITY;
        for (i, k) in self.command.iter().enumerate() {
            if !k.t.is_finite() || k.t < last_t {
                return Err(FieldError::new(
                    format!("command[{i}].t"),
                    k.t,
                    "keyframe times must be finite and non-decreasing",
                ));
            }
            last_t = k.t;
            for (axis, v) in ["v_x", "v_y", "v_θ"].iter().zip(k.target) {
                if !(v.is_finite() && (-1.0..=1.0).contains(&v)) {
                    return Err(FieldError::new(
                        format!("command[{i}].target"),
                        k.target,
                        format!("{axis} = {v} is outside [-1, 1]"),
                    ));
                }
            }
        }
        for (i, d) in self.disturbances.iter().enumerate() {
            match d {
                DisturbanceSpec::Push(p) => validate_push(i, p)?,
                DisturbanceSpec::Wall(w) => {
                    check::positive(&format!("disturbances[{i}].distance"), w.distance)?;
                    check::in_range(
                        &format!("disturbances[{i}].angle_deg"),
                        w.angle_deg,
                        -90.0,
                        90.0,
                    )?;
                    check::positive(&format!("disturbances[{i}].height"), w.height)?;
                }
            }
        }
        if let Some(f) = &self.forced_reflex {
            check::non_negative("forced_reflex.before", f.before)?;
        }
        self.judge.validate()
    }
}

/// Largest push impulse a scenario may ask for, N·s: about 300 times what fells a
/// walking KidSize humanoid (0.2–0.5 N·s); beyond it a push is a numerical overflow
/// of the simulation (rapier's forces are f32), not a push.
pub const MAX_IMPULSE_NS: f64 = 100.0;

/// Shortest control tick a scenario may have, s (0.1 ms: ten times faster than any
/// humanoid's control loop; shorter ticks only make a run that cannot finish).
pub const MIN_CONTROL_DT: f64 = 1e-4;

/// Shortest physics step, s.
pub const MIN_PHYSICS_DT: f64 = 1e-5;

/// Most control ticks a run may have (about 4 months of simulated time at 12 ms).
pub const MAX_TICKS: f64 = 1e9;

fn validate_push(i: usize, p: &PushSpec) -> Result<(), FieldError> {
    let f = |name: &str| format!("disturbances[{i}].{name}");
    check::in_range(&f("impulse"), p.impulse, 0.0, MAX_IMPULSE_NS)?;
    check::positive(&f("duration"), p.duration)?;
    match (p.at, p.after, p.phase) {
        (Some(at), None, None) => check::non_negative(&f("at"), at),
        (None, Some(after), Some(phase)) => {
            check::non_negative(&f("after"), after)?;
            check::in_range(
                &f("phase"),
                phase,
                -std::f64::consts::PI,
                std::f64::consts::PI,
            )
        }
        _ => Err(FieldError::new(
            f("at"),
            (p.at, p.after, p.phase),
            "give either `at: <time>` or both `after: <time>` and `phase: <rad>`",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"Scenario(
    name: "t",
    robot: (type: "double"),
    indicators: [
        (id: "a", type: "zero", config: (
            x: 1.0,
        )),
    ],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, -1.0))],
    disturbances: [Push(at: 1.0, point: "trunk_front", impulse: 0.3)],
    duration: 5.0,
)"#;

    fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_str_at(text, Path::new("test.ron"))
    }

    #[test]
    fn parses_and_keeps_config_position() {
        let s = parse(GOOD).expect("valid");
        assert_eq!(s.indicators[0].id, "a");
        assert_eq!(s.indicators[0].config.origin, Location { line: 5, col: 41 });
        assert!(s.indicators[0].config.text.starts_with('('));
        assert_eq!(s.robot.id, "double");
        assert_eq!(s.control_dt, DEFAULT_CONTROL_DT);
        assert_eq!(s.physics_steps_per_tick(), 12);
        assert_eq!(s.target_at(1.0), [0.25, 0.0, -0.5]);
        assert_eq!(s.target_at(9.0), [0.5, 0.0, -1.0]);
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let bad = GOOD.replace("duration: 5.0,", "duration: 5.0,,");
        let e = parse(&bad).expect_err("must be an error");
        assert_eq!(e.location.line, 11, "{e}");
        assert!(e.to_string().starts_with("test.ron:11:"), "{e}");
    }

    #[test]
    fn unknown_top_level_field_is_named() {
        let bad = GOOD.replace("duration: 5.0,", "duration: 5.0,\n    durration: 2.0,");
        let e = parse(&bad).expect_err("must be an error");
        assert!(e.message.contains("durration"), "{e}");
        assert_eq!(e.location.line, 12, "{e}");
    }

    #[test]
    fn out_of_range_values_are_located() {
        let e =
            parse(&GOOD.replace("duration: 5.0", "duration: -5.0")).expect_err("must be an error");
        assert!(
            e.message.contains("duration") && e.message.contains("-5.0"),
            "{e}"
        );
        assert_eq!(e.location.line, 11);
        let e = parse(&GOOD.replace("(0.5, 0.0, -1.0)", "(1.5, 0.0, -1.0)"))
            .expect_err("must be an error");
        assert!(e.message.contains("outside [-1, 1]"), "{e}");
        let e = parse(&GOOD.replace("duration: 5.0,", "duration: 5.0, physics_dt: 0.005,"))
            .expect_err("must be an error");
        assert!(
            e.message.contains("physics_dt") && e.message.contains("divide"),
            "{e}"
        );
    }

    #[test]
    fn duplicate_ids_are_rejected() {
        let bad = GOOD.replace(
            "indicators: [",
            "indicators: [\n        (id: \"a\", type: \"other\"),",
        );
        let e = parse(&bad).expect_err("must be an error");
        assert!(e.message.contains("already used"), "{e}");
    }

    #[test]
    fn push_needs_a_time() {
        let bad = GOOD.replace("Push(at: 1.0,", "Push(");
        let e = parse(&bad).expect_err("must be an error");
        assert!(e.message.contains("either `at"), "{e}");
    }
}
