//! Walks the default Jupp undisturbed at one or more commands (the ramp of the
//! `attitude_quality` measurement: command 0 for 6 s, then linearly to the speed at
//! 9 s) and summarises the lateral rocking per gait period: the trunk roll's
//! peak-to-peak, the smallest lateral gap between the sole centres (heading frame),
//! and, for a fall, the last periods before it.
//!
//! `cargo run --release -p upright-tools --bin corner_probe -- SECONDS "x,y,t;x,y,t" [SCALE [LIMIT]]`
//!
//! SCALE multiplies every commanded speed (default 1); LIMIT sets
//! `GaitParams::combined_speed_limit` (default: the gait's default; 3 walks without
//! a limit, e.g. `-- 260 "0.5,0.25,1;0.5,-0.25,-1" 1 3` falls after 158 s and 242 s).

use upright_core::command::parse_gait_targets;
use upright_core::{MotionCommand, Robot, Validate};
use upright_robots::{GaitParams, JuppOptions, JuppRobot};

#[derive(Clone, Copy, Debug)]
struct Period {
    t: f64,
    roll_min: f64,
    roll_max: f64,
    gap_min: f64,
    vy_max: f64,
}

/// `s` as a finite number.
fn finite(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Argument `i` (named `what`) as a number, `None` when absent; exits with a message
/// naming the argument and the value when it is not a finite number.
fn number(args: &[String], i: usize, what: &str) -> Option<f64> {
    let s = args.get(i)?;
    Some(finite(s).unwrap_or_else(|| {
        fail(&format!(
            "argument {} ({what}): {s:?} is not a finite number",
            i + 1
        ))
    }))
}

fn fail(msg: &str) -> ! {
    eprintln!("corner_probe: {msg}");
    std::process::exit(2);
}

/// Parses `"x,y,t;x,y,t"` (normalised speeds) or exits naming the bad entry.
fn speeds(list: &str) -> Vec<[f64; 3]> {
    parse_gait_targets(list).unwrap_or_else(|e| fail(&e))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let secs = number(&args, 0, "SECONDS").unwrap_or(60.0);
    let speeds = args
        .get(1)
        .map(|s| speeds(s))
        .unwrap_or_else(|| vec![[0.5, 0.25, 1.0]]);
    let scale = number(&args, 2, "SCALE").unwrap_or(1.0);
    let limit = number(&args, 3, "LIMIT");
    for v in speeds {
        let v = v.map(|c| c * scale);
        let t0 = std::time::Instant::now();
        let mut r = JuppRobot::default_robot(JuppOptions::default())
            .unwrap_or_else(|e| fail(&format!("building the robot: {e}")));
        if let Some(l) = limit {
            let p = GaitParams {
                combined_speed_limit: l,
                ..*r.gait().params()
            };
            if let Err(e) = p.validate() {
                fail(&format!("LIMIT: {}", e.within("gait")));
            }
            r.set_gait_params(p);
        }
        let ticks = (secs / 0.012).round() as usize;
        let mut periods: Vec<Period> = Vec::new();
        let mut cur: Option<Period> = None;
        let mut last = r.readings().gait.period;
        let mut fell = None;
        let mut reported = [0.0; 3];
        for _ in 0..ticks {
            let t = r.readings().t;
            let k = ((t - 6.0) / 3.0).clamp(0.0, 1.0);
            let cmd = MotionCommand::walk(v.map(|c| c * k));
            if r.step(&cmd).is_err() {
                fell = Some(t);
                break;
            }
            let g = r.ground_truth();
            if g.fallen || g.tilt > 45f64.to_radians() {
                fell = Some(g.t);
                break;
            }
            let rd = r.readings();
            reported = rd.gait.speed;
            let (c, s) = (g.trunk_yaw.cos(), g.trunk_yaw.sin());
            let l = r.sole_pose(0).translation.vector;
            let rr = r.sole_pose(1).translation.vector;
            let d = l - rr;
            let gap = -s * d.x + c * d.y;
            let vy = -s * g.com_velocity[0] + c * g.com_velocity[1];
            if rd.gait.period != last {
                if let Some(p) = cur.take() {
                    periods.push(p);
                }
                last = rd.gait.period;
            }
            let p = cur.get_or_insert(Period {
                t: g.t,
                roll_min: f64::INFINITY,
                roll_max: f64::NEG_INFINITY,
                gap_min: f64::INFINITY,
                vy_max: 0.0,
            });
            p.roll_min = p.roll_min.min(g.roll);
            p.roll_max = p.roll_max.max(g.roll);
            p.gap_min = p.gap_min.min(gap);
            p.vy_max = p.vy_max.max(vy.abs());
        }
        let steady: Vec<&Period> = periods.iter().filter(|p| p.t > 20.0).collect();
        let n = steady.len().max(1) as f64;
        let pp: Vec<f64> = steady.iter().map(|p| p.roll_max - p.roll_min).collect();
        let mean_pp = pp.iter().sum::<f64>() / n;
        let sd_pp = (pp.iter().map(|x| (x - mean_pp).powi(2)).sum::<f64>() / n).sqrt();
        let max_pp = pp.iter().copied().fold(0.0, f64::max);
        let mut sorted = pp.clone();
        sorted.sort_by(f64::total_cmp);
        let p99 = sorted
            .get(((sorted.len() as f64) * 0.99) as usize)
            .copied()
            .unwrap_or(f64::NAN);
        let gap = steady
            .iter()
            .map(|p| p.gap_min)
            .fold(f64::INFINITY, f64::min);
        let gap_mean = steady.iter().map(|p| p.gap_min).sum::<f64>() / n;
        println!(
            "{v:?}: fell {} | periods {} | roll p-p mean {:.2}° sd {:.2}° p99 {:.2}° max {:.2}° | sole gap min {:.3} mean-of-min {:.3} m | reported speed {reported:?} | {:.0} s wall",
            fell.map_or("-".to_string(), |t| format!("{t:.1} s")),
            steady.len(),
            mean_pp.to_degrees(),
            sd_pp.to_degrees(),
            p99.to_degrees(),
            max_pp.to_degrees(),
            gap,
            gap_mean,
            t0.elapsed().as_secs_f64()
        );
        let dump = std::env::var("DUMP").is_ok();
        if fell.is_some() || dump {
            let keep = if dump { periods.len() } else { 8 };
            for p in periods.iter().rev().take(keep).rev() {
                println!(
                    "    t {:7.2} roll {:+6.2} .. {:+6.2}° gap {:.3} m |v_y| max {:.3} m/s",
                    p.t,
                    p.roll_min.to_degrees(),
                    p.roll_max.to_degrees(),
                    p.gap_min,
                    p.vy_max
                );
            }
        }
    }
}
