//! `upright run` on a scenario without an experiment section: one run, recorded,
//! summarised, written to `signals.csv`, `summary.json` and `run.png`, and with
//! `outputs: (mcap: true)` to `run.mcap` ([`crate::mcap_out`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use upright_core::{Run, RunSummary, Scenario, SceneSeries, TimeSeries};

use crate::error::AppError;
use crate::output_files::{write_atomic, write_json};
use crate::plot::run_plot::{RunToPlot, plot_runs};

/// Options of one run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output directory (default `out/<scenario name>/`).
    pub out_dir: Option<PathBuf>,
    /// Seed overriding the scenario's.
    pub seed: Option<u64>,
    /// Show a progress bar on a terminal.
    pub progress: bool,
}

/// What a finished run produced.
pub struct RunOutput {
    /// The summary (also in `summary.json`).
    pub summary: RunSummary,
    /// The recorded signals (also in `signals.csv`).
    pub series: TimeSeries,
    /// Where the files went.
    pub out_dir: PathBuf,
}

/// The default output directory of a scenario.
pub fn default_out_dir(scenario: &Scenario) -> PathBuf {
    Path::new("out").join(&scenario.name)
}

/// Most memory a single run may record its signals in, bytes (4 GB: 8 bytes per
/// signal and tick; at Jupp's 12 ms tick and about 90 signals, some 18 hours).
pub const MAX_RECORDED_BYTES: f64 = 4e9;

/// Runs a scenario once and writes its outputs.
///
/// # Errors
/// Building the scenario's plugins, or writing the outputs.
pub fn run_single(scenario: &Scenario, opts: &RunOptions) -> Result<RunOutput, AppError> {
    let mut scenario = scenario.clone();
    if let Some(seed) = opts.seed {
        scenario.seed = seed;
    }
    let registry = crate::registry()?;
    let mut run = Run::from_scenario(&scenario, registry)?;
    // A replayed recording ends where its data does: no more ticks than that.
    let ticks = match run.robot().data_end_s() {
        Some(end) => scenario
            .ticks()
            .min((end / scenario.control_dt).floor() as u64),
        None => scenario.ticks(),
    };
    // The run records every signal of every tick in memory (for signals.csv, the
    // summary and the plot): refuse up front what would not fit.
    let width = TimeSeries::width_for(run.pipeline().layout().names().len());
    let bytes = (ticks as f64 + 1.0) * width as f64 * 8.0;
    if bytes > MAX_RECORDED_BYTES {
        return Err(AppError::Message(format!(
            "{}: duration = {} s at control_dt = {} s records {} ticks × {width} columns = \
             {:.1} GB in memory; at most {:.0} GB: shorten the duration",
            scenario.file.display(),
            scenario.duration,
            scenario.control_dt,
            ticks + 1,
            bytes / 1e9,
            MAX_RECORDED_BYTES / 1e9
        )));
    }
    run.record(ticks as usize + 1);
    if scenario.outputs.mcap {
        run.record_scene(ticks as usize + 1);
    }
    let bar = if opts.progress {
        let b = ProgressBar::new(ticks);
        b.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ticks, eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b.set_message(scenario.name.clone());
        b
    } else {
        ProgressBar::hidden()
    };
    while run.step() {
        if run.ticks() % 64 == 0 {
            bar.set_position(run.ticks());
        }
    }
    bar.finish_and_clear();
    let summary = run.summary();
    let series = run.take_series().unwrap_or_default();
    let scene = run.take_scene();
    let out_dir = opts
        .out_dir
        .clone()
        .unwrap_or_else(|| default_out_dir(&scenario));
    write_outputs(&scenario, &summary, &series, scene.as_ref(), &out_dir)?;
    Ok(RunOutput {
        summary,
        series,
        out_dir,
    })
}

