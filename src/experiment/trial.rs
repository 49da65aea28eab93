//! Trials: the Cartesian product of an experiment's factors, and running one trial.

use serde::{Deserialize, Serialize};
use upright_core::scenario::{CommandKey, PluginSpec};
use upright_core::{Disturbance, Push, PushTiming, Run, RunEnd, Scenario, Wall};

use super::spec::{ExperimentKind, ExperimentSpec, SupportPhase};
use crate::error::AppError;

/// What is done to the robot in one trial.
#[derive(Clone, Debug, PartialEq)]
pub enum TrialDisturbance {
    /// Nothing: undisturbed walking (false alarms, overspeed).
    None,
    /// A push at a support phase.
    Push {
        /// Push point.
        point: String,
        /// Impulse, N·s.
        impulse: f64,
        /// Support phase at impact.
        phase: SupportPhase,
        /// Duration, s.
        duration: f64,
    },
    /// A wall ahead.
    Wall {
        /// Angle, degrees.
        angle_deg: f64,
        /// Distance ahead, m.
        distance: f64,
    },
}

/// One trial of an experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSpec {
    /// Index in the experiment (stable across runs, shards and thread counts).
    pub index: usize,
    /// Index of the (condition, speed) group whose warm state the trial branches from.
    pub group: usize,
    /// Condition index.
    pub condition: usize,
    /// Speed index.
    pub speed: usize,
    /// The disturbance.
    pub disturbance: TrialDisturbance,
    /// Repetition number.
    pub repetition: u32,
    /// Seed of this trial's sensor noise and push timing jitter.
    pub seed: u64,
    /// How long the trial may run after branching, s.
    pub duration: f64,
}

/// A (condition, speed) pair: trials of one group branch from one warm state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// Condition index.
    pub condition: usize,
    /// Speed index.
    pub speed: usize,
}

/// SplitMix64: a well-mixed seed per trial from the scenario seed and an index.
pub fn mix_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The top 53 bits of `x` as a number in [0, 1), uniform when `x` is.
fn unit_interval(x: u64) -> f64 {
    (x >> 11) as f64 / (1u64 << 53) as f64
}

/// The groups of an experiment, condition-major.
pub fn groups(spec: &ExperimentSpec) -> Vec<Group> {
    (0..spec.conditions.len())
        .flat_map(|condition| (0..spec.speeds.len()).map(move |speed| Group { condition, speed }))
        .collect()
}

/// Every trial of an experiment, in a fixed order.
pub fn enumerate(spec: &ExperimentSpec, seed: u64) -> Vec<TrialSpec> {
    let mut out = Vec::new();
    let groups = groups(spec);
    let mut push =
        |group: usize, g: Group, disturbance: TrialDisturbance, repetition: u32, duration: f64| {
            let index = out.len();
            out.push(TrialSpec {
                index,
                group,
                condition: g.condition,
                speed: g.speed,
                disturbance,
                repetition,
                seed: 0,
                duration,
            });
        };
    for (gi, g) in groups.iter().enumerate() {
        if spec.undisturbed > 0.0 {
            push(gi, *g, TrialDisturbance::None, 0, spec.undisturbed);
        }
        match spec.kind {
            ExperimentKind::Falls | ExperimentKind::Forewarn | ExperimentKind::Matrix => {
                if let Some(p) = &spec.pushes {
                    for point in &p.points {
                        for impulse in p.impulses.values() {
                            for phase in &p.phases {
                                for r in 0..spec.repetitions {
                                    push(
                                        gi,
                                        *g,
                                        TrialDisturbance::Push {
                                            point: point.clone(),
                                            impulse,
                                            phase: *phase,
                                            duration: p.duration,
                                        },
                                        r,
                                        spec.trial_duration,
                                    );
                                }
                            }
                        }
                    }
                }
            }
            _ => {}
        }
        // Walls: the wall experiment, and the matrix's second kind of disturbance.
        match spec.kind {
            ExperimentKind::Wall | ExperimentKind::Matrix => {
                if let Some(w) = &spec.walls {
                    for &angle_deg in &w.angles_deg {
                        for r in 0..spec.repetitions {
                            push(
                                gi,
                                *g,
                                TrialDisturbance::Wall {
                                    angle_deg,
                                    distance: w.distance,
                                },
                                r,
                                spec.trial_duration,
                            );
                        }
                    }
                }
            }
            ExperimentKind::Overspeed => {
                for r in 0..spec.repetitions {
                    push(gi, *g, TrialDisturbance::None, r, spec.trial_duration);
                }
            }
            _ => {}
        }
    }
    // The seed depends on the factors, not on the condition, so every condition meets
    // the same pushes at the same times with the same sensor noise.
    let mut ordinal = 0u64;
    let mut last_group = usize::MAX;
    for t in &mut out {
        if t.group != last_group {
            ordinal = 0;
            last_group = t.group;
        }
        t.seed = mix_seed(seed, ((t.speed as u64) << 32) | ordinal);
        ordinal += 1;
    }
    out
}

