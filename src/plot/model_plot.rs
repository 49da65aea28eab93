//! `upright plot model`: the paper's Fig. 3 — attitude data of several gait cycles
//! against the gait phase with the model's mean ± std, four panels (φ_l, φ̇_l, φ_s,
//! φ̇_s) — and a Fig. 4-style view of the lateral tilt over 40 steps without and with
//! symmetry elimination.
//!
//! The data come from walking the robot at the requested speed through the same
//! attitude fusion the indicator uses; the model is the robot's shipped default or
//! a model file.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use upright_core::scenario::{CommandKey, PluginSpec};
use upright_core::{Run, Scenario};
use upright_plugins::AttitudeModel;
use upright_plugins::attitude_model::SENSOR_COUNT;
use upright_plugins::fourier_series::bin_centre;
use upright_plugins::gait_period::{PeriodLimits, PeriodTracker};
use upright_plugins::symmetry::{case_evidence, mirror_all};

use super::{FONT, PALETTE, draw_err, ensure_font};
use crate::error::AppError;

/// Options of `upright plot model`.
#[derive(Clone, Debug)]
pub struct ModelPlotOptions {
    /// Gait speed `[v_x, v_y, v_θ]`, normalised (default: the paper's Fig. 3 speed,
    /// forward 0.5).
    pub speed: [f64; 3],
    /// Model file (default: the robot's shipped model).
    pub model: Option<PathBuf>,
    /// Robot plugin (default "jupp").
    pub robot: String,
    /// Output PNG of the four panels; the symmetry view goes next to it as
    /// `<stem>_symmetry.png`.
    pub out: PathBuf,
    /// Gait cycles of data drawn in the four panels (default 6, as in the paper).
    pub cycles: usize,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl Default for ModelPlotOptions {
    fn default() -> Self {
        Self {
            speed: [0.5, 0.0, 0.0],
            model: None,
            robot: "jupp".into(),
            out: PathBuf::from("out/model.png"),
            cycles: 6,
            seed: 1,
        }
    }
}

const SENSOR_LABELS: [&str; SENSOR_COUNT] = [
    "lateral tilt φ_l [deg]",
    "lateral tilt rate φ̇_l [deg/s]",
    "sagittal tilt φ_s [deg]",
    "sagittal tilt rate φ̇_s [deg/s]",
];
const BINS: usize = 64;
/// Periods for the symmetry view (40 steps).
const SYMMETRY_PERIODS: usize = 20;

/// A period's samples (phase, values) and its resampled bins.
struct Period {
    samples: Vec<(f64, [f64; SENSOR_COUNT])>,
    bins: [Vec<f64>; SENSOR_COUNT],
}

/// Walks the robot at the speed and collects clean gait periods.
fn collect(opts: &ModelPlotOptions, periods: usize) -> Result<(Vec<Period>, String), AppError> {
    let mut s = Scenario::from_str_at(
        r#"Scenario(name: "plot_model", robot: (type: "jupp"),
            sensors: [(id: "fusion", type: "attitude_fusion")], duration: 600.0)"#,
        Path::new("plot_model.ron"),
    )?;
    s.robot = PluginSpec::inline("robot", &opts.robot, &opts.robot, "");
    s.seed = opts.seed;
    s.command = vec![
        CommandKey {
            t: 0.0,
            target: [0.0; 3],
        },
        CommandKey {
            t: 3.0,
            target: opts.speed,
        },
    ];
    let registry = crate::registry()?;
    let mut run = Run::from_scenario(&s, registry)?;
    let model_key = run.robot().info().model_key.clone();
    let dt = s.control_dt;
    let mut tracker = PeriodTracker::new(PeriodLimits::default(), BINS, dt);
    let mut out = Vec::new();
    let mut current: Vec<(f64, [f64; SENSOR_COUNT])> = Vec::new();
    // Let the gait ramp in and the fusion calibrate first.
    run.run_ticks((10.0 / dt) as u64);
    while out.len() < periods && run.step() {
        let obs = run.pipeline().observation();
        let Some(a) = obs.attitude else { continue };
        let values = a.as_array();
        let ev = tracker.push(&obs.raw.gait, Some(values));
        if ev.new_period {
            if ev.finished == Some(Ok(())) && !current.is_empty() {
                out.push(Period {
                    samples: std::mem::take(&mut current),
                    bins: tracker.finished().bins.clone(),
                });
            }
            current.clear();
        }
        current.push((obs.raw.gait.phase, values));
        if run.time() > 600.0 {
            break;
        }
    }
    if out.len() < periods {
        return Err(AppError::Message(format!(
            "only {} clean gait periods at speed {:?} (the robot fell or did not walk)",
            out.len(),
            opts.speed
        )));
    }
    Ok((out, model_key))
}

