//! The `experiment` section of a scenario: which factors to sweep, parsed with file
//! positions for every error.
//!
//! ```ron
//! experiment: (
//!     kind: Falls,                       // Falls | Forewarn | Wall | Overspeed | Matrix
//!     conditions: [
//!         (name: "no reaction", reflexes: []),
//!         (name: "reflexes"),            // the scenario's own reflexes
//!         (name: "forced stop", forced_reflex: (reflex: "stop", before: 0.096)),
//!     ],
//!     speeds: [(0.5, 0.0, 0.0)],
//!     pushes: (points: ["trunk_front"], impulses: Range(from: 0.1, to: 0.6, step: 0.05),
//!              phases: [Double, SingleLeft, SingleRight]),
//!     repetitions: 20,
//!     quick: (repetitions: 2, impulses: List([0.2, 0.4])),
//! )
//! ```

use std::f64::consts::TAU;
use std::path::Path;

use ron::value::RawValue;
use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigSource, Validate, check, ron_options};
use upright_core::scenario::{ForcedReflex, PluginSpec, SourceRef, plugin_spec, plugin_specs};
use upright_core::{FieldError, GaitTarget, Location, PluginKind, ScenarioError};

/// Which of the paper's experiments this is; decides the summary and the plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExperimentKind {
    /// Fall probability against push impulse per condition (paper Fig. 9).
    Falls,
    /// Forewarn time against false-alarm rate per indicator setting (paper Fig. 8).
    Forewarn,
    /// Walking into a wall at several angles (paper Fig. 10).
    Wall,
    /// Walking faster than the model was learned at: falls and smoothness.
    Overspeed,
    /// Indicators × reflex sets × disturbances, one table.
    Matrix,
}

/// Where in the gait cycle a push lands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SupportPhase {
    /// Double support (centred on Θ = ±π/2, the two weight transfers).
    Double,
    /// Left single support (centred on Θ = ±π).
    SingleLeft,
    /// Right single support (centred on Θ = 0).
    SingleRight,
    /// Any gait phase, rad.
    Phase(f64),
}

impl SupportPhase {
    /// The gait phase Θ of a push in this support phase, rad, in (−π, π]: the
    /// phase's centre moved by `(2u − 1)` times its half-width in `spread`; for
    /// `Double`, `v < 0.5` picks the transfer at −π/2, else the one at +π/2.
    /// `u`, `v` in [0, 1) (uniform draws from the trial's seed). `Phase(θ)` is θ.
    pub fn sample_theta(self, spread: &PhaseSpread, u: f64, v: f64) -> f64 {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (centre, half) = match self {
            Self::Double if v < 0.5 => (-FRAC_PI_2, spread.double_rad),
            Self::Double => (FRAC_PI_2, spread.double_rad),
            Self::SingleLeft => (PI, spread.single_rad),
            Self::SingleRight => (0.0, spread.single_rad),
            Self::Phase(p) => return p,
        };
        let t = centre + (2.0 * u - 1.0) * half;
        if t > PI { t - 2.0 * PI } else { t }
    }

    /// Label for tables.
    pub fn label(self) -> String {
        match self {
            Self::Double => "double".into(),
            Self::SingleLeft => "single_left".into(),
            Self::SingleRight => "single_right".into(),
            Self::Phase(p) => format!("phase_{p:.3}"),
        }
    }
}

/// A list of impulses, N·s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Impulses {
    /// Explicit values.
    List(Vec<f64>),
    /// `from`, `from + step`, … up to and including `to`.
    Range {
        /// First value.
        from: f64,
        /// Last value (included when hit within rounding).
        to: f64,
        /// Step.
        step: f64,
    },
}

/// Most impulse levels a sweep may have (a `Range` with more is refused: each level
/// multiplies the trials by points × phases × repetitions × conditions × speeds).
pub const MAX_IMPULSE_LEVELS: usize = 10_000;

