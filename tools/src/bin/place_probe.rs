//! Oracle probe of the targeted stop: walking at v_x = 0.5 (command), 20 pushes spread
//! over the gait phase; `delay` s after the push the command turns to `stop` with
//! crouch 1 and a step target at the *true* capture point (ground truth CoM, the
//! LIPM with the true CoM height) plus a margin; falls within 5 s. Shows what a
//! placement can do in principle, without the estimation and detection of the
//! reflex.
//!
//! `cargo run --release -p upright-tools --bin place_probe -- POINT IMPULSE DELAY VARIANTS [late_swing_limit] [max_steps]`
//! (VARIANTS: comma-separated; "n" = no stop, "f" = the fixed last-step factor, "t" =
//! the factor step shifted by GAIN × the sagittal and LAT × the lateral deviation of
//! the capture point from its mean at this gait phase in undisturbed walking; env
//! GAIN, LAT, BIAS (m), CROUCH, TRACE=trial).

use std::f64::consts::{PI, TAU};

use upright_core::{Disturbance, MotionCommand, Push, Robot, StepTarget};
use upright_robots::walk_stats::snapshots_at_phases;
use upright_robots::{GaitParams, JuppOptions, JuppRobot};

const BINS: usize = 32;

/// True capture point minus the midpoint of the soles, heading frame, m.
fn cp_rel(r: &JuppRobot) -> [f64; 2] {
    let g = r.ground_truth();
    let (c, v) = (g.com, g.com_velocity);
    let k = (c[2].max(0.05) / 9.81).sqrt();
    let cp = [c[0] + v[0] * k, c[1] + v[1] * k];
    let (sy, cy) = g.trunk_yaw.sin_cos();
    let p0 = r.sole_pose(0).translation.vector;
    let p1 = r.sole_pose(1).translation.vector;
    let d = [cp[0] - 0.5 * (p0.x + p1.x), cp[1] - 0.5 * (p0.y + p1.y)];
    [cy * d[0] + sy * d[1], -sy * d[0] + cy * d[1]]
}

fn bin(phase: f64) -> usize {
    (((phase + PI) / TAU * BINS as f64) as usize).min(BINS - 1)
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Shift = gain × (capture point deviation from the undisturbed one at this phase).
fn target(r: &JuppRobot, nominal: &[[f64; 2]; BINS]) -> StepTarget {
    let c = cp_rel(r);
    let n = nominal[bin(r.readings().gait.phase)];
    StepTarget {
        shift: [
            env("GAIN", 1.0) * (c[0] - n[0]) + env("BIAS", 0.0),
            env("LAT", 1.0) * (c[1] - n[1]),
        ],
    }
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let point = a.first().cloned().unwrap_or_else(|| "trunk_front".into());
    let impulse: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.4);
    let delay: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let margins: Vec<String> = a
        .get(3)
        .map_or(vec!["n".into(), "f".into(), "t".into()], |s| {
            s.split(',').map(String::from).collect()
        });
    let late: Option<f64> = a.get(4).and_then(|s| s.parse().ok());
    let steps: Option<u32> = a.get(5).and_then(|s| s.parse().ok());
    let walk = MotionCommand::walk([env("VX", 0.5), 0.0, 0.0]);
    let mut base = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    let mut p = *base.gait().params();
    if let Some(l) = late {
        p.stop.late_swing_limit = l;
    }
    if let Some(n) = steps {
        p.stop.max_steps = n;
    }
    base.set_gait_params_keep_state(GaitParams { ..p });
    let mut sum = [[0.0; 2]; BINS];
    let mut cnt = [0.0_f64; BINS];
    for k in 0..(10.0 / 0.012) as usize {
        base.step(&walk).expect("warm-up");
        if k as f64 * 0.012 > 5.0 {
            let b = bin(base.readings().gait.phase);
            let c = cp_rel(&base);
            sum[b][0] += c[0];
            sum[b][1] += c[1];
            cnt[b] += 1.0;
        }
    }
    let nominal: [[f64; 2]; BINS] =
        std::array::from_fn(|b| [sum[b][0] / cnt[b].max(1.0), sum[b][1] / cnt[b].max(1.0)]);
    let snaps: Vec<JuppRobot> = snapshots_at_phases(&base, &walk, 20)
        .expect("to phase")
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    for m in margins {
        let mut falls = Vec::new();
        for (j, snap) in snaps.iter().enumerate() {
            let mut r = snap.clone();
            r.apply(&Disturbance::Push(Push {
                point: point.clone(),
                impulse,
                duration: 0.01,
            }))
            .expect("push");
            let targeted = m == "t";
            let mut fell = false;
            for k in 0..(5.0 / 0.012) as usize {
                let t = k as f64 * 0.012;
                let cmd = if m == "n" || t < delay {
                    walk
                } else {
                    MotionCommand {
                        stop: true,
                        crouch: std::env::var("CROUCH")
                            .ok()
                            .and_then(|v| v.parse().ok())
                            .unwrap_or(1.0),
                        step_target: targeted.then(|| target(&r, &nominal)),
                        ..walk
                    }
                };
                if std::env::var("TRACE")
                    .ok()
                    .and_then(|v| v.parse::<usize>().ok())
                    == Some(j)
                {
                    let g = r.ground_truth();
                    let tg = target(&r, &nominal);
                    let (sy, cy) = g.trunk_yaw.sin_cos();
                    let p0 = r.sole_pose(0).translation.vector;
                    let p1 = r.sole_pose(1).translation.vector;
                    let d = [p0.x - p1.x, p0.y - p1.y];
                    let h = [cy * d[0] + sy * d[1], -sy * d[0] + cy * d[1]];
                    println!(
                        "t {t:.3} ph {:.2} leg {:?} steps {} shift ({:.3},{:.3}) L-R ({:.3},{:.3}) z ({:.3},{:.3}) pitch {:.1} roll {:.1}",
                        r.readings().gait.phase,
                        r.gait().stop_leg(),
                        r.gait().stop_steps(),
                        tg.shift[0],
                        tg.shift[1],
                        h[0],
                        h[1],
                        p0.z,
                        p1.z,
                        g.pitch.to_degrees(),
                        g.roll.to_degrees()
                    );
                }
                if r.step(&cmd).is_err() {
                    fell = true;
                    break;
                }
                let g = r.ground_truth();
                if g.fallen || g.tilt > 45f64.to_radians() {
                    fell = true;
                    break;
                }
            }
            if fell {
                falls.push(j);
            }
        }
        println!(
            "{point} {impulse} delay {delay} margin {m}: {}/20 falls {:?}",
            falls.len(),
            falls
        );
    }
}
