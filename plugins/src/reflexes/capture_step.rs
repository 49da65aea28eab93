//! `capture_step`: the reflex that steps where the capture point goes (the paper's
//! "lunge step" for a capture point outside the support polygon; Missura and
//! Behnke's capture steps), from what the robot senses.
//!
//! Reads the `capture_point` indicator's signals (capture point and sole centres in
//! the ground frame H, from the measured joint angles and the attitude estimate) and
//! the gait phase. It learns, while walking undisturbed, the capture point relative
//! to the standing sole per gait phase ([`CaptureDeviation`]) and each leg's landing
//! point relative to the other sole; the deviation from the first is what a push did.
//! Before each step (and at once when a push arrives during a swing that has time
//! left) it carries the deviation to the touchdown with the pendulum and, when it is
//! beyond the gait's own step, asks for a shifted, possibly earlier step
//! ([`crate::capture_step_plan`]), and follows the deviation with it until the gait
//! keeps the landing (the last fifth of the swing).
//!
//! It steps for lateral deviations and forward sagittal ones (`sagittal`), and not while
//! the gait ramps in after walking starts or resumes (`after_start_s`). With `walk_on`,
//! while the deviation stays beyond the trigger with no capture step planned it asks
//! for the undisturbed step (landing where undisturbed walking lands), so the robot
//! walks back to the gait's own step width and a stop waits until it is back on
//! course. It never stops the robot; with `stop_walk` in the scenario a stop waits until the
//! capture steps have landed (on Jupp it then makes the gait's own step, see
//! `GaitParams::steps`). It needs a robot that honours step requests
//! (`RobotInfo::stepping`); on another robot `init` fails and says so.
//!
//! Signals: `dev_x`, `dev_y` (the deviation now, m), `pred_x`, `pred_y` (predicted at
//! the planned touchdown, m), `landing_x`, `landing_y` (asked landing relative to the
//! standing sole, m), `leg` (0 left, 1 right; NaN idle), `steps` (capture steps
//! asked for since the start). Phase: 1–3 the [`crate::capture_step_plan::PlanKind`]
//! of the planned capture step, [`WALKING_ON_PHASE`] while it asks for the
//! undisturbed step, 0 idle.

use std::f64::consts::{FRAC_PI_2, TAU};

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, Leg, Observation, PluginError, PluginFactory,
    PluginRegistration, Reflex, ReflexOutput, SignalId, StepLimits, StepRequest,
};

use crate::capture_step_plan::{Plan, PlanConfig, StepSituation, plan_step};
use crate::step_placement::{CaptureDeviation, running_mean};

/// The reflex's `phase` while it asks for the undisturbed step
/// ([`CaptureStepConfig::walk_on`]); 1–3 are the [`crate::capture_step_plan::PlanKind`]s
/// of a capture step.
pub const WALKING_ON_PHASE: u8 = 4;

/// Which sagittal capture-point deviations (`x` in H, forward positive) the reflex
/// steps for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SagittalSteps {
    /// None: lateral deviations only.
    Off,
    /// Forward ones (towards the toes, `x > 0`): pushes from behind.
    Forward,
    /// Both ways.
    Both,
}

impl SagittalSteps {
    /// Whether a sagittal deviation `dx` (m, forward positive) is stepped for.
    pub fn steps_for(self, dx: f64) -> bool {
        match self {
            Self::Off => false,
            Self::Forward => dx > 0.0,
            Self::Both => true,
        }
    }
}

/// How a sagittal deviation is carried to the touchdown (lateral ones always use
/// the measured rate, [`SagittalGrowth::Measured`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SagittalGrowth {
    /// With the deviation's measured rate (the centre of pressure where the rate
    /// says it is, [`crate::capture_step_plan::predict`]).
    Measured,
    /// As the pendulum grows it from the undisturbed centre of pressure: `d·e^{ωt}`
    /// (rate `ω·d`), whatever the measured rate.
    Pendulum,
    /// Not at all: the long foot's centre of pressure holds the deviation it has
    /// (rate 0); the step takes out what there is now.
    Held,
}

impl SagittalGrowth {
    /// The rate (m/s) a sagittal deviation `d` (m) is carried to the touchdown with,
    /// given its `measured` rate (m/s) and the pendulum constant `omega` (1/s).
    pub fn rate(self, d: f64, measured: f64, omega: f64) -> f64 {
        match self {
            Self::Measured => measured,
            Self::Pendulum => omega * d,
            Self::Held => 0.0,
        }
    }
}

