//! What replaying a bag found about its timing: gaps, rate changes, and how much of
//! the IMU's span the other streams cover. Reported, not errors.

use std::fmt;
use std::path::PathBuf;

/// A gap in a stream: a stamp difference larger than [`GAP_FACTOR`] × its median.
#[derive(Clone, Debug, PartialEq)]
pub struct Gap {
    /// Index of the message after the gap, on its topic.
    pub index: usize,
    /// Stamp of the message before the gap, s since the first IMU stamp.
    pub from: f64,
    /// Stamp of the message after the gap, s since the first IMU stamp.
    pub to: f64,
}

/// A stretch of a stream whose median period differs from the stream's median by
/// more than [`RATE_TOLERANCE`].
#[derive(Clone, Debug, PartialEq)]
pub struct RateChange {
    /// Start, s since the first IMU stamp.
    pub from: f64,
    /// End, s since the first IMU stamp.
    pub to: f64,
    /// Median period within the stretch, s.
    pub period: f64,
}

/// Timing of one stream.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamReport {
    /// Topic.
    pub topic: String,
    /// Number of messages read.
    pub messages: usize,
    /// First and last stamp, s since the first IMU stamp.
    pub span: [f64; 2],
    /// Median stamp difference, s (NaN with fewer than two messages).
    pub median_period: f64,
    /// Gaps, in time order.
    pub gaps: Vec<Gap>,
    /// Rate changes, in time order.
    pub rate_changes: Vec<RateChange>,
    /// IMU samples stamped before this stream's first or after its last message,
    /// which take its first or last value (0 for the IMU itself).
    pub imu_samples_held: usize,
}

/// Timing of every stream of a replayed bag.
#[derive(Clone, Debug, PartialEq)]
pub struct BagReport {
    /// File.
    pub path: PathBuf,
    /// The IMU stream (it drives the replay), then the gait state, then the joint
    /// states if read.
    pub streams: Vec<StreamReport>,
    /// Topics whose schema text was empty: their field layout was not checked.
    pub unchecked_definitions: Vec<String>,
}

impl BagReport {
    /// Whether any stream has gaps, rate changes or held samples.
    pub fn has_findings(&self) -> bool {
        self.streams
            .iter()
            .any(|s| !s.gaps.is_empty() || !s.rate_changes.is_empty() || s.imu_samples_held > 0)
            || !self.unchecked_definitions.is_empty()
    }
}

/// A stamp difference larger than this × the median is a gap.
pub const GAP_FACTOR: f64 = 3.0;
/// Relative difference of a window's median period from the stream's that is a rate
/// change.
pub const RATE_TOLERANCE: f64 = 0.2;
/// Stamp differences per window when looking for rate changes.
pub const RATE_WINDOW: usize = 50;

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Timing of a stream with stamps `t` (s since the first IMU stamp, increasing).
pub fn stream_report(topic: &str, t: &[f64]) -> StreamReport {
    let dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let med = median(&mut dt.clone());
    let gaps = dt
        .iter()
        .enumerate()
        .filter(|&(_, &d)| d > GAP_FACTOR * med)
        .map(|(i, _)| Gap {
            index: i + 1,
            from: t[i],
            to: t[i + 1],
        })
        .collect();
    let mut rate_changes: Vec<RateChange> = Vec::new();
    for (w, chunk) in dt.chunks(RATE_WINDOW).enumerate() {
        if chunk.len() < RATE_WINDOW / 2 && w > 0 {
            break;
        }
        let period = median(&mut chunk.to_vec());
        if (period - med).abs() <= RATE_TOLERANCE * med {
            continue;
        }
        let from = t[w * RATE_WINDOW];
        let to = t[w * RATE_WINDOW + chunk.len()];
        match rate_changes.last_mut() {
            Some(last)
                if last.to == from && (last.period - period).abs() <= RATE_TOLERANCE * period =>
            {
                last.to = to;
            }
            _ => rate_changes.push(RateChange { from, to, period }),
        }
    }
    StreamReport {
        topic: topic.to_string(),
        messages: t.len(),
        span: [
            t.first().copied().unwrap_or(f64::NAN),
            t.last().copied().unwrap_or(f64::NAN),
        ],
        median_period: med,
        gaps,
        rate_changes,
        imu_samples_held: 0,
    }
}

/// At most this many gaps and rate changes each are listed per stream in
/// [`BagReport::notes`]; the rest are counted.
pub const NOTES_LISTED: usize = 5;

