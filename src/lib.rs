//! # upright
//!
//! The command-line program and experiment runner of upright. The binary `upright`
//! is a thin layer over this library, so integration tests can call the same code.

pub mod attitude_quality;
pub mod error;
pub mod experiment;
pub mod fnv;
pub mod learn;
pub mod mcap_out;
pub mod output_files;
pub mod plot;
pub mod replay;
pub mod shard;
pub mod single_run;

use upright_core::{Registry, RegistryError, Scenario, ScenarioError};

pub use error::AppError;

// The plugin crates register with `inventory`; they must be linked to be collected.
use upright_plugins as _;
use upright_robots as _;

/// The built-in default scenario (`scenarios/demo.ron`), used when `upright` runs
/// without arguments.
pub const DEFAULT_SCENARIO: &str = include_str!("../scenarios/demo.ron");
/// Path the built-in scenario is reported under.
pub const DEFAULT_SCENARIO_PATH: &str = "scenarios/demo.ron";

/// The registry of every plugin linked into upright (core, plugins, robots and
/// whatever else the binary links).
///
/// # Errors
/// If two plugins share a name.
pub fn registry() -> Result<&'static Registry, RegistryError> {
    Registry::global()
}

/// Loads a scenario file; `None` gives the built-in default scenario.
///
/// # Errors
/// A located [`ScenarioError`].
pub fn load_scenario(path: Option<&std::path::Path>) -> Result<Scenario, ScenarioError> {
    match path {
        Some(p) => Scenario::from_file(p),
        None => Scenario::from_str_at(
            DEFAULT_SCENARIO,
            std::path::Path::new(DEFAULT_SCENARIO_PATH),
        ),
    }
}

/// For programs that register their own plugins (see `examples/`): if the command
/// line names a scenario file, runs it — a single run or an experiment (`--quick`
/// honoured) — prints its summary and returns true; otherwise returns false.
///
/// # Errors
/// As `upright run`.
pub fn run_scenario_from_args() -> Result<bool, AppError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.iter().find(|a| !a.starts_with("--")) else {
        return Ok(false);
    };
    let s = Scenario::from_file(std::path::Path::new(path))?;
    if s.experiment.is_some() {
        let o = experiment::run_experiment(
            &s,
            &experiment::ExperimentOptions {
                quick: args.iter().any(|a| a == "--quick"),
                progress: true,
                ..Default::default()
            },
        )?;
        let text = format!("{}\n", experiment::report::format_experiment(&o));
        write_stdout(&text)?;
    } else {
        let o = single_run::run_single(&s, &single_run::RunOptions::default())?;
        let text = format!(
            "{}  wrote {}\n",
            single_run::format_summary(&o.summary),
            o.out_dir.display()
        );
        write_stdout(&text)?;
    }
    Ok(true)
}

/// Writes `text` to standard output and flushes it; a closed or full stdout is
/// [`AppError::Stdout`], not a panic (the command line prints through this only).
pub fn write_stdout(text: &str) -> Result<(), AppError> {
    use std::io::Write as _;
    let mut o = std::io::stdout().lock();
    o.write_all(text.as_bytes())
        .and_then(|()| o.flush())
        .map_err(AppError::Stdout)
}