/// Config of `capture_step`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaptureStepConfig {
    /// Id of the `capture_point` indicator whose signals are read (default "cp").
    /// Named `capture_point`, not `indicator`, because no indicator's τ drives this
    /// reflex: a matrix experiment, which points every reflex's `indicator` at the
    /// row's indicator, leaves it alone.
    pub capture_point: String,
    /// Deviation of the capture point now, `[sagittal, lateral]`, m, beyond which
    /// (on either axis) a step is planned at all (default `[0.015, 0.015]`: about
    /// twice the largest deviation the estimate shows in 40 s of undisturbed walking
    /// on Jupp at command 0.5, 8 mm sagittal and 6.5 mm lateral). Carried to the
    /// touchdown by the pendulum, estimation noise grows as much as a push does, so
    /// the trigger is on the deviation now.
    pub trigger: [f64; 2],
    /// The planner.
    pub plan: PlanConfig,
    /// Gait-phase bins of the undisturbed capture point (default 24).
    pub bins: usize,
    /// Weight of a new sample in the running means (default 0.05: about 20 gait
    /// periods of memory).
    pub learn_rate: f64,
    /// Samples a bin needs before the reflex acts, and landings each leg needs
    /// (default 8: four gait periods of steady walking at two control ticks per
    /// bin, four landings per leg; the experiments' 8 s warm-up has about seven
    /// periods of steady walking after the gait's 3 s start ramp).
    pub min_samples: u32,
    /// The gait speed must have stayed within `steady_tolerance` for this long
    /// before walking counts as undisturbed and is learned, s (default 1.0): the
    /// capture point's course over the gait phase depends on the speed, and the
    /// start and the speed ramps of the gait change it.
    pub steady_s: f64,
    /// How far the gait speed `[x m/s, y m/s, θ rad/s]` may move from where a steady
    /// stretch began and still count as steady (default `[0.03, 0.03, 0.1]`). The
    /// capture point leads the CoM by v/ω, so 0.03 m/s moves its course by 4.9 mm on
    /// Jupp (ω ≈ 6.1 /s), a third of `trigger`; without a tolerance `slow_down`'s small
    /// speed changes kept the reflex from learning at three of `falls_speeds.ron`'s four
    /// speeds (docs/experiments.md).
    pub steady_tolerance: [f64; 3],
    /// After a capture step, learning waits this long, s (default 2.0), so the
    /// recovery is not learned as undisturbed walking.
    pub relearn_after_s: f64,
    /// A push found later than this before the touchdown of the swinging foot is
    /// left to the next step, s (default 0.06: the foot cannot be moved far in the
    /// last few ticks of its swing).
    pub min_replan_s: f64,
    /// Control ticks over which the deviation's rate is measured (default 3: 36 ms
    /// on Jupp, long enough to average the estimate's tick-to-tick noise, short
    /// against the 0.26 s swing).
    pub rate_ticks: usize,
    /// Follow the deviation during the swing, re-planning each tick until the gait's
    /// re-plan limit (default true; false keeps the first plan of each step): the
    /// deviation a push leaves is still changing when the first plan is made
    /// (measurements: examples/capture_step/README.md, "The variants").
    pub replan: bool,
    /// A step is planned only this close to its touchdown (at the gait's own
    /// timing), s (default 0.12, about half of Jupp's 0.257 s swing): right after a
    /// push the deviation's rate is the push's, and the ankles and the gait take part
    /// of it back within 0.1–0.2 s, so steps planned at once overshoot (measurements:
    /// examples/capture_step/README.md, "The variants").
    pub decide_before_s: f64,
    /// Which sagittal deviations the reflex steps for (default
    /// [`SagittalSteps::Forward`]: lateral ones and those towards the toes, as a push
    /// from behind makes). `Both` throws pushes from the front, whose deviation the
    /// stop's placed last step takes better; `Off` steps for lateral deviations only
    /// (measurements: docs/experiments.md, "Forward capture steps").
    pub sagittal: SagittalSteps,
    /// How a sagittal deviation is carried to the touchdown (default
    /// [`SagittalGrowth::Pendulum`]): a forward step is decided within 0.1 s of a push
    /// from behind, while the push still acts, so the measured rate is the push's, not
    /// the pendulum's, and steps carried with it overshot (measurements:
    /// results/sagittal_growth/).
    pub sagittal_growth: SagittalGrowth,
    /// Plan a step towards the swinging leg as soon as the push is found, not
    /// `decide_before_s` before the gait's touchdown (default false). Such a push rolls
    /// the body onto the swinging foot, which lands about 0.1 s early on Jupp; planned
    /// at once the large pushes stop falling early but the small ones fall, as many in
    /// all (measurements: examples/capture_step/README.md, "What still falls").
    pub outward_at_once: bool,
    /// While the deviation is beyond `trigger` and no capture step is planned, ask for
    /// the next step at its undisturbed landing, so that the feet come back to the
    /// gait's own width and a stop waits until the robot is back on course (default
    /// false: no better on `scenarios/lateral.ron`; examples/capture_step/README.md).
    pub walk_on: bool,
    /// Capture steps per disturbance (steps asked for with less than
    /// `relearn_after_s` between them count as one; default 4): after a large push the
    /// body rocks from side to side for several steps, and stepping on for each swing
    /// was no better (measurements: examples/capture_step/README.md).
    pub max_steps: u32,
    /// After walking starts or resumes after a stop, no step is planned for this
    /// long, s (default 1.5, Jupp's `GaitParams::resume_ramp_s`): while the gait ramps
    /// its stepping in, the capture point's deviation from steady walking is the
    /// ramp's, not a push's; a robot whose gait ramps in longer needs more
    /// (measurements: examples/capture_step/README.md).
    pub after_start_s: f64,
    /// While re-planning, follow the deviation back as well: when it falls back
    /// within `trigger` during the swing, re-plan towards the undisturbed landing
    /// instead of keeping the last, wider plan (default true): the gait keeps a
    /// placement until asked for another, so a step asked for on a deviation the
    /// ankles then took back would land as wide as first planned
    /// (measurements: examples/capture_step/README.md).
    pub follow_back: bool,
}