/// Draws both figures; returns their paths.
///
/// # Errors
/// Unknown robot, unreadable model, a robot that does not walk at the speed, or an
/// output file that cannot be written.
pub fn plot_model(opts: &ModelPlotOptions) -> Result<(PathBuf, PathBuf), AppError> {
    ensure_font()?;
    let periods = opts.cycles.max(SYMMETRY_PERIODS);
    let (data, model_key) = collect(opts, periods)?;
    let model = match &opts.model {
        Some(p) => {
            AttitudeModel::load(p, &model_key).map_err(|e| AppError::Message(e.to_string()))?
        }
        None => upright_plugins::default_model(&model_key)
            .map_err(|e| AppError::Message(e.to_string()))?,
    };
    let sm = model.at_speed(opts.speed);
    let mean_bins: [Vec<f64>; SENSOR_COUNT] = std::array::from_fn(|i| {
        (0..BINS)
            .map(|j| upright_plugins::fourier_series::eval(&sm.mean[i], bin_centre(j, BINS)))
            .collect()
    });
    let mirrored: Vec<bool> = data
        .iter()
        .map(|p| {
            case_evidence(&p.bins, &mean_bins)
                .p_s2
                .is_some_and(|x| x > 0.5)
        })
        .collect();

    if let Some(dir) = opts.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| AppError::Io {
            path: dir.to_path_buf(),
            source: e,
        })?;
    }
    // Fig. 3: the last `cycles` periods, each mapped to case s1, with the model.
    let out = &opts.out;
    let root = BitMapBackend::new(out, (1300, 950)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(out))?;
    let (title, body) = root.split_vertically(40);
    title
        .titled(
            &format!(
                "attitude model at speed ({}, {}, {}): {} gait cycles, model mean ± std",
                opts.speed[0], opts.speed[1], opts.speed[2], opts.cycles
            ),
            (FONT, 22),
        )
        .map_err(draw_err(out))?;
    let panels = body.split_evenly((2, 2));
    let last = &data[data.len() - opts.cycles..];
    let last_mirrored = &mirrored[data.len() - opts.cycles..];
    for i in 0..SENSOR_COUNT {
        let pts: Vec<(f64, f64)> = last
            .iter()
            .zip(last_mirrored)
            .flat_map(|(p, &m)| {
                p.samples.iter().map(move |&(th, v)| {
                    if m {
                        mirror_sample(i, th, v[i])
                    } else {
                        (th, v[i])
                    }
                })
            })
            .map(|(th, v)| (th, v.to_degrees()))
            .collect();
        let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
            (0..=200)
                .map(|k| {
                    let th = -PI + 2.0 * PI * k as f64 / 200.0;
                    (th, f(th).to_degrees())
                })
                .collect()
        };
        let mean = |th: f64| sm.eval(th)[i].mean;
        let std = |th: f64| sm.eval(th)[i].std.max(0.0);
        let lines = [
            (curve(&mean), PALETTE[1].mix(1.0), 3),
            (curve(&|th| mean(th) + std(th)), PALETTE[1].mix(0.7), 1),
            (curve(&|th| mean(th) - std(th)), PALETTE[1].mix(0.7), 1),
        ];
        draw_phase_panel(&panels[i], out, SENSOR_LABELS[i], &pts, &lines)?;
    }
    root.present().map_err(draw_err(out))?;

    // Fig. 4: lateral tilt over 40 steps, without and with symmetry elimination.
    let sym = symmetry_path(out);
    draw_symmetry(&sym, &data, &mirrored)?;
    Ok((out.clone(), sym))
}

