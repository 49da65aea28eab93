//! The capture step on the point-mass pendulum double, against the theory: the
//! double's centre of mass follows the linear inverted pendulum exactly with its
//! centre of pressure at the stance sole's centre, so a step that lands shifted by
//! the capture point's deviation at the touchdown puts the capture point back where
//! undisturbed walking has it relative to the new stance foot (one-step
//! capturability), and a push whose step would be beyond reach needs a second step.
//!
//! The double plans its own steps only when each step begins (it does not react
//! within a step) and honours step requests; the reflex sees only what the double's
//! sensors give (IMU, joint encoding, foot forces) through the attitude fusion and
//! the `capture_point` indicator. The capture point of the truth, ξ = c + ċ/ω, is
//! compared at every touchdown with its undisturbed value on the same stance side.

mod common;

use std::path::Path;

use upright_core::scenario::{CommandKey, Judge};
use upright_core::{
    Built, Disturbance, GroundTruth, MotionCommand, Pipeline, PluginKind, Push, PushTiming,
    RawReadings, Robot, RobotError, RobotInfo, Run,
};
use upright_test_support::lipm_double::{LipmDouble, LipmParams};

const DT: f64 = 0.012;

fn params() -> LipmParams {
    LipmParams {
        replan_during_step: false,
        step_requests: true,
        yaw_sway: 0.0,
        ..LipmParams::default()
    }
}

fn build(kind: PluginKind, name: &str, config: &str) -> Built {
    common::build_plugin(kind, name, config, DT)
}

/// The capture step's config in these tests: the pendulum's deadbeat gain (1: the
/// double's foot is a point, so no share of the deviation is taken back by the
/// ankles as on Jupp), stepping for sagittal deviations too (a point foot holds none
/// of a sagittal push either), each carried to the touchdown with its measured rate
/// (the point foot's centre of pressure is where the rate says; the default
/// `sagittal_growth: Pendulum` is for a long foot during a push).
const DEADBEAT: &str = "(plan: (gain: (1.0, 1.0)), sagittal: Both, sagittal_growth: Measured)";

/// The pipeline: fusion, the capture-point indicator and (with `reflex`, its config)
/// the capture step.
fn pipeline(info: &RobotInfo, reflex: Option<&str>) -> Pipeline {
    let Built::Sensor(fusion) = build(PluginKind::Sensor, "attitude_fusion", "") else {
        unreachable!()
    };
    let Built::Indicator(cp) = build(PluginKind::Indicator, "capture_point", "") else {
        unreachable!()
    };
    let mut reflexes = Vec::new();
    if let Some(config) = reflex {
        let Built::Reflex(step) = build(PluginKind::Reflex, "capture_step", config) else {
            unreachable!()
        };
        reflexes.push(("step".to_string(), step));
    }
    Pipeline::new(
        info,
        DT,
        Path::new("."),
        vec![("fusion".into(), fusion)],
        vec![("cp".into(), cp)],
        reflexes,
    )
    .expect("pipeline")
}

/// One touchdown: time, the new stance foot (CoP), and the truth's capture point
/// relative to it, m (world; the double walks along x).
#[derive(Clone, Copy, Debug)]
struct Touchdown {
    t: f64,
    rel: [f64; 2],
}

struct Outcome {
    touchdowns: Vec<Touchdown>,
    /// Capture steps the reflex asked for (its `steps` signal at the end).
    steps: f64,
    fell: bool,
    /// When the push came, s.
    push_t: f64,
}

/// The double with its sensors broken (every IMU value and joint reading NaN, the
/// foot forces gone) from `from` to `to` s.
#[derive(Clone)]
struct Broken {
    inner: LipmDouble,
    from: f64,
    to: f64,
    readings: RawReadings,
}

