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
    g.bench_function("rapier_pipeline_step_1ms", |b| {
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
