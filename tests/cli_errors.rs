//! The command line reports bad scenarios with one located line and a non-zero exit
//! status; good scenarios pass `upright check`.

mod common;

use std::path::PathBuf;

use common::{check_text, upright};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

const GOOD: &str = r#"Scenario(
    name: "good",
    robot: (type: "synthetic"),
    indicators: [(id: "tilt", type: "tilt_threshold", config: (gyro_limit: 2.0))],
    command: [(t: 0.0, target: (0.0, 0.0, 0.0)), (t: 1.0, target: (0.5, 0.0, 0.0))],
    duration: 2.0,
)
"#;

/// The first stderr line, which must name the file, line and column.
fn first_line(stderr: &str) -> &str {
    stderr.lines().next().unwrap_or("")
}

#[test]
fn good_scenario_checks() {
    let (code, err) = check_text(GOOD);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn syntax_error_is_located() {
    let (code, err) = check_text(&GOOD.replace("duration: 2.0,", "duration: 2.0,,"));
    assert_eq!(code, 1);
    let l = first_line(&err);
    assert!(l.starts_with("error: s.ron:6:19:"), "{l}");
}

#[test]
fn unknown_plugin_lists_known_ones() {
    let (code, err) = check_text(&GOOD.replace("\"tilt_threshold\"", "\"tilt_treshold\""));
    assert_eq!(code, 1);
    let l = first_line(&err);
    assert!(l.starts_with("error: s.ron:4:"), "{l}");
    assert!(l.contains("indicators[0] (id \"tilt\""), "{l}");
    assert!(
        l.contains("unknown indicator plugin `tilt_treshold`"),
        "{l}"
    );
    assert!(
        l.contains("known indicator plugins:") && l.contains("tilt_threshold"),
        "{l}"
    );
}

#[test]
fn unknown_field_is_named_with_its_place() {
    let (code, err) = check_text(&GOOD.replace("gyro_limit: 2.0", "gyro_limmit: 2.0"));
    assert_eq!(code, 1);
    let l = first_line(&err);
    assert!(l.starts_with("error: s.ron:4:"), "{l}");
    assert!(
        l.contains("gyro_limmit") && l.contains("id \"tilt\""),
        "{l}"
    );
}

#[test]
fn out_of_range_value_is_named_with_field_and_value() {
    let (code, err) = check_text(&GOOD.replace("gyro_limit: 2.0", "gyro_limit: -2.0"));
    assert_eq!(code, 1);
    let l = first_line(&err);
    assert!(l.starts_with("error: s.ron:4:"), "{l}");
    assert!(l.contains("field `gyro_limit` = -2.0"), "{l}");
    let (code, err) = check_text(&GOOD.replace("duration: 2.0", "duration: -1.0"));
    assert_eq!(code, 1);
    assert!(
        first_line(&err).contains("field `duration` = -1.0"),
        "{err}"
    );
}

#[test]
fn missing_required_field_is_named() {
    let (code, err) = check_text(&GOOD.replace("    duration: 2.0,\n", ""));
    assert_eq!(code, 1);
    assert!(first_line(&err).contains("duration"), "{err}");
}

#[test]
fn one_bad_file_among_good_ones_fails_the_check() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("a.ron"), GOOD).expect("write");
    std::fs::write(dir.path().join("b.ron"), GOOD.replace("2.0,\n)", "2.0,\n")).expect("write");
    let out = upright(&["check", "a.ron", "b.ron"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("ok: a.ron"));
}

