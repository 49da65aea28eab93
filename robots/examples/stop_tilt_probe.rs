//! How much does the gait's stop tilt the trunk with no push? Walking at a command
//! (default v_x = 0.5), the stop is requested at 20 gait phases; prints the largest
//! trunk tilt (true, degrees) in the 4 s after the request, for crouch depths 0 and 1,
//! beside the largest tilt of walking on for 4 s.
//!
//! `cargo run -p upright-robots --release --example stop_tilt_probe -- [VX VY VTH]`

use std::f64::consts::{PI, TAU};

use upright_core::{MotionCommand, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let v = [
        a.first().copied().unwrap_or(0.5),
        a.get(1).copied().unwrap_or(0.0),
        a.get(2).copied().unwrap_or(0.0),
    ];
    let walk = MotionCommand::walk(v);
    let mut base = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    for _ in 0..(10.0 / 0.012) as usize {
        base.step(&walk).expect("warm-up");
    }
    let max_tilt = |snap: &JuppRobot, cmd: &MotionCommand| -> (f64, f64) {
        let mut r = snap.clone();
        let (mut m, mut at) = (0.0f64, 0.0);
        let t0 = r.time();
        for _ in 0..(4.0 / 0.012) as usize {
            if r.step(cmd).is_err() {
                return (f64::INFINITY, r.time() - t0);
            }
            let g = r.ground_truth();
            if g.tilt > m {
                m = g.tilt;
                at = r.time() - t0;
            }
        }
        (m.to_degrees(), at)
    };
    println!("phase  walk-on  stop(crouch 0) [at s]  stop(crouch 1) [at s]");
    for j in 0..20 {
        let target = -PI + TAU * (j as f64 + 0.5) / 20.0;
        let mut s = base.clone();
        let mut prev = s.readings().gait.phase;
        loop {
            s.step(&walk).expect("to phase");
            let ph = s.readings().gait.phase;
            if (target - prev).rem_euclid(TAU) <= (ph - prev).rem_euclid(TAU) {
                break;
            }
            prev = ph;
        }
        let (w, _) = max_tilt(&s, &walk);
        let stop0 = MotionCommand { stop: true, crouch: 0.0, ..walk };
        let stop1 = MotionCommand { stop: true, crouch: 1.0, ..walk };
        let (a0, t0) = max_tilt(&s, &stop0);
        let (a1, t1) = max_tilt(&s, &stop1);
        println!("{target:+.2}  {w:5.1}  {a0:5.1} [{t0:.2}]  {a1:5.1} [{t1:.2}]");
    }
}
