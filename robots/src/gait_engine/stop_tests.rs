//! Tests of the stop, its targeted steps and requested steps.

use std::f64::consts::TAU;

use upright_core::{Leg, MotionCommand, StepRequest, StepTarget};

use super::{GaitEngine, GaitParams, Mode, StepParams, StopParams};
use crate::leg_ik::LegInterface;

#[test]
fn stop_freezes_in_double_support_and_resumes() {
    let mut g = GaitEngine::new(GaitParams::default());
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    for _ in 0..400 {
        g.step(&walk, 0.012);
    }
    let stop = MotionCommand {
        stop: true,
        crouch: 1.0,
        ..walk
    };
    for _ in 0..150 {
        g.step(&stop, 0.012);
    }
    let r = g.reading();
    assert!(!r.walking);
    assert!(!g.swinging(0) && !g.swinging(1));
    assert!((g.crouch() - 1.0).abs() < 1e-9);
    let out = g.posture();
    // Feet apart: one forward, one back.
    assert!(out.legs[0].leg_pitch * out.legs[1].leg_pitch < 0.0);
    for _ in 0..200 {
        g.step(&walk, 0.012);
    }
    assert!(g.reading().walking);
    assert_eq!(g.crouch(), 0.0);
}

/// Sole centre of a leg in the level frame from its leg interface, by the full
/// rotation chain of the leg IK (independent of the engine's own placement math).
fn sole_of(g: &GaitEngine, side: usize, li: &LegInterface) -> [f64; 2] {
    use crate::leg_ik::{rot_x, rot_y, rot_z};
    let geo = g.geometry();
    let l = geo.leg_length * (1.0 - li.extension);
    let a = rot_z(li.leg_yaw)
        * rot_y(li.leg_pitch)
        * rot_x(li.leg_roll)
        * nalgebra::Vector3::new(0.0, 0.0, -l);
    [a.x, a.y + geo.hip_y[side]]
}

/// Walks 5 s at v_x = 0.5, then stops with `shift` (None: the gait's own
/// placement); returns (left − right sole offset when stopped, stop steps).
fn stop_with(shift: Option<[f64; 2]>, start: usize) -> ([f64; 2], u32) {
    let mut g = GaitEngine::new(GaitParams::default());
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    for _ in 0..(400 + start) {
        g.step(&walk, 0.012);
    }
    let stop = MotionCommand {
        stop: true,
        step_target: shift.map(|shift| StepTarget { shift }),
        ..walk
    };
    for _ in 0..100 {
        g.step(&stop, 0.012);
    }
    assert!(g.stopped());
    let out = g.posture();
    let l = sole_of(&g, 0, &out.legs[0]);
    let r = sole_of(&g, 1, &out.legs[1]);
    ([l[0] - r[0], l[1] - r[1]], g.stop_steps())
}

/// Walks 5 s at v_x = 0.5, then sends `req(leg)` for the leg whose swing comes
/// next (from double support) until that leg's touchdown; returns the landing
/// (stepping sole minus standing sole, level frame) and the swing's duration, s.
fn requested_step(req: impl Fn(Leg) -> StepRequest, stop: bool) -> (GaitEngine, [f64; 2], f64) {
    let dt = 0.012;
    let mut g = GaitEngine::new(GaitParams::default());
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    for _ in 0..400 {
        g.step(&walk, dt);
    }
    // To double support.
    while g.swinging(0) || g.swinging(1) {
        g.step(&walk, dt);
    }
    let leg = if (-g.p.sigma() - g.leg_phase(0)).rem_euclid(TAU)
        < (-g.p.sigma() - g.leg_phase(1)).rem_euclid(TAU)
    {
        Leg::Left
    } else {
        Leg::Right
    };
    let i = leg.index();
    let cmd = MotionCommand {
        step: Some(req(leg)),
        stop,
        ..walk
    };
    let (mut lifted, mut swing_s) = (false, 0.0);
    for _ in 0..200 {
        let out = g.step(&cmd, dt);
        if g.swinging(i) {
            lifted = true;
            swing_s += dt;
        } else if lifted {
            let a = sole_of(&g, i, &out.legs[i]);
            let b = sole_of(&g, 1 - i, &out.legs[1 - i]);
            return (g, [a[0] - b[0], a[1] - b[1]], swing_s);
        }
    }
    panic!("no touchdown");
}

#[test]
fn a_requested_step_lands_where_asked_and_the_gait_walks_on() {
    for y in [0.09, 0.12, 0.15] {
        let (g, landing, _) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.06, leg.side_sign() * y],
                touchdown_in: None,
                following: None,
            },
            false,
        );
        let want = [0.06, if landing[1] > 0.0 { y } else { -y }];
        assert!(
            (landing[0] - want[0]).abs() < 2e-3,
            "{landing:?} for {want:?}"
        );
        assert!(
            (landing[1] - want[1]).abs() < 2e-3,
            "{landing:?} for {want:?}"
        );
        assert!(g.reading().walking);
        assert_eq!(g.requested_steps(), 1);
    }
}

#[test]
fn a_requested_landing_never_crosses_the_standing_foot() {
    let min = StopParams::default().min_foot_gap;
    for y in [0.05, 0.0, -0.1] {
        let (_, landing, _) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.0, leg.side_sign() * y],
                touchdown_in: None,
                following: None,
            },
            false,
        );
        assert!(landing[1].abs() >= min - 2e-3, "y {y}: gap {}", landing[1]);
    }
}

