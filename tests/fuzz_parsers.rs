//! Bounded fuzzing of every parser a user feeds, on stable Rust and in the normal test
//! run: the shipped files (scenarios, the attitude model, the robot description and
//! URDF) and small valid CSV logs and recorded runs are mutated — bits flipped, tokens
//! such as `NaN`, `1e999`, `-`, `(`, `]` or `"` inserted, numbers replaced by them, spans
//! duplicated or deleted, the text truncated, brackets nested deep — and fed to the
//! parsers in-process, then to what consumes their output (experiment sections, plugin
//! builds, model evaluation, the log replay, the simulated robot's construction). Any
//! panic fails the test (proptest shrinks it to a small input first).
//!
//! Each target runs a fixed number of cases from a fixed seed, so the test is
//! deterministic; `PROPTEST_CASES=N` and `PROPTEST_RNG_SEED=S` run more or other
//! cases, e.g. `PROPTEST_CASES=20000 PROPTEST_RNG_SEED=7 cargo test --release --test
//! fuzz_parsers`. A crash found is kept in `tests/bad_inputs/` (see
//! `tests/bad_input_corpus.rs`) once fixed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use upright_core::config::parse_config;
use upright_core::{BuildContext, MotionCommand, PluginKind, Robot, Scenario};
use upright_plugins::{AttitudeLearner, AttitudeModel};
use upright_robots::csv_log::{AccelUnits, CsvLog, CsvLogConfig, CsvLogRobot, GyroUnits};
use upright_robots::jupp_description::{JUPP_RON, JUPP_URDF, parse_urdf};
use upright_robots::{JuppDescription, JuppOptions, JuppRobot};

/// Seed of the cases when `PROPTEST_RNG_SEED` is not set.
const SEED: u64 = 30;

/// Cases per target (unless `PROPTEST_CASES` is set).
const SCENARIO_CASES: u32 = 8192;
const BUILD_CASES: u32 = 2048;
const MODEL_CASES: u32 = 1024;
const CSV_CASES: u32 = 8192;
const ROBOT_CASES: u32 = 1024;
const PLOT_CASES: u32 = 512;

/// What is inserted, or put in place of a number.
const TOKENS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "1e999",
    "-1e999",
    "1e308",
    "1.7976931348623157e308",
    "5e-324",
    "-",
    "-0",
    "0",
    "-1",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999999",
    "(",
    ")",
    "[",
    "]",
    "{",
    "\"",
    "'",
    ",",
    ":",
    ";",
    "//",
    "/*",
    "\n",
    "\r\n",
    "\u{0}",
    "\u{feff}",
    "é",
    "()",
    "[]",
    "Some(",
    "None",
    "true",
    "r#\"",
    "x:",
    "<",
    ">",
    "</",
    "/>",
    "<!--",
    "&",
    "&amp;",
];

/// What a number is replaced by.
const VALUES: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "1e999",
    "-1e999",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-300",
    "0",
    "-0",
    "0.0",
    "-0.0",
    "-1",
    "1",
    "2",
    "0.5",
    "65",
    "1e9",
    "-1e9",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999999",
];

/// What the text of a string is replaced by.
const STRINGS: &[&str] = &[
    "",
    "x",
    "a b",
    "trunk_front",
    "tilt",
    "attitude",
    "jupp-v2",
    "../../x",
    "/dev/null",
    "\\u{0}",
    "é",
    "\\",
];

/// One edit of the input bytes; positions are taken modulo the input's length.
#[derive(Clone, Debug)]
enum Mutation {
    FlipBit { at: u32, bit: u8 },
    SetByte { at: u32, byte: u8 },
    Insert { at: u32, token: usize },
    ReplaceNumber { nth: u32, value: usize },
    ReplaceString { nth: u32, text: usize },
    Duplicate { from: u32, len: u16, to: u32 },
    Delete { from: u32, len: u16 },
    Truncate { at: u32 },
    Nest { at: u32, depth: u16, bracket: u8 },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let token = 0..TOKENS.len();
    prop_oneof![
        3 => (any::<u32>(), 0u8..8).prop_map(|(at, bit)| Mutation::FlipBit { at, bit }),
        1 => (any::<u32>(), any::<u8>()).prop_map(|(at, byte)| Mutation::SetByte { at, byte }),
        3 => (any::<u32>(), token.clone()).prop_map(|(at, token)| Mutation::Insert { at, token }),
        6 => (any::<u32>(), 0..VALUES.len())
            .prop_map(|(nth, value)| Mutation::ReplaceNumber { nth, value }),
        2 => (any::<u32>(), 0..STRINGS.len())
            .prop_map(|(nth, text)| Mutation::ReplaceString { nth, text }),
        1 => (any::<u32>(), 1u16..400, any::<u32>())
            .prop_map(|(from, len, to)| Mutation::Duplicate { from, len, to }),
        1 => (any::<u32>(), 1u16..200).prop_map(|(from, len)| Mutation::Delete { from, len }),
        1 => any::<u32>().prop_map(|at| Mutation::Truncate { at }),
        1 => (any::<u32>(), 1u16..3000, 0u8..4)
            .prop_map(|(at, depth, bracket)| Mutation::Nest { at, depth, bracket }),
    ]
}