impl Default for CaptureStepConfig {
    fn default() -> Self {
        Self {
            capture_point: "cp".into(),
            trigger: [0.015, 0.015],
            plan: PlanConfig::default(),
            bins: 24,
            learn_rate: 0.05,
            min_samples: 8,
            steady_s: 1.0,
            steady_tolerance: [0.03, 0.03, 0.1],
            relearn_after_s: 2.0,
            min_replan_s: 0.06,
            max_steps: 4,
            after_start_s: 1.5,
            follow_back: true,
            outward_at_once: false,
            walk_on: false,
            sagittal: SagittalSteps::Forward,
            sagittal_growth: SagittalGrowth::Pendulum,
            rate_ticks: 3,
            decide_before_s: 0.12,
            replan: true,
        }
    }
}

impl Validate for CaptureStepConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.plan.validate()?;
        for k in 0..2 {
            check::in_range(&format!("trigger[{k}]"), self.trigger[k], 0.0, 1.0)?;
        }
        check::in_range("bins", self.bins as f64, 1.0, 1000.0)?;
        check::in_range("learn_rate", self.learn_rate, 1e-6, 1.0)?;
        check::in_range("relearn_after_s", self.relearn_after_s, 0.0, 600.0)?;
        check::in_range("steady_s", self.steady_s, 0.0, 600.0)?;
        for k in 0..3 {
            check::in_range(
                &format!("steady_tolerance[{k}]"),
                self.steady_tolerance[k],
                0.0,
                10.0,
            )?;
        }
        check::in_range("after_start_s", self.after_start_s, 0.0, 600.0)?;
        check::in_range("rate_ticks", self.rate_ticks as f64, 1.0, 100.0)?;
        check::in_range("min_replan_s", self.min_replan_s, 0.0, 1.0)
    }
}

/// A capture step asked for and not yet landed.
#[derive(Clone, Copy, Debug)]
struct Active {
    plan: Plan,
    /// Time of the planned touchdown, s (robot time), if the timing was asked for.
    deadline: Option<f64>,
}