#[test]
fn shipped_scenarios_check() {
    let mut files: Vec<String> = std::fs::read_dir(repo().join("scenarios"))
        .expect("scenarios dir")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    assert!(!files.is_empty());
    let args: Vec<&str> = std::iter::once("check")
        .chain(files.iter().map(String::as_str))
        .collect();
    let out = upright(&args, &repo());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn list_names_every_registered_plugin() {
    let out = upright(&["list"], &repo());
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let reg = upright::registry().expect("registry");
    assert!(reg.entries().len() >= 3);
    for e in reg.entries() {
        assert!(
            text.lines().any(|l| l.trim_start().starts_with(e.name)),
            "`{}` missing from upright list:\n{text}",
            e.name
        );
    }
    for kind in [
        "robot plugins:",
        "sensor plugins:",
        "indicator plugins:",
        "reflex plugins:",
        "shipped robots",
    ] {
        assert!(text.contains(kind), "{text}");
    }
    // Every shipped robot with its size, mass and joints.
    for (name, joints) in [("jupp", "19 joints"), ("op3", "20 joints")] {
        assert!(
            text.lines().any(|l| l.trim_start().starts_with(name)
                && l.contains(" kg, ")
                && l.contains(joints)),
            "{name} missing from the shipped robots:\n{text}"
        );
    }
}

/// The out-of-range values the reliability issue lists, each refused with the field
/// and the value named: rates that do not divide, speeds outside [-1, 1], the
/// attitude sigmoid's a ≤ 0 and σ floors ≤ 0.
#[test]
fn listed_out_of_range_values_are_named() {
    let jupp = |indicator_cfg: &str| {
        format!(
            "Scenario(\n    name: \"x\",\n    robot: (type: \"jupp\"),\n    \
             sensors: [(id: \"fusion\", type: \"attitude_fusion\")],\n    \
             indicators: [(id: \"attitude\", type: \"attitude\", config: ({indicator_cfg}))],\n    \
             duration: 2.0,\n)\n"
        )
    };
    let cases: Vec<(String, &str, &str)> = vec![
        (
            GOOD.replace(
                "duration: 2.0,",
                "duration: 2.0,\n    control_dt: 0.012,\n    physics_dt: 0.005,",
            ),
            "physics_dt",
            "0.005",
        ),
        (
            GOOD.replace("target: (0.5, 0.0, 0.0)", "target: (1.5, 0.0, 0.0)"),
            "target",
            "1.5",
        ),
        (jupp("a: 0.0"), "`a`", "0"),
        (jupp("a: -3.0"), "`a`", "-3"),
        (jupp("sigma_min_tilt: 0.0"), "sigma_min_tilt", "0"),
        (jupp("sigma_min_rate: -0.01"), "sigma_min_rate", "-0.01"),
    ];
    for (text, field, value) in cases {
        let (code, err) = check_text(&text);
        let line = first_line(&err);
        assert_eq!(code, 1, "{line}");
        assert!(
            line.contains("s.ron:") && line.contains(field) && line.contains(value),
            "expected {field} = {value} named: {line}"
        );
    }
}

/// `upright check` builds the plugins of every experiment condition: a matrix naming
/// an unknown indicator is caught with its location and the condition, not only at
/// `upright run`.
#[test]
fn check_builds_the_plugins_of_matrix_conditions() {
    let matrix = std::fs::read_to_string(repo().join("scenarios/matrix.ron")).expect("read");
    assert!(matrix.contains(r#"type: "tilt_threshold""#));
    let (code, err) =
        check_text(&matrix.replace(r#"type: "tilt_threshold""#, r#"type: "tilt_treshold""#));
    assert_eq!(code, 1, "{err}");
    let l = first_line(&err);
    assert!(l.starts_with("error: s.ron: experiment condition"), "{l}");
    assert!(
        l.contains("s.ron:24:17:") && l.contains("unknown indicator plugin `tilt_treshold`"),
        "{l}"
    );
}

/// A push-phase window wider than a support phase is refused, naming the field.
#[test]
fn phase_spread_out_of_range_is_refused() {
    let demo = std::fs::read_to_string(repo().join("scenarios/demo.ron")).expect("demo");
    let bad = demo.replace(
        "phases: [Double, SingleLeft, SingleRight],",
        "phases: [Double, SingleLeft, SingleRight], phase_spread: (single_rad: 2.0),",
    );
    assert_ne!(bad, demo, "the demo's phases line moved");
    let (code, err) = check_text(&bad);
    assert_eq!(code, 1, "{err}");
    let l = first_line(&err);
    assert!(
        l.starts_with("error: s.ron:")
            && l.contains("phase_spread.single_rad")
            && l.contains("2.0"),
        "{l}"
    );
}

#[test]
fn plot_experiment_redraws_from_a_summary_and_names_a_missing_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scenario = repo().join("scenarios/forewarn.ron");
    let s = scenario.to_str().expect("utf-8 path");
    // No summary.json: the error names the file.
    let out = upright(&["plot", "experiment", s, "."], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("summary.json"), "{stderr}");
    // The committed full run's summary redraws its figure.
    std::fs::copy(
        repo().join("results/forewarn/summary.json"),
        dir.path().join("summary.json"),
    )
    .expect("copy");
    let out = upright(&["plot", "experiment", s, "."], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = std::fs::read(dir.path().join("forewarn.png")).expect("forewarn.png");
    assert!(png.starts_with(b"\x89PNG"), "not a PNG");
}