/// The byte spans of the numbers in `b` (a digit run with its sign, point, exponent).
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b"._+-".contains(&b[j])) {
                j += 1;
            }
            out.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The byte spans of the contents of the double-quoted strings in `b`.
fn strings(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' && b[j] != b'\n' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            let j = j.min(b.len());
            out.push((i + 1, j));
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(base: &str, edits: &[Mutation]) -> String {
    let mut b = base.as_bytes().to_vec();
    let pos = |at: u32, len: usize| at as usize % (len + 1);
    for m in edits {
        match *m {
            Mutation::FlipBit { at, bit } if !b.is_empty() => {
                let i = at as usize % b.len();
                b[i] ^= 1 << bit;
            }
            Mutation::SetByte { at, byte } if !b.is_empty() => {
                let i = at as usize % b.len();
                b[i] = byte;
            }
            Mutation::Insert { at, token } => {
                let i = pos(at, b.len());
                b.splice(i..i, TOKENS[token].bytes());
            }
            Mutation::ReplaceNumber { nth, value } => {
                let spans = numbers(&b);
                if !spans.is_empty() {
                    let (s, e) = spans[nth as usize % spans.len()];
                    b.splice(s..e, VALUES[value].bytes());
                }
            }
            Mutation::ReplaceString { nth, text } => {
                let spans = strings(&b);
                if !spans.is_empty() {
                    let (s, e) = spans[nth as usize % spans.len()];
                    b.splice(s..e, STRINGS[text].bytes());
                }
            }
            Mutation::Duplicate { from, len, to } => {
                let s = pos(from, b.len());
                let e = (s + usize::from(len)).min(b.len());
                let span: Vec<u8> = b[s..e].to_vec();
                let t = pos(to, b.len());
                b.splice(t..t, span);
            }
            Mutation::Delete { from, len } => {
                let s = pos(from, b.len());
                let e = (s + usize::from(len)).min(b.len());
                b.drain(s..e);
            }
            Mutation::Truncate { at } => {
                let i = pos(at, b.len());
                b.truncate(i);
            }
            Mutation::Nest { at, depth, bracket } => {
                let (open, close) =
                    [("(", ")"), ("[", "]"), ("{", "}"), ("<a>", "</a>")][usize::from(bracket) % 4];
                let i = pos(at, b.len());
                let d = usize::from(depth);
                let inner: Vec<u8> = open.repeat(d).into_bytes();
                let outer: Vec<u8> = close.repeat(d).into_bytes();
                b.splice(i..i, inner.into_iter().chain(outer));
            }
            _ => {}
        }
    }
    // The command line refuses a file that is not UTF-8 before parsing; the parsers
    // take text, so invalid sequences become U+FFFD here.
    String::from_utf8_lossy(&b).into_owned()
}

/// Cases per target: `cases`, or `PROPTEST_CASES`; seed [`SEED`] or
/// `PROPTEST_RNG_SEED`. No failure files are written.
fn config(cases: u32) -> Config {
    let env = Config::default(); // reads the PROPTEST_* variables
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            env.cases
        } else {
            cases
        },
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            env.rng_seed
        } else {
            RngSeed::Fixed(SEED)
        },
        failure_persistence: None,
        ..env
    }
}

