//! The terminal report of an experiment run.

use super::ExperimentOutput;
use super::analysis::percent as pct;
use super::spec::ExperimentKind;

/// Headline figures and the comparison table, for the terminal.
pub fn format_experiment(o: &ExperimentOutput) -> String {
    let s = &o.summary;
    let mut out = format!(
        "experiment {} ({:?}): {} trials ({} valid, {} invalid), {} run now in {:.1} s ({:.2} trials/s)\n",
        s.scenario,
        s.kind,
        s.trials,
        s.valid_trials,
        s.invalid_trials,
        o.ran_now,
        o.wall_s,
        if o.wall_s > 0.0 {
            o.ran_now as f64 / o.wall_s
        } else {
            0.0
        }
    );
    if let Some(f) = &s.falls
        && let Some(wp) = f.working_point_impulse_ns.filter(|x| x.is_finite())
    {
        out.push_str(&format!(
            "working point (no reaction falls 10%): {wp:.3} N·s; falls there: {} {}, {} {}; prevented {}\n",
            f.baseline_condition,
            pct(f.falls_no_reaction_at_wp),
            f.headline_condition,
            pct(f.falls_reflexes_at_wp),
            pct(f.prevented_share_at_wp),
        ));
        // Every condition at the working point, in the scenario's order: the headline
        // is the first condition with reflexes, not necessarily the best one.
        if s.conditions.len() > 2 {
            let parts: Vec<String> = s
                .conditions
                .iter()
                .map(|c| {
                    let at = f
                        .per_condition
                        .get(c)
                        .and_then(|p| p.fall_probability_at_wp);
                    format!("{c} {}", pct(at))
                })
                .collect();
            out.push_str(&format!(
                "falls at the working point: {}\n",
                parts.join(", ")
            ));
        }
    }
    if s.kind == ExperimentKind::Falls {
        if s.falls
            .as_ref()
            .is_none_or(|f| f.working_point_impulse_ns.is_none())
        {
            out.push_str(
                "working point (no reaction falls 10%): not within the measured impulses\n",
            );
        }
        // Fall counts per condition and disturbance: every indicator's row of a
        // condition carries the same counts, so take the first.
        let mut parts: Vec<String> = Vec::new();
        let mut seen = std::collections::BTreeSet::new();
        for row in &s.table {
            if seen.insert((row.condition.clone(), row.disturbance.clone())) {
                parts.push(format!(
                    "{} {}/{} ({})",
                    row.condition, row.tally.falls, row.tally.trials, row.disturbance,
                ));
            }
        }
        out.push_str(&format!("falls: {}\n", parts.join("; ")));
    }
    out.push_str(&s.matrix_markdown);
    out.push_str(&format!("wrote {}", o.out_dir.display()));
    out
}
