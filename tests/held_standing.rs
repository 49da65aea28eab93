//! Ending a trial once the robot is held standing (`held_end`) changes its length,
//! not its outcome: a push that the stop-walk reflex answers with a stop and a
//! crouch ends early as `Held`, not fallen, and the same trial run to its full
//! duration does not fall either.

use std::path::PathBuf;

use upright::experiment::experiment_of;
use upright::experiment::trial::{TrialDisturbance, enumerate, groups, run_trial, warm_up};
use upright_core::Scenario;

#[test]
fn a_crouched_stop_ends_held_with_the_outcome_of_the_full_trial() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/falls.ron");
    let scenario = Scenario::from_file(&path).expect("falls.ron");
    let spec = experiment_of(&scenario, true).expect("experiment");
    assert_eq!(spec.held_end, Some(2.0), "the documented default");
    let condition = spec
        .conditions
        .iter()
        .position(|c| c.name == "slow down + stop walk")
        .expect("condition");
    // Front and rear pushes of 0.4 N·s: the reflexes stop and crouch, and the robot
    // stays up; the first such trial that ends held is compared with its full run.
    // (Which one it is depends on the stop: since the crouch does not lean, the
    // robot often stands up and walks on before 2 s.)
    let trials = enumerate(&spec, scenario.seed);
    let candidates = trials.iter().filter(|t| {
        t.condition == condition
            && t.repetition == 0
            && matches!(&t.disturbance, TrialDisturbance::Push { point, impulse, .. }
                if (point == "trunk_front" || point == "trunk_rear") && (*impulse - 0.4).abs() < 1e-9)
    });
    // One condition at one speed: every candidate branches from the same warm state.
    let mut warm = None;
    let mut found = None;
    for t in candidates {
        let w = warm.get_or_insert_with(|| {
            warm_up(&scenario, &spec, groups(&spec)[t.group]).expect("warm-up")
        });
        let held = run_trial(w, &scenario, &spec, t);
        if held.end == "Held" {
            found = Some((t, held));
            break;
        }
    }
    let (t, held) = found.expect("a 0.4 N·s front or rear push that ends held");
    let warm = warm.expect("warmed up");
    let mut full_spec = spec.clone();
    full_spec.held_end = None;
    let full = run_trial(&warm, &scenario, &full_spec, t);

    assert_eq!(held.end, "Held", "{held:?}");
    assert!(!held.fell && !full.fell, "held {held:?}\nfull {full:?}");
    assert_eq!(full.end, "Duration");
    assert!(
        held.duration_s < full.duration_s - 1.0,
        "held ends at {} s, the full trial at {} s",
        held.duration_s,
        full.duration_s
    );
    // Up to the end of the shorter trial both are the same simulation.
    assert_eq!(held.push_after_s, full.push_after_s);
    assert_eq!(held.detections[0].delay_s, full.detections[0].delay_s);
}
