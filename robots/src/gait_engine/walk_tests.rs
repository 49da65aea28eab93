//! Tests of the phase, the speed limits and their parameter checks.

use std::f64::consts::PI;

use upright_core::{MotionCommand, Validate};

use super::{GaitEngine, GaitParams, limit_combined_speed};

#[test]
fn phase_wraps_and_counts_periods() {
    let mut g = GaitEngine::new(GaitParams::default());
    let cmd = MotionCommand::walk([0.0; 3]);
    for _ in 0..1000 {
        g.step(&cmd, 0.012);
        assert!((-PI..PI).contains(&g.phase()));
    }
    // 12 s at 1.75 Hz starting from −π/2: 21 periods.
    assert_eq!(g.reading().period, 21);
}

#[test]
fn left_leg_swings_around_theta_zero() {
    let mut g = GaitEngine::new(GaitParams::default());
    g.theta = 0.0;
    assert!(g.swinging(0) && !g.swinging(1));
    g.theta = -PI;
    assert!(g.swinging(1) && !g.swinging(0));
}

#[test]
fn speed_is_acceleration_limited() {
    let p = GaitParams {
        start_ramp_s: 0.0,
        ..GaitParams::default()
    };
    let mut g = GaitEngine::new(p);
    g.step(&MotionCommand::walk([1.0, 0.0, 0.0]), 0.1);
    assert!((g.reading().speed[0] - 0.05).abs() < 1e-12);
}

#[test]
fn combined_speed_limit_scales_only_targets_beyond_it() {
    let lim = GaitParams::default().combined_speed_limit;
    assert_eq!(lim, 1.6);
    // Inside (or on) the limit: unchanged, bit for bit. Every support-grid speed
    // but the four corners (0.5, ±0.25, ±1), and the single-axis maxima.
    for vx in [-0.3, 0.0, 0.25, 0.5] {
        for vy in [-0.25, 0.0, 0.25] {
            for vt in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                let v = [vx, vy, vt];
                let out = limit_combined_speed(v, lim);
                if vx == 0.5 && vy != 0.0 && vt.abs() == 1.0 {
                    continue;
                }
                assert_eq!(out.map(f64::to_bits), v.map(f64::to_bits), "{v:?}");
            }
        }
    }
    for v in [
        [1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.6, 0.0, 0.9],
    ] {
        assert_eq!(limit_combined_speed(v, lim), v);
    }
    // Beyond it: scaled uniformly onto the limit (direction kept), signs kept.
    for v in [
        [0.5, 0.25, 1.0],
        [0.5, -0.25, -1.0],
        [0.5, 0.25, -1.0],
        [-0.5, -0.25, 1.0],
        [1.0, 1.0, 1.0],
    ] {
        let out = limit_combined_speed(v, lim);
        let sum: f64 = out.iter().map(|c| c.abs()).sum();
        assert!((sum - lim).abs() < 1e-12, "{v:?} -> {out:?}");
        let k = lim / v.iter().map(|c| c.abs()).sum::<f64>();
        for i in 0..3 {
            assert!((out[i] - k * v[i]).abs() < 1e-15, "{v:?} -> {out:?}");
        }
    }
    let c = limit_combined_speed([0.5, 0.25, 1.0], lim);
    assert!((c[0] - 0.5 * 1.6 / 1.75).abs() < 1e-15);
    // 3 never limits.
    assert_eq!(
        limit_combined_speed([1.0, -1.0, 1.0], 3.0),
        [1.0, -1.0, 1.0]
    );
}

#[test]
fn gait_walks_and_reports_the_limited_speed() {
    let p = GaitParams {
        start_ramp_s: 0.0,
        ..GaitParams::default()
    };
    let lim = p.combined_speed_limit;
    let mut g = GaitEngine::new(p);
    let corner = MotionCommand::walk([0.5, -0.25, -1.0]);
    for _ in 0..1000 {
        g.step(&corner, 0.012);
    }
    let k = lim / 1.75;
    let r = g.reading().speed;
    for (i, want) in [0.5 * k, -0.25 * k, -k].into_iter().enumerate() {
        assert!((r[i] - want).abs() < 1e-12, "{r:?}");
    }
    // The same posture as commanding the limited speed directly.
    let mut h = GaitEngine::new(p);
    let scaled = MotionCommand::walk(limit_combined_speed([0.5, -0.25, -1.0], lim));
    for _ in 0..1000 {
        h.step(&scaled, 0.012);
    }
    assert_eq!(g.posture(), h.posture());
    // A reflex's speed scale applies first: half the corner is inside the limit.
    let mut s = GaitEngine::new(p);
    let slow = MotionCommand {
        speed_scale: 0.5,
        ..corner
    };
    for _ in 0..1000 {
        s.step(&slow, 0.012);
    }
    let r = s.reading().speed;
    for (i, want) in [0.25, -0.125, -0.5].into_iter().enumerate() {
        assert!((r[i] - want).abs() < 1e-12, "{r:?}");
    }
    // Inside the limit the gait is the unlimited one, bit for bit.
    let unlimited = GaitParams {
        combined_speed_limit: 3.0,
        ..p
    };
    for v in [
        [0.5, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.5, 0.0, 1.0],
        [-0.3, 0.25, -1.0],
    ] {
        let (mut a, mut b) = (GaitEngine::new(p), GaitEngine::new(unlimited));
        let cmd = MotionCommand::walk(v);
        for _ in 0..500 {
            assert_eq!(a.step(&cmd, 0.012), b.step(&cmd, 0.012), "{v:?}");
        }
        assert_eq!(a.reading(), b.reading());
    }
}

#[test]
fn bad_combined_speed_limit_is_rejected() {
    for l in [0.0, -1.0, 3.5, f64::NAN, f64::INFINITY] {
        let p = GaitParams {
            combined_speed_limit: l,
            ..GaitParams::default()
        };
        let e = p.validate().expect_err("bad limit accepted");
        assert_eq!(e.field, "combined_speed_limit");
        assert_eq!(e.value, format!("{l:?}"));
        assert!(e.reason.contains("(0, 3]"), "{e}");
    }
    for l in [0.5, 1.6, 3.0] {
        let p = GaitParams {
            combined_speed_limit: l,
            ..GaitParams::default()
        };
        assert_eq!(p.validate(), Ok(()));
    }
}