impl Robot for Broken {
    fn info(&self) -> &RobotInfo {
        self.inner.info()
    }
    fn readings(&self) -> &RawReadings {
        &self.readings
    }
    fn ground_truth(&self) -> GroundTruth {
        self.inner.ground_truth()
    }
    fn support_polygon(&self) -> Vec<[f64; 2]> {
        self.inner.support_polygon()
    }
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError> {
        self.inner.step(cmd)?;
        self.readings = self.inner.readings().clone();
        let t = self.readings.t;
        if t >= self.from && t < self.to {
            let imu = &mut self.readings.imu;
            imu.accel_x = f64::NAN;
            imu.accel_y = f64::NAN;
            imu.accel_z = Some(f64::NAN);
            imu.gyro_roll = f64::NAN;
            imu.gyro_pitch = f64::NAN;
            self.readings.joint_positions.fill(f64::NAN);
            self.readings.feet = None;
        }
        Ok(())
    }
    fn apply(&mut self, d: &Disturbance) -> Result<(), RobotError> {
        self.inner.apply(d)
    }
}

/// Walks the double at command 0.5 forward for 10 s, pushes it at `point` with
/// `impulse` at gait phase `phase` (rad), and walks on for 3 s.
fn walk(reflex: bool, point: &str, impulse: f64, phase: f64) -> Outcome {
    run_double(&DoubleTrial::walk(reflex, point, impulse, phase))
}

/// One run of the double.
struct DoubleTrial<'a> {
    params: LipmParams,
    /// The capture step's config; `None`: no reflex.
    reflex: Option<&'a str>,
    /// Pushes: `(after, gait phase, point, impulse)` (s, rad, –, N·s), each at the
    /// first crossing of its phase after its time.
    pushes: Vec<(f64, f64, &'a str, f64)>,
    /// Sensors broken from `.0` to `.1` s.
    broken: (f64, f64),
    /// Forward command keys `(t, command)`.
    keys: &'a [(f64, f64)],
    /// Length of the run, s.
    duration: f64,
}

impl<'a> DoubleTrial<'a> {
    /// [`walk`]'s run: the double's [`params`], the deadbeat capture step with
    /// `reflex`, command 0.5 forward, the push after 10 s, 13 s in all.
    fn walk(reflex: bool, point: &'a str, impulse: f64, phase: f64) -> Self {
        Self {
            params: params(),
            reflex: reflex.then_some(DEADBEAT),
            pushes: vec![(10.0, phase, point, impulse)],
            broken: (f64::INFINITY, f64::INFINITY),
            keys: &[(0.0, 0.5)],
            duration: 13.0,
        }
    }
}

fn run_double(d: &DoubleTrial<'_>) -> Outcome {
    let broken = d.broken;
    let inner = LipmDouble::new(d.params.clone());
    let readings = inner.readings().clone();
    let double = Broken {
        inner,
        from: broken.0,
        to: broken.1,
        readings,
    };
    let omega = (9.81 / d.params.com_height).sqrt();
    let pipe = pipeline(double.info(), d.reflex);
    let mut run = Run::new(
        "capture_step_lipm",
        1,
        DT,
        Box::new(double),
        pipe,
        d.keys
            .iter()
            .map(|&(t, v)| CommandKey {
                t,
                target: [v, 0.0, 0.0],
            })
            .collect(),
        Judge::default(),
    );
    run.set_duration(d.duration);
    for &(after, phase, point, impulse) in &d.pushes {
        run.schedule_push(
            PushTiming::Phase { after, phase },
            Push {
                point: point.into(),
                impulse,
                duration: 0.01,
            },
        );
    }
    let steps_id = run
        .pipeline()
        .layout()
        .names()
        .iter()
        .position(|n| n == "step.steps");
    let mut touchdowns = Vec::new();
    let mut cop = run.robot().ground_truth().cop.expect("cop");
    let mut fell = false;
    while run.step() {
        let t = run.robot().readings().t;
        if t >= broken.0 && t < broken.1 {
            assert_eq!(
                run.last_command().step,
                None,
                "a step asked at t = {t} on broken sensors"
            );
        }
        let g = run.robot().ground_truth();
        fell |= g.fallen;
        let now = g.cop.expect("cop");
        if now != cop {
            let xi = [
                g.com[0] + g.com_velocity[0] / omega,
                g.com[1] + g.com_velocity[1] / omega,
            ];
            touchdowns.push(Touchdown {
                t: g.t,
                rel: [xi[0] - now[0], xi[1] - now[1]],
            });
            cop = now;
        }
    }
    let steps = steps_id.map_or(0.0, |i| run.pipeline().signals()[i]);
    let push_t = run.summary().pushes.first().expect("pushed").t_s;
    Outcome {
        touchdowns,
        steps,
        fell,
        push_t,
    }
}

