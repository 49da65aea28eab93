//! The control loop: robot → sensors → indicators → reflexes → robot, at the control
//! rate, with scheduled disturbances, judged against ground truth, optionally
//! recorded.

use std::f64::consts::{PI, TAU};

use crate::command::MotionCommand;
use crate::disturbance::{Disturbance, Push};
use crate::error::{CoreError, PluginError, RobotError, ScenarioError};
use crate::pipeline::Pipeline;
use crate::recorder::TimeSeries;
use crate::registry::{BuildContext, Built, PluginKind, Registry};
use crate::robot::Robot;
use crate::scenario::{CommandKey, DisturbanceSpec, ForcedReflex, Judge, Scenario, target_at};
use crate::scene_series::SceneSeries;
use crate::summary::{PushRecord, RunJudge, RunSummary};

/// When a pending push fires.
#[derive(Clone, Debug, PartialEq)]
pub enum PushTiming {
    /// At the first tick with `t ≥` this time, s.
    At(f64),
    /// At the first tick after `after` (s) whose gait phase crosses `phase` (rad).
    Phase {
        /// Earliest time, s.
        after: f64,
        /// Gait phase, rad.
        phase: f64,
    },
}

/// How long the simulated state may stand still while the gait walks before the run
/// is invalid, s (half a second: two steps of Jupp's gait).
pub const FROZEN_AFTER_S: f64 = 0.5;

/// Since when the simulated state (centre of mass, trunk position) has stood bit for
/// bit still while `moving` (the gait walks and the robot has not fallen), if that
/// has lasted [`FROZEN_AFTER_S`]: a walking body always moves, so a state that does
/// not is a simulation that stopped (a stalled solver, a robot that no longer steps
/// its physics), and a trial of it would count as a robot that stayed up. A robot
/// without ground truth reports NaN, which never compares equal.
fn frozen(
    last: &mut Option<[f64; 6]>,
    since: &mut Option<f64>,
    t: f64,
    moving: bool,
    truth: &crate::GroundTruth,
) -> Option<f64> {
    let c = truth.com;
    let p = truth.trunk_position;
    let state = [c[0], c[1], c[2], p[0], p[1], p[2]];
    let still = moving && last.is_some_and(|s| s == state);
    *last = Some(state);
    if !still {
        *since = None;
        return None;
    }
    let from = *since.get_or_insert(t);
    (t - from >= FROZEN_AFTER_S).then_some(from)
}

#[derive(Clone, Debug)]
struct PendingPush {
    timing: PushTiming,
    push: Push,
    forced: bool,
}

/// Why a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEnd {
    /// Still running.
    Running,
    /// Reached the scenario's duration.
    Duration,
    /// The robot fell and `judge.stop_after_fall` passed.
    Fell,
    /// The robot was stable again for `judge.end_when_stable_for` after the last push.
    Stable,
    /// The robot stood on its feet with its CoM at rest, stopped by a reflex, for
    /// [`Run::end_when_held_for`] after the last push ([`crate::held_standing`]).
    Held,
    /// A replayed log ran out of samples.
    EndOfData,
    /// The simulation became invalid (the reason is in the summary).
    Invalid,
}

/// One run of a scenario. `Clone` copies the robot, every plugin's state and the
/// judge, so trials can branch from a saved state.
#[derive(Clone)]
pub struct Run {
    name: String,
    seed: u64,
    control_dt: f64,
    robot: Box<dyn Robot>,
    pipeline: Pipeline,
    command: Vec<CommandKey>,
    pushes: Vec<PendingPush>,
    forced: Option<ForcedReflex>,
    judge: RunJudge,
    recorder: Option<TimeSeries>,
    /// The 3D scene's recording (link poses, support polygons, pushes), if on.
    scene: Option<Box<SceneSeries>>,
    tick: u64,
    end_tick: u64,
    end: RunEnd,
    invalid: Option<String>,
    /// Whether the ground truth's centre of mass and trunk position were finite at
    /// the first tick (a simulation's are; a replayed log has none), `None` before it.
    truth_finite: Option<bool>,
    /// The simulated state (centre of mass, trunk position) last tick, and since when
    /// it has not changed while the gait walks, s.
    last_state: Option<[f64; 6]>,
    frozen_since: Option<f64>,
    prev_phase: f64,
    last_push_t: Option<f64>,
    stable_since: Option<f64>,
    end_when_stable_for: Option<f64>,
    held_since: Option<f64>,
    end_when_held_for: Option<f64>,
    last_cmd: MotionCommand,
}

