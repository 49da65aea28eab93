//! Aligning a bag's streams on the IMU's stamps: one [`LogSample`] per IMU message,
//! with the gait state and joint positions interpolated at its stamp.
//!
//! Time 0 is the first IMU stamp. Between two messages of the gait (or joint) stream
//! the values are interpolated linearly in stamp time (the gait phase across its wrap
//! at ±π, `walking` from the nearer message); before the stream's first or after its
//! last message the first or last value is held, and the number of such IMU samples
//! is reported.

use std::path::Path;

use upright_core::angle::wrap_angle;

use super::report::{BagReport, stream_report};
use super::streams::{BagStreams, Stamped};
use crate::log_replay::{LogSample, ReplayLog};

/// Where a stamp falls in a stream: the two messages around it and the fraction
/// `u` ∈ [0, 1] of the way from the first to the second.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bracket {
    a: usize,
    b: usize,
    u: f64,
    held: bool,
}

/// Walks a stream forward as the stamps asked for increase.
struct Cursor(usize);

impl Cursor {
    fn bracket<T>(&mut self, s: &[Stamped<T>], ns: i128) -> Bracket {
        while self.0 + 1 < s.len() && s[self.0 + 1].ns <= ns {
            self.0 += 1;
        }
        let a = self.0;
        if ns < s[a].ns || a + 1 == s.len() {
            return Bracket {
                a,
                b: a,
                u: 0.0,
                held: ns != s[a].ns,
            };
        }
        let u = (ns - s[a].ns) as f64 / (s[a + 1].ns - s[a].ns) as f64;
        Bracket {
            a,
            b: a + 1,
            u,
            held: false,
        }
    }
}

fn lerp(a: f64, b: f64, u: f64) -> f64 {
    a + u * (b - a)
}

fn seconds(ns: i128, t0: i128) -> f64 {
    // Division by 10⁹ (exact) rounds once; multiplying by 1e-9 (inexact) twice.
    (ns - t0) as f64 / 1e9
}

fn times<T>(s: &[Stamped<T>], t0: i128) -> Vec<f64> {
    s.iter().map(|m| seconds(m.ns, t0)).collect()
}

/// The replay log of a bag's streams and the report on their timing.
///
/// `topics` are the IMU, gait and joint-state topics, for the report.
pub fn align(
    streams: &BagStreams,
    joint_names: &[String],
    topics: [&str; 3],
    path: &Path,
) -> (ReplayLog, BagReport) {
    let t0 = streams.imu[0].ns;
    let mut gait = Cursor(0);
    let mut joints = Cursor(0);
    let mut held = [0usize; 2];
    let samples = streams
        .imu
        .iter()
        .enumerate()
        .map(|(k, imu)| {
            let g = gait.bracket(&streams.gait, imu.ns);
            held[0] += usize::from(g.held);
            let (ga, gb) = (&streams.gait[g.a].value, &streams.gait[g.b].value);
            let q = if streams.joints.is_empty() {
                Vec::new()
            } else {
                let j = joints.bracket(&streams.joints, imu.ns);
                held[1] += usize::from(j.held);
                let (qa, qb) = (&streams.joints[j.a].value, &streams.joints[j.b].value);
                qa.iter().zip(qb).map(|(&x, &y)| lerp(x, y, j.u)).collect()
            };
            LogSample {
                t: seconds(imu.ns, t0),
                imu: imu.value,
                phase: wrap_angle(ga.phase + g.u * wrap_angle(gb.phase - ga.phase)),
                speed: std::array::from_fn(|i| lerp(ga.speed[i], gb.speed[i], g.u)),
                walking: if g.u < 0.5 { ga.walking } else { gb.walking },
                feet: None,
                truth: streams.imu_attitude.get(k).copied().flatten(),
                joints: q,
            }
        })
        .collect();
    let mut reports = vec![
        stream_report(topics[0], &times(&streams.imu, t0)),
        stream_report(topics[1], &times(&streams.gait, t0)),
    ];
    reports[1].imu_samples_held = held[0];
    if !streams.joints.is_empty() {
        let mut r = stream_report(topics[2], &times(&streams.joints, t0));
        r.imu_samples_held = held[1];
        reports.push(r);
    }
    let log = ReplayLog {
        samples,
        has_feet: false,
        joint_names: if streams.joints.is_empty() {
            Vec::new()
        } else {
            joint_names.to_vec()
        },
    };
    let report = BagReport {
        path: path.to_path_buf(),
        streams: reports,
        unchecked_definitions: streams.unchecked_definitions.clone(),
    };
    (log, report)
}
