//! The corpus of bad inputs, `tests/bad_inputs/`: every file is fed to the commands
//! that read such a file, and each must refuse it cleanly — a non-zero exit status
//! (1 from `upright check`, 2 from the other verbs), never a panic (101), an abort
//! (134), a signal or a hang, an error on stderr that names the file, and no output
//! written.
//!
//! A file's name says what it is and what is wrong with it; its prefix says how it is
//! fed (see `tests/bad_inputs/README.md`):
//!
//! - `scenario_*.ron`: `upright check FILE` and `upright run FILE`;
//! - `learn_*.ron`: `upright learn FILE`;
//! - `model_*.ron`: an attitude model named by the `attitude` indicator of a small
//!   scenario on Jupp (`upright check`, `upright run`; one of them also `upright plot
//!   model --model FILE`);
//! - `csv_*.csv`: the log of a small scenario on the `csv_log` robot;
//! - `robot_description_*.ron`, `robot_urdf_*.urdf`: the `description` or `urdf` of
//!   the `jupp` robot of a small scenario;
//! - `signals_*.csv`: the `signals.csv` of a recorded run for `upright plot run`.
//!
//! Every command runs with its address space limited to 4 GB and a time limit, so that
//! a regression fails the test instead of exhausting the machine.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The model file also fed to `upright plot model --model`: only one, as that verb
/// walks the robot for its plot (about 7 s) before it reads the model.
const PLOT_MODEL_FILE: &str = "model_wrong_version.ron";

/// Address-space limit of every command, KiB (4 GB).
const MEMORY_LIMIT_KB: u64 = 4 << 20;
/// Time limit of every command.
const TIME_LIMIT: Duration = Duration::from_secs(60);

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

/// How a file is fed, from its name's prefix.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Class {
    Scenario,
    Learn,
    Model,
    CsvLog,
    RobotDescription,
    Urdf,
    Signals,
}

impl Class {
    const ALL: [(&'static str, Class); 7] = [
        ("scenario_", Class::Scenario),
        ("learn_", Class::Learn),
        ("model_", Class::Model),
        ("csv_", Class::CsvLog),
        ("robot_description_", Class::RobotDescription),
        ("robot_urdf_", Class::Urdf),
        ("signals_", Class::Signals),
    ];

    fn of(name: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .find(|(prefix, _)| name.starts_with(prefix))
            .map(|&(_, c)| c)
    }
}

/// What one command did.
struct Outcome {
    what: String,
    status: Option<ExitStatus>,
    stderr: String,
    elapsed: Duration,
}

impl Outcome {
    /// The first rule broken, if any: `expect` is the exit status the verb gives
    /// for a refused file; `file` must be named on stderr; `unwritten` must not
    /// exist afterwards.
    fn broken_rule(&self, expect: i32, file: &str, unwritten: &Path) -> Option<String> {
        let first = self.stderr.lines().next().unwrap_or("");
        let Some(status) = self.status else {
            return Some(format!(
                "{}: no exit after {:?} (killed)",
                self.what, TIME_LIMIT
            ));
        };
        let Some(code) = status.code() else {
            return Some(format!("{}: killed by a signal ({status})", self.what));
        };
        if code == 101 || code == 134 || self.stderr.contains("panicked") {
            return Some(format!(
                "{}: crashed (exit {code}): {}",
                self.what, self.stderr
            ));
        }
        if code != expect {
            return Some(format!(
                "{}: exit status {code}, expected {expect}: {first}",
                self.what
            ));
        }
        if !first.starts_with("error: ") || !self.stderr.contains(file) {
            return Some(format!(
                "{}: stderr does not name `{file}`: {}",
                self.what, self.stderr
            ));
        }
        if unwritten.exists() {
            return Some(format!(
                "{}: wrote {} although it failed",
                self.what,
                unwritten.display()
            ));
        }
        None
    }
}

/// Runs `upright ARGS` in `dir` under the memory and time limits.
fn upright(args: &[&str], dir: &Path) -> Outcome {
    let bin = env!("CARGO_BIN_EXE_upright");
    let started = Instant::now();
    let mut cmd = if Path::new("/bin/sh").exists() {
        let mut c = Command::new("/bin/sh");
        c.arg("-c")
            .arg(format!("ulimit -v {MEMORY_LIMIT_KB} && exec \"$0\" \"$@\""))
            .arg(bin);
        c
    } else {
        Command::new(bin)
    };
    let mut child = cmd
        .args(args)
        .current_dir(dir)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("JOB_COMPLETION_INDEX")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run upright");
    // Read stderr on a thread so that a chatty child cannot block on a full pipe.
    let mut err_pipe = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = std::io::Read::read_to_end(&mut err_pipe, &mut s);
        s
    });
    let status = loop {
        match child.try_wait().expect("wait") {
            Some(s) => break Some(s),
            None if started.elapsed() > TIME_LIMIT => {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            None => std::thread::sleep(Duration::from_millis(5)),
        }
    };
    let stderr = String::from_utf8_lossy(&reader.join().unwrap_or_default()).into_owned();
    Outcome {
        what: format!("upright {}", args.join(" ")),
        status,
        stderr,
        elapsed: started.elapsed(),
    }
}

/// A small scenario on `robot`, with the `attitude` indicator if `model` is given.
fn scenario_using(robot: &str, model: Option<&str>) -> String {
    let indicator = match model {
        Some(m) => format!(r#"(id: "att", type: "attitude", config: (model: "{m}"))"#),
        None => r#"(id: "tilt", type: "tilt_threshold")"#.to_string(),
    };
    format!(
        r#"Scenario(
    name: "corpus",
    robot: {robot},
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [{indicator}],
    command: [(t: 0.0, target: (0.5, 0.0, 0.0))],
    duration: 0.3,
)
"#
    )
}

