//! The speed of replaying a ROS 2 bag: a 10-minute recording at 100 Hz IMU and
//! 50 Hz gait state (60 000 + 30 000 messages, zstd chunks), read and aligned
//! (`read_bag`), and replayed end to end through the default replay pipeline (the
//! attitude fusion, the attitude indicator and the tilt threshold of
//! `scenarios/replay.ron`, at Jupp's 12 ms tick: 50 000 ticks), as
//! `upright replay` runs it without writing files. Target: under 5 s (issue 27).
//!
//!     cargo bench --bench bag_replay

use std::f64::consts::PI;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use upright_core::Run;
use upright_robots::ros2_bag::test_bag::{SEC, START, TestBag, array, cdr, imu};
use upright_robots::ros2_bag::{Ros2BagConfig, msgs, read_bag};

/// Length of the bag, s.
const MINUTES: i128 = 10;
const IMU_NS: i128 = SEC / 100;

/// A walking-like recording: the gait phase at 1.75 Hz, the trunk rocking with it.
fn ten_minute_bag() -> Vec<u8> {
    let mut bag = TestBag::new(Some(mcap::Compression::Zstd));
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    let n = MINUTES * 60 * 100;
    for k in 0..n {
        let ns = START + k * IMU_NS;
        let t = (k as f64) * 0.01;
        let w = 2.0 * PI * 1.75 * t;
        let gyro = [0.3 * w.cos(), 0.1 * (2.0 * w).sin(), 0.0];
        let accel = [0.2 * (2.0 * w).cos(), -0.8 * w.sin(), 9.81];
        bag.write(imu_ch, ns, &cdr(&imu(ns, gyro, accel)));
        if k % 2 == 0 {
            let phase = (w + PI).rem_euclid(2.0 * PI) - PI;
            bag.write(gait_ch, ns, &cdr(&array(vec![phase, 0.5, 0.0, 0.0, 1.0])));
        }
    }
    bag.finish()
}

fn benches(c: &mut Criterion) {
    let bytes = ten_minute_bag();
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("ten_minutes.mcap");
    std::fs::write(&bag, &bytes).expect("write bag");
    let cfg = Ros2BagConfig {
        path: bag.clone(),
        imu_axes: upright_robots::ros2_bag::ImuAxes {
            accel_z: false,
            gyro_yaw: false,
        },
        ..Ros2BagConfig::default()
    };
    let registry = upright::registry().expect("registry");
    let s = upright::replay::replay_scenario(&bag, &upright::replay::ReplayOptions::default())
        .expect("replay scenario");

    let mut g = c.benchmark_group("bag_replay");
    g.sample_size(10);
    g.bench_function("read_10min_100hz", |b| {
        b.iter(|| read_bag(&bytes, Path::new("ten_minutes.mcap"), &cfg).expect("reads"));
    });
    g.bench_function("replay_10min_100hz", |b| {
        b.iter(|| {
            let mut run = Run::from_scenario(&s, registry).expect("run");
            while run.step() {}
            assert!(run.time() > 599.0, "replayed to {} s", run.time());
            run.summary()
        });
    });
    g.finish();
}

criterion_group!(bag, benches);
criterion_main!(bag);
