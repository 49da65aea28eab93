//! The typed summary of an experiment: what `summary.json` holds, what the terminal
//! report prints and what the plots draw. Written as JSON with its keys in
//! alphabetical order (serialised through `serde_json::Value`, whose maps are
//! sorted), read back by `upright plot experiment`: a summary that lacks a figure the
//! plots need is an error naming the key, not a silent "?".

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::analysis::FallCount;
use super::spec::ExperimentKind;

/// Falls among a set of valid trials (invalid ones are counted apart).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallTally {
    /// Valid trials.
    pub trials: usize,
    /// Of those, falls.
    pub falls: usize,
    /// `falls / trials`; `None` without valid trials.
    pub fall_probability: Option<f64>,
}

impl From<FallCount> for FallTally {
    fn from(c: FallCount) -> Self {
        Self {
            trials: c.n,
            falls: c.falls,
            fall_probability: c.probability(),
        }
    }
}

/// One row of the comparison table (`matrix.md`, `matrix.csv`): a condition, an
/// indicator and a kind of disturbance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableRow {
    /// Condition name.
    pub condition: String,
    /// Indicator id.
    pub indicator: String,
    /// Kind of disturbance: `push`, `wall` or `none`.
    pub disturbance: String,
    /// Its falls, trials of this kind.
    #[serde(flatten)]
    pub tally: FallTally,
    /// Alarm ticks per undisturbed tick; `None` without undisturbed walking.
    pub false_alarm_rate: Option<f64>,
    /// Median forewarn over the trials whose tilt passed 25°, s.
    pub median_forewarn_s: Option<f64>,
    /// Median push-to-alarm delay, s.
    pub median_detection_latency_s: Option<f64>,
    /// Share of pushed trials with an alarm in the disturbed window.
    pub detected_share: Option<f64>,
}

/// Falls of one condition at one impulse level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallLevel {
    /// Impulse, N·s.
    pub impulse_ns: f64,
    /// Its falls.
    #[serde(flatten)]
    pub tally: FallTally,
    /// `1 − p / p_baseline` at this impulse; `None` where the baseline never falls.
    pub relative_performance: Option<f64>,
}

/// The fall figures of one condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConditionFalls {
    /// Per impulse level, ascending.
    pub levels: Vec<FallLevel>,
    /// Fall probability at the working point (interpolated); `None` without one.
    pub fall_probability_at_wp: Option<f64>,
    /// The largest impulse up to which no push fell, N·s.
    pub zero_falls_up_to_impulse_ns: Option<f64>,
    /// The impulse at which half the pushes fall (interpolated), N·s.
    pub impulse_50_ns: Option<f64>,
}

/// The fall figures of a `Falls` or `Matrix` experiment (pooled, or at one speed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallFigures {
    /// The "no reaction" condition.
    pub baseline_condition: String,
    /// The condition compared with it (the first with reflexes).
    pub headline_condition: String,
    /// Where the baseline falls 10% of the time, N·s; `None` outside the impulses.
    pub working_point_impulse_ns: Option<f64>,
    /// The baseline's fall probability there.
    pub falls_no_reaction_at_wp: Option<f64>,
    /// The headline condition's fall probability there.
    pub falls_reflexes_at_wp: Option<f64>,
    /// `1 − falls_reflexes_at_wp / falls_no_reaction_at_wp`.
    pub prevented_share_at_wp: Option<f64>,
    /// Per condition, by name.
    pub per_condition: BTreeMap<String, ConditionFalls>,
}

/// The fall figures at one gait speed of a sweep over several.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedFalls {
    /// Gait speed target `[x, y, θ]`, normalised.
    pub speed: [f64; 3],
    /// The figures of the trials at this speed alone (its own working point).
    #[serde(flatten)]
    pub figures: FallFigures,
}

/// One point of a forewarn curve: an indicator setting in a condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForewarnPoint {
    /// Indicator id (a sweep variant's `<id>-<k>`).
    pub indicator: String,
    /// Condition name.
    pub condition: String,
    /// The swept parameters' values.
    pub params: BTreeMap<String, f64>,
    /// Mean forewarn, s (a missed or late alarm counts as 0).
    pub forewarn_s: Option<f64>,
    /// Alarm ticks per undisturbed tick.
    pub false_alarm_rate: Option<f64>,
    /// Share of tilted trials warned before the tilt limit.
    pub warned_share: Option<f64>,
    /// Median push-to-alarm delay, s.
    pub median_detection_delay_s: Option<f64>,
    /// Trials whose tilt passed the forewarn limit.
    pub tilted_trials: usize,
}

/// Falls of a condition at a speed and a wall angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallRow {
    /// Gait speed target.
    pub speed: [f64; 3],
    /// Condition name.
    pub condition: String,
    /// Wall angle, degrees.
    pub angle_deg: f64,
    /// Its falls.
    #[serde(flatten)]
    pub tally: FallTally,
}

/// Over-speed walking of a condition at a speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OverspeedRow {
    /// Gait speed target.
    pub speed: [f64; 3],
    /// Condition name.
    pub condition: String,
    /// Its falls.
    #[serde(flatten)]
    pub tally: FallTally,
    /// Mean over the standing trials of the RMS trunk rate, deg/s.
    pub rms_trunk_rate_deg_s: Option<f64>,
    /// Mean walking speed of the standing trials, m/s.
    pub mean_speed_m_s: Option<f64>,
    /// Mean peak tilt of the standing trials, deg.
    pub max_tilt_deg: Option<f64>,
}

