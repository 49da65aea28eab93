//! A ROS 2 bag written by an independent writer from a recorded upright run replays
//! through the same pipeline to the same τ per tick.
//!
//! `upright run tests/fixtures/ros2_bag/record.ron` records Jupp walking and pushed;
//! `tests/fixtures/ros2_bag/write_bag.py` (the Python `mcap` and `mcap-ros2-support`
//! packages: their own CDR encoder and `.msg` parser, nothing of upright's) writes its
//! `signals.csv` as a bag (`sensor_msgs/Imu` on `/imu/data`, the gait state as
//! `std_msgs/Float64MultiArray` on `/gait/state`); `upright run` on a scenario with
//! the `ros2_bag` robot and the same sensors and indicators replays it. The τ of
//! every indicator must match the recording's at every tick to [`TAU_TOLERANCE`].
//!
//! The Python interpreter: [`upright_test_support::independent_python`].

use std::path::{Path, PathBuf};
use std::process::Command;

/// Largest difference of τ between the recording and the replay. The bag carries the
/// readings as float64 (exact) and the stamps as integer ns, so the replay's tick
/// times differ from the recording's by under 0.5 ns; the interpolation at the tick
/// then moves a reading by its rate × 0.5 ns, well below 1e-9 in τ.
const TAU_TOLERANCE: f64 = 1e-9;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn upright(args: &[&str], dir: &Path) -> String {
    let mut all = args.to_vec();
    all.extend(["--out", upright_test_support::cli::arg(dir)]);
    upright_test_support::cli::run_upright(env!("CARGO_BIN_EXE_upright"), &repo(), &all)
}

/// The columns of a `signals.csv` by name.
fn columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("signals.csv");
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, cell) in cols.iter_mut().zip(line.split(',')) {
            c.push(cell.parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    (names, cols)
}

fn column<'a>(table: &'a (Vec<String>, Vec<Vec<f64>>), name: &str) -> &'a [f64] {
    let i = table
        .0
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    &table.1[i]
}

#[test]
fn a_bag_written_from_a_run_replays_to_the_same_tau() {
    let Some(python) = upright_test_support::independent_python(&["mcap", "mcap_ros2"]) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let recorded = dir.path().join("recorded");
    upright(&["run", "tests/fixtures/ros2_bag/record.ron"], &recorded);
    let bag = dir.path().join("walk.mcap");
    let written = Command::new(&python)
        .arg(repo().join("tests/fixtures/ros2_bag/write_bag.py"))
        .arg(recorded.join("signals.csv"))
        .arg(&bag)
        .output()
        .expect("run write_bag.py");
    assert!(
        written.status.success(),
        "write_bag.py failed: {}",
        String::from_utf8_lossy(&written.stderr)
    );

    // The same sensors and indicators as record.ron, on the bag.
    let scenario = dir.path().join("replay.ron");
    std::fs::write(
        &scenario,
        r#"Scenario(
            name: "bag_replay",
            robot: (type: "ros2_bag", config: (
                path: "walk.mcap",
                imu_axes: (accel_z: false, gyro_yaw: false),
            )),
            sensors: [(id: "fusion", type: "attitude_fusion")],
            indicators: [
                (id: "attitude", type: "attitude"),
                (id: "tilt", type: "tilt_threshold"),
            ],
            duration: 100.0,
            outputs: (plot: false),
        )"#,
    )
    .expect("write scenario");
    let replayed = dir.path().join("replayed");
    let summary = upright(&["run", scenario.to_str().expect("utf-8 path")], &replayed);
    assert!(
        summary.contains("source: ") && summary.contains("/imu/data: 667 messages"),
        "the summary reports the bag's streams:\n{summary}"
    );

    let a = columns(&recorded.join("signals.csv"));
    let b = columns(&replayed.join("signals.csv"));
    let n = column(&a, "t").len();
    assert_eq!(column(&b, "t").len(), n, "every recorded tick is replayed");
    for name in ["attitude.tau", "tilt.tau", "fusion.roll", "fusion.pitch"] {
        let (x, y) = (column(&a, name), column(&b, name));
        let worst = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= TAU_TOLERANCE,
            "{name}: replay differs from the recording by up to {worst:e}"
        );
    }
    let tau = column(&a, "attitude.tau");
    assert!(
        tau.iter().any(|&t| t > 0.9),
        "the push must raise τ, or the comparison shows little"
    );
}