/// Runs `check` on `cases` mutations of the `bases` (name, text); fails with the
/// shrunk input on a panic.
fn fuzz(
    target: &str,
    cases: u32,
    bases: &[(String, String)],
    check: impl Fn(&str, &str, &Stages) -> Result<(), TestCaseError>,
) {
    assert!(!bases.is_empty(), "{target}: nothing to mutate");
    quiet_panics();
    let cfg = config(cases);
    let n = cfg.cases;
    let started = Instant::now();
    let mut runner = TestRunner::new(cfg);
    let strategy = (0..bases.len(), prop::collection::vec(mutation(), 1..4));
    let stages = Stages::default();
    let result = runner.run(&strategy, |(i, edits)| {
        let (name, base) = &bases[i];
        check(name, &apply(base, &edits), &stages)
    });
    eprintln!(
        "{target}: {n} cases on {} file(s) in {:.2} s; {}",
        bases.len(),
        started.elapsed().as_secs_f64(),
        stages.report()
    );
    if let Err(e) = result {
        panic!("{target}: {e}");
    }
}

/// Replaces the panic message (and backtrace) printed for every panic — proptest
/// calls the failing case again and again while it shrinks it — by one line per
/// place of panic; the failure itself is reported with its input by proptest.
fn quiet_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let seen = std::sync::Mutex::new(std::collections::HashSet::new());
        std::panic::set_hook(Box::new(move |info| {
            let place = info
                .location()
                .map_or_else(|| "?".to_string(), |l| format!("{}:{}", l.file(), l.line()));
            if seen.lock().is_ok_and(|mut s| s.insert(place.clone())) {
                let msg = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                eprintln!("panic at {place}: {msg}");
            }
        }));
    });
}

