//! `upright`: instability detection and fall-avoiding reflexes for walking humanoids.
//!
//! Run `upright --help` for the verbs. Without a verb, `upright` runs the built-in
//! default scenario.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use upright::error::AppError;
use upright::experiment::report::format_experiment;
use upright::experiment::{ExperimentOptions, merge, run_experiment};
use upright::single_run::{RunOptions, format_summary, run_single};
use upright::{load_scenario, registry};
use upright_core::{PluginKind, Run};

#[derive(Parser)]
#[command(
    name = "upright",
    version,
    about = "Instability detection and fall-avoiding reflexes for walking humanoids"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// List every registered plugin by kind, with a one-line description.
    List {
        /// Also print each plugin's default config (RON).
        #[arg(long)]
        configs: bool,
    },
    /// Validate scenario files: parse them and build every plugin. Exit status 1 if
    /// any file has an error.
    Check {
        /// Scenario files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Run a scenario: print a summary and write signals.csv, summary.json and
    /// run.png into the output directory.
    Run(RunArgs),
    /// Replay a ROS 2 bag (MCAP) recorded on a real robot through a scenario's
    /// sensors and indicators: print a summary and write signals.csv, summary.json,
    /// run.png and run.mcap (the detections on the recording, for Foxglove).
    Replay {
        /// The bag, one .mcap file (`ros2 bag record -s mcap`).
        bag: PathBuf,
        /// Scenario whose sensors and indicators run (default: the built-in
        /// scenarios/replay.ron); a `ros2_bag` robot in it gives the topic and field
        /// mapping, its path replaced by BAG.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Output directory (default out/replay_<bag name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replay only the first this many seconds (default: the whole bag).
        #[arg(long)]
        duration: Option<f64>,
        /// Do not write run.mcap.
        #[arg(long)]
        no_mcap: bool,
    },
    /// Learn an attitude model: walk the gait test sequence and write the model file.
    Learn {
        /// Learning scenario (default: the robot's built-in one, scenarios/learn_jupp.ron
        /// or, with --robot op3, scenarios/learn_op3.ron).
        scenario: Option<PathBuf>,
        /// Robot plugin to learn on (default: the scenario's, jupp).
        #[arg(long)]
        robot: Option<String>,
        /// Output model file (default out/<scenario name>/attitude_model.ron).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed overriding the scenario's.
        #[arg(long)]
        seed: Option<u64>,
        /// Length of the gait test sequence, s (default: the scenario's, 1200).
        #[arg(long)]
        duration: Option<f64>,
    },
    /// Join the shard directories of one experiment and write its outputs.
    Merge {
        /// The experiment's scenario file.
        scenario: PathBuf,
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory for the merged results.
        #[arg(long)]
        out: PathBuf,
        /// The shards were run with --quick.
        #[arg(long)]
        quick: bool,
        /// The seed the shards were run with (`--seed` of `upright run`), if not the
        /// scenario's.
        #[arg(long)]
        seed: Option<u64>,
        /// The robot type the shards were run with (`--robot` of `upright run`).
        #[arg(long)]
        robot: Option<String>,
    },
    /// Plots.
    Plot {
        #[command(subcommand)]
        what: PlotCommand,
    },
}