/// The scenario of one condition: its indicators and reflexes replace the
/// scenario's, every sweep variant is added, and the gait walks at `speed` (ramped
/// in over `ramp` seconds).
///
/// # Errors
/// If a sweep patch does not apply to its base config, or two plugins of the
/// assembled scenario have one id.
pub fn condition_scenario(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    condition: usize,
    speed: [f64; 3],
) -> Result<Scenario, AppError> {
    let c = &spec.conditions[condition];
    let mut s = scenario.clone();
    if let Some(i) = &c.indicators {
        s.indicators = i.clone();
    }
    s.indicators
        .extend(sweep_variants(spec)?.into_iter().map(|(spec, _)| spec));
    if let Some(r) = &c.reflexes {
        s.reflexes = r.clone();
    }
    s.forced_reflex = c.forced_reflex.clone();
    if let Some(why) = s.id_clash() {
        return Err(AppError::Message(format!(
            "{}: experiment condition {:?}: {why}",
            scenario.file.display(),
            c.name
        )));
    }
    s.disturbances.clear();
    s.command = vec![
        CommandKey {
            t: 0.0,
            target: [0.0; 3],
        },
        CommandKey {
            t: 3.0,
            target: speed.map(|v| v.clamp(-1.0, 1.0)),
        },
    ];
    s.duration = f64::MAX / 4.0;
    Ok(s)
}

/// One indicator sweep variant: its plugin entry and the (field, value) pairs set on
/// the base config.
pub type SweepVariant = (PluginSpec, Vec<(String, f64)>);

/// Every indicator sweep variant: its plugin entry (id `<base id>-<k>`) and the
/// parameter values that make it.
///
/// # Errors
/// If a field cannot be set on the base config text.
pub fn sweep_variants(spec: &ExperimentSpec) -> Result<Vec<SweepVariant>, AppError> {
    let mut out = Vec::new();
    for sw in &spec.sweeps {
        let mut combos: Vec<Vec<(String, f64)>> = vec![vec![]];
        for (field, values) in &sw.vary {
            let values: Vec<f64> = values.iter().copied().step_by(spec.sweep_stride).collect();
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |&v| {
                        let mut c = c.clone();
                        c.push((field.clone(), v));
                        c
                    })
                })
                .collect();
        }
        for (k, combo) in combos.into_iter().enumerate() {
            let mut p = sw.base.clone();
            p.id = format!("{}-{k}", sw.base.id);
            for (field, v) in &combo {
                p.config.text =
                    upright_core::config_patch::set_field(&p.config.text, field, &format!("{v:?}"))
                        .map_err(AppError::Message)?;
            }
            out.push((p, combo));
        }
    }
    Ok(out)
}

/// Outcome of one trial, as journaled (one JSON line) and tabulated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialResult {
    /// Trial index.
    pub trial: usize,
    /// Condition name.
    pub condition: String,
    /// Gait target.
    pub speed: [f64; 3],
    /// "push", "wall" or "none".
    pub disturbance: String,
    /// Push point ("" if none).
    pub point: String,
    /// Impulse, N·s (0 if none).
    pub impulse_ns: f64,
    /// Support phase label ("" if none).
    pub support_phase: String,
    /// Wall angle, degrees (0 if none).
    pub wall_angle_deg: f64,
    /// Repetition.
    pub repetition: u32,
    /// Trial seed.
    pub seed: u64,
    /// False if the simulation diverged: not counted.
    pub valid: bool,
    /// Reason if invalid.
    pub invalid_reason: Option<String>,
    /// Fell.
    pub fell: bool,
    /// Time from the push (or the branch) to the fall, s.
    pub fall_after_s: Option<f64>,
    /// Push time relative to the branch, s.
    pub push_after_s: Option<f64>,
    /// Gait phase at the push, rad.
    pub push_phase_rad: Option<f64>,
    /// Largest trunk tilt, degrees.
    pub max_tilt_deg: f64,
    /// RMS trunk roll/pitch rate, deg/s.
    pub rms_trunk_rate_deg_s: f64,
    /// Mean horizontal CoM speed over the trial, m/s.
    pub mean_speed_m_s: f64,
    /// Simulated time of the trial after branching, s.
    pub duration_s: f64,
    /// Why the trial ended.
    pub end: String,
    /// Per indicator.
    pub detections: Vec<Detection>,
    /// Per reflex: (id, activations, max activation).
    pub reflexes: Vec<(String, u64, f64)>,
    /// What the trial's impacts did to the robot (`upright_core::impact`); `None`
    /// for a robot without impact measures, and in journals written before them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage: Option<upright_core::Damage>,
    /// Which way it fell (`None`: it did not, or a journal written before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fall_direction: Option<upright_core::FallDirection>,
}