/// The reflex.
#[derive(Clone, Debug)]
pub struct CaptureStep {
    cfg: CaptureStepConfig,
    limits: StepLimits,
    /// Signals `cp_x, cp_y, sole_l_x, sole_l_y, sole_r_x, sole_r_y, com_height,
    /// tau_prime`.
    ids: [SignalId; 8],
    nominal_height: f64,
    gait_frequency: f64,
    /// The undisturbed capture point relative to the standing sole, per standing
    /// leg (the reference sole changes at the gait's nominal support exchange, so a
    /// phase bin around it would otherwise mix two references).
    deviation: [CaptureDeviation; 2],
    /// Undisturbed landing of each leg relative to the other sole, H, m.
    landing: [[f64; 2]; 2],
    landing_count: [u32; 2],
    swing_before: Option<Leg>,
    active: Option<Active>,
    since_active: f64,
    steps: u64,
    /// The gait speed where the current steady stretch began, and how long it has
    /// stayed within `steady_tolerance` of it, s.
    speed: [f64; 3],
    steady: f64,
    /// How long the gait has been walking without a stop, s.
    walking_for: f64,
    /// Capture steps asked for in the current disturbance.
    episode_steps: u32,
    /// The last `rate_ticks + 1` deviations and the standing leg they refer to.
    history: std::collections::VecDeque<(usize, [f64; 2])>,
}

impl CaptureStep {
    /// A reflex with this config (wired by `init`).
    pub fn new(cfg: CaptureStepConfig) -> Self {
        Self {
            deviation: [0, 1]
                .map(|_| CaptureDeviation::new(cfg.bins, cfg.learn_rate, cfg.min_samples)),
            cfg,
            limits: StepLimits {
                max_length: 0.0,
                min_width: 0.0,
                max_width: 0.0,
                min_step_time: 0.1,
                max_step_time: 0.1,
                swing_share: 1.0,
            },
            ids: [SignalId(0); 8],
            nominal_height: f64::NAN,
            gait_frequency: 1.0,
            landing: [[0.0; 2]; 2],
            landing_count: [0; 2],
            swing_before: None,
            active: None,
            since_active: f64::INFINITY,
            steps: 0,
            speed: [f64::NAN; 3],
            steady: 0.0,
            walking_for: 0.0,
            episode_steps: 0,
            history: std::collections::VecDeque::new(),
        }
    }

    /// Time to the touchdown of `leg` at the gait's own timing and at the fastest
    /// swing, s, from gait phase `theta`; `None` if the other leg swings now.
    fn touchdown_times(&self, theta: f64, leg: Leg) -> Option<(f64, f64)> {
        let own = TAU * self.gait_frequency;
        let sigma = self.limits.swing_share * FRAC_PI_2;
        match self.limits.swing_at(theta) {
            Some((l, left)) if l == leg => {
                Some((left / own, left / (2.0 * sigma) * self.limits.min_step_time))
            }
            Some(_) => None,
            None => {
                let (next, wait) = self.limits.next_swing(theta);
                (next == leg).then(|| {
                    (
                        (wait + 2.0 * sigma) / own,
                        wait / own + self.limits.min_step_time,
                    )
                })
            }
        }
    }
}