/// Fig. 4: the lateral tilt of the last 40 steps, original and mapped to case s1.
fn draw_symmetry(sym: &Path, data: &[Period], mirrored: &[bool]) -> Result<(), AppError> {
    let root = BitMapBackend::new(sym, (1300, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err(sym))?;
    let halves = root.split_evenly((1, 2));
    let sym_data = &data[data.len() - SYMMETRY_PERIODS..];
    let sym_mirrored = &mirrored[data.len() - SYMMETRY_PERIODS..];
    for (h, eliminate) in [(0usize, false), (1, true)] {
        let mut bins: Vec<[Vec<f64>; SENSOR_COUNT]> =
            sym_data.iter().map(|p| p.bins.clone()).collect();
        if eliminate {
            let mut scratch = vec![0.0; BINS];
            for (b, &m) in bins.iter_mut().zip(sym_mirrored) {
                if m {
                    mirror_all(b, &mut scratch);
                }
            }
        }
        let pts: Vec<(f64, f64)> = bins
            .iter()
            .flat_map(|b| (0..BINS).map(move |j| (bin_centre(j, BINS), b[0][j].to_degrees())))
            .collect();
        let (mu, sd): (Vec<f64>, Vec<f64>) = (0..BINS)
            .map(|j| {
                let n = bins.len() as f64;
                let m = bins.iter().map(|b| b[0][j]).sum::<f64>() / n;
                let v =
                    bins.iter().map(|b| (b[0][j] - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
                (m, v.sqrt())
            })
            .unzip();
        let line = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            (0..BINS)
                .map(|j| (bin_centre(j, BINS), f(j).to_degrees()))
                .collect()
        };
        let mean_sd = sd.iter().sum::<f64>() / BINS as f64;
        let lines = [
            (line(&|j| mu[j]), PALETTE[1].mix(1.0), 3),
            (line(&|j| mu[j] + sd[j]), PALETTE[1].mix(0.7), 1),
            (line(&|j| mu[j] - sd[j]), PALETTE[1].mix(0.7), 1),
        ];
        let label = format!(
            "{} — mean std {:.2}° ({} of {} periods mirrored)",
            if eliminate {
                "with symmetry elimination"
            } else {
                "original"
            },
            mean_sd.to_degrees(),
            if eliminate {
                sym_mirrored.iter().filter(|&&m| m).count()
            } else {
                0
            },
            SYMMETRY_PERIODS
        );
        draw_phase_panel(&halves[h], sym, &label, &pts, &lines)?;
    }
    root.present().map_err(draw_err(sym))?;
    Ok(())
}

/// Where the symmetry view of `out` goes.
pub fn symmetry_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or("model".into(), |s| s.to_string_lossy().to_string());
    out.with_file_name(format!("{stem}_symmetry.png"))
}

/// A sample mapped to the other case: lateral `−s(Θ + π)`, sagittal `s(Θ + π)`.
fn mirror_sample(sensor: usize, theta: f64, v: f64) -> (f64, f64) {
    let th = (theta + 2.0 * PI).rem_euclid(2.0 * PI) - PI;
    let sign = if sensor < 2 { -1.0 } else { 1.0 };
    (th, sign * v)
}

/// A curve of a phase panel: its points (rad, value), colour and stroke width (px).
type Line = (Vec<(f64, f64)>, RGBAColor, u32);

fn draw_phase_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    out: &Path,
    caption: &str,
    points: &[(f64, f64)],
    lines: &[Line],
) -> Result<(), AppError> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(_, v) in points.iter().chain(lines.iter().flat_map(|l| l.0.iter())) {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-6);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, 17))
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(-PI..PI, (lo - pad)..(hi + pad))
        .map_err(draw_err(out))?;
    chart
        .configure_mesh()
        .x_desc("gait phase Θ [rad]")
        .label_style((FONT, 13))
        .draw()
        .map_err(draw_err(out))?;
    chart
        .draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, 2, PALETTE[0].mix(0.45).filled())),
        )
        .map_err(draw_err(out))?;
    for (pts, color, width) in lines {
        chart
            .draw_series(LineSeries::new(
                pts.iter().copied(),
                color.stroke_width(*width),
            ))
            .map_err(draw_err(out))?;
    }
    Ok(())
}
