//! `upright plot run`: time series of one or more recorded runs, side by side: trunk
//! tilt (true and estimated), τ of each indicator, reflex activations and the speed
//! scale, with push onsets marked.

use std::path::Path;

use plotters::prelude::*;
use upright_core::TimeSeries;

use super::{FONT, PALETTE, draw_err, ensure_font};
use crate::error::AppError;

/// One run to draw: a title and its recorded series.
pub struct RunToPlot<'a> {
    /// Title of the column (e.g. "no reflexes").
    pub title: String,
    /// The recorded series.
    pub series: &'a TimeSeries,
    /// Push onset times, s.
    pub pushes: Vec<f64>,
}

fn columns_with_suffix<'a>(ts: &'a TimeSeries, suffix: &str) -> Vec<&'a str> {
    ts.columns
        .iter()
        .filter(|c| c.ends_with(suffix) && !c.starts_with("raw.") && !c.starts_with("cmd."))
        .map(String::as_str)
        .collect()
}

/// Draws the runs as columns of three panels each into a PNG at `out`.
///
/// # Errors
/// If the file cannot be written or a series lacks the `t` column.
pub fn plot_runs(runs: &[RunToPlot<'_>], out: &Path) -> Result<(), AppError> {
    ensure_font()?;
    if runs.is_empty() {
        return Err(AppError::Message("no run to plot".into()));
    }
    let width = 900 * runs.len() as u32;
    let root = BitMapBackend::new(out, (width, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    let cols = root.split_evenly((1, runs.len()));
    for (run, area) in runs.iter().zip(cols) {
        let t = run
            .series
            .column("t")
            .ok_or_else(|| AppError::Message("recorded series has no `t` column".into()))?;
        // The recorded span: an experiment's trial starts where its warm-up ended.
        let t_min = t.first().copied().filter(|x| x.is_finite()).unwrap_or(0.0);
        let t_max = t
            .last()
            .copied()
            .filter(|x| x.is_finite())
            .unwrap_or(1.0)
            .max(t_min + 1e-3);
        let (title_area, body) = area.split_vertically(40);
        title_area
            .titled(&run.title, (FONT, 24))
            .map_err(draw_err(out))?;
        let panels = body.split_evenly((3, 1));

        // Panel 1: tilt.
        let mut lines: Vec<(String, Vec<f64>)> = Vec::new();
        for (name, label) in [
            ("truth.tilt", "true tilt"),
            ("truth.roll", "true roll"),
            ("truth.pitch", "true pitch"),
        ] {
            if let Some(v) = run.series.column(name) {
                lines.push((label.into(), v.iter().map(|x| x.to_degrees()).collect()));
            }
        }
        for c in columns_with_suffix(run.series, ".roll")
            .into_iter()
            .chain(columns_with_suffix(run.series, ".pitch"))
        {
            if c.starts_with("truth.") {
                continue;
            }
            if let Some(v) = run.series.column(c) {
                lines.push((
                    format!("est. {c}"),
                    v.iter().map(|x| x.to_degrees()).collect(),
                ));
            }
        }
        let (lo, hi) = bounds(&lines, -10.0, 10.0);
        draw_panel(
            &panels[0],
            out,
            "trunk attitude [deg]",
            &t,
            (t_min, t_max),
            lo,
            hi,
            &lines,
            &run.pushes,
        )?;

        // Panel 2: τ per indicator.
        let lines: Vec<(String, Vec<f64>)> = columns_with_suffix(run.series, ".tau")
            .into_iter()
            .filter_map(|c| {
                Some((
                    c.trim_end_matches(".tau").to_string(),
                    run.series.column(c)?,
                ))
            })
            .collect();
        draw_panel(
            &panels[1],
            out,
            "instability τ",
            &t,
            (t_min, t_max),
            0.0,
            1.05,
            &lines,
            &run.pushes,
        )?;

        // Panel 3: reflexes.
        let mut lines: Vec<(String, Vec<f64>)> = columns_with_suffix(run.series, ".activation")
            .into_iter()
            .filter_map(|c| Some((c.to_string(), run.series.column(c)?)))
            .collect();
        if let Some(v) = run.series.column("cmd.speed_scale") {
            lines.push(("speed scale".into(), v));
        }
        draw_panel(
            &panels[2],
            out,
            "reflex activation",
            &t,
            (t_min, t_max),
            0.0,
            1.05,
            &lines,
            &run.pushes,
        )?;
    }
    root.present().map_err(draw_err(out))?;
    Ok(())
}

fn bounds(lines: &[(String, Vec<f64>)], lo: f64, hi: f64) -> (f64, f64) {
    let mut a = lo;
    let mut b = hi;
    for (_, v) in lines {
        for &x in v {
            if x.is_finite() {
                a = a.min(x);
                b = b.max(x);
            }
        }
    }
    (a.max(-100.0), b.min(100.0))
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    out: &Path,
    y_label: &str,
    t: &[f64],
    (t_min, t_max): (f64, f64),
    lo: f64,
    hi: f64,
    lines: &[(String, Vec<f64>)],
    pushes: &[f64],
) -> Result<(), AppError> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(t_min..t_max, lo..hi)
        .map_err(draw_err(out))?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style((FONT, 14))
        .draw()
        .map_err(draw_err(out))?;
    for &p in pushes {
        chart
            .draw_series(LineSeries::new(
                [(p, lo), (p, hi)],
                BLACK.mix(0.4).stroke_width(2),
            ))
            .map_err(draw_err(out))?;
    }
    for (i, (label, v)) in lines.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                t.iter()
                    .zip(v)
                    .filter(|(_, y)| y.is_finite())
                    .map(|(&x, &y)| (x, y.clamp(lo, hi))),
                color.stroke_width(2),
            ))
            .map_err(draw_err(out))?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    if !lines.is_empty() {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font((FONT, 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err(out))?;
    }
    Ok(())
}

/// A run loaded from its output directory.
pub struct LoadedRun {
    /// Title (the scenario name and directory).
    pub title: String,
    /// Recorded signals.
    pub series: TimeSeries,
    /// Push onset times, s.
    pub pushes: Vec<f64>,
}

impl LoadedRun {
    /// The run as something to plot.
    pub fn as_plot(&self) -> RunToPlot<'_> {
        RunToPlot {
            title: self.title.clone(),
            series: &self.series,
            pushes: self.pushes.clone(),
        }
    }
}