/// Most trials an experiment may have (ten million: about a month of a two-core
/// machine at Jupp's quarter second per trial, and some 10 GB of journal); beyond it
/// the trial list alone would not fit in memory.
pub const MAX_TRIALS: f64 = 1e7;

/// Most variants one indicator sweep may make (the product of its value lists).
pub const MAX_SWEEP_VARIANTS: f64 = 10_000.0;

/// Longest warm-up, trial and undisturbed walk of an experiment, s (a million
/// seconds, as for a single run's `learn --duration`): longer cannot finish.
pub const MAX_TRIAL_S: f64 = 1e6;

/// Largest push impulse a sweep may ask for, N·s (the scenario's bound).
pub use upright_core::scenario::MAX_IMPULSE_NS;

impl Impulses {
    /// The number of levels of a `Range` from `from` to `to` (included within
    /// rounding) by `step`, as a float so that an absurd count can be reported (0
    /// for an empty range or bounds that are not numbers).
    fn range_count(from: f64, to: f64, step: f64) -> f64 {
        (((to - from) / step + 1e-9).floor() + 1.0).max(0.0)
    }

    /// The values (none for a `Range` that [`Validate`] refuses).
    pub fn values(&self) -> Vec<f64> {
        match self {
            Self::List(v) => v.clone(),
            Self::Range { from, to, step } => {
                let n = Self::range_count(*from, *to, *step);
                if *step > 0.0 && n <= MAX_IMPULSE_LEVELS as f64 {
                    (0..n as usize).map(|i| from + i as f64 * step).collect()
                } else {
                    Vec::new()
                }
            }
        }
    }
}

/// The push factors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushFactors {
    /// Push points.
    pub points: Vec<String>,
    /// Impulse levels.
    pub impulses: Impulses,
    /// Support phases at impact.
    pub phases: Vec<SupportPhase>,
    /// Push duration, s (default 0.01).
    #[serde(default = "default_push_duration")]
    pub duration: f64,
    /// How far from the centre of its support phase a push may land.
    #[serde(default)]
    pub phase_spread: PhaseSpread,
}

/// Half-widths of the gait-phase windows that pushes of a named support phase are
/// drawn from (uniformly, from the trial's seed), rad of gait phase Θ. The defaults
/// stay inside Jupp's phases (swing ratio 0.9: single support ±1.41 rad around
/// 0 and π, double support ±0.157 rad around ±π/2); zero puts every push on the
/// phase's centre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhaseSpread {
    /// Half-width around the middle of single support, rad (default 1.2).
    pub single_rad: f64,
    /// Half-width around the middle of each double support, rad (default 0.15).
    pub double_rad: f64,
}

impl Default for PhaseSpread {
    fn default() -> Self {
        Self {
            single_rad: 1.2,
            double_rad: 0.15,
        }
    }
}

fn default_push_duration() -> f64 {
    0.01
}

/// The wall factors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallFactors {
    /// Angles between the wall's normal and the walking direction, degrees.
    pub angles_deg: Vec<f64>,
    /// Distance from the robot to the wall when it is placed, m (default 0.3).
    #[serde(default = "default_wall_distance")]
    pub distance: f64,
}

fn default_wall_distance() -> f64 {
    0.3
}

/// Smaller sizes for `--quick`; every field given replaces the full value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Quick {
    /// Gait speeds.
    pub speeds: Option<Vec<GaitTarget>>,
    /// Push points.
    pub points: Option<Vec<String>>,
    /// Impulses.
    pub impulses: Option<Impulses>,
    /// Support phases.
    pub phases: Option<Vec<SupportPhase>>,
    /// Wall angles.
    pub angles_deg: Option<Vec<f64>>,
    /// Repetitions.
    pub repetitions: Option<u32>,
    /// Undisturbed walking per group, s.
    pub undisturbed: Option<f64>,
    /// Trial duration, s.
    pub trial_duration: Option<f64>,
    /// Keep only every n-th value of each indicator sweep.
    pub sweep_stride: Option<usize>,
}

