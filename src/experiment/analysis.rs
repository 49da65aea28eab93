//! The headline figures of an experiment (`summary.json`), computed from its trial
//! results. Invalid trials are counted and reported, never counted as falls or
//! non-falls.

use std::collections::BTreeMap;

use serde::Serialize;
use upright_core::Scenario;

use super::spec::{ExperimentKind, ExperimentSpec};
use super::summary::{
    ConditionFalls, DamageRow, ExperimentSummary, FallFigures, FallLevel, ForewarnPoint,
    OverspeedRow, SpeedFalls, TableRow, WallRow,
};
use super::trial::{TrialResult, sweep_variants};
use crate::error::AppError;

/// Fall counts of a set of trials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FallCount {
    /// Valid trials.
    pub n: usize,
    /// Of those, falls.
    pub falls: usize,
}

impl FallCount {
    /// Adds a trial (invalid trials are ignored).
    pub fn add(&mut self, r: &TrialResult) {
        if r.valid {
            self.n += 1;
            self.falls += usize::from(r.fell);
        }
    }

    /// Fall probability, or `None` without valid trials.
    pub fn probability(&self) -> Option<f64> {
        (self.n > 0).then(|| self.falls as f64 / self.n as f64)
    }
}

/// A share as a percentage with one decimal (`12.5%`), `–` for none or a non-finite
/// value: how the tables and the report print probabilities.
pub fn percent(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or("–".to_string(), |x| format!("{:.1}%", 100.0 * x))
}

/// The median of some values (`None` if empty).
pub fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    })
}

/// Impulse at which a fall-probability curve (sorted by impulse) first reaches
/// `level`, linearly interpolated between the two surrounding levels; `None` if it
/// never does, or if already the lowest impulse is above `level` (the crossing lies
/// below the measured range and is not extrapolated).
pub fn crossing(curve: &[(f64, f64)], level: f64) -> Option<f64> {
    if let Some(&(x0, p0)) = curve.first() {
        if p0 == level {
            return Some(x0);
        }
        if p0 > level {
            return None;
        }
    }
    curve.windows(2).find_map(|w| {
        let ((x0, p0), (x1, p1)) = (w[0], w[1]);
        (p0 < level && p1 >= level).then(|| x0 + (level - p0) / (p1 - p0) * (x1 - x0))
    })
}

/// A curve's value at `x`, linearly interpolated (clamped at the ends).
pub fn value_at(curve: &[(f64, f64)], x: f64) -> Option<f64> {
    let first = curve.first()?;
    if x <= first.0 {
        return Some(first.1);
    }
    for w in curve.windows(2) {
        let ((x0, p0), (x1, p1)) = (w[0], w[1]);
        if x <= x1 {
            let u = if x1 > x0 { (x - x0) / (x1 - x0) } else { 1.0 };
            return Some(p0 + u * (p1 - p0));
        }
    }
    curve.last().map(|l| l.1)
}

/// Per indicator and condition: false alarms, forewarn and detection latency.
#[derive(Clone, Debug, Default, Serialize)]
pub struct DetectionStats {
    /// Undisturbed ticks counted.
    pub undisturbed_ticks: u64,
    /// Alarms among them.
    pub false_alarm_ticks: u64,
    /// Their ratio; `None` without undisturbed walking to count (a set of wall
    /// trials has none: the robot walks into the wall from the start).
    pub false_alarm_rate: Option<f64>,
    /// Mean forewarn over trials whose tilt passed 25°, s; a missed or late alarm
    /// counts as 0.
    pub mean_forewarn_s: Option<f64>,
    /// Median forewarn over those trials (missed = 0), s.
    pub median_forewarn_s: Option<f64>,
    /// Share of those trials with an alarm before the tilt limit.
    pub warned_share: Option<f64>,
    /// Median push-to-alarm delay over pushed trials that raised an alarm, s.
    pub median_detection_delay_s: Option<f64>,
    /// Share of pushed trials with an alarm within the disturbed window.
    pub detected_share: Option<f64>,
    /// Trials whose tilt passed the forewarn limit.
    pub tilted_trials: usize,
}