impl BagReport {
    /// One line per stream for the run's summary (`Robot::source_notes`): messages,
    /// span and median period, then the first [`NOTES_LISTED`] gaps and rate changes
    /// (and how many more), and the IMU samples held outside the stream's span.
    pub fn notes(&self) -> Vec<String> {
        use std::fmt::Write as _;
        self.streams
            .iter()
            .map(|s| {
                let mut o = format!(
                    "{} {}: {} messages, {:.3}..{:.3} s, median period {:.4} s",
                    self.path.display(),
                    s.topic,
                    s.messages,
                    s.span[0],
                    s.span[1],
                    s.median_period
                );
                for g in s.gaps.iter().take(NOTES_LISTED) {
                    let _ = write!(o, "; gap {:.3}..{:.3} s", g.from, g.to);
                }
                if s.gaps.len() > NOTES_LISTED {
                    let _ = write!(o, "; {} more gaps", s.gaps.len() - NOTES_LISTED);
                }
                for r in s.rate_changes.iter().take(NOTES_LISTED) {
                    let _ = write!(
                        o,
                        "; period {:.4} s in {:.3}..{:.3} s",
                        r.period, r.from, r.to
                    );
                }
                if s.rate_changes.len() > NOTES_LISTED {
                    let _ = write!(
                        o,
                        "; {} more rate changes",
                        s.rate_changes.len() - NOTES_LISTED
                    );
                }
                if s.imu_samples_held > 0 {
                    let _ = write!(
                        o,
                        "; {} IMU samples outside its span hold its first/last value",
                        s.imu_samples_held
                    );
                }
                o
            })
            .chain(self.unchecked_definitions.iter().map(|t| {
                format!(
                    "{} {t}: the schema text is empty, so its field layout was not checked",
                    self.path.display()
                )
            }))
            .collect()
    }
}

impl fmt::Display for BagReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.path.display())?;
        for s in &self.streams {
            write!(
                f,
                " {} {} messages, {:.3}..{:.3} s, median period {:.4} s",
                s.topic, s.messages, s.span[0], s.span[1], s.median_period
            )?;
            for g in &s.gaps {
                write!(f, "; gap {:.3}..{:.3} s", g.from, g.to)?;
            }
            for r in &s.rate_changes {
                write!(
                    f,
                    "; period {:.4} s in {:.3}..{:.3} s",
                    r.period, r.from, r.to
                )?;
            }
            if s.imu_samples_held > 0 {
                write!(
                    f,
                    "; {} IMU samples outside its span hold its first/last value",
                    s.imu_samples_held
                )?;
            }
            write!(f, ".")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_gaps_and_rate_changes() {
        // 100 Hz for 2 s, a 0.1 s gap, then 50 Hz for 2 s.
        let mut t: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
        let restart = 1.99 + 0.1;
        t.extend((0..100).map(|i| restart + f64::from(i) * 0.02));
        let r = stream_report("/imu", &t);
        assert!((r.median_period - 0.01).abs() < 1e-9, "{}", r.median_period);
        assert_eq!(
            r.gaps,
            [Gap {
                index: 200,
                from: 1.99,
                to: restart
            }]
        );
        assert_eq!(r.rate_changes.len(), 1, "{:?}", r.rate_changes);
        let c = &r.rate_changes[0];
        assert_eq!((c.from, c.to), (t[200], t[299]));
        assert!((c.period - 0.02).abs() < 1e-9);
        let steady = stream_report("/imu", &t[..200]);
        assert!(steady.gaps.is_empty() && steady.rate_changes.is_empty());
    }

    #[test]
    fn notes_list_a_few_gaps_and_count_the_rest() {
        // 100 Hz with a 0.1 s gap after every 20 messages: 9 gaps.
        let mut t = Vec::new();
        let mut now = 0.0;
        for block in 0..10 {
            if block > 0 {
                now += 0.1;
            }
            for _ in 0..20 {
                t.push(now);
                now += 0.01;
            }
        }
        let r = BagReport {
            path: "walk.mcap".into(),
            streams: vec![stream_report("/imu/data", &t)],
            unchecked_definitions: Vec::new(),
        };
        assert_eq!(r.streams[0].gaps.len(), 9);
        let notes = r.notes();
        assert_eq!(notes.len(), 1);
        let n = &notes[0];
        assert!(n.starts_with("walk.mcap /imu/data: 200 messages"), "{n}");
        assert_eq!(n.matches("; gap ").count(), NOTES_LISTED, "{n}");
        assert!(n.contains("; 4 more gaps"), "{n}");
    }
}