/// One experimental condition: the scenario with some plugins replaced.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Name used in tables and plots.
    pub name: String,
    /// Indicators replacing the scenario's (`None`: keep them).
    pub indicators: Option<Vec<PluginSpec>>,
    /// Reflexes replacing the scenario's (`None`: keep them).
    pub reflexes: Option<Vec<PluginSpec>>,
    /// Forced reflex before each push.
    pub forced_reflex: Option<ForcedReflex>,
}

/// One parameter sweep of an indicator: every combination of `vary` values gives a
/// variant, added to each condition's indicators as `<id>-<k>`.
#[derive(Clone, Debug, PartialEq)]
pub struct IndicatorSweep {
    /// The base indicator entry.
    pub base: PluginSpec,
    /// Field (dotted path) → values.
    pub vary: Vec<(String, Vec<f64>)>,
}

/// The parsed experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentSpec {
    /// Which experiment.
    pub kind: ExperimentKind,
    /// Conditions (at least one).
    pub conditions: Vec<Condition>,
    /// Indicator sweeps (forewarn).
    pub sweeps: Vec<IndicatorSweep>,
    /// Gait targets.
    pub speeds: Vec<GaitTarget>,
    /// Push factors, if the trials push.
    pub pushes: Option<PushFactors>,
    /// Wall factors, if the trials walk into a wall.
    pub walls: Option<WallFactors>,
    /// Repetitions per combination.
    pub repetitions: u32,
    /// Walking time before the trials branch off, s (0: every trial walks in from
    /// standstill).
    pub warmup: f64,
    /// Longest trial after branching, s.
    pub trial_duration: f64,
    /// End a trial once the robot has been stable this long after the push, s.
    pub stable_end: Option<f64>,
    /// End a trial once the robot has been held standing this long after the push,
    /// s: stopped by a reflex, its CoM at rest, its capture point inside its feet
    /// (`upright_core::held_standing`); `None`: never. Default 2 s: longer than a
    /// stop-walk reflex's stand-up from its crouch (`t_act4` = 1.44 s), because a
    /// robot can rest in the crouch and fall while it rises: with 1 s, 25 of the
    /// 13,630 falls of the 0.3.0 `falls.ron` run (sideways pushes towards the stance
    /// leg) came 0.6–1.5 s after the robot had been held for 1 s; with 2 s, none of
    /// its 2,432 falls later than 1 s after the push changes (`results/held_end/`).
    pub held_end: Option<f64>,
    /// Undisturbed walking per (condition, speed) for false alarms, s (0: none).
    pub undisturbed: f64,
    /// Name of the condition that is the "no reaction" baseline (default: the first).
    pub baseline: Option<String>,
    /// The `--quick` overrides.
    pub quick: Option<Quick>,
    /// Stride applied to sweep values (from quick).
    pub sweep_stride: usize,
    /// Record one example push in every condition and plot them side by side
    /// (`example.png`, `example/<k>/signals.csv`).
    pub example: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExperiment<'a> {
    kind: ExperimentKind,
    #[serde(default, borrow)]
    conditions: Vec<&'a RawValue>,
    #[serde(default, borrow)]
    matrix: Option<&'a RawValue>,
    #[serde(default, borrow)]
    indicator_sweeps: Vec<&'a RawValue>,
    speeds: Vec<GaitTarget>,
    #[serde(default)]
    pushes: Option<PushFactors>,
    #[serde(default)]
    walls: Option<WallFactors>,
    #[serde(default = "one")]
    repetitions: u32,
    #[serde(default = "default_warmup")]
    warmup: f64,
    #[serde(default = "default_trial_duration")]
    trial_duration: f64,
    #[serde(default = "default_stable_end")]
    stable_end: Option<f64>,
    #[serde(default = "default_held_end")]
    held_end: Option<f64>,
    #[serde(default)]
    undisturbed: f64,
    #[serde(default)]
    baseline: Option<String>,
    #[serde(default)]
    quick: Option<Quick>,
    #[serde(default)]
    example: bool,
}