/// Detection statistics of one indicator over a set of trials. False alarms pool the
/// undisturbed trials if there are any, otherwise the undisturbed ticks of the pushed
/// trials (the walking before the push); a wall trial has no undisturbed walking to
/// count.
pub fn detection_stats<'a>(
    results: impl Iterator<Item = &'a TrialResult> + Clone,
    indicator: &str,
) -> DetectionStats {
    let valid = results.filter(|r| r.valid);
    let has_undisturbed = valid.clone().any(|r| r.disturbance == "none");
    let mut s = DetectionStats::default();
    let mut forewarns = Vec::new();
    let mut delays = Vec::new();
    let (mut pushed, mut detected, mut warned) = (0usize, 0usize, 0usize);
    for r in valid {
        let Some(d) = r.detections.iter().find(|d| d.indicator == indicator) else {
            continue;
        };
        if r.disturbance == "none" || (!has_undisturbed && r.disturbance == "push") {
            s.undisturbed_ticks += d.undisturbed_ticks;
            s.false_alarm_ticks += d.false_alarm_ticks;
        }
        if r.disturbance == "push" {
            pushed += 1;
            if let Some(x) = d.delay_s {
                detected += 1;
                delays.push(x);
            }
        }
        if r.max_tilt_deg > 25.0 {
            s.tilted_trials += 1;
            let f = d.forewarn_s.unwrap_or(0.0).max(0.0);
            if f > 0.0 {
                warned += 1;
            }
            forewarns.push(f);
        }
    }
    s.false_alarm_rate =
        (s.undisturbed_ticks > 0).then(|| s.false_alarm_ticks as f64 / s.undisturbed_ticks as f64);
    if !forewarns.is_empty() {
        s.mean_forewarn_s = Some(forewarns.iter().sum::<f64>() / forewarns.len() as f64);
        s.warned_share = Some(warned as f64 / forewarns.len() as f64);
    }
    s.median_forewarn_s = median(&mut forewarns);
    s.median_detection_delay_s = median(&mut delays);
    if pushed > 0 {
        s.detected_share = Some(detected as f64 / pushed as f64);
    }
    s
}

fn by_condition<'a>(
    spec: &ExperimentSpec,
    results: &'a [TrialResult],
    c: usize,
) -> impl Iterator<Item = &'a TrialResult> + Clone {
    let name = spec.conditions[c].name.clone();
    results.iter().filter(move |r| r.condition == name)
}

fn indicator_ids(results: &[TrialResult], condition: &str) -> Vec<String> {
    let mut ids: Vec<String> = results
        .iter()
        .filter(|r| r.condition == condition)
        .flat_map(|r| r.detections.iter().map(|d| d.indicator.clone()))
        .collect();
    ids.sort();
    ids.dedup();
    ids
}

/// The comparison table: one row per condition, indicator and kind of disturbance
/// (`push`, `wall`); false alarms come from the undisturbed walking of the condition.
fn table(spec: &ExperimentSpec, results: &[TrialResult]) -> (Vec<TableRow>, String) {
    let mut rows = Vec::new();
    let mut md = String::from(
        "| condition | indicator | disturbance | trials | fall probability | false alarm rate | median forewarn [ms] | median detection latency [ms] |\n\
         | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    let mut kinds: Vec<String> = results
        .iter()
        .filter(|r| r.disturbance != "none")
        .map(|r| r.disturbance.clone())
        .collect();
    kinds.sort();
    kinds.dedup();
    if kinds.is_empty() {
        kinds.push("none".into());
    }
    for (c, cond) in spec.conditions.iter().enumerate() {
        for kind in &kinds {
            let of_kind = |r: &&TrialResult| r.disturbance == *kind;
            let mut fc = FallCount::default();
            for r in by_condition(spec, results, c).filter(of_kind) {
                fc.add(r);
            }
            for id in indicator_ids(results, &cond.name) {
                let d = detection_stats(
                    by_condition(spec, results, c)
                        .filter(|r| r.disturbance == "none" || r.disturbance == *kind),
                    &id,
                );
                let ms =
                    |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{:.0}", x * 1e3));
                md.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                    cond.name,
                    id,
                    kind,
                    fc.n,
                    percent(fc.probability()),
                    d.false_alarm_rate
                        .map_or("–".into(), |r| format!("{:.3}%", 100.0 * r)),
                    ms(d.median_forewarn_s),
                    ms(d.median_detection_delay_s)
                ));
                rows.push(TableRow {
                    condition: cond.name.clone(),
                    indicator: id.clone(),
                    disturbance: kind.clone(),
                    tally: fc.into(),
                    false_alarm_rate: d.false_alarm_rate,
                    median_forewarn_s: d.median_forewarn_s,
                    median_detection_latency_s: d.median_detection_delay_s,
                    detected_share: d.detected_share,
                });
            }
        }
    }
    (rows, md)
}