#[derive(Subcommand)]
enum PlotCommand {
    /// The attitude model (the paper's Fig. 3: data of several gait cycles and the
    /// model mean ± std per sensor) and the lateral tilt without and with symmetry
    /// elimination (Fig. 4), from walking the robot at a speed.
    Model {
        /// Gait speed `vx,vy,vθ`, normalised (default 0.5,0,0).
        #[arg(long, value_parser = parse_speed, default_value = "0.5,0,0", allow_hyphen_values = true)]
        speed: [f64; 3],
        /// Model file (default: the robot's shipped model).
        #[arg(long)]
        model: Option<PathBuf>,
        /// Robot plugin (default jupp).
        #[arg(long, default_value = "jupp")]
        robot: String,
        /// Output PNG (default out/model.png; the symmetry view goes to
        /// <stem>_symmetry.png).
        #[arg(long, default_value = "out/model.png")]
        out: PathBuf,
        /// Gait cycles of data drawn (default 6).
        #[arg(long, default_value_t = 6)]
        cycles: usize,
    },
    /// An experiment's plots (falls.png, forewarn.png, wall.png, overspeed.png),
    /// redrawn from the summary.json in its output directory, without running a
    /// trial.
    Experiment {
        /// The scenario the experiment was run from.
        scenario: PathBuf,
        /// Its output directory (with summary.json); the plots are written there.
        dir: PathBuf,
        /// The experiment was run with --quick.
        #[arg(long)]
        quick: bool,
    },
    /// Time series of recorded runs (tilt, τ per indicator, reflex activations),
    /// side by side.
    Run {
        /// Run output directories (each with signals.csv and summary.json).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output PNG (default: run.png in the first directory).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Exit status when standard output cannot be written (74, `EX_IOERR`).
const STDOUT_FAILED: u8 = 74;

/// `println!` through [`upright::write_stdout`]: returns `AppError::Stdout` from the
/// enclosing function instead of panicking when standard output is closed or full.
macro_rules! outln {
    ($($arg:tt)*) => {
        upright::write_stdout(&format!("{}\n", format_args!($($arg)*)))?
    };
}

/// `print!` through [`upright::write_stdout`] (see [`outln`]).
macro_rules! out {
    ($($arg:tt)*) => {
        upright::write_stdout(&format!($($arg)*))?
    };
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => cmd_run(RunArgs::default()),
        Some(Command::List { configs }) => cmd_list(configs),
        Some(Command::Check { files }) => cmd_check(&files),
        Some(Command::Run(args)) => cmd_run(args),
        Some(Command::Replay {
            bag,
            scenario,
            out,
            duration,
            no_mcap,
        }) => cmd_replay(&bag, scenario, out, duration, no_mcap),
        Some(Command::Learn {
            scenario,
            robot,
            out,
            seed,
            duration,
        }) => cmd_learn(scenario, robot, out, seed, duration),
        Some(Command::Merge {
            scenario,
            dirs,
            out,
            quick,
            seed,
            robot,
        }) => cmd_merge(&scenario, &dirs, &out, quick, seed, robot.as_deref()),
        Some(Command::Plot { what }) => match what {
            PlotCommand::Run { dirs, out } => cmd_plot_run(&dirs, out),
            PlotCommand::Experiment {
                scenario,
                dir,
                quick,
            } => cmd_plot_experiment(&scenario, &dir, quick),
            PlotCommand::Model {
                speed,
                model,
                robot,
                out,
                cycles,
            } => {
                let opts = upright::plot::model_plot::ModelPlotOptions {
                    speed,
                    model,
                    robot,
                    out,
                    cycles,
                    seed: 1,
                };
                upright::plot::model_plot::plot_model(&opts).and_then(|(a, b)| {
                    outln!("wrote {} and {}", a.display(), b.display());
                    Ok(ExitCode::SUCCESS)
                })
            }
        },
    };
    match result {
        Ok(code) => code,
        // A reader that went away (`upright list | head`) ends the command quietly.
        Err(AppError::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            ExitCode::from(STDOUT_FAILED)
        }
        Err(e @ AppError::Stdout(_)) => {
            eprintln!("error: {e}");
            ExitCode::from(STDOUT_FAILED)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn cmd_list(configs: bool) -> Result<ExitCode, AppError> {
    let reg = registry()?;
    for kind in PluginKind::ALL {
        outln!("{kind} plugins:");
        for e in reg.entries().iter().filter(|e| e.kind == kind) {
            let oracle = if e.oracle {
                " [oracle: reads ground truth]"
            } else {
                ""
            };
            outln!("  {:<22} {}{oracle}", e.name, e.description);
            if configs {
                for line in (e.default_config)().lines() {
                    outln!("      {line}");
                }
            }
        }
    }
    outln!("shipped robots (robot type, standing height, mass, joints, model key):");
    for (name, preset) in upright_robots::jupp_plugin::PRESETS {
        match upright_robots::robot_summary::summarize(preset) {
            Ok(s) => {
                let j = s.joints;
                outln!(
                    "  {name:<22} {:.2} m, {:.2} kg, {} joints ({} leg, {} arm, {} trunk, {} held), model key {}",
                    s.height_m,
                    s.mass_kg,
                    j.total(),
                    j.leg,
                    j.arm,
                    j.trunk,
                    j.held,
                    s.model_key
                );
            }
            Err(e) => outln!("  {name:<22} does not build: {e}"),
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn cmd_check(files: &[PathBuf]) -> Result<ExitCode, AppError> {
    let reg = registry()?;
    let mut failed = 0;
    for f in files {
        let result = load_scenario(Some(f))
            .map_err(AppError::from)
            .and_then(|s| {
                Run::from_scenario(&s, reg)
                    .map(|_| ())
                    .map_err(AppError::from)?;
                upright::experiment::check_experiment(&s)
            });
        match result {
            Ok(()) => outln!("ok: {}", f.display()),
            Err(e) => {
                failed += 1;
                eprintln!("error: {e}");
            }
        }
    }
    if failed > 0 {
        eprintln!("{failed} of {} scenario file(s) have errors", files.len());
        Ok(ExitCode::from(1))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}

fn parse_speed(s: &str) -> Result<[f64; 3], String> {
    let v = upright_core::command::parse_gait_target(s)?;
    if v.iter().all(|x| x.abs() <= 1.0) {
        Ok(v)
    } else {
        Err("each component must lie in [-1, 1]".into())
    }
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (k, n) = s.split_once('/').ok_or("expected K/N, e.g. 2/8")?;
    let k: usize = k
        .trim()
        .parse()
        .map_err(|_| format!("bad shard number {k:?}"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| format!("bad shard count {n:?}"))?;
    if n == 0 || k == 0 || k > n {
        return Err(format!("need 1 ≤ K ≤ N, got {k}/{n}"));
    }
    Ok((k, n))
}

/// The arguments of `upright run`.
#[derive(Args, Default)]
struct RunArgs {
    /// Scenario file (default: the built-in demo scenario).
    scenario: Option<PathBuf>,
    /// Output directory (default out/<scenario name>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed overriding the scenario's.
    #[arg(long)]
    seed: Option<u64>,
    /// Experiments: run the small version (for CI and trying it out).
    #[arg(long)]
    quick: bool,
    /// Experiments: worker threads (default, and 0: all cores; more than the cores
    /// are capped to them).
    #[arg(long)]
    threads: Option<usize>,
    /// Experiments: run only shard K of N (e.g. 2/8); join with `upright merge`.
    /// Without it, a Slurm array task runs its own shard (from
    /// SLURM_ARRAY_TASK_ID and the array's size), and so does a Kubernetes
    /// indexed job's pod with --shards (from JOB_COMPLETION_INDEX).
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Experiments: the number of shards, the shard number coming from the batch
    /// scheduler's environment (SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX).
    #[arg(long)]
    shards: Option<usize>,
    /// Experiments: no shortcuts, for measuring what they save: every trial walks
    /// its own warm-up instead of branching from a shared warm state, and runs its
    /// whole duration instead of ending once the robot is stable again.
    #[arg(long)]
    no_shortcuts: bool,
    /// Robot type replacing the scenario's (e.g. op3), with its default config;
    /// the default output directory becomes out/<scenario name>_<robot>/.
    #[arg(long)]
    robot: Option<String>,
    /// Also write the run as run.mcap, for Foxglove and Lichtblick (experiments:
    /// each condition's example trial); the same as `outputs: (mcap: true)`.
    #[arg(long)]
    mcap: bool,
}

fn cmd_run(args: RunArgs) -> Result<ExitCode, AppError> {
    let RunArgs {
        scenario,
        out,
        seed,
        quick,
        threads,
        shard,
        shards,
        no_shortcuts,
        robot,
        mcap,
    } = args;
    let mut s = load_scenario(scenario.as_deref())?;
    if let Some(r) = &robot {
        s.replace_robot(r);
    }
    if mcap {
        s.outputs.mcap = true;
    }
    if s.experiment.is_some() {
        let shard = upright::shard::resolve(shard, shards, |k| std::env::var(k).ok())
            .map_err(AppError::Message)?;
        if shard.count > 1 {
            eprintln!("{}: {shard}", s.name);
        }
        let opts = ExperimentOptions {
            out_dir: out,
            quick,
            threads,
            shard: (shard.index, shard.count),
            seed,
            progress: true,
            no_shortcuts,
        };
        let o = run_experiment(&s, &opts)?;
        outln!("{}", format_experiment(&o));
        return Ok(ExitCode::SUCCESS);
    }
    let opts = RunOptions {
        out_dir: out,
        seed,
        progress: true,
    };
    let result = run_single(&s, &opts)?;
    out!("{}", format_summary(&result.summary));
    outln!("  wrote {}", result.out_dir.display());
    Ok(ExitCode::SUCCESS)
}

fn cmd_replay(
    bag: &Path,
    scenario: Option<PathBuf>,
    out: Option<PathBuf>,
    duration: Option<f64>,
    no_mcap: bool,
) -> Result<ExitCode, AppError> {
    let opts = upright::replay::ReplayOptions { scenario, duration };
    let mut s = upright::replay::replay_scenario(bag, &opts)?;
    s.outputs.mcap = !no_mcap;
    let opts = RunOptions {
        out_dir: out,
        seed: None,
        progress: true,
    };
    let result = run_single(&s, &opts)?;
    out!("{}", format_summary(&result.summary));
    outln!("  wrote {}", result.out_dir.display());
    Ok(ExitCode::SUCCESS)
}

fn cmd_learn(
    scenario: Option<PathBuf>,
    robot: Option<String>,
    out: Option<PathBuf>,
    seed: Option<u64>,
    duration: Option<f64>,
) -> Result<ExitCode, AppError> {
    let s = upright::learn::load_learn_scenario(scenario.as_deref(), robot.as_deref())?;
    let opts = upright::learn::LearnOptions {
        robot,
        out,
        seed,
        sequence_s: duration,
        progress: true,
    };
    let o = upright::learn::learn(&s, &opts)?;
    let r = &o.report;
    outln!(
        "learned {} support models from {} of {} gait periods ({} mirrored) in {:.1} s simulated, {:.1} s wall; learner state {} kB",
        r.models.len(),
        r.periods_used,
        r.periods_seen,
        r.mirrored_periods,
        o.simulated_s,
        o.wall_s,
        o.learner_bytes / 1024
    );
    for (reason, n) in r.skipped.iter().filter(|(_, n)| *n > 0) {
        outln!("  skipped {n} period(s): {reason}");
    }
    let meta = &o.model.learning;
    if r.unsteady_periods > 0 {
        outln!(
            "  not learned {} clean period(s): speed not held for {} periods (tolerance {})",
            r.unsteady_periods,
            meta.steady_periods,
            meta.steady_tolerance
        );
    }
    if meta.cases_aligned {
        outln!(
            "  case alignment mirrored {} support model(s) into the common case",
            meta.realigned_models
        );
    }
    let low: Vec<_> = r.insufficient().collect();
    if !low.is_empty() {
        outln!(
            "  {} support model(s) got less than {} periods' weight:",
            low.len(),
            r.min_weight
        );
        for m in low {
            outln!(
                "    ({:+.2}, {:+.2}, {:+.2}): weight {:.1}, {} periods",
                m.speed[0],
                m.speed[1],
                m.speed[2],
                m.weight,
                m.periods
            );
        }
    }
    let size = std::fs::metadata(&o.path).map(|m| m.len()).unwrap_or(0);
    outln!("wrote {} ({} kB)", o.path.display(), size / 1024);
    Ok(ExitCode::SUCCESS)
}

fn cmd_merge(
    scenario: &std::path::Path,
    dirs: &[PathBuf],
    out: &std::path::Path,
    quick: bool,
    seed: Option<u64>,
    robot: Option<&str>,
) -> Result<ExitCode, AppError> {
    let mut s = load_scenario(Some(scenario))?;
    if let Some(seed) = seed {
        s.seed = seed;
    }
    if let Some(r) = robot {
        s.replace_robot(r);
    }
    let summary = merge(&s, dirs, out, quick)?;
    outln!(
        "merged {} trials of {} into {}",
        summary.trials,
        s.name,
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn cmd_plot_experiment(scenario: &Path, dir: &Path, quick: bool) -> Result<ExitCode, AppError> {
    let s = upright_core::Scenario::from_file(scenario)?;
    let spec = upright::experiment::experiment_of(&s, quick)?;
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|source| AppError::Io {
        path: path.clone(),
        source,
    })?;
    let summary: upright::experiment::summary::ExperimentSummary = serde_json::from_str(&text)
        .map_err(|e| AppError::BadData {
            path: path.clone(),
            message: format!("not an experiment summary: {e}"),
        })?;
    upright::experiment::plots::plot_experiment(&spec, &summary, dir)?;
    outln!(
        "wrote the plots of {} into {}",
        scenario.display(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn cmd_plot_run(dirs: &[PathBuf], out: Option<PathBuf>) -> Result<ExitCode, AppError> {
    let loaded = upright::plot::run_plot::load_run_dirs(dirs)?;
    let out = out.unwrap_or_else(|| dirs[0].join("run.png"));
    let runs: Vec<_> = loaded.iter().map(|l| l.as_plot()).collect();
    upright::plot::run_plot::plot_runs(&runs, &out)?;
    outln!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}