impl Run {
    /// Builds the robot and every plugin of a scenario.
    ///
    /// # Errors
    /// Located [`ScenarioError`]s for unknown plugins, bad configs and failed wiring.
    pub fn from_scenario(scenario: &Scenario, registry: &Registry) -> Result<Self, CoreError> {
        let base_dir = scenario.base_dir();
        let ctx = BuildContext {
            seed: scenario.seed,
            control_dt: scenario.control_dt,
            physics_dt: scenario.physics_dt,
            base_dir: &base_dir,
        };
        let Built::Robot(mut robot) =
            scenario.build_plugin(registry, PluginKind::Robot, &scenario.robot, &ctx)?
        else {
            return Err(scenario.plugin_error(&scenario.robot, "not a robot").into());
        };
        let mut sensors = Vec::new();
        for spec in &scenario.sensors {
            if let Built::Sensor(p) =
                scenario.build_plugin(registry, PluginKind::Sensor, spec, &ctx)?
            {
                sensors.push((spec.id.clone(), p));
            }
        }
        let mut indicators = Vec::new();
        for spec in &scenario.indicators {
            if let Built::Indicator(p) =
                scenario.build_plugin(registry, PluginKind::Indicator, spec, &ctx)?
            {
                indicators.push((spec.id.clone(), p));
            }
        }
        let mut reflexes = Vec::new();
        for spec in &scenario.reflexes {
            if let Built::Reflex(p) =
                scenario.build_plugin(registry, PluginKind::Reflex, spec, &ctx)?
            {
                reflexes.push((spec.id.clone(), p));
            }
        }
        let pipeline = Pipeline::new(
            robot.info(),
            scenario.control_dt,
            &base_dir,
            sensors,
            indicators,
            reflexes,
        )
        .map_err(|e| locate_plugin_error(scenario, e))?;
        let mut pushes = Vec::new();
        for d in &scenario.disturbances {
            match d {
                DisturbanceSpec::Push(p) => {
                    let timing = match (p.at, p.after, p.phase) {
                        (Some(at), _, _) => PushTiming::At(at),
                        (None, Some(after), Some(phase)) => PushTiming::Phase { after, phase },
                        _ => PushTiming::At(0.0),
                    };
                    if !robot.info().push_points.contains(&p.point) {
                        return Err(CoreError::Robot(RobotError::UnknownPushPoint {
                            point: p.point.clone(),
                            known: robot.info().push_points.clone(),
                        }));
                    }
                    pushes.push(PendingPush {
                        timing,
                        push: p.push(),
                        forced: false,
                    });
                }
                DisturbanceSpec::Wall(w) => robot.apply(&Disturbance::Wall(w.clone()))?,
            }
        }
        let mut run = Self::new(
            &scenario.name,
            scenario.seed,
            scenario.control_dt,
            robot,
            pipeline,
            scenario.command.clone(),
            scenario.judge.clone(),
        );
        run.end_tick = scenario.ticks();
        run.pushes = pushes;
        if let Some(why) = scenario.unknown_forced_reflex() {
            return Err(CoreError::Plugin(PluginError::new("forced_reflex", why)));
        }
        run.forced = scenario.forced_reflex.clone();
        Ok(run)
    }

    /// A run of an already built robot and pipeline, for `duration` of the
    /// scenario's default (set with [`Run::set_duration`]).
    pub fn new(
        name: &str,
        seed: u64,
        control_dt: f64,
        robot: Box<dyn Robot>,
        pipeline: Pipeline,
        command: Vec<CommandKey>,
        judge: Judge,
    ) -> Self {
        let judge = RunJudge::new(
            judge,
            pipeline.indicator_ids().map(str::to_string).collect(),
            pipeline.reflex_ids().map(str::to_string).collect(),
        );
        let prev_phase = robot.readings().gait.phase;
        Self {
            name: name.to_string(),
            seed,
            control_dt,
            robot,
            pipeline,
            command,
            pushes: Vec::new(),
            forced: None,
            judge,
            recorder: None,
            scene: None,
            tick: 0,
            end_tick: u64::MAX,
            end: RunEnd::Running,
            invalid: None,
            truth_finite: None,
            last_state: None,
            frozen_since: None,
            prev_phase,
            last_push_t: None,
            stable_since: None,
            end_when_stable_for: None,
            held_since: None,
            end_when_held_for: None,
            last_cmd: MotionCommand::default(),
        }
    }