fn fall_curves(spec: &ExperimentSpec, results: &[TrialResult]) -> Vec<Vec<(f64, FallCount)>> {
    (0..spec.conditions.len())
        .map(|c| {
            let mut m: BTreeMap<u64, (f64, FallCount)> = BTreeMap::new();
            for r in by_condition(spec, results, c).filter(|r| r.disturbance == "push") {
                let key = (r.impulse_ns * 1e6).round() as u64;
                m.entry(key)
                    .or_insert((r.impulse_ns, FallCount::default()))
                    .1
                    .add(r);
            }
            m.into_values().collect()
        })
        .collect()
}

/// The headline figures of an experiment.
///
/// # Errors
/// If the sweep variants cannot be rebuilt from the spec.
pub fn summarise(
    scenario: &Scenario,
    spec: &ExperimentSpec,
    results: &[TrialResult],
) -> Result<ExperimentSummary, AppError> {
    let invalid: Vec<&TrialResult> = results.iter().filter(|r| !r.valid).collect();
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    for r in &invalid {
        *reasons
            .entry(r.invalid_reason.clone().unwrap_or_default())
            .or_default() += 1;
    }
    let (table_rows, markdown) = table(spec, results);
    let mut s = ExperimentSummary {
        scenario: scenario.name.clone(),
        kind: spec.kind,
        seed: scenario.seed,
        trials: results.len(),
        valid_trials: results.len() - invalid.len(),
        invalid_trials: invalid.len(),
        invalid_reasons: reasons,
        conditions: spec.conditions.iter().map(|c| c.name.clone()).collect(),
        table: table_rows,
        matrix_markdown: markdown,
        falls: None,
        per_speed: None,
        curves: None,
        wall: None,
        overspeed: None,
        damage: None,
        shard: None,
    };
    match spec.kind {
        ExperimentKind::Falls | ExperimentKind::Matrix => {
            let (pooled, per_speed) = falls_summary(spec, results);
            s.falls = Some(pooled);
            s.per_speed = per_speed;
            s.damage = damage_rows(spec, results);
        }
        ExperimentKind::Forewarn => s.curves = Some(forewarn_curves(spec, results)?),
        ExperimentKind::Wall => s.wall = Some(wall_rows(spec, results)),
        ExperimentKind::Overspeed => s.overspeed = Some(overspeed(spec, results)),
    }
    Ok(s)
}