impl Reflex for CaptureStep {
    fn signal_names(&self) -> Vec<String> {
        [
            "dev_x",
            "dev_y",
            "pred_x",
            "pred_y",
            "landing_x",
            "landing_y",
            "leg",
            "steps",
        ]
        .map(String::from)
        .to_vec()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        self.limits = ctx.robot.stepping.ok_or_else(|| {
            PluginError::new(
                ctx.plugin_id,
                format!(
                    "robot `{}` does not honour step requests (its RobotInfo::stepping is \
                     None), so `capture_step` cannot place steps",
                    ctx.robot.name
                ),
            )
        })?;
        let names = [
            "cp_x",
            "cp_y",
            "sole_l_x",
            "sole_l_y",
            "sole_r_x",
            "sole_r_y",
            "com_height",
            "tau_prime",
        ];
        for (id, n) in self.ids.iter_mut().zip(names) {
            *id = ctx.signal(&format!("{}.{n}", self.cfg.capture_point))?;
        }
        self.nominal_height = ctx.robot.com_height;
        self.gait_frequency = ctx.robot.gait_frequency;
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> ReflexOutput {
        let v = self.ids.map(|id| obs.signal(id));
        let theta = obs.raw.gait.phase;
        let walking = obs.raw.gait.walking;
        let soles = [[v[2], v[3]], [v[4], v[5]]];
        // On a tick whose readings the indicator could not use, its `tau_prime` is
        // NaN and its capture point and soles are the last good tick's: nothing to
        // plan a step on.
        let finite = v[..6].iter().all(|x| x.is_finite()) && v[7].is_finite() && theta.is_finite();
        let swing = self.limits.swing_at(theta).map(|s| s.0);
        let speed = obs.raw.gait.speed;
        let within =
            (0..3).all(|k| (speed[k] - self.speed[k]).abs() <= self.cfg.steady_tolerance[k]);
        if within {
            self.steady += obs.dt;
        } else {
            self.steady = 0.0;
            self.speed = speed;
        }
        self.walking_for = if walking {
            self.walking_for + obs.dt
        } else {
            0.0
        };
        let settled = self.walking_for >= self.cfg.after_start_s;
        let undisturbed = walking
            && self.active.is_none()
            && self.since_active > self.cfg.relearn_after_s
            && self.steady >= self.cfg.steady_s;
        // Touchdowns: learn the landing, retire the capture step that landed.
        if let Some(l) = self.swing_before
            && swing != Some(l)
            && walking
        {
            let (i, o) = (l.index(), l.other().index());
            if self.active.is_some_and(|a| a.plan.request.leg == l) {
                self.active = None;
            } else if finite && undisturbed {
                let rel = [soles[i][0] - soles[o][0], soles[i][1] - soles[o][1]];
                running_mean(
                    &mut self.landing[i],
                    &mut self.landing_count[i],
                    self.cfg.learn_rate,
                    rel,
                );
            }
        }
        self.swing_before = swing;
        if !walking {
            // A stopped robot's capture point is not the walking one's: nothing to
            // compare with; the stop reflex has it.
            self.active = None;
        }
        let (next, _) = self.limits.next_swing(theta);
        let stance = next.other().index();
        let h = if v[6].is_finite() && v[6] > 0.0 {
            v[6]
        } else {
            self.nominal_height
        };
        let omega = (9.81 / h).sqrt();
        let mut dev = [f64::NAN; 2];
        if finite {
            let rel = [v[0] - soles[stance][0], v[1] - soles[stance][1]];
            let model = &mut self.deviation[stance];
            if undisturbed {
                model.learn(theta, rel);
            }
            if model.mean(theta).is_some() {
                dev = model.deviation(theta, rel);
            }
        }
        let learned = self
            .landing_count
            .iter()
            .all(|&c| c >= self.cfg.min_samples.div_ceil(2));
        // The deviation's rate over the last ticks, on the same standing leg.
        if self.history.len() > self.cfg.rate_ticks {
            self.history.pop_front();
        }
        self.history.push_back((stance, dev));
        let rate = match self.history.front() {
            Some(&(leg, old))
                if leg == stance
                    && self.history.len() > self.cfg.rate_ticks
                    && old.iter().all(|v| v.is_finite()) =>
            {
                let span = self.cfg.rate_ticks as f64 * obs.dt;
                [(dev[0] - old[0]) / span, (dev[1] - old[1]) / span]
            }
            _ => [f64::NAN; 2],
        };
        let measured = dev;
        let (mut dev, mut rate) = (dev, rate);
        if dev[0].is_finite() && !self.cfg.sagittal.steps_for(dev[0]) {
            // Left to the gait and the stop.
            dev[0] = 0.0;
            rate[0] = 0.0;
        }
        if dev[0].is_finite() && rate[0].is_finite() {
            rate[0] = self.cfg.sagittal_growth.rate(dev[0], rate[0], omega);
        }
        let pushed = (dev[0].abs() >= self.cfg.trigger[0] || dev[1].abs() >= self.cfg.trigger[1])
            && rate.iter().all(|r| r.is_finite());
        let followable = dev.iter().chain(&rate).all(|x| x.is_finite());
        let replanning = self.cfg.replan
            && self.active.is_some_and(|a| {
                a.plan.request.leg == next && (pushed || (self.cfg.follow_back && followable))
            });
        if self.since_active > self.cfg.relearn_after_s {
            self.episode_steps = 0;
        }
        if (replanning
            || (pushed && self.active.is_none() && self.episode_steps < self.cfg.max_steps))
            && walking
            && settled
            && learned
            && let Some((own, early)) = self.touchdown_times(theta, next)
            && own >= self.cfg.min_replan_s
            && (own <= self.cfg.decide_before_s
                || (self.cfg.outward_at_once
                    && swing == Some(next)
                    && dev[1] * next.side_sign() > 0.0))
        {
            let s = StepSituation {
                leg: next,
                time_to_touchdown: own,
                earliest_touchdown: early.min(own),
                deviation: dev,
                deviation_rate: rate,
                nominal_landing: self.landing[next.index()],
                nominal_following: self.landing[next.other().index()],
                omega: if omega.is_finite() { omega } else { 0.0 },
            };
            // Following a step back, the planner's threshold would leave the last
            // plan standing: without it, a deviation within it plans the step
            // towards the undisturbed landing.
            let unthresholded;
            let plan_cfg = if replanning && !pushed {
                unthresholded = PlanConfig {
                    threshold: [0.0; 2],
                    ..self.cfg.plan.clone()
                };
                &unthresholded
            } else {
                &self.cfg.plan
            };
            if let Some(plan) = plan_step(&s, &self.limits, plan_cfg) {
                if !replanning {
                    self.steps += 1;
                    self.episode_steps += 1;
                }
                self.active = Some(Active {
                    plan,
                    deadline: plan.request.touchdown_in.map(|t| obs.t + t),
                });
            }
        }
        let mut request = self.active.map(|a| StepRequest {
            touchdown_in: a.deadline.map(|d| (d - obs.t).max(0.0)),
            ..a.plan.request
        });
        let walking_on =
            request.is_none() && self.cfg.walk_on && walking && settled && learned && pushed;
        if walking_on {
            // Off course with no capture step planned: the undisturbed step.
            request = Some(StepRequest {
                leg: next,
                landing: self.landing[next.index()],
                touchdown_in: None,
                following: None,
            });
        }
        // Off course is not undisturbed walking: learning waits for it too.
        self.since_active = if request.is_some() {
            0.0
        } else {
            self.since_active + obs.dt
        };
        let pred = self.active.map_or([f64::NAN; 2], |a| a.plan.predicted);
        let landing = request.map_or([f64::NAN; 2], |r| r.landing);
        out[0] = measured[0];
        out[1] = measured[1];
        out[2] = pred[0];
        out[3] = pred[1];
        out[4] = landing[0];
        out[5] = landing[1];
        out[6] = request.map_or(f64::NAN, |r| r.leg.index() as f64);
        out[7] = self.steps as f64;
        ReflexOutput {
            activation: if request.is_some() { 1.0 } else { 0.0 },
            phase: match self.active {
                Some(a) => a.plan.kind as u8,
                None if walking_on => WALKING_ON_PHASE,
                None => 0,
            },
            step: request,
            ..ReflexOutput::IDLE
        }
    }
}

/// Factory of `capture_step`.
pub struct CaptureStepFactory;

impl PluginFactory for CaptureStepFactory {
    const NAME: &'static str = "capture_step";
    const DESCRIPTION: &'static str = "reflex: step where the capture point goes (shifted and earlier steps from the LIPM; the paper's lunge step)";
    type Config = CaptureStepConfig;
    type Output = Box<dyn Reflex>;

    fn build(cfg: CaptureStepConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(CaptureStep::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<CaptureStepFactory>());

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sagittal_growth_carries_a_deviation_as_it_says() {
        use crate::capture_step_plan::predict;
        let (d, measured, omega, t) = (0.02, 0.3, 6.0, 0.12);
        let at =
            |g: SagittalGrowth| predict([d, 0.0], [g.rate(d, measured, omega), 0.0], omega, t)[0];
        assert!((at(SagittalGrowth::Pendulum) - d * (omega * t).exp()).abs() < 1e-12);
        assert_eq!(at(SagittalGrowth::Held), d);
        let with_rate = d + measured * ((omega * t).exp() - 1.0) / omega;
        assert!((at(SagittalGrowth::Measured) - with_rate).abs() < 1e-12);
    }

    #[test]
    fn sagittal_steps_say_which_deviations_they_step_for() {
        for dx in [-0.05, 0.0, 0.05] {
            assert!(!SagittalSteps::Off.steps_for(dx));
            assert!(SagittalSteps::Both.steps_for(dx));
            assert_eq!(SagittalSteps::Forward.steps_for(dx), dx > 0.0);
        }
    }
}