/// One indicator's figures in one trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// Indicator id.
    pub indicator: String,
    /// Push-to-alarm delay, s.
    pub delay_s: Option<f64>,
    /// Forewarn before the 25° tilt, s.
    pub forewarn_s: Option<f64>,
    /// Undisturbed ticks counted.
    pub undisturbed_ticks: u64,
    /// Alarms among them.
    pub false_alarm_ticks: u64,
    /// Largest τ.
    pub max_tau: f64,
}

/// Builds the warm state of a group: the condition's pipeline walking at the
/// group's speed for `spec.warmup` seconds.
///
/// # Errors
/// If the scenario's plugins cannot be built.
pub fn warm_up(scenario: &Scenario, spec: &ExperimentSpec, g: Group) -> Result<Run, AppError> {
    let s = condition_scenario(scenario, spec, g.condition, spec.speeds[g.speed])?;
    let registry = crate::registry()?;
    let mut run = Run::from_scenario(&s, registry)?;
    let ticks = (spec.warmup / s.control_dt).round() as u64;
    run.run_ticks(ticks);
    Ok(run)
}

/// Why a warm-up that ended before its trials cannot be branched from (the
/// invalid reason of every trial of its group).
pub fn warm_up_failure(warm: &Run) -> String {
    let s = warm.summary();
    match warm.end() {
        RunEnd::Fell => format!(
            "the robot fell during the warm-up (at t = {:.2} s, before any push): the \
             condition does not walk undisturbed at this speed",
            s.fall_time_s.unwrap_or(s.duration_s)
        ),
        RunEnd::Invalid => format!(
            "the warm-up became invalid: {}",
            s.invalid_reason.as_deref().unwrap_or("no reason given")
        ),
        end => format!(
            "the warm-up ended early ({end:?} at t = {:.2} s)",
            s.duration_s
        ),
    }
}

/// Runs one trial from a warm state (or from standstill when `warm` is a fresh run
/// and the experiment runs with `ExperimentOptions::no_shortcuts`).
pub fn run_trial(
    warm: &Run,
    scenario: &Scenario,
    spec: &ExperimentSpec,
    t: &TrialSpec,
) -> TrialResult {
    run_trial_recorded(warm, scenario, spec, t, Record::Nothing).0
}

/// What [`run_trial_recorded`] records of a trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Record {
    /// Nothing (the experiment's trials).
    Nothing,
    /// Every signal of every tick (`signals.csv`).
    Signals,
    /// The signals and the 3D scene (`run.mcap`; [`upright_core::SceneSeries`]).
    SignalsAndScene,
}

/// What a recorded trial recorded.
pub struct TrialRecording {
    /// Every signal of every tick.
    pub series: upright_core::TimeSeries,
    /// The 3D scene, if asked for ([`Record::SignalsAndScene`]).
    pub scene: Option<upright_core::SceneSeries>,
}