/// What the falls did per condition and fall direction (and all directions), over
/// the fallen valid trials with impact measures; `None` if there is none.
fn damage_rows(spec: &ExperimentSpec, results: &[TrialResult]) -> Option<Vec<DamageRow>> {
    use upright_core::FallDirection as D;
    let mut rows = Vec::new();
    for c in &spec.conditions {
        let fallen: Vec<&TrialResult> = results
            .iter()
            .filter(|r| r.condition == c.name && r.valid && r.fell && r.damage.is_some())
            .collect();
        for dir in [
            None,
            Some(D::Forward),
            Some(D::Backward),
            Some(D::Left),
            Some(D::Right),
        ] {
            let of: Vec<&upright_core::Damage> = fallen
                .iter()
                .filter(|r| dir.is_none() || r.fall_direction == dir)
                .filter_map(|r| r.damage.as_ref())
                .collect();
            if of.is_empty() {
                continue;
            }
            let med = |f: &dyn Fn(&upright_core::Damage) -> Option<f64>| {
                median(&mut of.iter().filter_map(|d| f(d)).collect::<Vec<f64>>())
            };
            rows.push(DamageRow {
                condition: c.name.clone(),
                direction: dir.map_or("all", D::name).to_string(),
                falls: of.len(),
                trunk_peak_accel_m_s2: med(&|d| Some(d.trunk_peak_accel_m_s2)),
                first_touch_speed_m_s: med(&|d| d.first_touch_speed_m_s),
                top_peak_force_n: med(&|d| Some(d.top_peak_force_n)),
                peak_joint_torque_nm: med(&|d| d.peak_joint_torque.as_ref().map(|p| p.value)),
                peak_joint_speed_rad_s: med(&|d| d.peak_joint_speed.as_ref().map(|p| p.value)),
            });
        }
    }
    (!rows.is_empty()).then_some(rows)
}

/// `damage.md`: the damage rows as a Markdown table.
pub fn damage_markdown(rows: &[DamageRow]) -> String {
    let f =
        |v: Option<f64>, digits: usize| v.map_or("–".to_string(), |x| format!("{x:.digits$}"));
    let mut o = String::from(
        "| condition | fall direction | falls | trunk peak accel m/s² | first touch m/s | top peak force N | peak joint torque N·m | peak joint speed rad/s |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        o.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.condition,
            r.direction,
            r.falls,
            f(r.trunk_peak_accel_m_s2, 0),
            f(r.first_touch_speed_m_s, 2),
            f(r.top_peak_force_n, 0),
            f(r.peak_joint_torque_nm, 2),
            f(r.peak_joint_speed_rad_s, 1),
        ));
    }
    o
}

/// The fall figures of a `Falls` or `Matrix` experiment, pooled over its gait
/// speeds; with more than one speed also `per_speed`: the same figures for the
/// trials at each speed alone (its own working point), in the order of `speeds`.
fn falls_summary(
    spec: &ExperimentSpec,
    results: &[TrialResult],
) -> (FallFigures, Option<Vec<SpeedFalls>>) {
    let per_speed = (spec.speeds.len() > 1).then(|| {
        spec.speeds
            .iter()
            .map(|v| {
                let at: Vec<TrialResult> =
                    results.iter().filter(|r| &r.speed == v).cloned().collect();
                SpeedFalls {
                    speed: *v,
                    figures: fall_figures(spec, &at),
                }
            })
            .collect()
    });
    (fall_figures(spec, results), per_speed)
}