/// What the falls of one condition in one direction did to the robot: medians over
/// its fallen valid trials with impact measures (`upright_core::impact`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamageRow {
    /// Condition name.
    pub condition: String,
    /// Fall direction (`forward`, `backward`, `left`, `right`), or `all`.
    pub direction: String,
    /// Falls counted.
    pub falls: usize,
    /// Median peak trunk specific force, m/s².
    pub trunk_peak_accel_m_s2: Option<f64>,
    /// Median speed of the first link other than the feet to touch the ground, m/s
    /// (over the falls where one did).
    pub first_touch_speed_m_s: Option<f64>,
    /// Median peak contact force on the top links, N.
    pub top_peak_force_n: Option<f64>,
    /// Median peak servo torque (over the joints), N·m.
    pub peak_joint_torque_nm: Option<f64>,
    /// Median peak joint speed (over the joints), rad/s.
    pub peak_joint_speed_rad_s: Option<f64>,
}

/// The summary of an experiment (`summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExperimentSummary {
    /// Scenario name.
    pub scenario: String,
    /// Experiment kind.
    pub kind: ExperimentKind,
    /// Scenario seed.
    pub seed: u64,
    /// Trials summarised.
    pub trials: usize,
    /// Of those, valid.
    pub valid_trials: usize,
    /// Of those, invalid.
    pub invalid_trials: usize,
    /// Invalid trials per reason.
    pub invalid_reasons: BTreeMap<String, usize>,
    /// Condition names, in the scenario's order.
    pub conditions: Vec<String>,
    /// The comparison table.
    pub table: Vec<TableRow>,
    /// The comparison table as Markdown (`matrix.md`).
    pub matrix_markdown: String,
    /// `Falls` and `Matrix`: the fall figures, pooled over the speeds.
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub falls: Option<FallFigures>,
    /// `Falls` and `Matrix` over several speeds: the figures per speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_speed: Option<Vec<SpeedFalls>>,
    /// `Forewarn`: per indicator, its settings' points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curves: Option<BTreeMap<String, Vec<ForewarnPoint>>>,
    /// `Wall`: falls per speed, condition and angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<Vec<WallRow>>,
    /// `Overspeed`: per speed and condition.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overspeed: Option<Vec<OverspeedRow>>,
    /// `Falls` and `Matrix`: what the falls did, per condition and fall direction
    /// (`damage.md`); absent without impact measures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage: Option<Vec<DamageRow>>,
    /// The shard `[k, n]` these figures are of (`[1, 1]`: the whole experiment).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[usize; 2]>,
}

impl ExperimentSummary {
    /// The summary as JSON, keys in alphabetical order (the format of
    /// `summary.json`).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn falls_summary() -> ExperimentSummary {
        let level = FallLevel {
            impulse_ns: 0.3,
            tally: FallCount { n: 10, falls: 2 }.into(),
            relative_performance: None,
        };
        let figures = FallFigures {
            baseline_condition: "no reaction".into(),
            headline_condition: "reflexes".into(),
            working_point_impulse_ns: Some(0.275),
            falls_no_reaction_at_wp: Some(0.1),
            falls_reflexes_at_wp: None,
            prevented_share_at_wp: None,
            per_condition: [(
                "no reaction".to_string(),
                ConditionFalls {
                    levels: vec![level],
                    fall_probability_at_wp: Some(0.1),
                    zero_falls_up_to_impulse_ns: None,
                    impulse_50_ns: None,
                },
            )]
            .into(),
        };
        ExperimentSummary {
            scenario: "s".into(),
            kind: ExperimentKind::Falls,
            seed: 7,
            trials: 10,
            valid_trials: 10,
            invalid_trials: 0,
            invalid_reasons: BTreeMap::new(),
            conditions: vec!["no reaction".into(), "reflexes".into()],
            table: vec![],
            matrix_markdown: String::new(),
            per_speed: Some(vec![SpeedFalls {
                speed: [0.5, 0.0, 0.0],
                figures: figures.clone(),
            }]),
            falls: Some(figures),
            curves: None,
            wall: None,
            overspeed: None,
            damage: None,
            shard: Some([1, 1]),
        }
    }

    #[test]
    fn a_summary_reads_back_as_written_with_its_keys_sorted() {
        let s = falls_summary();
        let json = s.to_json();
        let text = serde_json::to_string(&json).expect("json");
        let back: ExperimentSummary = serde_json::from_str(&text).expect("reads back");
        assert_eq!(back, s);
        // The flattened fall figures sit at the top level among the common keys, all
        // in alphabetical order (with serde_json's `preserve_order` they would come in
        // declaration order, and summary.json's bytes would change); absent kinds' keys
        // are not written; `None` is `null`.
        let object = json.as_object().expect("object");
        let keys: Vec<&String> = object.keys().collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys, sorted);
        assert!(object.contains_key("baseline_condition") && !object.contains_key("curves"));
        assert!(object["prevented_share_at_wp"].is_null());
        // The tally of a level is flattened too.
        let level = &object["per_condition"]["no reaction"]["levels"][0];
        assert_eq!(level["trials"], 10);
        assert_eq!(level["fall_probability"], 0.2);
    }

    #[test]
    fn a_summary_without_a_required_figure_is_refused_naming_it() {
        let mut v = falls_summary().to_json();
        v.as_object_mut().expect("object").remove("matrix_markdown");
        let e = serde_json::from_value::<ExperimentSummary>(v).expect_err("refused");
        assert!(e.to_string().contains("matrix_markdown"), "{e}");
    }
}
