//! Replaying a CSV log through an indicator gives exactly the τ series of feeding the
//! same samples through the indicator directly.

use std::path::Path;

use upright_core::config::ConfigSource;
use upright_core::{
    BuildContext, Built, GaitReading, ImuReading, Pipeline, PluginKind, RawReadings, Run, Scenario,
};

/// Records a walk with pushes on the physics-free double and writes it as a log.
fn make_log(dir: &Path) -> Vec<RawReadings> {
    let scenario = Scenario::from_str_at(
        r#"Scenario(
            name: "log_source",
            robot: (type: "synthetic"),
            command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, 0.0))],
            disturbances: [Push(at: 5.0, point: "trunk_left", impulse: 0.7)],
            duration: 9.0,
            seed: 3,
        )"#,
        Path::new("source.ron"),
    )
    .expect("scenario");
    let reg = upright::registry().expect("registry");
    let mut run = Run::from_scenario(&scenario, reg).expect("run");
    let mut samples = vec![run.robot().readings().clone()];
    while run.step() {
        samples.push(run.robot().readings().clone());
    }
    let mut csv = String::from(
        "t,accel_x,accel_y,gyro_roll,gyro_pitch,gait_phase,gait_v_x,gait_v_y,gait_v_theta,walking\n",
    );
    for r in &samples {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            r.t,
            r.imu.accel_x,
            r.imu.accel_y,
            r.imu.gyro_roll,
            r.imu.gyro_pitch,
            r.gait.phase,
            r.gait.speed[0],
            r.gait.speed[1],
            r.gait.speed[2],
            u8::from(r.gait.walking)
        ));
    }
    std::fs::write(dir.join("walk.csv"), csv).expect("write log");
    samples
}

#[test]
fn replayed_log_gives_the_same_tau_as_direct_feeding() {
    let dir = tempfile::tempdir().expect("tempdir");
    let samples = make_log(dir.path());

    // 1. Replay the log with the csv_log robot.
    let replay = Scenario::from_str_at(
        r#"Scenario(
            name: "replay",
            robot: (type: "csv_log", config: (path: "walk.csv")),
            indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 0.5))],
            duration: 100.0,
        )"#,
        &dir.path().join("replay.ron"),
    )
    .expect("scenario");
    let reg = upright::registry().expect("registry");
    let mut run = Run::from_scenario(&replay, reg).expect("run");
    run.record(1000);
    run.run_to_end();
    assert_eq!(*run.end(), upright_core::RunEnd::EndOfData);
    let replayed = run
        .series()
        .expect("series")
        .column("tilt.tau")
        .expect("tau");

    // 2. Feed the same samples directly into the indicator.
    let ctx = BuildContext {
        seed: 0,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: dir.path(),
    };
    let Built::Indicator(ind) = (reg
        .find(PluginKind::Indicator, "tilt_threshold")
        .expect("plugin")
        .build)(&ConfigSource::inline("(gyro_limit: 0.5)"), &ctx)
    .expect("build") else {
        panic!("not an indicator")
    };
    let info = run.robot().info().clone();
    let mut pipeline = Pipeline::new(
        &info,
        0.012,
        dir.path(),
        vec![],
        vec![("tilt".into(), ind)],
        vec![],
    )
    .expect("pipeline");
    let direct: Vec<f64> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let raw = RawReadings {
                t: s.t,
                imu: ImuReading {
                    accel_z: None,
                    gyro_yaw: None,
                    ..s.imu
                },
                gait: GaitReading {
                    period: 0,
                    ..s.gait
                },
                ..RawReadings::default()
            };
            pipeline.tick(k as u64, &raw, [0.0; 3]);
            pipeline.tau()[0]
        })
        .collect();

    assert_eq!(replayed.len(), direct.len());
    assert!(
        direct.iter().any(|&t| t > 0.5),
        "the push must raise an alarm"
    );
    assert_eq!(replayed, direct);
}