/// The working point (where the baseline condition falls 10% of the time), the fall
/// probabilities there, the share the headline condition prevents, and per
/// condition the curve over the impulse, of `results`.
fn fall_figures(spec: &ExperimentSpec, results: &[TrialResult]) -> FallFigures {
    let curves = fall_curves(spec, results);
    let prob = |c: &[(f64, FallCount)]| -> Vec<(f64, f64)> {
        c.iter()
            .filter_map(|(x, f)| Some((*x, f.probability()?)))
            .collect()
    };
    let base = spec.baseline_index();
    let headline = spec.headline_index();
    let base_curve = prob(&curves[base]);
    let wp = crossing(&base_curve, 0.10);
    let mut per_condition = BTreeMap::new();
    for (c, cond) in spec.conditions.iter().enumerate() {
        let pc = prob(&curves[c]);
        let levels = curves[c]
            .iter()
            .map(|(x, f)| {
                let rel = match (f.probability(), value_at(&base_curve, *x)) {
                    (Some(p), Some(b)) if b > 0.0 => Some(1.0 - p / b),
                    _ => None,
                };
                FallLevel {
                    impulse_ns: *x,
                    tally: (*f).into(),
                    relative_performance: rel,
                }
            })
            .collect();
        let zero_fall_below = curves[c]
            .iter()
            .take_while(|(_, f)| f.falls == 0 && f.n > 0)
            .last()
            .map(|(x, _)| *x);
        per_condition.insert(
            cond.name.clone(),
            ConditionFalls {
                levels,
                fall_probability_at_wp: wp.and_then(|w| value_at(&pc, w)),
                zero_falls_up_to_impulse_ns: zero_fall_below,
                impulse_50_ns: crossing(&pc, 0.5),
            },
        );
    }
    let at_wp = |c: usize| wp.and_then(|w| value_at(&prob(&curves[c]), w));
    let none_wp = at_wp(base);
    let refl_wp = at_wp(headline);
    FallFigures {
        baseline_condition: spec.conditions[base].name.clone(),
        headline_condition: spec.conditions[headline].name.clone(),
        working_point_impulse_ns: wp,
        falls_no_reaction_at_wp: none_wp,
        falls_reflexes_at_wp: refl_wp,
        prevented_share_at_wp: match (none_wp, refl_wp) {
            (Some(n), Some(r)) if n > 0.0 => Some(1.0 - r / n),
            _ => None,
        },
        per_condition,
    }
}

fn forewarn_curves(
    spec: &ExperimentSpec,
    results: &[TrialResult],
) -> Result<BTreeMap<String, Vec<ForewarnPoint>>, AppError> {
    let variants = sweep_variants(spec)?;
    let params: BTreeMap<String, &Vec<(String, f64)>> =
        variants.iter().map(|(p, v)| (p.id.clone(), v)).collect();
    let bases: BTreeMap<String, String> = variants
        .iter()
        .map(|(p, _)| {
            (
                p.id.clone(),
                p.id.rsplit_once('-')
                    .map_or(p.id.clone(), |(b, _)| b.to_string()),
            )
        })
        .collect();
    let mut curves: BTreeMap<String, Vec<ForewarnPoint>> = BTreeMap::new();
    for (c, cond) in spec.conditions.iter().enumerate() {
        for id in indicator_ids(results, &cond.name) {
            let d = detection_stats(by_condition(spec, results, c), &id);
            let base = bases.get(&id).cloned().unwrap_or_else(|| id.clone());
            let p: BTreeMap<String, f64> = params
                .get(&id)
                .map(|v| v.iter().cloned().collect())
                .unwrap_or_default();
            curves.entry(base).or_default().push(ForewarnPoint {
                indicator: id.clone(),
                condition: cond.name.clone(),
                params: p,
                forewarn_s: d.mean_forewarn_s,
                false_alarm_rate: d.false_alarm_rate,
                warned_share: d.warned_share,
                median_detection_delay_s: d.median_detection_delay_s,
                tilted_trials: d.tilted_trials,
            });
        }
    }
    Ok(curves)
}

/// Falls per speed, condition and wall angle.
fn wall_rows(spec: &ExperimentSpec, results: &[TrialResult]) -> Vec<WallRow> {
    let mut out = Vec::new();
    for (si, v) in spec.speeds.iter().enumerate() {
        for (c, cond) in spec.conditions.iter().enumerate() {
            let mut m: BTreeMap<i64, (f64, FallCount)> = BTreeMap::new();
            for r in by_condition(spec, results, c).filter(|r| r.speed == spec.speeds[si]) {
                let k = r.wall_angle_deg;
                m.entry((k * 1e6).round() as i64)
                    .or_insert((k, FallCount::default()))
                    .1
                    .add(r);
            }
            for (k, f) in m.into_values() {
                out.push(WallRow {
                    speed: *v,
                    condition: cond.name.clone(),
                    angle_deg: k,
                    tally: f.into(),
                });
            }
        }
    }
    out
}