/// How far the cases of a target got: counts per named stage (e.g. "parsed").
#[derive(Default)]
struct Stages(std::sync::Mutex<Vec<(&'static str, usize)>>);

impl Stages {
    fn reached(&self, stage: &'static str) {
        let mut v = self.0.lock().expect("lock");
        match v.iter_mut().find(|(s, _)| *s == stage) {
            Some((_, n)) => *n += 1,
            None => v.push((stage, 1)),
        }
    }

    fn report(&self) -> String {
        let v = self.0.lock().expect("lock");
        v.iter()
            .map(|(s, n)| format!("{s} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> (String, String) {
    let text = std::fs::read_to_string(repo().join(rel)).expect("shipped file");
    (rel.to_string(), text)
}

/// The shipped scenarios, in name order.
fn shipped_scenarios() -> Vec<(String, String)> {
    let mut names: Vec<String> = std::fs::read_dir(repo().join("scenarios"))
        .expect("scenarios/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron"))
        .collect();
    names.sort();
    names
        .iter()
        .map(|n| read(&format!("scenarios/{n}")))
        .collect()
}

/// A small valid scenario per feature the shipped ones may not use (every disturbance
/// form, judge, outputs, a forced reflex, each robot type with a config).
const SMALL_SCENARIO: &str = r#"Scenario(
    name: "small",
    robot: (type: "synthetic", config: ()),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [
        (id: "tilt", type: "tilt_threshold", config: (gyro_limit: 1.5, tilt_limit_deg: 20.0)),
        (id: "tilt2", type: "tilt_threshold", config: (tilt_limit_deg: 30.0)),
    ],
    reflexes: [
        (id: "slow", type: "slow_down", config: (indicator: "tilt")),
        (id: "stop", type: "stop_walk", config: (indicator: "tilt2")),
    ],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 1.0, target: (0.5, -0.1, 0.2))],
    disturbances: [
        Push(at: 1.5, point: "trunk_front", impulse: 0.3, duration: 0.01),
        Push(after: 2.0, phase: -1.57, point: "trunk_left", impulse: 0.2),
        Wall(distance: 0.6, angle_deg: 20.0),
    ],
    forced_reflex: (reflex: "slow", before: 0.096),
    duration: 4.0,
    seed: 7,
    control_dt: 0.012,
    physics_dt: 0.001,
    judge: (fall_tilt_deg: 45.0, forewarn_tilt_deg: 25.0, alarm_threshold: 0.5,
            disturbed_window: 3.0, settle_time: 3.0, stop_after_fall: 1.0,
            legs_overlap_m: Some(0.01)),
    outputs: (signals_csv: false, summary: true, plot: false),
    learn: (sequence_s: 60.0, learner: (bins: 32, grid: (v_x: [0.0, 0.5], v_y: [0.0], v_theta: [0.0]))),
)
"#;

#[test]
fn scenario_files() {
    let mut bases = shipped_scenarios();
    bases.push(("small.ron".into(), SMALL_SCENARIO.into()));
    for (name, text) in &bases {
        assert!(
            Scenario::from_str_at(text, Path::new(name)).is_ok(),
            "{name} parses"
        );
    }
    let registry = upright::registry().expect("registry");
    fuzz("scenario", SCENARIO_CASES, &bases, |name, text, stages| {
        let Ok(s) = Scenario::from_str_at(text, Path::new(name)) else {
            return Ok(());
        };
        stages.reached("parsed");
        // Everything `upright check` does but building the robot and the
        // experiment's conditions (which mean the physics for Jupp): the plugins of
        // the scenario, the experiment section (full and `--quick`) with its
        // conditions' scenarios, and the learning section.
        let ctx = BuildContext {
            seed: s.seed,
            control_dt: s.control_dt,
            physics_dt: s.physics_dt,
            base_dir: &s.base_dir(),
        };
        for (kind, specs) in [
            (PluginKind::Sensor, &s.sensors),
            (PluginKind::Indicator, &s.indicators),
            (PluginKind::Reflex, &s.reflexes),
        ] {
            for spec in specs {
                if s.build_plugin(registry, kind, spec, &ctx).is_ok() {
                    stages.reached("plugins built");
                }
            }
        }
        if s.experiment.is_some() {
            for quick in [false, true] {
                if let Ok(spec) = upright::experiment::experiment_of(&s, quick) {
                    stages.reached("experiments parsed");
                    let speed = spec.speeds.first().copied().unwrap_or([0.0; 3]);
                    let _ = spec.baseline_index();
                    let _ = spec.headline_index();
                    for c in 0..spec.conditions.len() {
                        let _ = upright::experiment::trial::condition_scenario(&s, &spec, c, speed);
                    }
                }
            }
        }
        if let Some(src) = &s.learn
            && let Ok(spec) = parse_config::<upright::learn::LearnSpec>(src)
        {
            stages.reached("learn sections parsed");
            let _ = AttitudeLearner::new("fuzz", spec.learner, s.control_dt);
        }
        Ok(())
    });
}

#[test]
fn scenarios_on_the_physics_free_robot_build_or_fail_cleanly() {
    // The whole `upright check` path, robot included, where it is cheap (the
    // physics-free robot has no walls).
    let text = SMALL_SCENARIO.replace("        Wall(distance: 0.6, angle_deg: 20.0),\n", "");
    let registry = upright::registry().expect("registry");
    let s = Scenario::from_str_at(&text, Path::new("small.ron")).expect("the base parses");
    assert!(
        upright_core::Run::from_scenario(&s, registry).is_ok(),
        "the base builds"
    );
    let bases = vec![("small.ron".to_string(), text)];
    fuzz(
        "scenario+build",
        BUILD_CASES,
        &bases,
        |name, text, stages| {
            if let Ok(s) = Scenario::from_str_at(text, Path::new(name))
                && let Ok(mut run) = upright_core::Run::from_scenario(&s, registry)
            {
                stages.reached("built");
                // A few ticks: what was built must also step.
                run.set_duration(0.06);
                while run.step() {}
            }
            Ok(())
        },
    );
}

/// A small valid attitude model for `jupp-v2` (the shipped one is 167 KB: most of
/// its mutations only change a coefficient's digits).
const SMALL_MODEL: &str = r#"// a small model
(
    format: "upright-attitude-model",
    format_version: 1,
    model_key: "jupp-v2",
    sensors: ["roll", "roll_rate", "pitch", "pitch_rate"],
    grid: (v_x: [0.0, 0.5], v_y: [0.0], v_theta: [-0.5, 0.5]),
    orders: (
        roll: (mean: 1, std: 0),
        roll_rate: (mean: 1, std: 1),
        pitch: (mean: 2, std: 0),
        pitch_rate: (mean: 0, std: 0),
    ),
    learning: (seed: Some(1), ticks: 100, duration_s: 1.2, bins: 64, note: "fuzz"),
    models: [
        (speed: (0.0, 0.0, -0.5), weight: 20.0, periods: 20, status: Learned, sensors: (
            roll: (mean: [0.0, 0.01, 0.0], std: [0.01]),
            roll_rate: (mean: [0.0, 0.1, 0.0], std: [0.1, 0.0, 0.01]),
            pitch: (mean: [0.05, 0.0, 0.01, 0.0, 0.0], std: [0.01]),
            pitch_rate: (mean: [0.0], std: [0.1]))),
        (speed: (0.0, 0.0, 0.5), weight: 2.0, periods: 2, status: Sparse, sensors: (
            roll: (mean: [0.0, 0.01, 0.0], std: [0.01]),
            roll_rate: (mean: [0.0, 0.1, 0.0], std: [0.1, 0.0, 0.01]),
            pitch: (mean: [0.05, 0.0, 0.01, 0.0, 0.0], std: [0.01]),
            pitch_rate: (mean: [0.0], std: [0.1]))),
        (speed: (0.5, 0.0, -0.5), weight: 0.0, periods: 0, status: Filled(from: 0), sensors: (
            roll: (mean: [0.0, 0.01, 0.0], std: [0.01]),
            roll_rate: (mean: [0.0, 0.1, 0.0], std: [0.1, 0.0, 0.01]),
            pitch: (mean: [0.05, 0.0, 0.01, 0.0, 0.0], std: [0.01]),
            pitch_rate: (mean: [0.0], std: [0.1]))),
        (speed: (0.5, 0.0, 0.5), weight: 20.0, periods: 20, status: Learned, sensors: (
            roll: (mean: [0.0, 0.01, 0.0], std: [0.01]),
            roll_rate: (mean: [0.0, 0.1, 0.0], std: [0.1, 0.0, 0.01]),
            pitch: (mean: [0.05, 0.0, 0.01, 0.0, 0.0], std: [0.01]),
            pitch_rate: (mean: [0.0], std: [0.1]))),
    ],
)
"#;

#[test]
fn attitude_model_files() {
    let bases = vec![
        read("robots/data/jupp_attitude_model.ron"),
        ("small_model.ron".to_string(), SMALL_MODEL.to_string()),
        ("small_model_2.ron".to_string(), SMALL_MODEL.to_string()),
    ];
    assert!(
        AttitudeModel::from_ron_str(SMALL_MODEL, Path::new("m.ron"), Some("jupp-v2")).is_ok(),
        "the small model is valid"
    );
    fuzz(
        "attitude model",
        MODEL_CASES,
        &bases,
        |name, text, stages| {
            let path = Path::new(name);
            let _ = AttitudeModel::from_ron_str(text, path, Some("jupp-v2"));
            if let Ok(m) = AttitudeModel::from_ron_str(text, path, None) {
                stages.reached("loaded");
                // A model that loads evaluates to finite means and deviations anywhere,
                // at any speed (NaN and ±∞ speeds included).
                for v in [
                    [0.1, -0.2, 0.3],
                    [0.0; 3],
                    [9.0, -9.0, 1e300],
                    [f64::NAN, f64::INFINITY, f64::NEG_INFINITY],
                ] {
                    let sm = m.at_speed(v);
                    for k in 0..16 {
                        let theta = -std::f64::consts::PI + f64::from(k) * 0.4;
                        for ms in sm.eval(theta).iter().chain(&sm.eval_case(theta, true)) {
                            prop_assert!(
                                ms.mean.is_finite() && ms.std.is_finite(),
                                "non-finite model value at speed {v:?}, phase {theta}"
                            );
                        }
                    }
                }
            }
            Ok(())
        },
    );
}

const CSV_HEADER: &str =
    "t,accel_x,accel_y,gyro_roll,gyro_pitch,gait_phase,gait_v_x,gait_v_y,gait_v_theta";

/// A small valid log: `rows` samples every `dt` s, optionally with every optional
/// column.
fn csv_log(rows: usize, dt: f64, all_columns: bool) -> String {
    let mut s = String::from(CSV_HEADER);
    if all_columns {
        s.push_str(",accel_z,gyro_yaw,walking,left_force,left_cop_x,left_cop_y,right_force,right_cop_x,right_cop_y,truth_roll,truth_pitch");
    }
    s.push('\n');
    for i in 0..rows {
        let t = i as f64 * dt;
        let phase = (t * 11.0 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        s.push_str(&format!(
            "{t:.3},{:.4},{:.4},{:.4},{:.4},{phase:.4},0.5,0,-0.1",
            0.1 * phase.sin(),
            0.2 * phase.cos(),
            0.05 * phase.cos(),
            0.02 * phase.sin()
        ));
        if all_columns {
            s.push_str(&format!(
                ",9.8,0.01,{},12.0,0.01,-0.005,10.5,0.0,0.004,{:.4},0.02",
                u8::from(i % 50 < 45),
                0.01 * phase.sin()
            ));
        }
        s.push('\n');
    }
    s
}

#[test]
fn csv_logs() {
    let bases = vec![
        ("log.csv".to_string(), csv_log(40, 0.012, false)),
        ("log_all_columns.csv".to_string(), csv_log(30, 0.01, true)),
        ("log_slow.csv".to_string(), csv_log(12, 0.1, true)),
    ];
    for (name, text) in &bases {
        let parsed = CsvLog::parse(
            text,
            Path::new(name),
            AccelUnits::G,
            GyroUnits::RadiansPerSecond,
        );
        assert!(parsed.is_ok(), "{name}: {parsed:?}");
    }
    let cfg = CsvLogConfig {
        path: "log.csv".into(),
        ..CsvLogConfig::default()
    };
    fuzz("csv log", CSV_CASES, &bases, |name, text, stages| {
        for (accel, gyro) in [
            (
                AccelUnits::MetersPerSecondSquared,
                GyroUnits::RadiansPerSecond,
            ),
            (AccelUnits::G, GyroUnits::DegreesPerSecond),
        ] {
            let Ok(log) = CsvLog::parse(text, Path::new(name), accel, gyro) else {
                continue;
            };
            stages.reached("parsed");
            prop_assert!(!log.samples.is_empty());
            // Replaying what parsed: a few ticks, through the end of the log.
            let mut robot = CsvLogRobot::new(log, &cfg, 0.012);
            for _ in 0..60 {
                if robot.step(&MotionCommand::default()).is_err() {
                    break;
                }
                let _ = robot.readings();
                let _ = robot.ground_truth();
            }
        }
        Ok(())
    });
}

/// Options for building Jupp in the fuzz targets: the defaults.
fn jupp_options() -> JuppOptions {
    JuppOptions::default()
}

/// A few control ticks of walking forward, turning: what was built must also step.
fn walk_a_little(r: &mut JuppRobot) {
    let cmd = MotionCommand {
        target: [0.5, 0.0, 0.3],
        ..MotionCommand::default()
    };
    for _ in 0..5 {
        if r.step(&cmd).is_err() {
            break;
        }
    }
}

#[test]
fn robot_descriptions() {
    let bases = vec![("robots/data/jupp.ron".to_string(), JUPP_RON.to_string())];
    fuzz(
        "robot description",
        ROBOT_CASES,
        &bases,
        |name, text, stages| {
            if let Ok(desc) = JuppDescription::parse(text, name) {
                stages.reached("parsed");
                // What parsed must build a robot or give an error, on the shipped URDF.
                if let Ok(mut r) = JuppRobot::new(desc, JUPP_URDF, "jupp.urdf", jupp_options()) {
                    stages.reached("built");
                    walk_a_little(&mut r);
                }
            }
            Ok(())
        },
    );
}

#[test]
fn urdf_files() {
    let bases = vec![("robots/data/jupp.urdf".to_string(), JUPP_URDF.to_string())];
    let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("shipped description");
    fuzz("urdf", ROBOT_CASES, &bases, |name, text, stages| {
        if parse_urdf(text, name).is_ok() {
            stages.reached("parsed");
        }
        if let Ok(mut r) = JuppRobot::new(desc.clone(), text, name, jupp_options()) {
            stages.reached("built");
            walk_a_little(&mut r);
        }
        Ok(())
    });
}

/// A small recorded series as `upright run` writes it (`signals.csv`).
fn signals_csv() -> String {
    let mut s = String::from(
        "t,raw.accel_x,fusion.roll,fusion.pitch,tilt.tau,slow.activation,cmd.speed_scale,truth.tilt\n",
    );
    for i in 0..30 {
        let x = f64::from(i) / 5.0;
        s.push_str(&format!(
            "{:.3},{:.3},{:.4},0.02,{:.2},0,1,NaN\n",
            f64::from(i) * 0.012,
            0.1 * x.sin(),
            0.01 * x.sin(),
            (f64::from(i) / 30.0).min(1.0)
        ));
    }
    s
}

#[test]
fn recorded_runs() {
    // `upright plot run` reads `signals.csv` and plots it; the plot is what an
    // infinite time made hang, so a series that reads is also plotted (small).
    let bases = vec![("signals.csv".to_string(), signals_csv())];
    assert!(upright_core::TimeSeries::read_csv(&signals_csv()).is_ok());
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("run.png");
    fuzz("recorded run", PLOT_CASES, &bases, |_, text, stages| {
        if let Ok(series) = upright_core::TimeSeries::read_csv(text) {
            stages.reached("parsed");
            let run = upright::plot::run_plot::RunToPlot {
                title: "fuzz".into(),
                series: &series,
                pushes: vec![0.1],
            };
            let _ = upright::plot::run_plot::plot_runs(&[run], &out);
        }
        Ok(())
    });
}