/// The undisturbed capture point relative to the stance foot, for the stance side
/// of touchdown `k` (touchdowns alternate sides): the mean of the touchdowns of the
/// same side between 6 and 10 s.
fn undisturbed(o: &Outcome, k: usize) -> [f64; 2] {
    let same: Vec<_> = o
        .touchdowns
        .iter()
        .enumerate()
        .filter(|(i, d)| i % 2 == k % 2 && d.t > 6.0 && d.t < 10.0)
        .map(|(_, d)| d.rel)
        .collect();
    assert!(same.len() >= 4, "{} undisturbed touchdowns", same.len());
    let n = same.len() as f64;
    [
        same.iter().map(|r| r[0]).sum::<f64>() / n,
        same.iter().map(|r| r[1]).sum::<f64>() / n,
    ]
}

/// Deviation of touchdown `k` from the undisturbed capture point, m.
fn deviation(o: &Outcome, k: usize) -> f64 {
    let u = undisturbed(o, k);
    let r = o.touchdowns[k].rel;
    (r[0] - u[0]).hypot(r[1] - u[1])
}

/// Index of the first touchdown after the push.
fn first_after_push(o: &Outcome) -> usize {
    o.touchdowns
        .iter()
        .position(|d| d.t > o.push_t)
        .expect("a touchdown after the push")
}

#[test]
fn one_step_captures_a_push_the_theory_says_one_step_captures() {
    // Sideways towards the swinging left leg, 0.125 s before its touchdown: the
    // capture point jumps by J/(m·ω) = 2.1 cm and grows to about 4 cm at the
    // touchdown, within the 5 cm the step can widen.
    let (point, impulse, phase) = ("trunk_right", 0.3, 0.0);
    let with = walk(true, point, impulse, phase);
    let without = walk(false, point, impulse, phase);
    assert!(!with.fell && !without.fell);
    let k = first_after_push(&with);
    assert_eq!(first_after_push(&without), k);
    let (d_with, d_without) = (deviation(&with, k), deviation(&without, k));
    // Without the reflex the double's own step, planned before the push, lands
    // where undisturbed walking lands: the deviation has grown.
    assert!(d_without > 0.03, "without: {d_without}");
    // With it the foot lands under the capture point's new course.
    assert!(
        d_with < 0.2 * d_without,
        "with: {d_with}, without: {d_without}"
    );
    // One capture step, and the next touchdowns are undisturbed ones.
    assert_eq!(with.steps, 1.0);
    for j in k + 1..k + 4 {
        assert!(deviation(&with, j) < 0.2 * d_without, "touchdown {j}");
    }
}

