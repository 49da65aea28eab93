//! The terminal report of an experiment run.

use super::ExperimentOutput;

/// Headline figures and the comparison table, for the terminal.
pub fn format_experiment(o: &ExperimentOutput) -> String {
    let s = &o.summary;
    let mut out = format!(
        "experiment {} ({}): {} trials ({} valid, {} invalid), {} run now in {:.1} s ({:.2} trials/s)\n",
        s["scenario"].as_str().unwrap_or("?"),
        s["kind"].as_str().unwrap_or("?"),
        s["trials"],
        s["valid_trials"],
        s["invalid_trials"],
        o.ran_now,
        o.wall_s,
        if o.wall_s > 0.0 {
            o.ran_now as f64 / o.wall_s
        } else {
            0.0
        }
    );
    if let Some(wp) = s["working_point_impulse_ns"].as_f64() {
        let pct = |v: &serde_json::Value| {
            v.as_f64()
                .map_or("–".to_string(), |x| format!("{:.1}%", 100.0 * x))
        };
        out.push_str(&format!(
            "working point (no reaction falls 10%): {wp:.3} N·s; falls there: {} {}, {} {}; prevented {}\n",
            s["baseline_condition"].as_str().unwrap_or(""),
            pct(&s["falls_no_reaction_at_wp"]),
            s["headline_condition"].as_str().unwrap_or(""),
            pct(&s["falls_reflexes_at_wp"]),
            pct(&s["prevented_share_at_wp"]),
        ));
        // Every condition at the working point, in the scenario's order: the headline
        // is the first condition with reflexes, not necessarily the best one.
        if s["conditions"].as_array().is_some_and(|c| c.len() > 2) {
            let parts: Vec<String> = s["conditions"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|c| c.as_str())
                .map(|c| {
                    format!(
                        "{c} {}",
                        pct(&s["per_condition"][c]["fall_probability_at_wp"])
                    )
                })
                .collect();
            out.push_str(&format!(
                "falls at the working point: {}\n",
                parts.join(", ")
            ));
        }
    }
    if s["kind"].as_str() == Some("Falls") {
        if s["working_point_impulse_ns"].is_null() {
            out.push_str(
                "working point (no reaction falls 10%): not within the measured impulses\n",
            );
        }
        // Fall counts per condition and disturbance: every indicator's row of a
        // condition carries the same counts, so take the first.
        let mut parts: Vec<String> = Vec::new();
        let mut seen = std::collections::BTreeSet::new();
        for row in s["table"].as_array().into_iter().flatten() {
            if seen.insert((row["condition"].to_string(), row["disturbance"].to_string())) {
                parts.push(format!(
                    "{} {}/{} ({})",
                    row["condition"].as_str().unwrap_or("?"),
                    row["falls"],
                    row["trials"],
                    row["disturbance"].as_str().unwrap_or("?"),
                ));
            }
        }
        out.push_str(&format!("falls: {}\n", parts.join("; ")));
    }
    if let Some(md) = s["matrix_markdown"].as_str() {
        out.push_str(md);
    }
    out.push_str(&format!("wrote {}", o.out_dir.display()));
    out
}
