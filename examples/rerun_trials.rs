//! Reruns chosen trials of an experiment with the current code and prints their
//! outcomes, to check a change against a committed run trial by trial without
//! rerunning the whole sweep (e.g. that ending trials when the robot is held standing
//! changes no outcome: rerun every committed fall that came later than the shortest
//! hold after its push).
//!
//!     cargo run --release --example rerun_trials -- SCENARIO TRIALS_FILE [THREADS [SIGNALS_DIR]]
//!
//! With SIGNALS_DIR, every chosen trial's signals are written to
//! `SIGNALS_DIR/trial_N.csv` (the columns of a single run's `signals.csv`), for
//! tracing why a trial fell.
//! TRIALS_FILE holds trial indices (as in `trials.csv`), one per line. Prints CSV:
//! `trial,fell,fall_after_s,end,duration_s`, in trial order. Every trial branches
//! from its group's warm state exactly as in `upright run`, so its outcome is the one
//! a full run would give.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Mutex;

use rayon::prelude::*;
use upright::experiment::{experiment_of, trial};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(scenario_path), Some(list)) = (args.get(1), args.get(2)) else {
        return Err("usage: rerun_trials SCENARIO TRIALS_FILE [THREADS]".into());
    };
    let threads: usize = match args.get(3) {
        Some(t) => t.parse().map_err(|e| format!("THREADS {t:?}: {e}"))?,
        None => 0,
    };
    let signals_dir = args.get(4).map(std::path::PathBuf::from);
    let scenario = upright::load_scenario(Some(Path::new(scenario_path)))?;
    let spec = experiment_of(&scenario, false)?;
    let text = std::fs::read_to_string(list).map_err(|e| format!("{list}: {e}"))?;
    let mut wanted = BTreeSet::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let i: usize = line
            .parse()
            .map_err(|e| format!("{list}:{}: {line:?}: {e}", n + 1))?;
        wanted.insert(i);
    }
    let all = trial::enumerate(&spec, scenario.seed);
    if let Some(&last) = wanted.iter().next_back()
        && last >= all.len()
    {
        return Err(format!(
            "{list}: trial {last}: the experiment has {} trials",
            all.len()
        )
        .into());
    }
    let chosen: Vec<&trial::TrialSpec> = all.iter().filter(|t| wanted.contains(&t.index)).collect();
    let groups = trial::groups(&spec);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let mut needed: Vec<usize> = chosen.iter().map(|t| t.group).collect();
    needed.sort_unstable();
    needed.dedup();
    // `Run` is `Send`, not `Sync`: each warm state behind a mutex, cloned per trial.
    let warm: std::collections::BTreeMap<usize, Mutex<upright_core::Run>> = pool.install(|| {
        needed
            .par_iter()
            .map(|&g| trial::warm_up(&scenario, &spec, groups[g]).map(|r| (g, Mutex::new(r))))
            .collect::<Result<_, _>>()
    })?;
    // Every chosen trial's group is in `warm`: `needed` holds all of them.
    let record = if signals_dir.is_some() {
        trial::Record::Signals
    } else {
        trial::Record::Nothing
    };
    let results: Vec<(trial::TrialResult, Option<trial::TrialRecording>)> = pool.install(|| {
        chosen
            .par_iter()
            .filter_map(|t| {
                let w = warm.get(&t.group)?.lock().ok()?.clone();
                Some(trial::run_trial_recorded(&w, &scenario, &spec, t, record))
            })
            .collect()
    });
    if results.len() != chosen.len() {
        return Err(format!(
            "{} of {} trials did not run",
            chosen.len() - results.len(),
            chosen.len()
        )
        .into());
    }
    if let Some(dir) = &signals_dir {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for (r, recording) in &results {
            let Some(recording) = recording else { continue };
            let path = dir.join(format!("trial_{}.csv", r.trial));
            let file =
                std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            recording
                .series
                .write_csv(std::io::BufWriter::new(file))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    println!("trial,fell,fall_after_s,end,duration_s");
    for (r, _) in results {
        println!(
            "{},{},{},{},{}",
            r.trial,
            r.fell,
            r.fall_after_s.map(|f| f.to_string()).unwrap_or_default(),
            r.end,
            r.duration_s
        );
    }
    Ok(())
}
