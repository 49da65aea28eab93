//! A matrix experiment points every reflex that an indicator's τ drives at the row's
//! indicator, and leaves a reflex without an `indicator` field as it is: the
//! `capture_step` reflex, which reads the capture point's signals, keeps them in
//! every cell, and every cell's pipeline builds.

use upright::experiment::experiment_of;
use upright::experiment::trial::condition_scenario;
use upright_core::Scenario;

const SCENARIO: &str = r#"Scenario(
    name: "matrix_capture_step",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    duration: 20.0,
    seed: 5,
    experiment: (
        kind: Matrix,
        matrix: (
            indicators: [(id: "attitude", type: "attitude"), (id: "zmp", type: "zmp")],
            common_indicators: [(id: "cp", type: "capture_point")],
            reflex_sets: [
                (name: "stop + capture step", reflexes: [
                    (id: "stop", type: "stop_walk"),
                    (id: "step", type: "capture_step"),
                ]),
            ],
        ),
        speeds: [(0.5, 0.0, 0.0)],
        pushes: (points: ["trunk_left"], impulses: List([0.3]), phases: [Double]),
        repetitions: 1,
        warmup: 1.0,
        trial_duration: 1.0,
    ),
)"#;

#[test]
fn a_capture_step_in_a_matrix_keeps_reading_the_capture_point() {
    let dir = std::env::temp_dir().join(format!("upright_matrix_cs_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("matrix.ron");
    std::fs::write(&path, SCENARIO).expect("write");
    let scenario = Scenario::from_file(&path).expect("scenario");
    let spec = experiment_of(&scenario, false).expect("experiment");
    let cells: Vec<_> = spec
        .conditions
        .iter()
        .filter(|c| c.name.ends_with("stop + capture step"))
        .collect();
    assert_eq!(cells.len(), 2, "one cell per indicator");
    let registry = upright::registry().expect("registry");
    for (k, cell) in cells.iter().enumerate() {
        let reflexes = cell.reflexes.as_ref().expect("reflexes");
        let ind = if cell.name.starts_with("attitude") {
            "attitude"
        } else {
            "zmp"
        };
        let stop = reflexes.iter().find(|r| r.id == "stop").expect("stop");
        assert!(
            stop.config.text.contains(&format!("indicator: {ind:?}")),
            "{}: {}",
            cell.name,
            stop.config.text
        );
        let step = reflexes.iter().find(|r| r.id == "step").expect("step");
        assert!(
            !step.config.text.contains("indicator"),
            "{}: {}",
            cell.name,
            step.config.text
        );
        let index = spec
            .conditions
            .iter()
            .position(|c| c.name == cell.name)
            .expect("cell");
        let s = condition_scenario(&scenario, &spec, index, spec.speeds[0]).expect("cell scenario");
        upright_core::Run::from_scenario(&s, registry)
            .unwrap_or_else(|e| panic!("cell {k} ({}) does not build: {e}", cell.name));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
