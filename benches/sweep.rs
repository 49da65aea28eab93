//! The cost of experiments: one push trial end to end (branching from a warm state,
//! push, run to a fall, to stable again, or, with reflexes, to held standing), and
//! the throughput of a small sweep on 1 and 2 threads.
//!
//!     cargo bench --bench sweep

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use upright::experiment::trial::{enumerate, groups, run_trial, warm_up};
use upright::experiment::{ExperimentOptions, experiment_of, run_experiment};
use upright_core::Scenario;

const SCENARIO: &str = r#"Scenario(
    name: "bench_sweep",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [(id: "attitude", type: "attitude"), (id: "cp", type: "capture_point")],
    reflexes: [(id: "slow", type: "slow_down"), (id: "stop", type: "stop_walk")],
    duration: 30.0,
    seed: 1,
    experiment: (
        kind: Falls,
        conditions: [(name: "no reaction", reflexes: []), (name: "reflexes")],
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_front", "trunk_left"], impulses: List([0.3, 0.45]), phases: [Double, SingleLeft]),
        repetitions: 1,
        warmup: 6.0,
        trial_duration: 6.0,
    ),
)"#;

fn benches(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bench_sweep.ron");
    std::fs::write(&path, SCENARIO).expect("write");
    let s = Scenario::from_file(Path::new(&path)).expect("scenario");
    let spec = experiment_of(&s, false).expect("experiment");
    let trials = enumerate(&spec, s.seed);
    let g0 = groups(&spec)[0];
    let warm = warm_up(&s, &spec, g0).expect("warm-up");

    let mut g = c.benchmark_group("trial");
    g.sample_size(10);
    // A push that fells the robot (front 0.45 N·s) and one it survives (front 0.3).
    for (label, impulse) in [("push_trial_survived", 0.3), ("push_trial_fell", 0.45)] {
        let t = trials
            .iter()
            .find(|t| {
                t.group == 0
                    && matches!(&t.disturbance, upright::experiment::trial::TrialDisturbance::Push { impulse: j, point, .. }
                        if (*j - impulse).abs() < 1e-9 && point == "trunk_front")
            })
            .expect("trial");
        g.bench_function(label, |b| b.iter(|| run_trial(&warm, &s, &spec, t)));
    }
    // A push the reflexes answer with a stop and a crouch: the trial ends once the
    // robot is held standing (`held_end`) instead of running out its 6 s.
    let g1 = groups(&spec)[1];
    let warm_reflexes = warm_up(&s, &spec, g1).expect("warm-up");
    let t = trials
        .iter()
        .find(|t| {
            t.group == 1
                && matches!(&t.disturbance, upright::experiment::trial::TrialDisturbance::Push { impulse: j, point, .. }
                    if (*j - 0.3).abs() < 1e-9 && point == "trunk_left")
        })
        .expect("trial");
    let r = run_trial(&warm_reflexes, &s, &spec, t);
    eprintln!(
        "reflex_trial: ends {} after {:.2} s simulated (fell: {})",
        r.end, r.duration_s, r.fell
    );
    g.bench_function("reflex_trial", |b| {
        b.iter(|| run_trial(&warm_reflexes, &s, &spec, t))
    });
    g.finish();

    let mut g = c.benchmark_group("sweep_16_trials");
    g.sample_size(10);
    for threads in [1usize, 2] {
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                let out = tempfile::tempdir().expect("tempdir");
                run_experiment(
                    &s,
                    &ExperimentOptions {
                        out_dir: Some(out.path().to_path_buf()),
                        threads: Some(threads),
                        ..ExperimentOptions::default()
                    },
                )
                .expect("sweep")
            })
        });
    }
    g.finish();
}

criterion_group!(sweep, benches);
criterion_main!(sweep);
