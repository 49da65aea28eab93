//! Tidy CSV tables of an experiment: `trials.csv` (one row per trial, every factor a
//! column) and `detections.csv` (one row per trial and indicator).

use std::path::Path;

use super::summary::TableRow;
use super::trial::TrialResult;
use crate::error::AppError;
use crate::output_files::write_atomic;

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

/// Column names of `trials.csv`.
pub const TRIAL_COLUMNS: [&str; 33] = [
    "trial",
    "condition",
    "speed_x",
    "speed_y",
    "speed_theta",
    "disturbance",
    "point",
    "impulse_ns",
    "support_phase",
    "wall_angle_deg",
    "repetition",
    "seed",
    "valid",
    "invalid_reason",
    "fell",
    "fall_after_s",
    "push_after_s",
    "push_phase_rad",
    "max_tilt_deg",
    "rms_trunk_rate_deg_s",
    "mean_speed_m_s",
    "duration_s",
    "end",
    "fall_direction",
    "top_peak_force_n",
    "top_peak_impulse_ns",
    "trunk_peak_accel_m_s2",
    "first_touch_link",
    "first_touch_speed_m_s",
    "peak_joint_torque_nm",
    "peak_torque_joint",
    "peak_joint_speed_rad_s",
    "peak_speed_joint",
];

/// Writes `trials.csv`.
///
/// # Errors
/// I/O errors.
pub fn write_trials_csv(path: &Path, results: &[TrialResult]) -> Result<(), AppError> {
    write_atomic(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(TRIAL_COLUMNS)?;
        for r in results {
            let d = r.damage.as_ref();
            c.write_record([
                r.trial.to_string(),
                r.condition.clone(),
                r.speed[0].to_string(),
                r.speed[1].to_string(),
                r.speed[2].to_string(),
                r.disturbance.clone(),
                r.point.clone(),
                r.impulse_ns.to_string(),
                r.support_phase.clone(),
                r.wall_angle_deg.to_string(),
                r.repetition.to_string(),
                r.seed.to_string(),
                r.valid.to_string(),
                r.invalid_reason.clone().unwrap_or_default(),
                r.fell.to_string(),
                opt(r.fall_after_s),
                opt(r.push_after_s),
                opt(r.push_phase_rad),
                r.max_tilt_deg.to_string(),
                r.rms_trunk_rate_deg_s.to_string(),
                r.mean_speed_m_s.to_string(),
                r.duration_s.to_string(),
                r.end.clone(),
                r.fall_direction.map_or("", |f| f.name()).to_string(),
                opt(d.map(|d| d.top_peak_force_n)),
                opt(d.map(|d| d.top_peak_impulse_ns)),
                opt(d.map(|d| d.trunk_peak_accel_m_s2)),
                d.and_then(|d| d.first_touch_link.clone())
                    .unwrap_or_default(),
                opt(d.and_then(|d| d.first_touch_speed_m_s)),
                opt(d.and_then(|d| d.peak_joint_torque.as_ref().map(|p| p.value))),
                d.and_then(|d| d.peak_joint_torque.as_ref().map(|p| p.joint.clone()))
                    .unwrap_or_default(),
                opt(d.and_then(|d| d.peak_joint_speed.as_ref().map(|p| p.value))),
                d.and_then(|d| d.peak_joint_speed.as_ref().map(|p| p.joint.clone()))
                    .unwrap_or_default(),
            ])?;
        }
        c.flush()
    })
}

/// Writes `detections.csv`.
///
/// # Errors
/// I/O errors.
pub fn write_detections_csv(path: &Path, results: &[TrialResult]) -> Result<(), AppError> {
    write_atomic(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record([
            "trial",
            "condition",
            "disturbance",
            "point",
            "impulse_ns",
            "support_phase",
            "indicator",
            "delay_s",
            "forewarn_s",
            "undisturbed_ticks",
            "false_alarm_ticks",
            "max_tau",
            "fell",
        ])?;
        for r in results {
            for d in &r.detections {
                c.write_record([
                    r.trial.to_string(),
                    r.condition.clone(),
                    r.disturbance.clone(),
                    r.point.clone(),
                    r.impulse_ns.to_string(),
                    r.support_phase.clone(),
                    d.indicator.clone(),
                    opt(d.delay_s),
                    opt(d.forewarn_s),
                    d.undisturbed_ticks.to_string(),
                    d.false_alarm_ticks.to_string(),
                    d.max_tau.to_string(),
                    r.fell.to_string(),
                ])?;
            }
        }
        c.flush()
    })
}

/// Columns of `matrix.csv`, the comparison table (one row per condition, indicator
/// and kind of disturbance), in order; the same fields as `summary.json`'s `table`.
pub const MATRIX_COLUMNS: [&str; 10] = [
    "condition",
    "indicator",
    "disturbance",
    "trials",
    "falls",
    "fall_probability",
    "false_alarm_rate",
    "median_forewarn_s",
    "median_detection_latency_s",
    "detected_share",
];

/// Writes `matrix.csv` from the `table` rows of a summary; missing values are empty
/// cells.
///
/// # Errors
/// I/O errors.
pub fn write_matrix_csv(path: &Path, table: &[TableRow]) -> Result<(), AppError> {
    write_atomic(path, |w| {
        let mut c = csv::Writer::from_writer(w);
        c.write_record(MATRIX_COLUMNS)?;
        for row in table {
            // Numbers as JSON writes them (the shortest form that reads back exactly).
            let row = serde_json::to_value(row).unwrap_or_default();
            c.write_record(MATRIX_COLUMNS.iter().map(|k| match row.get(*k) {
                None | Some(serde_json::Value::Null) => String::new(),
                Some(serde_json::Value::String(s)) => s.clone(),
                Some(v) => v.to_string(),
            }))?;
        }
        c.flush()
    })
}
