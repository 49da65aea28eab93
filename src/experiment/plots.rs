//! PNG plots of experiments in the style of the paper's figures: fall probability
//! against impulse (Fig. 9), forewarn time against false-alarm rate (Fig. 8), falls
//! against wall angle (Fig. 10), and over-speed falls and smoothness.

use std::path::Path;

use plotters::prelude::*;

use super::spec::{ExperimentKind, ExperimentSpec};
use super::summary::{ExperimentSummary, OverspeedRow};
use crate::error::AppError;
use crate::plot::{FONT, PALETTE, draw_err, ensure_font};

/// A figure to draw: `None` and non-finite values (written as `null`) are not.
fn f(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite())
}

/// Draws the plots of an experiment's summary into `out_dir`.
///
/// # Errors
/// If a file cannot be drawn.
pub fn plot_experiment(
    spec: &ExperimentSpec,
    summary: &ExperimentSummary,
    out_dir: &Path,
) -> Result<(), AppError> {
    ensure_font()?;
    match spec.kind {
        ExperimentKind::Falls | ExperimentKind::Matrix => {
            plot_falls(summary, &out_dir.join("falls.png"))
        }
        ExperimentKind::Forewarn => plot_forewarn(summary, &out_dir.join("forewarn.png")),
        ExperimentKind::Wall => plot_wall(spec, summary, &out_dir.join("wall.png")),
        ExperimentKind::Overspeed => plot_overspeed(spec, summary, &out_dir.join("overspeed.png")),
    }
}

fn plot_falls(summary: &ExperimentSummary, out: &Path) -> Result<(), AppError> {
    let Some(falls) = &summary.falls else {
        return Ok(());
    };
    let per = &falls.per_condition;
    // Per condition: its name, the fall probability and the relative performance
    // against the impulse (N·s).
    type Curve = Vec<(f64, f64)>;
    let mut series: Vec<(String, Curve, Curve)> = Vec::new();
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for name in &summary.conditions {
        let Some(levels) = per.get(name).map(|c| &c.levels) else {
            continue;
        };
        let pts: Vec<(f64, f64)> = levels
            .iter()
            .filter_map(|l| Some((f(Some(l.impulse_ns))?, f(l.tally.fall_probability)?)))
            .collect();
        let rel: Vec<(f64, f64)> = levels
            .iter()
            .filter_map(|l| Some((f(Some(l.impulse_ns))?, f(l.relative_performance)?)))
            .collect();
        for p in &pts {
            xmin = xmin.min(p.0);
            xmax = xmax.max(p.0);
        }
        series.push((name.to_string(), pts, rel));
    }
    if !xmin.is_finite() {
        return Ok(());
    }
    if xmax <= xmin {
        xmax = xmin + 1.0;
    }
    let root = BitMapBackend::new(out, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Fall probability against push impulse", (FONT, 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(xmin..xmax, 0.0..1.02)
        .map_err(draw_err(out))?;
    chart
        .configure_mesh()
        .x_desc("impulse [N·s]")
        .y_desc("fall probability / relative performance (dotted)")
        .label_style((FONT, 15))
        .draw()
        .map_err(draw_err(out))?;
    let headline = falls.headline_condition.as_str();
    for (i, (name, pts, rel)) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(3)))
            .map_err(draw_err(out))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(3)));
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
            .map_err(draw_err(out))?;
        if name == headline {
            chart
                .draw_series(
                    rel.iter()
                        .map(|&p| Circle::new(p, 2, color.mix(0.6).filled())),
                )
                .map_err(draw_err(out))?;
        }
    }
    if let Some(wp) = f(falls.working_point_impulse_ns) {
        chart
            .draw_series(DashedLineSeries::new(
                [(wp, 0.0), (wp, 1.0)],
                8,
                6,
                BLACK.stroke_width(1),
            ))
            .map_err(draw_err(out))?;
        chart
            .draw_series(DashedLineSeries::new(
                [(xmin, 0.1), (xmax, 0.1)],
                8,
                6,
                BLACK.stroke_width(1),
            ))
            .map_err(draw_err(out))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(draw_err(out))?;
    root.present().map_err(draw_err(out))?;
    Ok(())
}

/// Floor of the forewarn plot's false-alarm axis, %: below one alarm in the 25,000
/// undisturbed ticks of `forewarn.ron`'s five minutes (0.004%), where a rate of zero
/// is drawn.
const ZERO_RATE_PCT: f64 = 0.001;

