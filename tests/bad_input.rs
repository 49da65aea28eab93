//! Bad input gets a one-line error naming the file, the place (line and column, or
//! row and column), the field and the value, a non-zero exit status, and no output
//! files: broken attitude-model files and broken CSV logs.

mod common;

use std::path::Path;
use std::process::Output;

use common::upright;

use upright_core::{Run, Scenario};
use upright_plugins::{AttitudeLearner, LearnerConfig};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Learns a small model on the physics-free double and writes it to `dir/model.ron`.
fn good_model(dir: &Path) -> String {
    let s = Scenario::from_str_at(
        r#"Scenario(
            name: "learn_synthetic",
            robot: (type: "synthetic"),
            sensors: [(id: "fusion", type: "attitude_fusion")],
            command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 2.0, target: (0.5, 0.0, 0.0))],
            duration: 30.0,
        )"#,
        Path::new("learn.ron"),
    )
    .expect("scenario");
    let mut run = Run::from_scenario(&s, upright::registry().expect("registry")).expect("run");
    let mut learner = AttitudeLearner::new(
        run.robot().info().model_key.clone(),
        LearnerConfig::default(),
        s.control_dt,
    )
    .expect("learner");
    while run.step() {
        learner.observe_observation(run.pipeline().observation());
    }
    let model = learner.finish().expect("model");
    let path = dir.join("model.ron");
    model.save_atomic(&path).expect("save");
    std::fs::read_to_string(&path).expect("read")
}

fn scenario_with_model(model_file: &str) -> String {
    format!(
        r#"Scenario(
    name: "bad_model",
    robot: (type: "synthetic"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [(id: "att", type: "attitude", config: (model: "{model_file}"))],
    duration: 3.0,
)
"#
    )
}

/// Runs `upright check` and `upright run` on a scenario using `model_text`.
fn model_error(model_text: &str) -> (String, bool) {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("m.ron"), model_text).expect("write model");
    std::fs::write(dir.path().join("s.ron"), scenario_with_model("m.ron")).expect("write scenario");
    let check = upright(&["check", "s.ron"], dir.path());
    assert_eq!(check.status.code(), Some(1), "{}", stderr(&check));
    let run = upright(&["run", "s.ron", "--out", "out"], dir.path());
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let wrote_nothing = !dir.path().join("out").exists();
    (
        stderr(&check).lines().next().unwrap_or("").to_string(),
        wrote_nothing,
    )
}

#[test]
fn broken_model_files_are_refused_with_place_and_reason() {
    let dir = tempfile::tempdir().expect("tempdir");
    let good = good_model(dir.path());
    // The good model itself checks.
    std::fs::write(dir.path().join("s.ron"), scenario_with_model("model.ron")).expect("write");
    let ok = upright(&["check", "s.ron"], dir.path());
    assert!(ok.status.success(), "{}", stderr(&ok));

    // Truncated.
    let (line, clean) = model_error(&good[..good.len() / 2]);
    assert!(line.starts_with("error: s.ron:5:"), "{line}");
    assert!(
        line.contains("id \"att\"") && line.contains("field `model`"),
        "{line}"
    );
    assert!(
        line.contains("m.ron:"),
        "names the model file with a position: {line}"
    );
    assert!(clean, "nothing written");

    // Corrupted number.
    let corrupted = good.replacen("format_version: 1", "format_version: one", 1);
    let (line, clean) = model_error(&corrupted);
    assert!(
        line.contains("m.ron:") && line.contains("field `model`"),
        "{line}"
    );
    assert!(clean);

    // Another format version.
    let v2 = good.replacen("format_version: 1", "format_version: 2", 1);
    let (line, _) = model_error(&v2);
    assert!(line.contains('2') && line.contains("version"), "{line}");

    // Another robot's model.
    let other = good.replacen("model_key: \"synthetic-v1\"", "model_key: \"jupp-v2\"", 1);
    assert_ne!(other, good, "the learned model names its robot");
    let (line, clean) = model_error(&other);
    assert!(
        line.contains("jupp-v2") && line.contains("synthetic-v1"),
        "{line}"
    );
    assert!(clean);

    // Missing file.
    let d2 = tempfile::tempdir().expect("tempdir");
    std::fs::write(d2.path().join("s.ron"), scenario_with_model("nope.ron")).expect("write");
    let o = upright(&["check", "s.ron"], d2.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("nope.ron"), "{}", stderr(&o));
}

const HEADER: &str =
    "t,accel_x,accel_y,gyro_roll,gyro_pitch,gait_phase,gait_v_x,gait_v_y,gait_v_theta";

fn log_error(log: &str) -> String {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("log.csv"), log).expect("write log");
    std::fs::write(
        dir.path().join("s.ron"),
        r#"Scenario(
    name: "replay",
    robot: (type: "csv_log", config: (path: "log.csv")),
    indicators: [(id: "tilt", type: "tilt_threshold")],
    duration: 10.0,
)"#,
    )
    .expect("write scenario");
    let o = upright(&["check", "s.ron"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let run = upright(&["run", "s.ron", "--out", "out"], dir.path());
    assert_ne!(run.status.code(), Some(0));
    assert!(!dir.path().join("out").exists(), "nothing written");
    stderr(&o).lines().next().unwrap_or("").to_string()
}

#[test]
fn broken_csv_logs_are_refused_with_row_column_and_value() {
    let row = "0,0,0,0,0,0,0.5,0,0";
    let l = log_error("t,accel_x\n0,0\n");
    assert!(
        l.contains("log.csv") && l.contains("missing column") && l.contains("gyro_roll"),
        "{l}"
    );
    let l = log_error(&format!("{HEADER}\n{row}\n0.012,0,zero,0,0,0,0.5,0,0\n"));
    assert!(
        l.contains("row 3, column `accel_y`") && l.contains("\"zero\""),
        "{l}"
    );
    let l = log_error(&format!(
        "{HEADER}\n0.5,0,0,0,0,0,0.5,0,0\n0.2,0,0,0,0,0,0.5,0,0\n"
    ));
    assert!(l.contains("row 3, column `t`") && l.contains("0.2"), "{l}");
    let l = log_error(&format!("{HEADER}\n{row}\n0.012,0,0,NaN,0,0,0.5,0,0\n"));
    assert!(
        l.contains("row 3, column `gyro_roll`") && l.contains("NaN"),
        "{l}"
    );
    let l = log_error(&format!("{HEADER}\n{row}\n0.012,0,0,0,inf,0,0.5,0,0\n"));
    assert!(
        l.contains("column `gyro_pitch`") && l.contains("not finite"),
        "{l}"
    );
    let l = log_error(&format!("{HEADER}\n{row}\n0.012,0,0,0,0\n"));
    assert!(l.contains("row 3") || l.contains("line 3"), "{l}");
    let l = log_error(&format!("{HEADER}\n"));
    assert!(l.contains("no data rows"), "{l}");
}