/// [`run_trial`], optionally recording the trial's signals and scene (`record`).
/// Recording changes no result.
pub fn run_trial_recorded(
    warm: &Run,
    scenario: &Scenario,
    spec: &ExperimentSpec,
    t: &TrialSpec,
    record: Record,
) -> (TrialResult, Option<TrialRecording>) {
    let mut run = warm.clone();
    let capacity = (t.duration / run.control_dt()) as usize + 2;
    if record != Record::Nothing {
        run.record(capacity);
    }
    if record == Record::SignalsAndScene {
        run.record_scene(capacity);
    }
    run.robot_mut().reseed(t.seed);
    let mut judge = scenario.judge.clone();
    judge.settle_time = 0.0;
    // A trial's only undisturbed ticks are those before its push: everything after
    // it is the push's aftermath. False alarms of undisturbed walking come from the
    // experiment's `undisturbed` trials.
    judge.disturbed_window = judge.disturbed_window.max(t.duration);
    run.reset_judge(judge);
    let t0 = run.time();
    run.set_duration(t0 + t.duration);
    // Jitter the push within a gait period so repetitions land in different steps,
    // and draw its gait phase within its support phase's window.
    let period = 1.0 / run.robot().info().gait_frequency.max(0.1);
    let jitter = unit_interval(t.seed);
    let mut kind = "none";
    let (mut point, mut impulse, mut phase_label, mut angle) =
        (String::new(), 0.0, String::new(), 0.0);
    let mut setup_error = None;
    match &t.disturbance {
        TrialDisturbance::None => {}
        TrialDisturbance::Push {
            point: p,
            impulse: j,
            phase,
            duration,
        } => {
            kind = "push";
            point = p.clone();
            impulse = *j;
            phase_label = phase.label();
            let spread = spec
                .pushes
                .as_ref()
                .map(|p| p.phase_spread)
                .unwrap_or_default();
            run.schedule_push(
                PushTiming::Phase {
                    after: t0 + 0.1 + jitter * period,
                    phase: phase.sample_theta(
                        &spread,
                        unit_interval(mix_seed(t.seed, 1)),
                        unit_interval(mix_seed(t.seed, 2)),
                    ),
                },
                Push {
                    point: p.clone(),
                    impulse: *j,
                    duration: *duration,
                },
            );
            run.end_when_stable_for(spec.stable_end);
            run.end_when_held_for(spec.held_end);
        }
        TrialDisturbance::Wall {
            angle_deg,
            distance,
        } => {
            kind = "wall";
            angle = *angle_deg;
            if let Err(e) = run.robot_mut().apply(&Disturbance::Wall(Wall {
                distance: *distance,
                angle_deg: *angle_deg,
                height: Wall::default_height(),
            })) {
                setup_error = Some(e.to_string());
            }
        }
    }
    // A warm-up that ended (the robot fell, or the simulation became invalid) has
    // no walking robot to push: its trials are invalid and say so, rather than
    // valid trials of zero length that did not fall.
    if setup_error.is_none() && !matches!(warm.end(), RunEnd::Running) {
        setup_error = Some(warm_up_failure(warm));
    }
    if setup_error.is_none() {
        while run.step() {}
    }
    let s = run.summary();
    let push = s.pushes.first();
    let elapsed = (s.duration_s).max(1e-9);
    let detections = s
        .indicators
        .iter()
        .map(|(id, i)| Detection {
            indicator: id.clone(),
            delay_s: i.detection_delay_s.first().copied().flatten(),
            forewarn_s: i.forewarn_s,
            undisturbed_ticks: i.undisturbed_ticks,
            false_alarm_ticks: i.false_alarm_ticks,
            max_tau: i.max_tau,
        })
        .collect();
    let invalid_reason = setup_error.or(s.invalid_reason.clone());
    let recording = run.take_series().map(|series| TrialRecording {
        series,
        scene: run.take_scene(),
    });
    let result = TrialResult {
        trial: t.index,
        condition: spec.conditions[t.condition].name.clone(),
        speed: spec.speeds[t.speed],
        disturbance: kind.into(),
        point,
        impulse_ns: impulse,
        support_phase: phase_label,
        wall_angle_deg: angle,
        repetition: t.repetition,
        seed: t.seed,
        valid: invalid_reason.is_none(),
        invalid_reason,
        fell: s.fell,
        fall_after_s: s.fall_time_s.map(|f| f - push.map_or(t0, |p| p.t_s)),
        push_after_s: push.map(|p| p.t_s - t0),
        push_phase_rad: push.map(|p| p.phase_rad),
        max_tilt_deg: s.max_tilt_deg,
        rms_trunk_rate_deg_s: s.rms_trunk_rate_deg_s,
        mean_speed_m_s: s.com_displacement_m[0].hypot(s.com_displacement_m[1]) / elapsed,
        duration_s: s.duration_s,
        end: format!("{:?}", run.end()),
        detections,
        reflexes: s
            .reflexes
            .iter()
            .map(|(id, r)| (id.clone(), r.activations, r.max_activation))
            .collect(),
        damage: s
            .damage
            .clone()
            .map(upright_core::Damage::without_joint_maps),
        fall_direction: s.fall_direction,
    };
    (result, recording)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counted_trials_are_the_enumerated_ones() {
        for name in [
            "falls",
            "forewarn",
            "wall",
            "matrix",
            "overspeed",
            "lateral",
            "falls_speeds",
            "demo",
        ] {
            let path = format!("scenarios/{name}.ron");
            let s = crate::load_scenario(Some(std::path::Path::new(&path))).expect("scenario");
            for quick in [false, true] {
                let spec = crate::experiment::experiment_of(&s, quick).expect("spec");
                let n = enumerate(&spec, 1).len();
                assert_eq!(spec.trial_count(), n as f64, "{name}, quick {quick}");
            }
        }
    }

    #[test]
    fn seeds_differ_and_are_stable() {
        assert_eq!(mix_seed(1, 0), mix_seed(1, 0));
        assert_ne!(mix_seed(1, 0), mix_seed(1, 1));
        assert_ne!(mix_seed(1, 0), mix_seed(2, 0));
    }
}