/// Loads `signals.csv` and `summary.json` of each run directory.
///
/// # Errors
/// A missing or malformed file (a `signals.csv` without a `t` column too, see
/// [`TimeSeries::read_csv`]), named with its path.
pub fn load_run_dirs(dirs: &[std::path::PathBuf]) -> Result<Vec<LoadedRun>, AppError> {
    dirs.iter()
        .map(|d| {
            let csv_path = d.join("signals.csv");
            let text = std::fs::read_to_string(&csv_path).map_err(|e| AppError::Io {
                path: csv_path.clone(),
                source: e,
            })?;
            let series = TimeSeries::read_csv(&text).map_err(|m| AppError::BadData {
                path: csv_path.clone(),
                message: m,
            })?;
            let sum_path = d.join("summary.json");
            let (title, pushes) = match std::fs::read_to_string(&sum_path) {
                Ok(t) => {
                    let s: upright_core::RunSummary =
                        serde_json::from_str(&t).map_err(|e| AppError::BadData {
                            path: sum_path.clone(),
                            message: e.to_string(),
                        })?;
                    let fell = if s.fell { "fell" } else { "stayed up" };
                    (
                        format!("{} — {fell}", d.display()),
                        s.pushes.iter().map(|p| p.t_s).collect(),
                    )
                }
                Err(_) => (d.display().to_string(), Vec::new()),
            };
            Ok(LoadedRun {
                title,
                series,
                pushes,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_without_a_time_column_are_refused_naming_the_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let run = dir.path().join("run");
        std::fs::create_dir(&run).expect("mkdir");
        let csv = run.join("signals.csv");
        std::fs::write(&csv, "time,tilt.tau\n0.0,0.1\n0.012,0.2\n").expect("write");
        let e = load_run_dirs(std::slice::from_ref(&run))
            .err()
            .expect("no `t` column");
        assert!(matches!(e, AppError::BadData { .. }), "{e}");
        assert_eq!(
            e.to_string(),
            format!(
                "{}: row 1: no `t` column (the time, s) in the header: `time`, `tilt.tau`",
                csv.display()
            )
        );
        // With the column, the same series loads.
        std::fs::write(&csv, "t,tilt.tau\n0.0,0.1\n0.012,0.2\n").expect("write");
        let loaded = load_run_dirs(std::slice::from_ref(&run)).expect("loads");
        assert_eq!(loaded[0].series.rows(), 2);
    }
}