fn one() -> u32 {
    1
}
fn default_warmup() -> f64 {
    8.0
}
fn default_trial_duration() -> f64 {
    6.0
}
fn default_stable_end() -> Option<f64> {
    Some(2.0)
}
fn default_held_end() -> Option<f64> {
    Some(2.0)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCondition<'a> {
    name: String,
    #[serde(default, borrow)]
    indicators: Option<Vec<&'a RawValue>>,
    #[serde(default, borrow)]
    reflexes: Option<Vec<&'a RawValue>>,
    #[serde(default)]
    forced_reflex: Option<ForcedReflex>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMatrix<'a> {
    #[serde(borrow)]
    indicators: Vec<&'a RawValue>,
    /// Indicators every combination has besides its own (e.g. the capture point the
    /// stop-walk reflex places its steps with); they trigger nothing.
    #[serde(default, borrow)]
    common_indicators: Vec<&'a RawValue>,
    #[serde(borrow)]
    reflex_sets: Vec<&'a RawValue>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReflexSet<'a> {
    name: String,
    #[serde(default, borrow)]
    reflexes: Vec<&'a RawValue>,
    #[serde(default)]
    forced_reflex: Option<ForcedReflex>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep<'a> {
    #[serde(borrow)]
    base: &'a RawValue,
    vary: Vec<(String, Vec<f64>)>,
}

fn parse_part<'a, T: Deserialize<'a>>(
    file: &Path,
    parent: &SourceRef<'a>,
    raw: &'a RawValue,
    what: &str,
) -> Result<T, ScenarioError> {
    let src = upright_core::scenario::sub_source(parent, Some(raw));
    ron_options()
        .from_str(raw.get_ron())
        .map_err(|e| ScenarioError {
            file: file.to_path_buf(),
            location: src.absolute(Location {
                line: e.span.start.line,
                col: e.span.start.col,
            }),
            context: format!("{what}: "),
            message: upright_core::config::ron_error_message(raw.get_ron(), &e),
        })
}

impl ExperimentSpec {
    /// Parses the experiment section `src` of scenario file `file`.
    ///
    /// # Errors
    /// Located [`ScenarioError`]s.
    pub fn parse(file: &Path, src: &ConfigSource) -> Result<Self, ScenarioError> {
        let parent = SourceRef::of(src);
        let err_at = |location: Location, message: String| ScenarioError {
            file: file.to_path_buf(),
            location,
            context: "experiment: ".into(),
            message,
        };
        let raw: RawExperiment<'_> = ron_options().from_str(&src.text).map_err(|e| {
            err_at(
                src.absolute(Location {
                    line: e.span.start.line,
                    col: e.span.start.col,
                }),
                upright_core::config::ron_error_message(&src.text, &e),
            )
        })?;
        let mut conditions = Vec::new();
        for (i, c) in raw.conditions.iter().enumerate() {
            let section = format!("experiment.conditions[{i}]");
            let rc: RawCondition<'_> = parse_part(file, &parent, c, &section)?;
            conditions.push(Condition {
                name: rc.name,
                indicators: rc
                    .indicators
                    .map(|v| plugin_specs(file, &parent, &format!("{section}.indicators"), &v))
                    .transpose()?,
                reflexes: rc
                    .reflexes
                    .map(|v| plugin_specs(file, &parent, &format!("{section}.reflexes"), &v))
                    .transpose()?,
                forced_reflex: rc.forced_reflex,
            });
        }
        if let Some(m) = raw.matrix {
            let rm: RawMatrix<'_> = parse_part(file, &parent, m, "experiment.matrix")?;
            let indicators = plugin_specs(
                file,
                &parent,
                "experiment.matrix.indicators",
                &rm.indicators,
            )?;
            let common = plugin_specs(
                file,
                &parent,
                "experiment.matrix.common_indicators",
                &rm.common_indicators,
            )?;
            for (j, rs) in rm.reflex_sets.iter().enumerate() {
                let section = format!("experiment.matrix.reflex_sets[{j}]");
                let set: RawReflexSet<'_> = parse_part(file, &parent, rs, &section)?;
                let reflexes =
                    plugin_specs(file, &parent, &format!("{section}.reflexes"), &set.reflexes)?;
                for ind in &indicators {
                    conditions.push(matrix_condition(
                        file,
                        ind,
                        &common,
                        &set.name,
                        &reflexes,
                        set.forced_reflex.clone(),
                    )?);
                }
            }
        }
        if conditions.is_empty() {
            conditions.push(Condition {
                name: "scenario".into(),
                indicators: None,
                reflexes: None,
                forced_reflex: None,
            });
        }
        let mut sweeps = Vec::new();
        for (i, s) in raw.indicator_sweeps.iter().enumerate() {
            let section = format!("experiment.indicator_sweeps[{i}]");
            let rs: RawSweep<'_> = parse_part(file, &parent, s, &section)?;
            sweeps.push(IndicatorSweep {
                base: plugin_spec(file, &parent, format!("{section}.base"), rs.base)?,
                vary: rs.vary,
            });
        }
        let spec = Self {
            kind: raw.kind,
            conditions,
            sweeps,
            speeds: raw.speeds,
            pushes: raw.pushes,
            walls: raw.walls,
            repetitions: raw.repetitions,
            warmup: raw.warmup,
            trial_duration: raw.trial_duration,
            stable_end: raw.stable_end,
            held_end: raw.held_end,
            undisturbed: raw.undisturbed,
            baseline: raw.baseline,
            quick: raw.quick,
            sweep_stride: 1,
            example: raw.example,
        };
        spec.validate()
            .map_err(|f| err_at(src.locate_field(&f.field), f.to_string()))?;
        if spec.quick.is_some() {
            // The small version is a sweep of its own: the same checks.
            spec.quick().validate().map_err(|mut f| {
                f.field = format!("quick.{}", f.field);
                err_at(src.locate_field(&f.field), f.to_string())
            })?;
        }
        Ok(spec)
    }

    /// The spec with the `quick` overrides applied.
    pub fn quick(&self) -> Self {
        let mut s = self.clone();
        let Some(q) = &self.quick else {
            return s;
        };
        if let Some(v) = &q.speeds {
            s.speeds = v.clone();
        }
        if let Some(p) = &mut s.pushes {
            if let Some(v) = &q.points {
                p.points = v.clone();
            }
            if let Some(v) = &q.impulses {
                p.impulses = v.clone();
            }
            if let Some(v) = &q.phases {
                p.phases = v.clone();
            }
        }
        if let (Some(w), Some(a)) = (&mut s.walls, &q.angles_deg) {
            w.angles_deg = a.clone();
        }
        if let Some(r) = q.repetitions {
            s.repetitions = r;
        }
        if let Some(u) = q.undisturbed {
            s.undisturbed = u;
        }
        if let Some(d) = q.trial_duration {
            s.trial_duration = d;
        }
        if let Some(k) = q.sweep_stride {
            s.sweep_stride = k.max(1);
        }
        s
    }

    /// Index of the baseline ("no reaction") condition.
    pub fn baseline_index(&self) -> usize {
        self.baseline
            .as_ref()
            .and_then(|b| self.conditions.iter().position(|c| &c.name == b))
            .unwrap_or(0)
    }

    /// Index of the headline condition, compared with the baseline in the summary
    /// (`falls_reflexes_at_wp`, …) and the example plot: the first other condition
    /// whose reflexes (or forced reflex) differ from the baseline's, so that in a
    /// matrix it is a cell with reactions, not another indicator without any; else
    /// the first other condition; the baseline itself when it is the only one.
    pub fn headline_index(&self) -> usize {
        let base = self.baseline_index();
        let b = &self.conditions[base];
        let others = || (0..self.conditions.len()).filter(move |&c| c != base);
        others()
            .find(|&c| {
                let c = &self.conditions[c];
                c.reflexes != b.reflexes || c.forced_reflex != b.forced_reflex
            })
            .or_else(|| others().next())
            .unwrap_or(base)
    }
}

