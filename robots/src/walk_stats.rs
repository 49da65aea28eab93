//! Measurement helpers: walk a robot under a command schedule and summarise what it
//! did (falls, speeds reached in the body frame, trunk sway per gait period).

use upright_core::angle::wrap_angle as wrap;
use upright_core::{MotionCommand, Robot, RobotError};

use crate::JuppRobot;

/// What a walk did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WalkStats {
    /// Time of the first fall (ground truth `fallen` or tilt > 45°), s.
    pub fell_at: Option<f64>,
    /// Mean speed over the measurement window in the heading frame: m/s forward,
    /// m/s left, rad/s turning left.
    pub speed: [f64; 3],
    /// Trunk roll per complete gait period in the window: (peak-to-peak / 2) mean
    /// and standard deviation across periods, rad.
    pub roll_amplitude: (f64, f64),
    /// Same for pitch, rad.
    pub pitch_amplitude: (f64, f64),
    /// Cycle-to-cycle spread: rms over the phase of the standard deviation of roll
    /// across periods (phase binned into 24 bins), rad.
    pub roll_spread: f64,
    /// Same for pitch, rad.
    pub pitch_spread: f64,
    /// Periods measured.
    pub periods: usize,
}

/// Walks `robot` for `secs` seconds, `cmd_at(t)` giving the command, measuring from
/// `measure_from` s on. Stops at the first fall.
///
/// # Errors
/// A [`RobotError`] from the robot (divergence).
pub fn walk(
    robot: &mut JuppRobot,
    secs: f64,
    measure_from: f64,
    mut cmd_at: impl FnMut(f64) -> MotionCommand,
) -> Result<WalkStats, RobotError> {
    let mut st = WalkStats::default();
    let dt = 0.012;
    let ticks = (secs / dt).round() as usize;
    let mut yaw_prev: Option<f64> = None;
    let mut yaw_sum = 0.0;
    let (mut vx, mut vy, mut n) = (0.0, 0.0, 0usize);
    let mut t_start: Option<f64> = None;
    let mut t_window = 0.0;
    // Per-period samples: (phase, roll, pitch).
    let mut cur: Vec<(f64, f64, f64)> = Vec::new();
    let mut periods: Vec<Vec<(f64, f64, f64)>> = Vec::new();
    let mut last_period = robot.readings().gait.period;
    for _ in 0..ticks {
        let t = robot.readings().t;
        let cmd = cmd_at(t);
        robot.step(&cmd)?;
        let g = robot.ground_truth();
        if g.fallen || g.tilt > 45f64.to_radians() {
            st.fell_at = Some(g.t);
            break;
        }
        let r = robot.readings();
        if g.t < measure_from {
            last_period = r.gait.period;
            continue;
        }
        let (_, _, yaw) = robot.trunk_pose().rotation.euler_angles();
        if let Some(y0) = yaw_prev {
            yaw_sum += wrap(yaw - y0);
        }
        yaw_prev = Some(yaw);
        let (c, s) = (yaw.cos(), yaw.sin());
        vx += c * g.com_velocity[0] + s * g.com_velocity[1];
        vy += -s * g.com_velocity[0] + c * g.com_velocity[1];
        n += 1;
        let t0 = *t_start.get_or_insert(g.t);
        t_window = g.t - t0;
        if r.gait.period != last_period {
            if !cur.is_empty() {
                periods.push(std::mem::take(&mut cur));
            }
            last_period = r.gait.period;
        }
        cur.push((r.gait.phase, g.roll, g.pitch));
    }
    if n > 0 {
        st.speed = [vx / n as f64, vy / n as f64, yaw_sum / t_window.max(1e-9)];
    }
    // Drop the first (partial) period.
    if !periods.is_empty() {
        periods.remove(0);
    }
    st.periods = periods.len();
    let amp = |k: usize| {
        let a: Vec<f64> = periods
            .iter()
            .map(|p| {
                let vals = p.iter().map(|s| if k == 0 { s.1 } else { s.2 });
                let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
                (hi - lo) / 2.0
            })
            .collect();
        mean_sd(&a)
    };
    st.roll_amplitude = amp(0);
    st.pitch_amplitude = amp(1);
    let spread = |k: usize| {
        const B: usize = 24;
        let mut bins: Vec<Vec<f64>> = vec![Vec::new(); B];
        for p in &periods {
            let mut per: Vec<(f64, usize)> = vec![(0.0, 0); B];
            for s in p {
                let b =
                    (((s.0 + std::f64::consts::PI) / std::f64::consts::TAU) * B as f64) as usize;
                let b = b.min(B - 1);
                per[b].0 += if k == 0 { s.1 } else { s.2 };
                per[b].1 += 1;
            }
            for (b, (sum, c)) in per.iter().enumerate() {
                if *c > 0 {
                    bins[b].push(sum / *c as f64);
                }
            }
        }
        let v: Vec<f64> = bins
            .iter()
            .filter(|b| b.len() > 1)
            .map(|b| mean_sd(b).1.powi(2))
            .collect();
        if v.is_empty() {
            0.0
        } else {
            (v.iter().sum::<f64>() / v.len() as f64).sqrt()
        }
    };
    st.roll_spread = spread(0);
    st.pitch_spread = spread(1);
    Ok(st)
}

/// Mean and (sample) standard deviation.
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (0.0, 0.0);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

/// Copies of `base`, walked on under `cmd` to `n` gait phases spread evenly over the
/// cycle: for k = 0…n−1 the target Θ_k = −π + 2π(k + ½)/n, rad, and the copy stops at
/// the first control tick whose gait phase has reached or passed Θ_k. Returns
/// `(Θ_k, copy)` pairs, for probes that start something at many phases.
///
/// # Errors
/// A [`RobotError`] from the robot (divergence) while walking a copy on.
pub fn snapshots_at_phases<R: Robot + Clone>(
    base: &R,
    cmd: &MotionCommand,
    n: usize,
) -> Result<Vec<(f64, R)>, RobotError> {
    use std::f64::consts::{PI, TAU};
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let target = -PI + TAU * (k as f64 + 0.5) / n as f64;
        let mut s = base.clone();
        let mut prev = s.readings().gait.phase;
        loop {
            s.step(cmd)?;
            let ph = s.readings().gait.phase;
            if (target - prev).rem_euclid(TAU) <= (ph - prev).rem_euclid(TAU) {
                break;
            }
            prev = ph;
        }
        out.push((target, s));
    }
    Ok(out)
}
