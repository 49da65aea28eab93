//! The experiment runner: sweeps of pushed, walled or over-speeding trials, run in
//! parallel (rayon), each branching from a saved steady-walking state, stopping early
//! once the robot has fallen or is stable again, journaled as they finish (resumable,
//! shardable), then summarised, tabulated and plotted.
//!
//! Results do not depend on the thread count: every trial is a deterministic
//! function of its warm state and its own seed.

pub mod analysis;
pub mod journal;
pub mod plots;
pub mod report;
pub mod spec;
pub mod summary;
pub mod tables;
pub mod trial;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use upright_core::{Run, Scenario};

use crate::error::AppError;
use journal::{Journal, JournalHeader, fnv1a};
use spec::ExperimentSpec;
use trial::{TrialResult, TrialSpec, enumerate, groups, run_trial, warm_up};

/// Options of `upright run` on an experiment scenario.
#[derive(Clone, Debug)]
pub struct ExperimentOptions {
    /// Output directory (default `out/<scenario name>/`, with `-quick` appended for
    /// `--quick`).
    pub out_dir: Option<PathBuf>,
    /// Run the small version.
    pub quick: bool,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Shard `k` of `n`, 1-based.
    pub shard: (usize, usize),
    /// Seed overriding the scenario's.
    pub seed: Option<u64>,
    /// Show progress bars on a terminal.
    pub progress: bool,
    /// No shortcuts (for measuring what they save): every trial walks its own
    /// warm-up from standstill instead of cloning the group's warm state, and runs
    /// its whole `trial_duration` (`stable_end` and `held_end` off). The outcome of
    /// each trial is that of the same trial with shortcuts except where a robot
    /// falls after having been stable for `stable_end` or held standing for
    /// `held_end`.
    pub no_shortcuts: bool,
}

impl Default for ExperimentOptions {
    fn default() -> Self {
        Self {
            out_dir: None,
            quick: false,
            threads: None,
            shard: (1, 1),
            seed: None,
            progress: false,
            no_shortcuts: false,
        }
    }
}

/// What an experiment run produced.
pub struct ExperimentOutput {
    /// Every trial of this run's shard, in trial order.
    pub results: Vec<TrialResult>,
    /// The headline figures (`summary.json` is [`summary::ExperimentSummary::to_json`]).
    pub summary: summary::ExperimentSummary,
    /// Where the files are.
    pub out_dir: PathBuf,
    /// Trials run now (the rest came from the journal).
    pub ran_now: usize,
    /// Wall time of this invocation, s.
    pub wall_s: f64,
}

/// The parsed experiment of a scenario, with `--quick` applied.
///
/// # Errors
/// If the scenario has no experiment section or it is malformed.
pub fn experiment_of(scenario: &Scenario, quick: bool) -> Result<ExperimentSpec, AppError> {
    let src = scenario.experiment.as_ref().ok_or_else(|| {
        AppError::Message(format!(
            "{}: no `experiment` section",
            scenario.file.display()
        ))
    })?;
    let spec = ExperimentSpec::parse(&scenario.file, src)?;
    Ok(if quick { spec.quick() } else { spec })
}

/// Checks an experiment without running it: its section parses (full and `--quick`),
/// and the plugins of every condition (matrix combinations and sweep variants
/// included) build and wire on the robot. Scenarios without an experiment pass.
///
/// # Errors
/// The first malformed section or plugin that does not build, naming the condition.
pub fn check_experiment(scenario: &Scenario) -> Result<(), AppError> {
    if scenario.experiment.is_none() {
        return Ok(());
    }
    let registry = crate::registry()?;
    for quick in [false, true] {
        let spec = experiment_of(scenario, quick)?;
        let speed = spec.speeds.first().copied().unwrap_or([0.0; 3]);
        for (c, cond) in spec.conditions.iter().enumerate() {
            let s = trial::condition_scenario(scenario, &spec, c, speed)?;
            upright_core::Run::from_scenario(&s, registry).map_err(|e| {
                AppError::Message(format!(
                    "{}: experiment condition {:?}{}: {e}",
                    scenario.file.display(),
                    cond.name,
                    if quick { " (--quick)" } else { "" }
                ))
            })?;
        }
    }
    Ok(())
}

/// Worker threads for `--threads`: the machine's cores for `None` or `0`, and at
/// most that many (a sweep is bound by the CPU: more threads only add memory and
/// switching; said once on stderr). Results do not depend on it.
pub fn worker_threads(asked: Option<usize>) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    match asked {
        None | Some(0) => cores,
        Some(n) if n > cores => {
            eprintln!(
                "note: --threads {n} is more than this machine's {cores} cores; using {cores}"
            );
            cores
        }
        Some(n) => n,
    }
}