fn plot_forewarn(summary: &ExperimentSummary, out: &Path) -> Result<(), AppError> {
    let Some(curves) = &summary.curves else {
        return Ok(());
    };
    let mut series = Vec::new();
    let (mut xmax, mut ymax) = (0.1f64, 0.01f64);
    for (name, pts) in curves {
        let pts: Vec<(f64, f64)> = pts
            .iter()
            .filter_map(|p| Some((f(p.forewarn_s)?, 100.0 * f(p.false_alarm_rate)?)))
            .collect();
        for p in &pts {
            xmax = xmax.max(p.0);
            ymax = ymax.max(p.1);
        }
        series.push((name.clone(), pts));
    }
    // False alarms on a log axis, where the low-false-alarm settings are told
    // apart; a rate of zero is drawn at the axis floor as a hollow circle.
    let root = BitMapBackend::new(out, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Forewarn time against false alarm rate", (FONT, 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            0.0..xmax * 1.1,
            (ZERO_RATE_PCT..(ymax * 2.0).max(ZERO_RATE_PCT * 10.0)).log_scale(),
        )
        .map_err(draw_err(out))?;
    chart
        .configure_mesh()
        .x_desc("mean forewarn time [s]")
        .y_desc(format!(
            "false alarm rate [%] (log; hollow: none, drawn at {ZERO_RATE_PCT}%)"
        ))
        .y_label_formatter(&|y| format!("{y}"))
        .label_style((FONT, 15))
        .draw()
        .map_err(draw_err(out))?;
    for (i, (name, pts)) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = |p: &(f64, f64)| {
            if p.1 > 0.0 {
                Circle::new(*p, 5, color.filled())
            } else {
                Circle::new((p.0, ZERO_RATE_PCT), 5, color.stroke_width(2))
            }
        };
        chart
            .draw_series(pts.iter().map(style))
            .map_err(draw_err(out))?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font((FONT, 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(draw_err(out))?;
    root.present().map_err(draw_err(out))?;
    Ok(())
}

fn plot_wall(
    spec: &ExperimentSpec,
    summary: &ExperimentSummary,
    out: &Path,
) -> Result<(), AppError> {
    let x_desc = "wall angle [deg]";
    let rows = summary.wall.as_deref().unwrap_or_default();
    let xs: Vec<f64> = rows.iter().filter_map(|r| f(Some(r.angle_deg))).collect();
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !xmin.is_finite() {
        return Ok(());
    }
    let xmax = if xmax > xmin { xmax } else { xmin + 1.0 };
    let root = BitMapBackend::new(out, (600 * spec.speeds.len() as u32, 550)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    for (si, area) in root.split_evenly((1, spec.speeds.len())).iter().enumerate() {
        let v = spec.speeds[si];
        let mut chart = ChartBuilder::on(area)
            .caption(format!("speed ({}, {}, {})", v[0], v[1], v[2]), (FONT, 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(xmin..xmax, 0.0..1.02)
            .map_err(draw_err(out))?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("fall probability")
            .label_style((FONT, 14))
            .draw()
            .map_err(draw_err(out))?;
        for (ci, cond) in spec.conditions.iter().enumerate() {
            let color = PALETTE[ci % PALETTE.len()];
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.condition == cond.name && r.speed == v)
                .filter_map(|r| Some((f(Some(r.angle_deg))?, f(r.tally.fall_probability)?)))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(3)))
                .map_err(draw_err(out))?
                .label(cond.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(3))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(draw_err(out))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font((FONT, 14))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err(out))?;
    }
    root.present().map_err(draw_err(out))?;
    Ok(())
}

fn plot_overspeed(
    spec: &ExperimentSpec,
    summary: &ExperimentSummary,
    out: &Path,
) -> Result<(), AppError> {
    let rows = summary.overspeed.as_deref().unwrap_or_default();
    if rows.is_empty() {
        return Ok(());
    }
    let root = BitMapBackend::new(out, (1200, 550)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    let panels = root.split_evenly((1, 2));
    let speed_of = |r: &OverspeedRow| f(Some(r.speed[0]));
    let xs: Vec<f64> = rows.iter().filter_map(&speed_of).collect();
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let xmax = if xmax > xmin { xmax } else { xmin + 0.1 };
    type Field = fn(&OverspeedRow) -> Option<f64>;
    let panels_of: [(Field, &str); 2] = [
        (|r| r.tally.fall_probability, "fall probability"),
        (|r| r.rms_trunk_rate_deg_s, "RMS trunk rate [deg/s]"),
    ];
    for (pi, (field, y_desc)) in panels_of.iter().enumerate() {
        let ymax = rows
            .iter()
            .filter_map(|r| f(field(r)))
            .fold(0.0f64, f64::max)
            .max(1.0);
        let mut chart = ChartBuilder::on(&panels[pi])
            .caption(
                if pi == 0 {
                    "falls"
                } else {
                    "smoothness (lower is smoother)"
                },
                (FONT, 20),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(xmin..xmax, 0.0..ymax * 1.05)
            .map_err(draw_err(out))?;
        chart
            .configure_mesh()
            .x_desc("forward speed command v_x")
            .y_desc(*y_desc)
            .label_style((FONT, 14))
            .draw()
            .map_err(draw_err(out))?;
        for (ci, cond) in spec.conditions.iter().enumerate() {
            let color = PALETTE[ci % PALETTE.len()];
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.condition == cond.name)
                .filter_map(|r| Some((speed_of(r)?, f(field(r))?)))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(3)))
                .map_err(draw_err(out))?
                .label(cond.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font((FONT, 14))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err(out))?;
    }
    root.present().map_err(draw_err(out))?;
    Ok(())
}
