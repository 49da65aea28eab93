//! Fall probability against push impulse without any reflex, per push point: 20
//! pushes per level spread evenly over the gait phase, each from a snapshot of
//! steady walking (or standing), a fall being tilt > 45° (or the robot's own
//! `fallen`) within 5 s of the push. Pushes last 10 ms.
//!
//! `cargo run --release -p upright-tools --bin push_curve -- [walk|stand] [STEP] [points,...] [START]`

use std::f64::consts::{PI, TAU};

use upright_core::{Disturbance, MotionCommand, Push, Robot};
use upright_robots::{JuppOptions, JuppRobot};

const N_PHASES: usize = 20;

fn fell_after(mut r: JuppRobot, cmd: &MotionCommand, push: &Push) -> bool {
    if r.apply(&Disturbance::Push(push.clone())).is_err() {
        return true;
    }
    for _ in 0..(5.0 / 0.012) as usize {
        if r.step(cmd).is_err() {
            return true;
        }
        let g = r.ground_truth();
        if g.fallen || g.tilt > 45f64.to_radians() {
            return true;
        }
    }
    false
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let walking = args.first().is_none_or(|a| a != "stand");
    let step: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.1);
    let start: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(step);
    let points: Vec<String> = args.get(2).map_or_else(
        || {
            [
                "trunk_front",
                "trunk_rear",
                "trunk_left",
                "trunk_right",
                "arm_front",
                "arm_rear",
            ]
            .map(String::from)
            .to_vec()
        },
        |s| s.split(',').map(String::from).collect(),
    );
    let cmd = if walking {
        MotionCommand::walk([0.5, 0.0, 0.0])
    } else {
        MotionCommand {
            stop: true,
            ..MotionCommand::default()
        }
    };
    // Warm up, then take one snapshot per push phase.
    let mut r = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    for _ in 0..(10.0 / 0.012) as usize {
        r.step(&cmd).expect("warm-up");
    }
    let mut snaps = Vec::new();
    if walking {
        for j in 0..N_PHASES {
            let target = -PI + TAU * (j as f64 + 0.5) / N_PHASES as f64;
            let mut s = r.clone();
            let mut prev = s.readings().gait.phase;
            loop {
                s.step(&cmd).expect("to phase");
                let ph = s.readings().gait.phase;
                let d = (ph - prev).rem_euclid(TAU);
                if (target - prev).rem_euclid(TAU) <= d {
                    break;
                }
                prev = ph;
            }
            snaps.push(s);
        }
    } else {
        // Standing: the phase is frozen; spread the push times over 0.57 s instead.
        for j in 0..N_PHASES {
            let mut s = r.clone();
            for _ in 0..(j * 48 / N_PHASES) {
                s.step(&cmd).expect("wait");
            }
            snaps.push(s);
        }
    }
    let t0 = std::time::Instant::now();
    println!(
        "condition: {} (v_x = 0.5 command), 10 ms pushes, 20 per level",
        if walking { "walking" } else { "standing" }
    );
    let results = std::thread::scope(|sc| {
        let hs: Vec<_> = points
            .chunks(points.len().div_ceil(2))
            .map(|chunk| {
                let snaps = &snaps;
                let cmd = &cmd;
                sc.spawn(move || {
                    let mut out = Vec::new();
                    for p in chunk {
                        let mut rows = Vec::new();
                        let mut full = 0;
                        let mut k = 0;
                        while full < 2 && start + (k as f64) * step <= 4.0 + 1e-9 {
                            let impulse = start + k as f64 * step;
                            let push = Push {
                                point: p.clone(),
                                impulse,
                                duration: 0.01,
                            };
                            let falls = snaps
                                .iter()
                                .filter(|s| fell_after((*s).clone(), cmd, &push))
                                .count();
                            rows.push((impulse, falls));
                            full = if falls == N_PHASES { full + 1 } else { 0 };
                            k += 1;
                        }
                        out.push((p.clone(), rows));
                    }
                    out
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect::<Vec<_>>()
    });
    for (p, rows) in results {
        let line: Vec<String> = rows.iter().map(|(i, f)| format!("{i:.3}:{f}")).collect();
        let first = rows.iter().find(|r| r.1 > 0).map_or(f64::NAN, |r| r.0);
        let all = rows
            .iter()
            .find(|r| r.1 == N_PHASES)
            .map_or(f64::NAN, |r| r.0);
        let half = rows
            .iter()
            .find(|r| 2 * r.1 >= N_PHASES)
            .map_or(f64::NAN, |r| r.0);
        println!(
            "{p:12} first fall {first:.2} N·s, ≥50% at {half:.2}, 100% at {all:.2} | {}",
            line.join(" ")
        );
    }
    println!("({:.0} s wall)", t0.elapsed().as_secs_f64());
}
