//! The cost of one control tick: each plugin alone, the whole default pipeline, the
//! attitude-model lookup at the start of a gait period, and one physics tick of the
//! robot for comparison.
//!
//!     cargo bench --bench control_tick
//!
//! Inputs are 20 s of recorded Jupp walking with two pushes, replayed in a loop, so
//! the plugins see real readings (the physics is not part of the plugin figures).

use std::path::Path;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use upright_core::config::ConfigSource;
use upright_core::{
    BuildContext, Built, InstabilityIndicator, Observation, Pipeline, PluginKind, RawReadings,
    Reflex, Run, Scenario,
};

const SCENARIO: &str = r#"Scenario(
    name: "bench",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [
        (id: "attitude", type: "attitude"),
        (id: "zmp", type: "zmp"),
        (id: "cp", type: "capture_point"),
        (id: "tilt", type: "tilt_threshold"),
    ],
    reflexes: [
        (id: "slow", type: "slow_down"),
        (id: "stop", type: "stop_walk", config: (crouch: Dynamic(signal: "cp.dynamic_stability",
            reference_distance: 0.03, min_depth: 0.2, max_depth: 1.0))),
    ],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 3.0, target: (0.5, 0.0, 0.2))],
    disturbances: [Push(at: 10.0, point: "trunk_rear", impulse: 0.3), Push(at: 15.0, point: "trunk_left", impulse: 0.2)],
    duration: 20.0,
    seed: 1,
)"#;

struct Recording {
    run: Run,
    raw: Vec<RawReadings>,
    obs: Vec<Observation>,
}

fn record() -> Recording {
    let s = Scenario::from_str_at(SCENARIO, Path::new("bench.ron")).expect("scenario");
    let registry = upright::registry().expect("registry");
    let mut run = Run::from_scenario(&s, registry).expect("run");
    let fresh = run.clone();
    let mut raw = Vec::new();
    let mut obs = Vec::new();
    while run.step() {
        raw.push(run.pipeline().observation().raw.clone());
        // Without the pipeline's shared forward kinematics, so that each plugin alone
        // pays for its own (the pipeline figure shares one pass between ZMP and
        // capture point).
        let mut o = run.pipeline().observation().clone();
        o.body = None;
        obs.push(o);
    }
    Recording {
        run: fresh,
        raw,
        obs,
    }
}

fn build(kind: PluginKind, name: &str, config: &str) -> Built {
    let registry = upright::registry().expect("registry");
    let ctx = BuildContext {
        seed: 1,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: Path::new("."),
    };
    (registry.find(kind, name).expect("plugin").build)(&ConfigSource::inline(config), &ctx)
        .expect("build")
}

