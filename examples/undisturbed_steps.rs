//! Undisturbed walking with the capture-step reflex set: per gait speed, how many
//! capture steps are asked for and how many stops are triggered without any push
//! (both should be 0), the walking speed reached against the same walk without
//! reflexes, and how close the two legs came to each other (the simulation has no
//! leg-to-leg contact; they must never overlap).
//!
//!     cargo run --release --example undisturbed_steps -- [minutes] [speeds]
//!
//! `speeds` is `"x,y,t;x,y,t;…"` (default: the five speeds of `forewarn.ron`).

use std::path::Path;

use upright_core::command::parse_gait_targets;
use upright_core::scenario::CommandKey;
use upright_core::{Run, Scenario};

const WITH: &str = r#"Scenario(
    name: "undisturbed",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [
        (id: "attitude", type: "attitude"),
        (id: "cp", type: "capture_point"),
    ],
    reflexes: [
        (id: "slow", type: "slow_down"),
        (id: "stop", type: "stop_walk", config: (crouch: Dynamic(
            signal: "cp.dynamic_stability", reference_distance: 0.03,
            min_depth: 0.2, max_depth: 1.0))),
        (id: "step", type: "capture_step"),
    ],
    duration: 600.0,
    seed: 1,
)"#;

struct Walk {
    steps: f64,
    stops: u64,
    speed: f64,
    closest: f64,
    overlap_s: f64,
    fell: bool,
}

fn walk(text: &str, v: [f64; 3], seconds: f64) -> Result<Walk, Box<dyn std::error::Error>> {
    let mut s = Scenario::from_str_at(text, Path::new("undisturbed.ron"))?;
    s.duration = seconds;
    s.command = vec![CommandKey { t: 0.0, target: v }];
    let registry = upright::registry()?;
    let mut run = Run::from_scenario(&s, registry)?;
    let layout = run.pipeline().layout().clone();
    let find = |n: &str| layout.names().iter().position(|x| x == n);
    let (steps, stop) = (find("step.steps"), find("stop.phase"));
    let (mut stops, mut was_idle) = (0, true);
    let (mut overlap, mut closest) = (0u64, f64::INFINITY);
    let (mut dist, mut t0, mut p0) = (0.0, f64::NAN, [0.0; 2]);
    let mut fell = false;
    while run.step() {
        let truth = run.robot().ground_truth();
        overlap += u64::from(truth.legs_distance < 0.0);
        closest = closest.min(truth.legs_distance);
        fell |= truth.fallen;
        let t = run.time();
        if t >= 10.0 && t0.is_nan() {
            t0 = t;
            p0 = [truth.com[0], truth.com[1]];
        }
        if !t0.is_nan() {
            dist = (truth.com[0] - p0[0]).hypot(truth.com[1] - p0[1]);
        }
        if let Some(i) = stop {
            let idle = run.pipeline().signals()[i] == 0.0;
            stops += u64::from(was_idle && !idle);
            was_idle = idle;
        }
    }
    let sig = run.pipeline().signals();
    Ok(Walk {
        steps: steps.map_or(0.0, |i| sig[i]),
        stops,
        speed: dist / (run.time() - t0),
        closest,
        overlap_s: overlap as f64 * s.control_dt,
        fell,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let minutes: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(10.0);
    let speeds = parse_gait_targets(
        args.get(2)
            .map_or("0.5,0,0;-0.3,0,0;0,0.25,0;0,0,0.5;0,0,1", String::as_str),
    )?;
    println!(
        "speed            capture steps  stops  speed [m/s] with / without reflexes  closest legs [mm] / overlap [s]  fell"
    );
    for v in speeds {
        let a = walk(WITH, v, minutes * 60.0)?;
        let plain = WITH
            .split("    reflexes: [")
            .next()
            .unwrap_or(WITH)
            .to_string()
            + "    duration: 600.0,\n    seed: 1,\n)";
        let b = walk(&plain, v, minutes * 60.0)?;
        println!(
            "{:<16} {:>13} {:>6}  {:>10.4} / {:<10.4}               {:>8.3} / {:<8.3}  {} / {}",
            format!("{v:?}"),
            a.steps,
            a.stops,
            a.speed,
            b.speed,
            1e3 * a.closest.min(b.closest),
            a.overlap_s + b.overlap_s,
            a.fell,
            b.fell
        );
    }
    Ok(())
}