/// Whether reflexes of type `ty` are driven by an indicator's τ: their config has
/// a top-level `indicator` field (as `slow_down` and `stop_walk`). A reflex without
/// one (as `capture_step`, which reads the capture point's signals) is left as it is
/// in a matrix cell. An unknown type counts as driven (building it names the error).
fn driven_by_indicator(ty: &str) -> bool {
    let Ok(entry) = crate::registry().and_then(|r| r.find(PluginKind::Reflex, ty)) else {
        return true;
    };
    upright_core::config_patch::split_struct(&(entry.default_config)())
        .is_none_or(|(_, fields)| fields.iter().any(|(k, _)| k == "indicator"))
}

/// A matrix cell: indicator `ind` driving the reflexes of a set (each reflex's
/// `indicator` field is pointed at it; reflexes without one, see
/// [`driven_by_indicator`], are kept as they are).
fn matrix_condition(
    file: &Path,
    ind: &PluginSpec,
    common: &[PluginSpec],
    set_name: &str,
    reflexes: &[PluginSpec],
    forced_reflex: Option<ForcedReflex>,
) -> Result<Condition, ScenarioError> {
    let mut rs = Vec::new();
    for r in reflexes {
        let mut r = r.clone();
        if !driven_by_indicator(&r.type_name) {
            rs.push(r);
            continue;
        }
        let text = upright_core::config_patch::set_field(
            &r.config.text,
            "indicator",
            &format!("{:?}", ind.id),
        )
        .map_err(|m| ScenarioError {
            file: file.to_path_buf(),
            location: r.config.origin,
            context: format!("{}: ", r.section),
            message: m,
        })?;
        r.config.text = text;
        rs.push(r);
    }
    Ok(Condition {
        name: format!("{} + {set_name}", ind.id),
        indicators: Some(
            std::iter::once(ind.clone())
                .chain(common.iter().cloned())
                .collect(),
        ),
        reflexes: Some(rs),
        forced_reflex,
    })
}