/// Feeds one corpus file to its commands; returns the outcomes, each with the exit
/// status expected and the path that must not be written.
fn feed(name: &str, class: Class) -> Vec<(Outcome, i32, PathBuf)> {
    let src = corpus_dir().join(name);
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let out = d.join("out");
    let mut outcomes = Vec::new();
    let check_and_run = |outcomes: &mut Vec<(Outcome, i32, PathBuf)>, scenario: &str| {
        outcomes.push((upright(&["check", scenario], d), 1, out.clone()));
        outcomes.push((
            upright(&["run", scenario, "--out", "out"], d),
            2,
            out.clone(),
        ));
    };
    let scenario_with = |robot: String, model: Option<&str>| {
        std::fs::copy(&src, d.join(name)).expect("copy");
        std::fs::write(d.join("s.ron"), scenario_using(&robot, model)).expect("write");
    };
    match class {
        Class::Scenario => {
            let path = src.display().to_string();
            check_and_run(&mut outcomes, &path);
        }
        Class::Learn => {
            let path = src.display().to_string();
            outcomes.push((
                upright(&["learn", &path, "--out", "out/m.ron"], d),
                2,
                out.clone(),
            ));
        }
        Class::Model => {
            scenario_with(r#"(type: "jupp")"#.into(), Some(name));
            check_and_run(&mut outcomes, "s.ron");
            if name == PLOT_MODEL_FILE {
                outcomes.push((
                    upright(&["plot", "model", "--model", name, "--out", "out/m.png"], d),
                    2,
                    out.clone(),
                ));
            }
        }
        Class::CsvLog => {
            scenario_with(
                format!(r#"(type: "csv_log", config: (path: "{name}"))"#),
                None,
            );
            check_and_run(&mut outcomes, "s.ron");
        }
        Class::RobotDescription => {
            scenario_with(
                format!(r#"(type: "jupp", config: (description: "{name}"))"#),
                None,
            );
            check_and_run(&mut outcomes, "s.ron");
        }
        Class::Urdf => {
            scenario_with(format!(r#"(type: "jupp", config: (urdf: "{name}"))"#), None);
            check_and_run(&mut outcomes, "s.ron");
        }
        Class::Signals => {
            let run = d.join("run");
            std::fs::create_dir(&run).expect("mkdir");
            // Without a summary.json: `plot run` then draws the series alone.
            std::fs::copy(&src, run.join("signals.csv")).expect("copy");
            outcomes.push((
                upright(&["plot", "run", "run", "--out", "out.png"], d),
                2,
                d.join("out.png"),
            ));
        }
    }
    outcomes
}

/// The name a file's error must carry: its own, or `signals.csv` for recorded runs
/// (fed under that name).
fn named_as(name: &str, class: Class) -> &str {
    if class == Class::Signals {
        "signals.csv"
    } else {
        name
    }
}

/// The corpus files, sorted, with their class (README.md excepted).
fn corpus() -> Vec<(String, Class)> {
    let mut files: Vec<(String, Class)> = std::fs::read_dir(corpus_dir())
        .expect("tests/bad_inputs/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "README.md")
        .map(|n| {
            let class = Class::of(&n).unwrap_or_else(|| {
                panic!("tests/bad_inputs/{n}: no known prefix (see tests/bad_inputs/README.md)")
            });
            (n, class)
        })
        .collect();
    files.sort();
    files
}

/// Feeds `files` on two threads; returns the rules broken, the commands run and the
/// time taken.
fn feed_all(files: &[(String, Class)]) -> (Vec<String>, usize, Duration) {
    let started = Instant::now();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let problems = std::sync::Mutex::new(Vec::new());
    let commands = std::sync::atomic::AtomicUsize::new(0);
    let slowest = std::sync::Mutex::new((Duration::ZERO, String::new()));
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some((name, class)) = files.get(i) else {
                        break;
                    };
                    for (o, expect, unwritten) in feed(name, *class) {
                        commands.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        {
                            let mut sl = slowest.lock().expect("lock");
                            if o.elapsed > sl.0 {
                                *sl = (o.elapsed, o.what.clone());
                            }
                        }
                        if let Some(b) = o.broken_rule(expect, named_as(name, *class), &unwritten) {
                            problems.lock().expect("lock").push(format!("{name}: {b}"));
                        }
                    }
                }
            });
        }
    });
    let (t, what) = slowest.into_inner().expect("lock");
    if !what.is_empty() {
        eprintln!("slowest command: {what} ({:.2} s)", t.as_secs_f64());
    }
    (
        problems.into_inner().expect("lock"),
        commands.into_inner(),
        started.elapsed(),
    )
}

#[test]
fn every_bad_input_is_refused_cleanly() {
    let all = corpus();
    let mut per_class = std::collections::BTreeMap::new();
    for (_, c) in &all {
        *per_class.entry(format!("{c:?}")).or_insert(0) += 1;
    }
    eprintln!("{} corpus files: {per_class:?}", all.len());
    assert!(all.len() >= 40, "the corpus has {} files", all.len());
    for (_, c) in Class::ALL {
        assert!(
            all.iter().any(|(_, k)| *k == c),
            "no corpus file of class {c:?}"
        );
    }
    let (problems, n, t) = feed_all(&all);
    eprintln!(
        "{} files refused cleanly by {n} commands; {:.1} s",
        all.len(),
        t.as_secs_f64()
    );
    assert!(
        problems.is_empty(),
        "{} problem(s):\n{}",
        problems.len(),
        problems.join("\n")
    );
}