fn overspeed(spec: &ExperimentSpec, results: &[TrialResult]) -> Vec<OverspeedRow> {
    let mut out = Vec::new();
    for v in &spec.speeds {
        for (c, cond) in spec.conditions.iter().enumerate() {
            let rs: Vec<&TrialResult> = by_condition(spec, results, c)
                .filter(|r| &r.speed == v && r.valid)
                .collect();
            let mut f = FallCount::default();
            rs.iter().for_each(|r| f.add(r));
            let standing: Vec<&&TrialResult> = rs.iter().filter(|r| !r.fell).collect();
            let mean = |g: &dyn Fn(&TrialResult) -> f64| {
                (!standing.is_empty())
                    .then(|| standing.iter().map(|r| g(r)).sum::<f64>() / standing.len() as f64)
            };
            out.push(OverspeedRow {
                speed: *v,
                condition: cond.name.clone(),
                tally: f.into(),
                rms_trunk_rate_deg_s: mean(&|r| r.rms_trunk_rate_deg_s),
                mean_speed_m_s: mean(&|r| r.mean_speed_m_s),
                max_tilt_deg: mean(&|r| r.max_tilt_deg),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::trial::Detection;

    #[test]
    fn crossing_interpolates_and_value_at_clamps() {
        let c = [(1.0, 0.0), (2.0, 0.05), (3.0, 0.25), (4.0, 0.9)];
        let x = crossing(&c, 0.1).expect("crosses");
        assert!((x - 2.25).abs() < 1e-12);
        assert!((value_at(&c, 2.25).expect("v") - 0.1).abs() < 1e-12);
        assert_eq!(value_at(&c, 0.0), Some(0.0));
        assert_eq!(value_at(&c, 9.0), Some(0.9));
        assert_eq!(crossing(&c, 0.95), None);
        // Not extrapolated below the lowest impulse.
        let high = [(1.0, 0.3), (2.0, 0.8)];
        assert_eq!(crossing(&high, 0.1), None);
        assert_eq!(crossing(&high, 0.3), Some(1.0));
    }

    fn trial(disturbance: &str, undisturbed: u64, alarms: u64) -> TrialResult {
        TrialResult {
            trial: 0,
            condition: "c".into(),
            speed: [0.5, 0.0, 0.0],
            disturbance: disturbance.into(),
            point: String::new(),
            impulse_ns: 0.0,
            support_phase: String::new(),
            wall_angle_deg: 0.0,
            repetition: 0,
            seed: 1,
            valid: true,
            invalid_reason: None,
            fell: false,
            fall_after_s: None,
            push_after_s: None,
            push_phase_rad: None,
            max_tilt_deg: 5.0,
            rms_trunk_rate_deg_s: 10.0,
            mean_speed_m_s: 0.1,
            duration_s: 3.0,
            end: "Duration".into(),
            detections: vec![Detection {
                indicator: "a".into(),
                delay_s: None,
                forewarn_s: None,
                undisturbed_ticks: undisturbed,
                false_alarm_ticks: alarms,
                max_tau: 0.0,
            }],
            reflexes: Vec::new(),
            damage: None,
            fall_direction: None,
        }
    }

    #[test]
    fn false_alarms_come_from_undisturbed_walking_only() {
        // Undisturbed trials, when there are any, are the only ones counted.
        let set = [
            trial("none", 100, 1),
            trial("push", 10, 5),
            trial("wall", 50, 40),
        ];
        assert_eq!(
            detection_stats(set.iter(), "a").false_alarm_rate,
            Some(0.01)
        );
        // Without them, the walking before the pushes; a wall trial has none.
        let set = [trial("push", 10, 1), trial("wall", 50, 40)];
        assert_eq!(detection_stats(set.iter(), "a").false_alarm_rate, Some(0.1));
        let walls = [trial("wall", 50, 40)];
        assert_eq!(detection_stats(walls.iter(), "a").false_alarm_rate, None);
    }

    #[test]
    fn damage_rows_take_medians_per_condition_and_direction() {
        use upright_core::{Damage, FallDirection};
        let scenario = crate::load_scenario(Some(std::path::Path::new("scenarios/lateral.ron")))
            .expect("lateral.ron");
        let spec = crate::experiment::experiment_of(&scenario, false).expect("spec");
        let name = spec.conditions[0].name.clone();
        let fallen = |dir: FallDirection, accel: f64, touch: Option<f64>| {
            let mut r = trial("push", 10, 0);
            r.condition = name.clone();
            r.fell = true;
            r.fall_direction = Some(dir);
            r.damage = Some(Damage {
                trunk_peak_accel_m_s2: accel,
                first_touch_speed_m_s: touch,
                ..Damage::default()
            });
            r
        };
        let mut standing = trial("push", 10, 0);
        standing.condition = name.clone();
        standing.damage = Some(Damage {
            trunk_peak_accel_m_s2: 1e6,
            ..Damage::default()
        });
        let results = [
            fallen(FallDirection::Left, 100.0, Some(1.0)),
            fallen(FallDirection::Left, 300.0, None),
            fallen(FallDirection::Forward, 1000.0, Some(2.0)),
            standing,
        ];
        let rows = damage_rows(&spec, &results).expect("rows");
        let row = |d: &str| rows.iter().find(|r| r.direction == d).expect(d);
        assert_eq!(rows.len(), 3, "all, forward, left: {rows:?}");
        assert_eq!(
            (row("all").falls, row("all").trunk_peak_accel_m_s2),
            (3, Some(300.0))
        );
        assert_eq!(row("left").trunk_peak_accel_m_s2, Some(200.0));
        assert_eq!(
            row("left").first_touch_speed_m_s,
            Some(1.0),
            "over the touches"
        );
        assert_eq!(row("forward").falls, 1);
        assert!(damage_markdown(&rows).contains("| left | 2 | 200 | 1.00 |"));
        assert_eq!(damage_rows(&spec, &results[3..]), None, "no falls, no rows");
    }

    #[test]
    fn a_sweep_over_several_speeds_has_each_speeds_own_working_point() {
        let scenario = crate::load_scenario(Some(std::path::Path::new("scenarios/lateral.ron")))
            .expect("lateral.ron");
        let spec = crate::experiment::experiment_of(&scenario, false).expect("spec");
        assert!(spec.speeds.len() == 3);
        // The baseline falls from 0.3 N·s at the first speed and from 0.4 at the
        // others; 10 trials per level, 2 falls at the first falling level.
        let mut results = Vec::new();
        for (si, v) in spec.speeds.iter().enumerate() {
            for (k, x) in [0.25, 0.3, 0.4, 0.5].into_iter().enumerate() {
                let first = if si == 0 { 1 } else { 2 };
                let falls = match k.cmp(&first) {
                    std::cmp::Ordering::Less => 0,
                    std::cmp::Ordering::Equal => 2,
                    std::cmp::Ordering::Greater => 8,
                };
                for n in 0..10 {
                    let mut r = trial("push", 10, 0);
                    r.condition = spec.conditions[spec.baseline_index()].name.clone();
                    r.speed = *v;
                    r.impulse_ns = x;
                    r.fell = n < falls;
                    results.push(r);
                }
            }
        }
        let (pooled, per) = falls_summary(&spec, &results);
        let per = per.expect("per_speed");
        assert_eq!(per.len(), 3);
        let wp = |v: &SpeedFalls| v.figures.working_point_impulse_ns.expect("wp");
        // 10% is half way to the first level's 20%.
        assert!((wp(&per[0]) - 0.275).abs() < 1e-9, "{:?}", per[0]);
        assert!((wp(&per[1]) - 0.35).abs() < 1e-9, "{:?}", per[1]);
        assert_eq!(per[2].speed, spec.speeds[2]);
        // Pooled: between the two.
        let pooled = pooled.working_point_impulse_ns.expect("pooled wp");
        assert!(pooled > wp(&per[0]) && pooled < wp(&per[1]), "{pooled}");
    }

    #[test]
    fn median_of_even_and_odd() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