impl ExperimentSpec {
    /// How many trials the experiment has, as [`crate::experiment::trial::enumerate`]
    /// makes them (in floating point, so a sweep too large to enumerate is counted
    /// without overflow).
    pub fn trial_count(&self) -> f64 {
        let reps = f64::from(self.repetitions);
        let mut per_group = if self.undisturbed > 0.0 { 1.0 } else { 0.0 };
        let pushes = matches!(
            self.kind,
            ExperimentKind::Falls | ExperimentKind::Forewarn | ExperimentKind::Matrix
        );
        if pushes && let Some(p) = &self.pushes {
            let levels = match &p.impulses {
                Impulses::List(v) => v.len() as f64,
                Impulses::Range { from, to, step } => Impulses::range_count(*from, *to, *step),
            };
            per_group += p.points.len() as f64 * levels * p.phases.len() as f64 * reps;
        }
        match self.kind {
            ExperimentKind::Wall | ExperimentKind::Matrix => {
                if let Some(w) = &self.walls {
                    per_group += w.angles_deg.len() as f64 * reps;
                }
            }
            ExperimentKind::Overspeed => per_group += reps,
            _ => {}
        }
        self.conditions.len() as f64 * self.speeds.len() as f64 * per_group
    }
}

/// Refuses a factor list in which a level appears twice: the levels key the rows of
/// the results, so the trials of both would merge into one row (and, with the same
/// push seeds, count the same pushes twice).
fn unique<T: PartialEq + std::fmt::Debug>(field: &str, items: &[T]) -> Result<(), FieldError> {
    match check::first_repeat(items, |x| x) {
        Some((i, j)) => Err(FieldError::new(
            format!("{field}[{i}]"),
            &items[i],
            format!(
                "{field}[{j}] has this value too; give each level once (the results of the two would merge)"
            ),
        )),
        None => Ok(()),
    }
}