#[test]
fn forward_steps_step_for_a_push_from_behind_and_not_for_one_from_the_front() {
    // `sagittal: Forward`: a capture point driven towards the toes is stepped for,
    // one driven towards the heels left to the stop (none here): the push from the
    // front goes as with lateral steps only.
    let trial = |point, config| {
        run_double(&DoubleTrial {
            reflex: Some(config),
            ..DoubleTrial::walk(true, point, 0.5, 0.0)
        })
    };
    let forward = "(plan: (gain: (1.0, 1.0)), sagittal: Forward)";
    let behind = trial("trunk_rear", forward);
    assert!(!behind.fell);
    assert!(behind.steps >= 1.0, "{} steps", behind.steps);
    let k = first_after_push(&behind);
    let without = walk(false, "trunk_rear", 0.5, 0.0);
    assert!(
        deviation(&behind, k) < 0.5 * deviation(&without, k),
        "with: {}, without: {}",
        deviation(&behind, k),
        deviation(&without, k)
    );
    // The double has no stop and falls backward either way; the two steps after the
    // push are the ones a capture step would have moved.
    let front = trial("trunk_front", forward);
    let lateral_only = trial("trunk_front", "(plan: (gain: (1.0, 1.0)), sagittal: Off)");
    let at = |o: &Outcome| {
        o.touchdowns
            .iter()
            .filter(|d| d.t < o.push_t + 0.6)
            .map(|d| (d.t, d.rel))
            .collect::<Vec<_>>()
    };
    assert_eq!(at(&front), at(&lateral_only));
    // Stepping both ways, the same push is stepped for and goes otherwise.
    let both = trial("trunk_front", DEADBEAT);
    assert_ne!(at(&both), at(&lateral_only));
}

#[test]
fn a_push_beyond_one_steps_reach_is_captured_in_two() {
    // From behind at 0.9 N·s, 0.125 s before the touchdown: the capture point jumps
    // by J/(m·ω) = 6.3 cm and is 14 cm beyond its course at the touchdown, a step
    // of about 17 cm where the double makes at most 15. The rest, about 2 cm at the
    // touchdown, grows by e^{ωT} = 4.8 over the next step, which can still take it
    // (with more than about 2.5 cm left no second step could; at 0.8 N·s the
    // longest step just suffices).
    let (point, impulse, phase) = ("trunk_rear", 0.9, 0.0);
    let with = walk(true, point, impulse, phase);
    assert!(!with.fell);
    let k = first_after_push(&with);
    let without = walk(false, point, impulse, phase);
    let d0 = deviation(&without, k);
    // The first step, at its longest, leaves part of the deviation…
    let d1 = deviation(&with, k);
    assert!(d1 > 0.01 && d1 < d0, "after one step: {d1} (without: {d0})");
    // …which the second step takes.
    let d2 = deviation(&with, k + 1);
    assert!(d2 < 0.2 * d1, "after two steps: {d2} (after one: {d1})");
    assert_eq!(with.steps, 2.0);
    // Carried from the undisturbed centre of pressure (the default), the deviation
    // is predicted without the push's rate: the double is caught too.
    let pendulum = run_double(&DoubleTrial {
        reflex: Some("(plan: (gain: (1.0, 1.0)), sagittal: Both, sagittal_growth: Pendulum)"),
        ..DoubleTrial::walk(true, point, impulse, phase)
    });
    assert!(!pendulum.fell, "{} steps", pendulum.steps);
}

#[test]
fn after_a_burst_of_broken_readings_the_capture_step_works_again() {
    // Half a second of NaN readings at 6 s: no step is asked for on them (checked
    // every tick in `run_double`); the push at 10 s is caught as without the burst.
    let (point, impulse, phase) = ("trunk_right", 0.3, 0.0);
    let clean = walk(true, point, impulse, phase);
    let with = run_double(&DoubleTrial {
        broken: (6.0, 6.5),
        ..DoubleTrial::walk(true, point, impulse, phase)
    });
    let without = walk(false, point, impulse, phase);
    assert!(!with.fell);
    let k = first_after_push(&with);
    let d = deviation(&with, k);
    assert!(d < 0.2 * deviation(&without, k), "after the burst: {d}");
    assert_eq!(with.steps, clean.steps);
}