    /// Starts recording every signal from now on (expected rows: `capacity`).
    pub fn record(&mut self, capacity: usize) {
        self.recorder = Some(TimeSeries::new(self.pipeline.layout().names(), capacity));
    }

    /// The recorded series, if recording.
    pub fn series(&self) -> Option<&TimeSeries> {
        self.recorder.as_ref()
    }

    /// Takes the recorded series out of the run.
    pub fn take_series(&mut self) -> Option<TimeSeries> {
        self.recorder.take()
    }

    /// Starts recording the 3D scene from now on (expected ticks: `capacity`): per
    /// tick the robot's link poses and true support polygon, and each push with the
    /// force the robot applied ([`SceneSeries`]; ground truth, for `run.mcap`).
    /// Started together with [`Run::record`], its ticks are the series' rows. A run
    /// that does not record its scene does no work for it.
    pub fn record_scene(&mut self, capacity: usize) {
        self.scene = Some(Box::new(SceneSeries::new(
            self.robot.scene_links(),
            capacity,
        )));
    }

    /// Takes the recorded scene out of the run.
    pub fn take_scene(&mut self) -> Option<SceneSeries> {
        self.scene.take().map(|s| *s)
    }

    /// Sets the run's end to `t` seconds after its start.
    pub fn set_duration(&mut self, t: f64) {
        self.end_tick = (t / self.control_dt).round() as u64;
    }

    /// Ends the run once the robot has been stable for `seconds` after the last push
    /// (tilt below 10°, every τ below the alarm threshold, every reflex idle).
    pub fn end_when_stable_for(&mut self, seconds: Option<f64>) {
        self.end_when_stable_for = seconds;
    }

    /// Ends the run once the robot has been held standing for `seconds` after the
    /// last push: stopped, its CoM at rest, its capture point inside its feet
    /// ([`crate::held_standing::is_held_standing`] with the default limits), whatever
    /// its reflexes are doing. Judged on ground truth.
    pub fn end_when_held_for(&mut self, seconds: Option<f64>) {
        self.end_when_held_for = seconds;
    }

    /// Replaces the gait target schedule.
    pub fn set_command(&mut self, command: Vec<CommandKey>) {
        self.command = command;
    }

    /// Schedules a push.
    pub fn schedule_push(&mut self, timing: PushTiming, push: Push) {
        self.pushes.push(PendingPush {
            timing,
            push,
            forced: false,
        });
    }

    /// Forces a reflex before every push from now on.
    pub fn set_forced_reflex(&mut self, forced: Option<ForcedReflex>) {
        self.forced = forced;
    }

    /// Starts a fresh judgement (e.g. after branching from a warm-up), keeping the
    /// robot's and plugins' state.
    pub fn reset_judge(&mut self, judge: Judge) {
        self.judge = RunJudge::new(
            judge,
            self.pipeline.indicator_ids().map(str::to_string).collect(),
            self.pipeline.reflex_ids().map(str::to_string).collect(),
        );
        self.stable_since = None;
        self.held_since = None;
        self.last_push_t = None;
    }

    /// The robot.
    pub fn robot(&self) -> &dyn Robot {
        self.robot.as_ref()
    }

    /// The robot, mutably (e.g. to re-seed its noise after branching).
    pub fn robot_mut(&mut self) -> &mut dyn Robot {
        self.robot.as_mut()
    }

    /// The pipeline.
    pub fn pipeline(&self) -> &Pipeline {
        &self.pipeline
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.robot.readings().t
    }

    /// Control ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }

    /// Control period, s.
    pub fn control_dt(&self) -> f64 {
        self.control_dt
    }

    /// Why the run ended, or [`RunEnd::Running`].
    pub fn end(&self) -> &RunEnd {
        &self.end
    }

    /// The judge so far.
    pub fn judge(&self) -> &RunJudge {
        &self.judge
    }

    /// The last command sent to the robot.
    pub fn last_command(&self) -> MotionCommand {
        self.last_cmd
    }

