//! How much does the gait's stop tilt the trunk with no push? Walking at a command
//! (default v_x = 0.5), the stop is requested at 20 gait phases; prints the largest
//! trunk tilt (true, degrees) in the 4 s after the request, for crouch depths 0 and 1,
//! beside the largest tilt of walking on for 4 s.
//!
//! With `POINT IMPULSE DELAY`, a push (10 ms) at POINT comes DELAY s after the stop
//! request (and at the same time while walking on); a tilt over 45° counts as a fall.
//!
//! `cargo run --release -p upright-tools --bin stop_tilt_probe -- [VX VY VTH [POINT IMPULSE DELAY]]`

use upright_core::{Disturbance, MotionCommand, Push, Robot};
use upright_robots::walk_stats::snapshots_at_phases;
use upright_robots::{JuppOptions, JuppRobot};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let a: Vec<f64> = args.iter().take(3).filter_map(|s| s.parse().ok()).collect();
    let push = match (args.get(3), args.get(4), args.get(5)) {
        (Some(p), Some(j), Some(d)) => Some((
            p.clone(),
            j.parse::<f64>().expect("IMPULSE"),
            d.parse::<f64>().expect("DELAY"),
        )),
        _ => None,
    };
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
    // Stop parameters from the environment (probe only): CROUCH_PITCH, CROUCH_EXT,
    // CROUCH_BLEND, SHIFT_BLEND.
    let env = |k: &str| {
        std::env::var(k).ok().map(|v| {
            v.parse::<f64>().unwrap_or_else(|_| {
                eprintln!("error: environment variable {k}={v:?}: not a number");
                std::process::exit(2)
            })
        })
    };
    let mut p = *base.gait().params();
    if let Some(x) = env("CROUCH_PITCH") {
        p.stop.crouch_trunk_pitch = x;
    }
    if let Some(x) = env("CROUCH_EXT") {
        p.stop.crouch_extension = x;
    }
    if let Some(x) = env("CROUCH_BLEND") {
        p.stop.crouch_blend_s = x;
    }
    if let Some(x) = env("SHIFT_BLEND") {
        p.stop.shift_blend_s = x;
    }
    base.set_gait_params_keep_state(p);
    let max_tilt = |snap: &JuppRobot, cmd: &MotionCommand| -> (f64, f64) {
        let mut r = snap.clone();
        let (mut m, mut at) = (0.0f64, 0.0);
        let t0 = r.time();
        for k in 0..(4.0 / 0.012) as usize {
            if let Some((point, impulse, delay)) = &push
                && k == (delay / 0.012).round() as usize
            {
                r.apply(&Disturbance::Push(Push {
                    point: point.clone(),
                    impulse: *impulse,
                    duration: 0.01,
                }))
                .expect("push");
            }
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
    for (target, s) in snapshots_at_phases(&base, &walk, 20).expect("to phase") {
        let (w, _) = max_tilt(&s, &walk);
        let stop0 = MotionCommand {
            stop: true,
            crouch: 0.0,
            ..walk
        };
        let stop1 = MotionCommand {
            stop: true,
            crouch: 1.0,
            ..walk
        };
        let (a0, t0) = max_tilt(&s, &stop0);
        let (a1, t1) = max_tilt(&s, &stop1);
        println!("{target:+.2}  {w:5.1}  {a0:5.1} [{t0:.2}]  {a1:5.1} [{t1:.2}]");
    }
}