impl Validate for ExperimentSpec {
    fn validate(&self) -> Result<(), FieldError> {
        if self.speeds.is_empty() {
            return Err(FieldError::new(
                "speeds",
                "[]",
                "give at least one gait speed",
            ));
        }
        unique("speeds", &self.speeds)?;
        for (i, v) in self.speeds.iter().enumerate() {
            if v.iter().any(|x| !x.is_finite() || x.abs() > 1.5) {
                return Err(FieldError::new(
                    format!("speeds[{i}]"),
                    v,
                    "each component must be finite and within [-1.5, 1.5] (1 = the robot's maximum)",
                ));
            }
        }
        if let Some(p) = &self.pushes {
            if p.points.is_empty() || p.phases.is_empty() {
                return Err(FieldError::new(
                    "points",
                    &p.points,
                    "give at least one push point and one phase",
                ));
            }
            unique("points", &p.points)?;
            unique("phases", &p.phases)?;
            if let Impulses::List(v) = &p.impulses {
                unique("impulses", v)?;
            }
            if let Impulses::Range { from, to, step } = p.impulses {
                check::positive("impulses.step", step)?;
                check::non_negative("impulses.from", from)?;
                check::non_negative("impulses.to", to)?;
                let n = Impulses::range_count(from, to, step);
                if n > MAX_IMPULSE_LEVELS as f64 {
                    return Err(FieldError::new(
                        "impulses",
                        &p.impulses,
                        format!(
                            "{n:.3e} impulse levels; at most {MAX_IMPULSE_LEVELS} (raise `step`)"
                        ),
                    ));
                }
            }
            let imp = p.impulses.values();
            if imp.is_empty() {
                return Err(FieldError::new("impulses", &p.impulses, "no impulse level"));
            }
            for v in imp {
                check::in_range("impulses", v, 0.0, MAX_IMPULSE_NS)?;
            }
            for (i, ph) in p.phases.iter().enumerate() {
                if let SupportPhase::Phase(theta) = ph {
                    // Any finite angle is a gait phase (modulo 2π); beyond one turn
                    // either way it is more likely a slip of the unit.
                    check::in_range(&format!("phases[{i}]"), *theta, -TAU, TAU)?;
                }
            }
            check::positive("duration", p.duration)?;
            check::in_range(
                "phase_spread.single_rad",
                p.phase_spread.single_rad,
                0.0,
                1.5,
            )?;
            check::in_range(
                "phase_spread.double_rad",
                p.phase_spread.double_rad,
                0.0,
                0.5,
            )?;
        }
        if let Some(w) = &self.walls {
            unique("angles_deg", &w.angles_deg)?;
            for a in &w.angles_deg {
                check::in_range("angles_deg", *a, -90.0, 90.0)?;
            }
            check::positive("distance", w.distance)?;
        }
        if self.repetitions == 0 {
            return Err(FieldError::new("repetitions", 0, "must be at least 1"));
        }
        check::in_range("warmup", self.warmup, 0.0, MAX_TRIAL_S)?;
        check::positive("trial_duration", self.trial_duration)?;
        check::in_range("trial_duration", self.trial_duration, 0.0, MAX_TRIAL_S)?;
        check::in_range("undisturbed", self.undisturbed, 0.0, MAX_TRIAL_S)?;
        if let Some(s) = self.stable_end {
            check::positive("stable_end", s)?;
        }
        if let Some(s) = self.held_end {
            check::positive("held_end", s)?;
        }
        // Condition names key the result rows: two of one name would merge.
        if let Some((i, j)) = check::first_repeat(&self.conditions, |c| &c.name) {
            return Err(FieldError::new(
                format!("conditions[{i}].name"),
                &self.conditions[i].name,
                format!("conditions[{j}] has this name too; condition names must be unique"),
            ));
        }
        if let Some(b) = &self.baseline
            && !self.conditions.iter().any(|c| &c.name == b)
        {
            return Err(FieldError::new("baseline", b, "no condition has this name"));
        }
        // A sweep's variants are named `<id>-<k>`: two sweeps of one indicator id
        // would give their variants the same names, and their results would merge.
        let ids: Vec<&str> = self.sweeps.iter().map(|s| s.base.id.as_str()).collect();
        unique("indicator_sweeps.id", &ids)?;
        for s in &self.sweeps {
            let fields: Vec<&str> = s.vary.iter().map(|(f, _)| f.as_str()).collect();
            unique("vary", &fields)?;
            let mut variants = 1.0_f64;
            for (field, values) in &s.vary {
                if values.is_empty() {
                    return Err(FieldError::new("vary", field, "give at least one value"));
                }
                variants *= values.len() as f64;
            }
            if variants > MAX_SWEEP_VARIANTS {
                return Err(FieldError::new(
                    "vary",
                    &fields,
                    format!(
                        "{variants:.3e} variants of indicator {:?} (the product of the value \
                         lists); at most {MAX_SWEEP_VARIANTS}",
                        s.base.id
                    ),
                ));
            }
        }
        let trials = self.trial_count();
        if trials > MAX_TRIALS {
            return Err(FieldError::new(
                "repetitions",
                self.repetitions,
                format!(
                    "{trials:.3e} trials (conditions × speeds × factor levels × repetitions); \
                     at most {MAX_TRIALS:.0e}"
                ),
            ));
        }
        let needs_push = matches!(self.kind, ExperimentKind::Falls | ExperimentKind::Forewarn);
        if needs_push && self.pushes.is_none() {
            return Err(FieldError::new(
                "pushes",
                "None",
                "this experiment kind needs push factors",
            ));
        }
        if self.kind == ExperimentKind::Wall && self.walls.is_none() {
            return Err(FieldError::new(
                "walls",
                "None",
                "the Wall experiment needs wall factors",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn sampled_push_phases_stay_in_their_support_phase_window() {
        let s = PhaseSpread::default();
        for k in 0..=100 {
            let u = k as f64 / 100.0 * 0.999_999;
            let r = SupportPhase::SingleRight.sample_theta(&s, u, 0.0);
            assert!(r.abs() <= s.single_rad + 1e-12, "{r}");
            let l = SupportPhase::SingleLeft.sample_theta(&s, u, 0.0);
            assert!(l > -PI && l <= PI, "{l}");
            assert!(PI - l.abs() <= s.single_rad + 1e-12, "{l}");
            for v in [0.2, 0.7] {
                let d = SupportPhase::Double.sample_theta(&s, u, v);
                assert!((d.abs() - FRAC_PI_2).abs() <= s.double_rad + 1e-12, "{d}");
                assert_eq!(d < 0.0, v < 0.5, "{d} for v = {v}");
            }
        }
        // The window's ends are reached, and a zero spread is the centre.
        let r0 = SupportPhase::SingleRight.sample_theta(&s, 0.0, 0.0);
        assert!((r0 + s.single_rad).abs() < 1e-12);
        let zero = PhaseSpread {
            single_rad: 0.0,
            double_rad: 0.0,
        };
        assert_eq!(
            SupportPhase::Double.sample_theta(&zero, 0.3, 0.1),
            -FRAC_PI_2
        );
        assert_eq!(SupportPhase::SingleLeft.sample_theta(&zero, 0.9, 0.1), PI);
        assert_eq!(SupportPhase::Phase(0.4).sample_theta(&s, 0.9, 0.9), 0.4);
    }
}