/// Wires one plugin alone into a pipeline so its `init` runs, then takes it out.
fn wired_indicator(rec: &Recording, name: &str) -> (Box<dyn InstabilityIndicator>, usize) {
    let Built::Indicator(i) = build(PluginKind::Indicator, name, "") else {
        panic!("{name} is not an indicator")
    };
    let layout = rec.run.pipeline().layout().clone();
    let mut i = i;
    let ids = [
        "attitude".to_string(),
        "zmp".into(),
        "cp".into(),
        "tilt".into(),
    ];
    let ctx = upright_core::InitContext {
        plugin_id: "x",
        robot: rec.run.robot().info(),
        control_dt: 0.012,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    i.init(&ctx).expect("init");
    let n = i.signal_names().len();
    (i, n)
}

fn wired_reflex(rec: &Recording, name: &str, config: &str) -> (Box<dyn Reflex>, usize) {
    let Built::Reflex(r) = build(PluginKind::Reflex, name, config) else {
        panic!("{name} is not a reflex")
    };
    let layout = rec.run.pipeline().layout().clone();
    let mut r = r;
    let ids = [
        "attitude".to_string(),
        "zmp".into(),
        "cp".into(),
        "tilt".into(),
    ];
    let ctx = upright_core::InitContext {
        plugin_id: "x",
        robot: rec.run.robot().info(),
        control_dt: 0.012,
        layout: &layout,
        indicator_ids: &ids,
        base_dir: Path::new("."),
    };
    r.init(&ctx).expect("init");
    let n = r.signal_names().len();
    (r, n)
}

fn benches(c: &mut Criterion) {
    let rec = record();
    let n = rec.obs.len();

    let mut g = c.benchmark_group("plugin_tick");
    {
        let Built::Sensor(mut s) = build(PluginKind::Sensor, "attitude_fusion", "") else {
            panic!("sensor")
        };
        let layout = rec.run.pipeline().layout().clone();
        let ctx = upright_core::InitContext {
            plugin_id: "fusion",
            robot: rec.run.robot().info(),
            control_dt: 0.012,
            layout: &layout,
            indicator_ids: &[],
            base_dir: Path::new("."),
        };
        s.init(&ctx).expect("init");
        let mut out = vec![0.0; s.signal_names().len()];
        let mut obs = rec.obs[0].clone();
        let mut k = 0;
        g.bench_function("attitude_fusion", |b| {
            b.iter(|| {
                obs.raw.clone_from(&rec.raw[k % n]);
                s.update(&mut obs, &mut out);
                k += 1;
            })
        });
    }
    {
        let kin = rec
            .run
            .robot()
            .info()
            .kinematics
            .clone()
            .expect("Jupp's kinematics");
        // What the pipeline runs each tick: the run's own body pass.
        let mut pass = kin.body_pass().expect("Jupp's body pass");
        let mut k = 0;
        g.bench_function("body_kinematics", |b| {
            b.iter(|| {
                let body = pass.body(&rec.raw[k % n].joint_positions);
                k += 1;
                body
            })
        });
    }
    for name in ["attitude", "zmp", "capture_point", "tilt_threshold"] {
        let (mut ind, m) = wired_indicator(&rec, name);
        let mut out = vec![0.0; m];
        let mut k = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                let tau = ind.update(&rec.obs[k % n], &mut out);
                k += 1;
                tau
            })
        });
    }
    for (name, config) in [
        ("slow_down", ""),
        (
            "stop_walk",
            r#"(crouch: Dynamic(signal: "cp.dynamic_stability", reference_distance: 0.03, min_depth: 0.2, max_depth: 1.0))"#,
        ),
    ] {
        let (mut r, m) = wired_reflex(&rec, name, config);
        let mut out = vec![0.0; m];
        let mut k = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                let o = r.update(&rec.obs[k % n], &mut out);
                k += 1;
                o
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("pipeline");
    {
        let mut p: Pipeline = rec.run.pipeline().clone();
        let mut k = 0u64;
        g.bench_function("default_pipeline_tick", |b| {
            b.iter(|| {
                let cmd = p.tick(k, &rec.raw[k as usize % n], [0.5, 0.0, 0.2]);
                k += 1;
                cmd
            })
        });
    }
    {
        let model =
            Arc::new(upright_plugins::default_model("jupp-v2").expect("the shipped Jupp model"));
        let mut sm = model.speed_model();
        let mut k = 0usize;
        let speeds = [
            [0.1, 0.05, 0.3],
            [0.37, -0.12, -0.7],
            [-0.2, 0.2, 0.9],
            [0.5, 0.0, 0.0],
        ];
        g.bench_function("model_lookup_trilinear", |b| {
            b.iter(|| {
                model.interpolate_into(speeds[k % speeds.len()], &mut sm);
                k += 1;
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("physics");
    g.sample_size(20);
    {
        let mut run = rec.run.clone();
        let cmd = upright_core::MotionCommand::walk([0.5, 0.0, 0.2]);
        for _ in 0..500 {
            run.robot_mut().step(&cmd).expect("step");
        }
        g.bench_function("robot_control_tick_12_physics_steps", |b| {
            b.iter(|| run.robot_mut().step(&cmd).expect("step"))
        });
    }
    g.finish();
}

criterion_group!(control_tick, benches);
criterion_main!(control_tick);