/// Writes `signals.csv`, `summary.json`, `run.png` and `run.mcap` as the
/// scenario's outputs section asks (`run.mcap` with the 3D scene when `scene` is
/// given, else its signals alone).
///
/// # Errors
/// If a file cannot be written.
pub fn write_outputs(
    scenario: &Scenario,
    summary: &RunSummary,
    series: &TimeSeries,
    scene: Option<&SceneSeries>,
    out_dir: &Path,
) -> Result<(), AppError> {
    std::fs::create_dir_all(out_dir).map_err(|e| AppError::Io {
        path: out_dir.to_path_buf(),
        source: e,
    })?;
    if scenario.outputs.signals_csv {
        write_atomic(&out_dir.join("signals.csv"), |w| series.write_csv(w))?;
    }
    if scenario.outputs.summary {
        write_json(&out_dir.join("summary.json"), summary)?;
    }
    if scenario.outputs.plot {
        let png = out_dir.join("run.png");
        plot_runs(
            &[RunToPlot {
                title: scenario.name.clone(),
                series,
                pushes: summary.pushes.iter().map(|p| p.t_s).collect(),
            }],
            &png,
        )?;
    }
    if scenario.outputs.mcap {
        crate::mcap_out::write_run_mcap(
            &out_dir.join("run.mcap"),
            &crate::mcap_out::McapRun {
                scenario: &scenario.name,
                seed: scenario.seed,
                series,
                scene,
            },
        )?;
    }
    Ok(())
}

/// A human-readable summary for the terminal.
pub fn format_summary(s: &RunSummary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "scenario {} (seed {}): {:.2} s {}{}",
        s.scenario,
        s.seed,
        s.duration_s,
        if s.recording { "replayed" } else { "simulated" },
        if s.valid { "" } else { ", INVALID" }
    );
    if let Some(r) = &s.invalid_reason {
        let _ = writeln!(o, "  invalid: {r}");
    }
    match s.fall_time_s {
        Some(t) if s.recording => {
            let _ = writeln!(
                o,
                "  the recording's reference attitude tilts past the fall limit at t = {t:.2} s"
            );
        }
        None if s.recording => {
            let _ = writeln!(
                o,
                "  a replayed recording: falls are judged only on a reference attitude it \
                 carries, and alarms are counted on every tick after the settle time"
            );
        }
        Some(t) => {
            let _ = writeln!(
                o,
                "  fell at t = {t:.2} s (max tilt {:.1}°)",
                s.max_tilt_deg
            );
        }
        None => {
            let _ = writeln!(o, "  did not fall (max tilt {:.1}°)", s.max_tilt_deg);
        }
    }
    for p in &s.pushes {
        let _ = writeln!(
            o,
            "  push at t = {:.3} s: {} {:.3} N·s (gait phase {:+.2} rad)",
            p.t_s, p.point, p.impulse_ns, p.phase_rad
        );
    }
    for (id, i) in &s.indicators {
        let delays: Vec<String> = i
            .detection_delay_s
            .iter()
            .map(|d| d.map_or("missed".into(), |d| format!("{:.0} ms", d * 1e3)))
            .collect();
        if s.recording {
            let _ = writeln!(
                o,
                "  indicator {id}: τ ≥ 1 on {:.3}% of {} ticks; max τ {:.2}",
                100.0 * i.false_alarm_rate,
                i.undisturbed_ticks,
                i.max_tau
            );
            continue;
        }
        let _ = writeln!(
            o,
            "  indicator {id}: false alarms {:.3}% of {} undisturbed ticks; detection [{}]; forewarn {}; max τ {:.2}",
            100.0 * i.false_alarm_rate,
            i.undisturbed_ticks,
            delays.join(", "),
            i.forewarn_s
                .map_or("-".into(), |f| format!("{:.0} ms", f * 1e3)),
            i.max_tau
        );
    }
    for (id, r) in &s.reflexes {
        let _ = writeln!(
            o,
            "  reflex {id}: {} activation(s), active {:.1}% of the time, max {:.2}",
            r.activations,
            100.0 * r.active_share,
            r.max_activation
        );
    }
    for n in &s.source_notes {
        let _ = writeln!(o, "  source: {n}");
    }
    o
}
