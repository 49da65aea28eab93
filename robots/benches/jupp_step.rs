//! Speed of the simulated Jupp: one control tick (12 physics steps of 1 ms with
//! gait, servos, sensors) against rapier's bare `PhysicsPipeline::step`.
//!
//! `cargo bench -p upright-robots --bench jupp_step`

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use upright_core::{MotionCommand, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn walking_robot() -> JuppRobot {
    let mut r = JuppRobot::default_robot(JuppOptions::default()).expect("robot");
    let cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
    for _ in 0..500 {
        r.step(&cmd).expect("step");
    }
    r
}

fn bench(c: &mut Criterion) {
    let base = walking_robot();
    let cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
    let mut g = c.benchmark_group("jupp");
    g.sample_size(30);
    g.bench_function("control_tick_12ms", |b| {
        let mut r = base.clone();
        let mut k = 0;
        b.iter(|| {
            // Restart from the snapshot every 2 s so the robot stays in steady walking.
            k += 1;
            if k % 160 == 0 {
                r = base.clone();
            }
            r.step(black_box(&cmd)).expect("step");
        })
    });
    // rapier's share of a walking control tick, timed inside the loop.
    {
        let mut r = base.clone();
        let t0 = std::time::Instant::now();
        let r0 = r.rapier_seconds();
        for _ in 0..1000 {
            r.step(&cmd).expect("step");
        }
        let wall = t0.elapsed().as_secs_f64();
        let rapier = r.rapier_seconds() - r0;
        println!(
            "walking 12 s: {:.1} simulated s per wall s, {:.1} µs per 1 ms physics step, rapier PhysicsPipeline::step {:.1} µs ({:.0}%)",
            12.0 / wall,
            wall / 12.0 * 1e3,
            rapier / 12.0 * 1e3,
            100.0 * rapier / wall
        );
    }
    g.bench_function("rapier_pipeline_step_1ms_frozen_motors", |b| {
        let mut r = base.clone();
        let mut k = 0;
        b.iter(|| {
            k += 1;
            if k % 2000 == 0 {
                r = base.clone();
            }
            r.step_physics_only();
        })
    });
    g.bench_function("clone_snapshot", |b| b.iter(|| black_box(base.clone())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
