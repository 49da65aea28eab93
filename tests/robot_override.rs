//! Another robot for the same scenario: `upright run --robot`, and attitude models
//! that belong to one robot only.

mod common;

use common::upright;

/// A short single run on Jupp with the capture point, written to a fresh directory.
const RUN: &str = r#"Scenario(
    name: "short",
    robot: (type: "jupp", config: (noise: false)),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [(id: "cp", type: "capture_point")],
    command: [(t: 0.0, target: (0.3, 0.0, 0.0))],
    duration: 2.0,
)
"#;

#[test]
fn run_with_robot_puts_that_robot_in_the_scenario_and_names_the_output_after_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("s.ron"), RUN).expect("write");
    let out = upright(&["run", "s.ron", "--robot", "op3"], dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("scenario short_op3"), "{stdout}");
    let summary = std::fs::read_to_string(dir.path().join("out/short_op3/summary.json"))
        .expect("summary in out/short_op3/");
    assert!(summary.contains("\"scenario\": \"short_op3\""), "{summary}");
    // The file's robot config (noise off) went with the file's robot: the OP3 runs
    // with its defaults, noise on, so its run differs from Jupp's.
    let jupp = upright(&["run", "s.ron"], dir.path());
    assert!(jupp.status.success());
    let j = std::fs::read_to_string(dir.path().join("out/short/signals.csv")).expect("jupp");
    let o = std::fs::read_to_string(dir.path().join("out/short_op3/signals.csv")).expect("op3");
    assert_ne!(j, o);
    // An unknown robot type is refused by name, with the known ones.
    let out = upright(&["run", "s.ron", "--robot", "nao"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("nao") && stderr.contains("op3"), "{stderr}");
}

#[test]
fn a_model_learned_on_jupp_is_refused_on_the_op3() {
    let dir = tempfile::tempdir().expect("tempdir");
    let model = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("robots/data/jupp_attitude_model.ron");
    let text = format!(
        "Scenario(\n    name: \"x\",\n    robot: (type: \"op3\"),\n    \
         sensors: [(id: \"fusion\", type: \"attitude_fusion\")],\n    \
         indicators: [(id: \"attitude\", type: \"attitude\", config: (model: Some({:?})))],\n    \
         duration: 1.0,\n)\n",
        model.display().to_string()
    );
    std::fs::write(dir.path().join("s.ron"), text).expect("write");
    let out = upright(&["check", "s.ron"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains(
            "was learned for robot model_key `jupp-v2`, but robot `op3` has model_key `op3-v2`"
        ),
        "{stderr}"
    );
}

#[test]
fn the_humanoid_robot_type_names_the_files_it_lacks() {
    for (config, missing) in [
        ("", "fields `description` and `urdf` missing"),
        ("config: (urdf: \"my.urdf\")", "field `description` missing"),
    ] {
        let text = format!(
            "Scenario(\n    name: \"x\",\n    robot: (type: \"humanoid\", {config}),\n    duration: 1.0,\n)\n"
        );
        let (code, err) = common::check_text(&text);
        assert_eq!(code, 1, "{err}");
        assert!(
            err.contains(missing) && err.contains("docs/adding_a_robot.md"),
            "{err}"
        );
    }
}
