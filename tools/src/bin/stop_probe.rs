//! Does the gait's stop help after a push? Walking at v_x = 0.5 (command), 20 pushes
//! spread over the gait phase; from the push on, the command is `stop` with crouch
//! depth 1 (held to the end), for several last-step factors; falls within 5 s.
//!
//! `cargo run --release -p upright-tools --bin stop_probe -- POINT IMPULSE [factors,...]`

use upright_core::{Disturbance, MotionCommand, Push, Robot};
use upright_robots::walk_stats::snapshots_at_phases;
use upright_robots::{GaitParams, JuppOptions, JuppRobot};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let point = a.first().cloned().unwrap_or_else(|| "trunk_front".into());
    let impulse: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let factors: Vec<f64> = a.get(2).map_or(vec![1.0, 1.25, 1.5, 1.75, 2.0], |s| {
        s.split(',').filter_map(|x| x.parse().ok()).collect()
    });
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    let mut base = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    for _ in 0..(10.0 / 0.012) as usize {
        base.step(&walk).expect("warm-up");
    }
    let snaps: Vec<JuppRobot> = snapshots_at_phases(&base, &walk, 20)
        .expect("to phase")
        .into_iter()
        .map(|(_, s)| s)
        .collect();
    let run_t = |snap: &JuppRobot, stop: Option<f64>| -> Option<f64> {
        let mut r = snap.clone();
        if let Some(f) = stop {
            let p = GaitParams {
                stop: upright_robots::StopParams {
                    last_step_factor: f,
                    ..Default::default()
                },
                ..*r.gait().params()
            };
            r.set_gait_params_keep_state(p);
        }
        r.apply(&Disturbance::Push(Push {
            point: point.clone(),
            impulse,
            duration: 0.01,
        }))
        .expect("push");
        let cmd = match stop {
            Some(_) => MotionCommand {
                stop: true,
                crouch: 1.0,
                ..walk
            },
            None => walk,
        };
        let t0 = r.time();
        for _ in 0..(5.0 / 0.012) as usize {
            if r.step(&cmd).is_err() {
                return Some(r.time() - t0);
            }
            let g = r.ground_truth();
            if g.fallen || g.tilt > 45f64.to_radians() {
                return Some(r.time() - t0);
            }
        }
        None
    };
    let run = |snap: &JuppRobot, stop: Option<f64>| run_t(snap, stop).is_some();
    let mut delays: Vec<f64> = snaps.iter().filter_map(|s| run_t(s, None)).collect();
    delays.sort_by(f64::total_cmp);
    let none = delays.len();
    let median = if delays.is_empty() {
        f64::NAN
    } else {
        delays[delays.len() / 2]
    };
    println!(
        "{point} {impulse} N·s: no reflex {none}/20 falls, median time from push to fall {median:.2} s (range {:.2}–{:.2} s)",
        delays.first().copied().unwrap_or(f64::NAN),
        delays.last().copied().unwrap_or(f64::NAN)
    );
    for f in factors {
        let n = snaps.iter().filter(|s| run(s, Some(f))).count();
        println!("  stop at push onset, last-step factor {f}: {n}/20 falls");
    }
}