/// The default output directory of an experiment.
pub fn default_out_dir(scenario: &Scenario, quick: bool) -> PathBuf {
    let name = if quick {
        format!("{}-quick", scenario.name)
    } else {
        scenario.name.clone()
    };
    Path::new("out").join(name)
}

fn header(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    opts: &ExperimentOptions,
    total: usize,
) -> JournalHeader {
    JournalHeader {
        format: "upright-trials-v1".into(),
        experiment: experiment_hash(scenario, spec),
        scenario: scenario.name.clone(),
        quick: opts.quick,
        shard: [opts.shard.0, opts.shard.1],
        trials_total: total,
        build: Some(journal::BUILD.into()),
    }
}

/// The identity of an experiment in its journal: a hash of the parsed scenario (its
/// seed included, not its file's path), the experiment as run and the upright version.
fn experiment_hash(scenario: &Scenario, spec: &ExperimentSpec) -> String {
    let mut s = scenario.clone();
    s.file = PathBuf::new();
    let def = format!("{s:?}\n{spec:?}");
    fnv1a(&[def.as_bytes(), env!("CARGO_PKG_VERSION").as_bytes()])
}

/// Runs (or resumes) an experiment and writes its outputs.
///
/// # Errors
/// Scenario, plugin and I/O errors; a journal of another experiment in the output
/// directory, or of another build with trials left to run
/// ([`journal::finished_trials`]).
pub fn run_experiment(
    scenario: &Scenario,
    opts: &ExperimentOptions,
) -> Result<ExperimentOutput, AppError> {
    let started = std::time::Instant::now();
    let mut scenario = scenario.clone();
    if let Some(seed) = opts.seed {
        scenario.seed = seed;
    }
    let mut spec = experiment_of(&scenario, opts.quick)?;
    if opts.no_shortcuts {
        spec.stable_end = None;
        spec.held_end = None;
    }
    let (k, n) = opts.shard;
    if n == 0 || k == 0 || k > n {
        return Err(AppError::Message(format!(
            "--shard {k}/{n}: need 1 ≤ k ≤ n"
        )));
    }
    let all = enumerate(&spec, scenario.seed);
    let mine: Vec<TrialSpec> = all
        .iter()
        .filter(|t| crate::shard::shard_of(t.index, n) == k)
        .cloned()
        .collect();
    let out_dir = opts
        .out_dir
        .clone()
        .unwrap_or_else(|| default_out_dir(&scenario, opts.quick));
    let journal_header = header(&scenario, &spec, opts, all.len());
    // Read what is done without touching the directory: nothing is written until the
    // plugins have been built and warmed up (nor at all if the journal is refused).
    let (done, other_build) = journal::finished_trials(&out_dir, &journal_header)?;
    if let Some(warning) = other_build {
        eprintln!("{warning}");
    }
    let pending: Vec<&TrialSpec> = mine
        .iter()
        .filter(|t| !done.contains_key(&t.index))
        .collect();

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(worker_threads(opts.threads))
        .build()
        .map_err(|e| AppError::Message(format!("cannot start worker threads: {e}")))?;

    // Warm states of the groups that still have trials to run.
    let all_groups = groups(&spec);
    let mut needed: Vec<usize> = pending.iter().map(|t| t.group).collect();
    needed.sort_unstable();
    needed.dedup();
    let bar_style =
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar());
    let bar = |len: usize, msg: &str| {
        let b = if opts.progress {
            ProgressBar::new(len as u64)
        } else {
            ProgressBar::hidden()
        };
        b.set_style(bar_style.clone());
        b.set_message(msg.to_string());
        b
    };
    let wbar = bar(needed.len(), "warm-up");
    let warm: Vec<(usize, Result<Run, AppError>)> = pool.install(|| {
        needed
            .par_iter()
            .map(|&g| {
                let r = warm_up(&scenario, &spec, all_groups[g]);
                wbar.inc(1);
                (g, r)
            })
            .collect()
    });
    wbar.finish_and_clear();
    let mut warm_runs: BTreeMap<usize, Mutex<Run>> = BTreeMap::new();
    for (g, r) in warm {
        let r = r?;
        if !matches!(r.end(), upright_core::RunEnd::Running) {
            let group = all_groups[g];
            eprintln!(
                "warning: condition \"{}\" at speed {:?}: {}; its trials are invalid",
                spec.conditions[group.condition].name,
                spec.speeds[group.speed],
                trial::warm_up_failure(&r)
            );
        }
        warm_runs.insert(g, Mutex::new(r));
    }
    let (mut journal, mut done) = Journal::open(&out_dir, &journal_header)?;
    let pending: Vec<&TrialSpec> = pending
        .into_iter()
        .filter(|t| !done.contains_key(&t.index))
        .collect();

    // Trials, in parallel; the journal is written here as results arrive. The bar
    // counts the whole shard, finished trials included, and its rate and time left
    // come from the trials run now only (a resumed run starts with the journal's).
    let tbar = if opts.progress {
        ProgressBar::new(mine.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    tbar.set_style(
        ProgressStyle::with_template(
            "{msg:>12} [{bar:40}] {pos}/{len} ({per_sec:.2}, {elapsed} so far, {eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    tbar.set_message("trials");
    tbar.set_position((mine.len() - pending.len()) as u64);
    tbar.reset_eta();
    let (tx, rx) = std::sync::mpsc::channel::<TrialResult>();
    let mut write_error = None;
    std::thread::scope(|scope| {
        let scenario = &scenario;
        let spec = &spec;
        let warm_runs = &warm_runs;
        let pending = &pending;
        let pool = &pool;
        scope.spawn(move || {
            pool.install(|| {
                pending.par_iter().for_each_with(tx, |tx, t| {
                    let Some(w) = warm_runs.get(&t.group) else {
                        return;
                    };
                    // The group's warm-up already succeeded with the same inputs and is
                    // deterministic, so walking it again cannot fail.
                    let fresh = if opts.no_shortcuts {
                        warm_up(scenario, spec, all_groups[t.group]).ok()
                    } else {
                        None
                    };
                    let base = match (fresh, w.lock()) {
                        (Some(f), _) => f,
                        (None, Ok(g)) => g.clone(),
                        (None, Err(p)) => p.into_inner().clone(),
                    };
                    let r = run_trial(&base, scenario, spec, t);
                    let _ = tx.send(r);
                });
            });
        });
        for r in rx {
            if write_error.is_none()
                && let Err(e) = journal.append(&r)
            {
                write_error = Some(e);
            }
            done.insert(r.trial, r);
            tbar.inc(1);
        }
    });
    tbar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e);
    }
    let ran_now = pending.len();
    let results: Vec<TrialResult> = mine.iter().filter_map(|t| done.remove(&t.index)).collect();
    let summary = write_experiment_outputs(&scenario, &spec, &results, &out_dir, opts.shard)?;
    if spec.example && opts.shard == (1, 1) {
        record_example(
            &scenario,
            &spec,
            &all,
            &results,
            &warm_or_build(&scenario, &spec, warm_runs)?,
            &out_dir,
        )?;
    }
    Ok(ExperimentOutput {
        results,
        summary,
        out_dir,
        ran_now,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Writes `trials.csv`, `detections.csv`, `summary.json` and the plots of a set of
/// trial results, and returns the summary.
///
/// # Errors
/// I/O errors.
pub fn write_experiment_outputs(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    results: &[TrialResult],
    out_dir: &Path,
    shard: (usize, usize),
) -> Result<summary::ExperimentSummary, AppError> {
    tables::write_trials_csv(&out_dir.join("trials.csv"), results)?;
    tables::write_detections_csv(&out_dir.join("detections.csv"), results)?;
    let mut summary = analysis::summarise(scenario, spec, results)?;
    summary.shard = Some([shard.0, shard.1]);
    crate::output_files::write_json(&out_dir.join("summary.json"), &summary.to_json())?;
    crate::output_files::write_atomic(&out_dir.join("matrix.md"), |w| {
        w.write_all(summary.matrix_markdown.as_bytes())
    })?;
    tables::write_matrix_csv(&out_dir.join("matrix.csv"), &summary.table)?;
    if let Some(rows) = &summary.damage {
        let md = analysis::damage_markdown(rows);
        crate::output_files::write_atomic(&out_dir.join("damage.md"), |w| {
            w.write_all(md.as_bytes())
        })?;
    }
    plots::plot_experiment(spec, &summary, out_dir)?;
    Ok(summary)
}

/// The shard directories to merge: each of `dirs` that holds a journal, and for one
/// that does not, every directory directly inside it that does (in name order), so
/// that a cluster job's output directory (`out/falls/shard-1`, `…/shard-2`, …) can be
/// given as one.
///
/// # Errors
/// A directory that neither holds a journal nor has a subdirectory with one, or
/// cannot be read.
pub fn shard_dirs(dirs: &[PathBuf]) -> Result<Vec<PathBuf>, AppError> {
    let mut out = Vec::new();
    for d in dirs {
        if d.join(journal::JOURNAL).is_file() {
            out.push(d.clone());
            continue;
        }
        let entries = std::fs::read_dir(d).map_err(|e| AppError::Io {
            path: d.clone(),
            source: e,
        })?;
        let mut inner: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.join(journal::JOURNAL).is_file())
            .collect();
        if inner.is_empty() {
            return Err(AppError::Message(format!(
                "{}: no {} in it nor in any directory directly inside it: not a shard directory \
                 nor a directory of shard directories",
                d.display(),
                journal::JOURNAL
            )));
        }
        inner.sort();
        out.extend(inner);
    }
    Ok(out)
}

/// Joins the journals of several shard directories (or directories of them, see
/// [`shard_dirs`]) into `out_dir` and writes the whole experiment's outputs. Shards
/// written by different builds ([`JournalHeader::build`]) are merged with a warning
/// naming them.
///
/// # Errors
/// Missing or mismatched journals, duplicate or missing trials.
pub fn merge(
    scenario: &Scenario,
    dirs: &[PathBuf],
    out_dir: &Path,
    quick: bool,
) -> Result<summary::ExperimentSummary, AppError> {
    let spec = experiment_of(scenario, quick)?;
    let all = enumerate(&spec, scenario.seed);
    // What a shard of this scenario (with this seed and --quick) has in its journal,
    // with or without --no-shortcuts.
    let mut no_shortcuts = spec.clone();
    no_shortcuts.stable_end = None;
    no_shortcuts.held_end = None;
    let expected = [
        experiment_hash(scenario, &spec),
        experiment_hash(scenario, &no_shortcuts),
    ];
    let mut merged: BTreeMap<usize, TrialResult> = BTreeMap::new();
    let mut hash: Option<String> = None;
    let mut shard_counts = std::collections::BTreeSet::new();
    let mut builds: Vec<(PathBuf, String)> = Vec::new();
    for d in &shard_dirs(dirs)? {
        let path = d.join(journal::JOURNAL);
        let (h, results, _) = journal::read_journal(&path)?;
        let h = h.ok_or_else(|| AppError::BadData {
            path: path.clone(),
            message: "empty journal".into(),
        })?;
        if !expected.contains(&h.experiment) {
            return Err(AppError::BadData {
                path,
                message: format!(
                    "journal of another experiment than {} with seed {}{} (hash {}, expected {}): \
                     another scenario text, --seed, --quick or upright version",
                    scenario.file.display(),
                    scenario.seed,
                    if quick { " and --quick" } else { "" },
                    h.experiment,
                    expected[0]
                ),
            });
        }
        match &hash {
            None => hash = Some(h.experiment.clone()),
            Some(x) if *x != h.experiment => {
                return Err(AppError::BadData {
                    path,
                    message: format!(
                        "journal of another experiment (hash {} vs {x}): shards run with and \
                         without --no-shortcuts",
                        h.experiment
                    ),
                });
            }
            _ => {}
        }
        shard_counts.insert(h.shard[1]);
        builds.push((d.clone(), h.build_name()));
        if h.trials_total != all.len() {
            return Err(AppError::BadData {
                path,
                message: format!(
                    "journal has {} trials in its experiment, this scenario {} (different --quick?)",
                    h.trials_total,
                    all.len()
                ),
            });
        }
        for (i, r) in results {
            if merged.insert(i, r).is_some() {
                return Err(AppError::BadData {
                    path: path.clone(),
                    message: format!("trial {i} appears in more than one shard"),
                });
            }
        }
    }
    let missing: Vec<usize> = all
        .iter()
        .map(|t| t.index)
        .filter(|i| !merged.contains_key(i))
        .collect();
    if !missing.is_empty() {
        // With one shard count throughout, name the shards the missing trials belong to.
        let shards = match (shard_counts.len(), shard_counts.first()) {
            (1, Some(&n)) if n > 1 => {
                let s: std::collections::BTreeSet<usize> = missing
                    .iter()
                    .map(|&i| crate::shard::shard_of(i, n))
                    .collect();
                let s: Vec<String> = s.iter().map(|k| format!("{k}/{n}")).collect();
                format!(" (of shards {})", s.join(", "))
            }
            _ => String::new(),
        };
        return Err(AppError::Message(format!(
            "{} of {} trials are missing from the shards{shards} (first: {:?}); run the missing shards first",
            missing.len(),
            all.len(),
            &missing[..missing.len().min(5)]
        )));
    }
    if builds.windows(2).any(|w| w[0].1 != w[1].1) {
        let list: Vec<String> = builds
            .iter()
            .map(|(d, b)| format!("{} ({b})", d.display()))
            .collect();
        eprintln!(
            "warning: the shards were written by different builds of upright, and the merged \
             results mix their trials: {}",
            list.join(", ")
        );
    }
    let results: Vec<TrialResult> = merged.into_values().collect();
    write_experiment_outputs(scenario, &spec, &results, out_dir, (1, 1))
}

/// The warm states of every group (reusing the ones already built).
fn warm_or_build(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    mut built: BTreeMap<usize, Mutex<Run>>,
) -> Result<BTreeMap<usize, Run>, AppError> {
    let mut out = BTreeMap::new();
    for (g, group) in groups(spec).into_iter().enumerate() {
        let run = match built.remove(&g) {
            Some(m) => m
                .into_inner()
                .unwrap_or_else(std::sync::PoisonError::into_inner),
            None => warm_up(scenario, spec, group)?,
        };
        out.insert(g, run);
    }
    Ok(out)
}

/// Records one push in every condition, the same factors in each: the first push
/// that fells the robot in the baseline condition but not in the headline condition
/// (else the first push that fells the baseline, else the first push), and plots
/// them side by side as `example.png`.
fn record_example(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    all: &[TrialSpec],
    results: &[TrialResult],
    warm: &BTreeMap<usize, Run>,
    out_dir: &Path,
) -> Result<(), AppError> {
    let base = spec.baseline_index();
    let headline = spec.headline_index();
    let by_index: BTreeMap<usize, &TrialResult> = results.iter().map(|r| (r.trial, r)).collect();
    let same_factors = |a: &TrialSpec, b: &TrialSpec| {
        a.speed == b.speed && a.disturbance == b.disturbance && a.repetition == b.repetition
    };
    let twin =
        |t: &TrialSpec, c: usize| all.iter().find(|u| u.condition == c && same_factors(u, t));
    let fell = |t: Option<&TrialSpec>| {
        t.and_then(|t| by_index.get(&t.index))
            .is_some_and(|r| r.fell)
    };
    let pushes: Vec<&TrialSpec> = all
        .iter()
        .filter(|t| {
            t.condition == base && matches!(t.disturbance, trial::TrialDisturbance::Push { .. })
        })
        .collect();
    let chosen = pushes
        .iter()
        .find(|t| fell(Some(t)) && !fell(twin(t, headline)))
        .or_else(|| pushes.iter().find(|t| fell(Some(t))))
        .or_else(|| pushes.first());
    let Some(chosen) = chosen else {
        return Ok(());
    };
    let mut loaded = Vec::new();
    for (c, cond) in spec.conditions.iter().enumerate() {
        let Some(t) = twin(chosen, c) else { continue };
        let Some(w) = warm.get(&t.group) else {
            continue;
        };
        let record = if scenario.outputs.mcap {
            trial::Record::SignalsAndScene
        } else {
            trial::Record::Signals
        };
        let (r, recording) = trial::run_trial_recorded(w, scenario, spec, t, record);
        let Some(trial::TrialRecording { series, scene }) = recording else {
            continue;
        };
        let dir = out_dir.join("example").join(format!("{c}"));
        let mut single = scenario.clone();
        single.name = cond.name.clone();
        single.seed = r.seed;
        single.outputs.plot = false;
        single.outputs.summary = false;
        crate::single_run::write_outputs(
            &single,
            &upright_core::RunSummary::default(),
            &series,
            scene.as_ref(),
            &dir,
        )?;
        crate::output_files::write_json(&dir.join("trial.json"), &r)?;
        let pushes = r
            .push_after_s
            .map(|p| vec![series.values.first().copied().unwrap_or(0.0) + p])
            .unwrap_or_default();
        // Impulses of a range carry float noise (0.15000000000000002): three decimals.
        let impulse = format!("{:.3}", r.impulse_ns);
        let impulse = impulse.trim_end_matches('0').trim_end_matches('.');
        loaded.push(crate::plot::run_plot::LoadedRun {
            title: format!(
                "{}: {} ({} {impulse} N·s, {})",
                cond.name,
                if r.fell { "fell" } else { "stayed up" },
                r.point,
                r.support_phase.replace('_', " "),
            ),
            series,
            pushes,
        });
    }
    let runs: Vec<_> = loaded.iter().map(|l| l.as_plot()).collect();
    crate::plot::run_plot::plot_runs(&runs, &out_dir.join("example.png"))
}