#[test]
fn a_requested_early_touchdown_shortens_the_swing_within_the_limit() {
    let own = GaitParams::default().swing_ratio / (2.0 * GaitParams::default().frequency_hz);
    let (_, _, plain) = requested_step(
        |leg| StepRequest {
            leg,
            landing: [0.0, leg.side_sign() * 0.09],
            touchdown_in: None,
            following: None,
        },
        false,
    );
    assert!((plain - own).abs() < 0.025, "{plain} vs {own}");
    let (_, _, quick) = requested_step(
        |leg| StepRequest {
            leg,
            landing: [0.0, leg.side_sign() * 0.09],
            touchdown_in: Some(0.0),
            following: None,
        },
        false,
    );
    let min = StepParams::default().min_step_time;
    assert!((quick - min).abs() < 0.025, "{quick} vs the shortest {min}");
    let (_, _, slow) = requested_step(
        |leg| StepRequest {
            leg,
            landing: [0.0, leg.side_sign() * 0.09],
            touchdown_in: Some(0.35),
            following: None,
        },
        false,
    );
    assert!(slow > own + 0.05, "{slow} vs {own}");
}

#[test]
fn a_stop_waits_for_the_requested_step_then_stops() {
    let (mut g, landing, _) = requested_step(
        |leg| StepRequest {
            leg,
            landing: [0.0, leg.side_sign() * 0.12],
            touchdown_in: None,
            following: None,
        },
        true,
    );
    assert!((landing[1].abs() - 0.12).abs() < 2e-3, "{landing:?}");
    // The stop began after the requested step landed; it stops within a step.
    let stop = MotionCommand {
        stop: true,
        ..MotionCommand::walk([0.5, 0.0, 0.0])
    };
    for _ in 0..60 {
        g.step(&stop, 0.012);
    }
    assert!(g.stopped());
}

#[test]
fn a_stop_right_after_a_requested_step_makes_the_gaits_own_step() {
    let request = |leg: Leg| StepRequest {
        leg,
        landing: [0.0, leg.side_sign() * 0.12],
        touchdown_in: None,
        following: None,
    };
    let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
    let stop = MotionCommand {
        stop: true,
        step_target: Some(StepTarget { shift: [0.0, 0.05] }),
        ..walk
    };
    // Within `plain_stop_after_s` of the requested touchdown: no longer last
    // step, no shift towards the stop's target.
    let (mut g, _, _) = requested_step(request, false);
    g.step(&stop, 0.012);
    assert!(matches!(g.mode, Mode::Stopping { .. }));
    assert_eq!(g.extra, None);
    assert!(
        g.place.iter().flatten().all(|p| p.requested),
        "{:?}",
        g.place
    );
    // A second later the stop places its step as before.
    let (mut g, _, _) = requested_step(request, false);
    for _ in 0..90 {
        g.step(&walk, 0.012);
    }
    g.step(&stop, 0.012);
    assert!(
        g.place.iter().flatten().any(|p| !p.requested),
        "{:?}",
        g.place
    );
}

#[test]
fn targeted_stop_step_lands_where_asked() {
    // Stops requested at several gait phases (both legs making the step).
    for start in [0, 7, 15, 30] {
        let (own, _) = stop_with(None, start);
        let (zero, steps) = stop_with(Some([0.0, 0.0]), start);
        // A zero shift is the gait's own stop step, which is longer than a normal
        // step: at v_x = 0.5 the feet end about 6 cm apart.
        assert!((own[0] - zero[0]).abs() < 1e-3 && (own[1] - zero[1]).abs() < 1e-3);
        assert!((0.05..0.08).contains(&own[0].abs()), "{own:?}");
        assert_eq!(steps, 1);
        // The stepping foot is the front one; shift it 2 cm further forward and
        // 3 cm outward (away from the standing foot).
        let front_is_left = own[0] > 0.0;
        let out = if front_is_left { 0.03 } else { -0.03 };
        let (moved, steps) = stop_with(Some([0.02, out]), start);
        let sgn = if front_is_left { 1.0 } else { -1.0 };
        let dx = sgn * (moved[0] - own[0]);
        let dy = moved[1] - own[1];
        assert!((dx - 0.02).abs() < 2e-3, "start {start}: dx {dx}");
        assert!((dy - 0.03).abs() < 2e-3, "start {start}: dy {dy}");
        assert_eq!(steps, 1, "reachable: one step");
    }
}

#[test]
fn unreachable_lateral_target_keeps_the_legs_apart_and_takes_a_second_step() {
    for start in [0, 15] {
        let (own, _) = stop_with(None, start);
        let front_is_left = own[0] > 0.0;
        // Asked to land 10 cm inward, i.e. across the standing foot.
        let inward = if front_is_left { -0.1 } else { 0.1 };
        let (p, steps) = stop_with(Some([0.0, inward]), start);
        let gap = p[1];
        let min = StopParams::default().min_foot_gap;
        assert!(gap >= min - 2e-3, "legs crossed: gap {gap}");
        assert_eq!(steps, 2, "the other leg stepped out too");
        // The shift is a direction in the ground frame: the second foot steps
        // out that way (away from the first), wide.
        assert!(gap > 0.12, "gap {gap}");
    }
}