    /// Runs one control tick. Returns false once the run has ended.
    pub fn step(&mut self) -> bool {
        if self.end != RunEnd::Running {
            return false;
        }
        if self.tick >= self.end_tick {
            self.end = RunEnd::Duration;
            return false;
        }
        let raw = self.robot.readings();
        let t = raw.t;
        let phase = raw.gait.phase;
        let walking = raw.gait.walking;
        let target = target_at(&self.command, t);
        let mut truth = self.robot.ground_truth();
        // A simulated state that turns non-finite is a broken simulation, whatever
        // the robot's own checks caught: the run is invalid, never a valid non-fall.
        let finite = truth
            .com
            .iter()
            .chain(&truth.trunk_position)
            .all(|v| v.is_finite());
        if *self.truth_finite.get_or_insert(finite) && !finite {
            self.invalid = Some(format!(
                "simulation state became non-finite at t = {t:.3} s (centre of mass {:?}, \
                 trunk at {:?})",
                truth.com, truth.trunk_position
            ));
            self.end = RunEnd::Invalid;
            return false;
        }
        let moving = walking && self.judge.fall_time().is_none();
        if let Some(since) = frozen(
            &mut self.last_state,
            &mut self.frozen_since,
            t,
            moving,
            &truth,
        ) {
            self.invalid = Some(format!(
                "simulation froze: the state (centre of mass {:?}, trunk at {:?}) has not \
                 changed since t = {since:.3} s while the gait walks",
                truth.com, truth.trunk_position
            ));
            self.end = RunEnd::Invalid;
            return false;
        }
        if let Some(depth) = self.judge.config().legs_overlap_m
            && truth.legs_distance < -depth
            && self.last_push_t.is_some()
        {
            // The simulation has no leg-to-leg contact: a leg that passed into the
            // other after a push did what a real robot cannot (it would trip over
            // its own legs), so the trial counts as a fall from then on.
            truth.fallen = true;
        }
        let cmd = if self.pipeline.has_oracles() {
            let polygon = self.robot.support_polygon();
            self.pipeline
                .tick_with_truth(self.tick, raw, target, Some((&truth, &polygon)))
        } else {
            self.pipeline.tick(self.tick, raw, target)
        };
        self.last_cmd = cmd;
        if let Some(rec) = &mut self.recorder {
            rec.push(t, self.pipeline.signals(), &truth);
        }
        if let Some(scene) = &mut self.scene {
            scene.record_tick(t, self.robot.as_ref());
        }
        self.judge
            .observe(&truth, self.pipeline.tau(), self.pipeline.reflex_outputs());
        if let Some(sample) = self.robot.impact() {
            self.judge.observe_impact(t, sample);
        }

        if let Err(reason) = self.fire_pushes(t, phase) {
            self.invalid = Some(reason);
            self.end = RunEnd::Invalid;
            return false;
        }
        self.prev_phase = phase;

        if let Some(fall) = self.judge.fall_time()
            && t >= fall + self.judge.config().stop_after_fall
        {
            self.end = RunEnd::Fell;
            return false;
        }
        if self.check_stable(t, truth.tilt) {
            self.end = RunEnd::Stable;
            return false;
        }
        if self.check_held(t, walking, &truth) {
            self.end = RunEnd::Held;
            return false;
        }
        match self.robot.step(&cmd) {
            Ok(()) => {}
            Err(RobotError::EndOfData { .. }) => {
                self.end = RunEnd::EndOfData;
                return false;
            }
            Err(e) => {
                self.invalid = Some(e.to_string());
                self.end = RunEnd::Invalid;
                return false;
            }
        }
        self.tick += 1;
        true
    }

    fn check_stable(&mut self, t: f64, tilt: f64) -> bool {
        let (Some(hold), Some(last)) = (self.end_when_stable_for, self.last_push_t) else {
            return false;
        };
        if self.judge.fall_time().is_some() || t < last {
            return false;
        }
        let th = self.judge.config().alarm_threshold;
        let calm = tilt.to_degrees() < 10.0
            && self.pushes.is_empty()
            && self.pipeline.tau().iter().all(|&x| x < th)
            && self
                .pipeline
                .reflex_outputs()
                .iter()
                .all(|o| o.activation == 0.0);
        if !calm {
            self.stable_since = None;
            return false;
        }
        let since = *self.stable_since.get_or_insert(t);
        t - since >= hold
    }

    fn check_held(&mut self, t: f64, walking: bool, truth: &crate::GroundTruth) -> bool {
        let (Some(hold), Some(last)) = (self.end_when_held_for, self.last_push_t) else {
            return false;
        };
        if self.judge.fall_time().is_some() || t < last || !self.pushes.is_empty() {
            self.held_since = None;
            return false;
        }
        // The support polygon (a hull built from contacts) only while stopped.
        let held = !walking && {
            let polygon = self.robot.support_polygon();
            let limits = crate::held_standing::HeldStanding::default();
            crate::held_standing::is_held_standing(walking, truth, &polygon, &limits)
        };
        if !held {
            self.held_since = None;
            return false;
        }
        let since = *self.held_since.get_or_insert(t);
        t - since >= hold
    }