#[test]
fn no_capture_step_while_the_gait_ramps_in_after_a_stop() {
    // The double stops at 10 s and walks on at 11 s. While a gait starts, the
    // capture point's course is not the learned one of steady walking (the double
    // starts from a narrower sway), and its deviation is no push: with no
    // `after_start_s` wait this restart alone had the reflex ask for two capture
    // steps. With it, none; and a push 2.5 s after the restart is caught as usual.
    // (The command is interpolated between keys: each change takes 10 ms.)
    let keys = [
        (0.0, 0.5),
        (9.99, 0.5),
        (10.0, 0.0),
        (10.99, 0.0),
        (11.0, 0.5),
    ];
    let restarted = |impulse: f64| {
        run_double(&DoubleTrial {
            pushes: vec![(13.5, 0.0, "trunk_right", impulse)],
            keys: &keys,
            duration: 16.5,
            ..DoubleTrial::walk(true, "trunk_right", impulse, 0.0)
        })
    };
    let unpushed = restarted(0.0);
    assert!(!unpushed.fell);
    assert_eq!(
        unpushed.steps, 0.0,
        "capture steps asked for by the restart"
    );
    let pushed = restarted(0.3);
    assert!(!pushed.fell);
    assert!(
        pushed.steps >= 1.0,
        "no capture step 2.5 s after the restart"
    );
}

#[test]
fn a_step_follows_a_deviation_that_goes_away_back_to_the_undisturbed_landing() {
    // A sideways push 0.125 s before the left foot's touchdown, the capture step
    // planned for it, and 28 ms later an equal push the other way that cancels it:
    // the double, re-planning its step mid-swing, lands where undisturbed walking
    // lands only if the step follows the deviation back (`follow_back`): 0.7 cm
    // from the undisturbed capture point at the touchdown. Keeping the plan of the
    // first push, it lands as wide as planned for it, 3.7 cm off (and the double,
    // four capture steps asked for in all, falls).
    let trial = |config: &'static str| {
        run_double(&DoubleTrial {
            params: LipmParams {
                replan_during_step: true,
                ..params()
            },
            reflex: Some(config),
            pushes: vec![
                (10.0, 0.0, "trunk_right", 0.3),
                (10.0, 0.35, "trunk_left", 0.3),
            ],
            ..DoubleTrial::walk(true, "trunk_right", 0.3, 0.0)
        })
    };
    let kept = trial("(plan: (gain: (1.0, 1.0)), sagittal: Both, follow_back: false)");
    let followed = trial("(plan: (gain: (1.0, 1.0)), sagittal: Both, follow_back: true)");
    assert!(!followed.fell);
    let k = first_after_push(&followed);
    assert_eq!(first_after_push(&kept), k);
    let (d_kept, d_followed) = (deviation(&kept, k), deviation(&followed, k));
    assert!(d_kept > 0.01, "kept: {d_kept}");
    assert!(
        d_followed < 0.3 * d_kept,
        "followed: {d_followed}, kept: {d_kept}"
    );
}

#[test]
fn a_gait_speed_that_wanders_a_little_is_still_learned_and_a_push_caught() {
    // The command wanders between 0.5 and 0.48 m/s all the time (as slow_down's
    // small, graded activations move the gait speed of a robot whose τ touches its
    // threshold in undisturbed walking). Within `steady_tolerance` this is steady
    // walking: the reflex learns it and catches the sideways push of
    // `one_step_captures_a_push_the_theory_says_one_step_captures`. Asking for an
    // exactly constant speed (no tolerance), it never learns and never steps.
    let keys: Vec<(f64, f64)> = (0..28)
        .map(|k| (0.5 * f64::from(k), if k % 2 == 0 { 0.5 } else { 0.48 }))
        .collect();
    let trial = |config: &'static str| {
        run_double(&DoubleTrial {
            reflex: Some(config),
            keys: &keys,
            ..DoubleTrial::walk(true, "trunk_right", 0.3, 0.0)
        })
    };
    let tolerant = trial(DEADBEAT);
    assert!(!tolerant.fell);
    assert!(
        tolerant.steps >= 1.0,
        "no capture step on a wandering speed"
    );
    let strict =
        trial("(plan: (gain: (1.0, 1.0)), sagittal: Both, steady_tolerance: (0.0, 0.0, 0.0))");
    assert_eq!(strict.steps, 0.0, "learned a speed that was never constant");
}