    fn fire_pushes(&mut self, t: f64, phase: f64) -> Result<(), String> {
        let half_tick = 0.5 * self.control_dt;
        let phase_rate = wrap_positive(phase - self.prev_phase) / self.control_dt;
        let mut i = 0;
        while i < self.pushes.len() {
            let p = &mut self.pushes[i];
            // Forced reflex: start it `before` ahead of the push.
            if let (Some(f), false) = (&self.forced, p.forced) {
                match p.timing {
                    PushTiming::At(at) => {
                        if t + half_tick >= at - f.before {
                            p.forced = true;
                            self.pipeline.force_reflex(&f.reflex);
                        }
                    }
                    PushTiming::Phase {
                        after,
                        phase: target,
                    } => {
                        if t >= after && phase_rate > 0.0 && phase_rate < PI / self.control_dt {
                            let ahead = wrap_positive(target - phase) / phase_rate;
                            if ahead <= f.before + half_tick {
                                p.forced = true;
                                // The stop freezes the gait phase: fix the push time now.
                                p.timing = PushTiming::At(t + f.before);
                                self.pipeline.force_reflex(&f.reflex);
                            }
                        }
                    }
                }
            }
            let fire = match p.timing {
                PushTiming::At(at) => t + half_tick >= at,
                PushTiming::Phase {
                    after,
                    phase: target,
                } => t >= after && crossed(self.prev_phase, phase, target),
            };
            if fire {
                let p = self.pushes.remove(i);
                self.robot
                    .apply(&Disturbance::Push(p.push.clone()))
                    .map_err(|e| e.to_string())?;
                if let Some(scene) = &mut self.scene {
                    scene.record_push(t, &p.push, self.robot.active_push());
                }
                self.last_push_t = Some(t);
                self.stable_since = None;
                self.held_since = None;
                self.judge.push_started(PushRecord {
                    t_s: t,
                    point: p.push.point,
                    impulse_ns: p.push.impulse,
                    phase_rad: phase,
                });
            } else {
                i += 1;
            }
        }
        Ok(())
    }

    /// Runs until the end; returns the summary.
    pub fn run_to_end(&mut self) -> RunSummary {
        while self.step() {}
        self.summary()
    }

    /// Runs `n` ticks (or until the end).
    pub fn run_ticks(&mut self, n: u64) {
        for _ in 0..n {
            if !self.step() {
                break;
            }
        }
    }

    /// The summary of the run so far.
    pub fn summary(&self) -> RunSummary {
        let mut s =
            self.judge
                .summary(&self.name, self.seed, self.control_dt, self.invalid.clone());
        s.source_notes = self.robot.source_notes();
        s.recording = self.robot.data_end_s().is_some();
        s.damage = self.judge.damage(&self.robot.info().joint_names);
        s
    }
}

/// Maps an angle difference to [0, 2π).
fn wrap_positive(a: f64) -> f64 {
    a.rem_euclid(TAU)
}

/// Whether a phase moving forward from `prev` to `cur` (by less than π) passed
/// `target` (prev < target ≤ cur, modulo 2π).
fn crossed(prev: f64, cur: f64, target: f64) -> bool {
    let step = wrap_positive(cur - prev);
    if step == 0.0 || step >= PI {
        return false;
    }
    let to_target = wrap_positive(target - prev);
    to_target > 0.0 && to_target <= step
}

fn locate_plugin_error(scenario: &Scenario, e: PluginError) -> CoreError {
    let spec = std::iter::once(&scenario.robot)
        .chain(&scenario.sensors)
        .chain(&scenario.indicators)
        .chain(&scenario.reflexes)
        .find(|s| s.id == e.plugin);
    match spec {
        Some(s) => CoreError::Scenario(scenario.plugin_error(s, e.message)),
        None => CoreError::Scenario(ScenarioError {
            file: scenario.file.clone(),
            location: crate::error::Location::default(),
            context: String::new(),
            message: e.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_crossing_handles_wrap() {
        assert!(crossed(-0.1, 0.1, 0.0));
        assert!(!crossed(0.1, 0.2, 0.0));
        assert!(crossed(3.1, -3.1, PI - 0.01));
        assert!(crossed(3.1, -3.1, -PI));
        assert!(!crossed(0.0, 0.0, 0.0));
        assert!(!crossed(0.1, -0.1, 0.0), "backwards is no crossing");
    }
}
