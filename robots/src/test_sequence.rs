//! The gait test sequence for learning the attitude model (docs/method.md §3.1): one speed
//! component at a time up to its limits, then two at a time, then all three, with
//! the speed changing continuously (linear ramps between waypoints; the control
//! loop's `target_at` interpolates linearly between keys).
//!
//! The third part visits every support speed of the learner's grid along a
//! serpentine path (neighbouring waypoints differ by one grid step in one
//! component), so that every support model gets data of its own speed, not only of
//! the ramps between the box corners (the corners alone left 4 of the 60 Jupp models
//! without a single period and 30 with less than 10 periods' weight).

use upright_core::scenario::CommandKey;

/// Share of each waypoint's time spent ramping from the previous one; the rest is
/// held, so that the attitude estimate settles at every speed.
pub const RAMP_SHARE: f64 = 0.3;

/// The default support grid of the learner (docs/method.md §3: 4 × 3 × 5 = 60 speeds,
/// normalised, per axis x forward, y left, θ turning left), the same as
/// `upright_plugins::speed_grid::SpeedGrid::default()` (this crate does not depend on
/// the plugins; `upright learn` passes the learner's own grid to
/// [`gait_test_sequence_over`]).
pub const GRID_POINTS: [&[f64]; 3] = [
    &[-0.3, 0.0, 0.25, 0.5],
    &[-0.25, 0.0, 0.25],
    &[-1.0, -0.5, 0.0, 0.5, 1.0],
];

/// The waypoints of the sequence over the default grid, in order (each visited, then
/// held).
pub fn waypoints() -> Vec<[f64; 3]> {
    waypoints_over(GRID_POINTS)
}

/// The waypoints over a grid given by its sorted points per axis `[v_x, v_y, v_θ]`
/// (normalised speeds): single components to the grid's limits, pairs to the
/// corners of each plane, then every grid speed along a serpentine.
pub fn waypoints_over(axes: [&[f64]; 3]) -> Vec<[f64; 3]> {
    let lim = |a: &[f64]| {
        [
            a.iter().copied().fold(f64::INFINITY, f64::min).min(0.0),
            a.iter().copied().fold(f64::NEG_INFINITY, f64::max).max(0.0),
        ]
    };
    let limits = [lim(axes[0]), lim(axes[1]), lim(axes[2])];
    let [x, y, t] = limits;
    let mut w: Vec<[f64; 3]> = Vec::new();
    // (1) one component at a time.
    for (axis, lim) in [(0, x), (1, y), (2, t)] {
        for v in [lim[1], 0.0, lim[0], 0.0] {
            let mut p = [0.0; 3];
            p[axis] = v;
            w.push(p);
        }
    }
    // (2) two components at a time: the corners of each plane.
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let (la, lb) = (limits[a], limits[b]);
        for (va, vb) in [
            (la[1], lb[1]),
            (la[1], lb[0]),
            (la[0], lb[0]),
            (la[0], lb[1]),
        ] {
            let mut p = [0.0; 3];
            p[a] = va;
            p[b] = vb;
            w.push(p);
        }
        w.push([0.0; 3]);
    }
    // (3) all three: every grid speed, serpentine (v_θ fastest, then v_y, then v_x,
    // each inner axis reversing direction so that consecutive points are neighbours).
    let mut forward_y = true;
    let mut forward_t = true;
    for &vx in axes[0] {
        let ys: Vec<f64> = if forward_y {
            axes[1].to_vec()
        } else {
            axes[1].iter().rev().copied().collect()
        };
        for vy in ys {
            let ts: Vec<f64> = if forward_t {
                axes[2].to_vec()
            } else {
                axes[2].iter().rev().copied().collect()
            };
            for vt in ts {
                w.push([vx, vy, vt]);
            }
            forward_t = !forward_t;
        }
        forward_y = !forward_y;
    }
    w.push([0.0; 3]);
    w
}

/// The sequence over the default grid as command keys lasting `total_s` seconds (1200 s
/// for the standard 20-minute sequence); see [`gait_test_sequence_over`].
pub fn gait_test_sequence(total_s: f64) -> Vec<CommandKey> {
    gait_test_sequence_over(total_s, GRID_POINTS)
}

/// The sequence over a grid as command keys lasting `total_s` seconds, one pass over
/// the waypoints; see [`gait_test_sequence_passes`].
pub fn gait_test_sequence_over(total_s: f64, axes: [&[f64]; 3]) -> Vec<CommandKey> {
    gait_test_sequence_passes(total_s, axes, 1)
}

/// The waypoints of `passes` passes over the grid: [`waypoints_over`], then the same in
/// reverse, then forward again, and so on (`passes` 0 is taken as 1). Each later pass
/// leaves out its first waypoint, the one the pass before ended on, so the path stays
/// continuous and every step is still one grid step; in a reversed pass every speed
/// is reached from its other neighbour.
///
/// Why more than one pass: a single visit of some tens of seconds catches the robot's
/// slow wander at a speed (the gait's, the fusion's bias calibration) at one point;
/// visits at different times let the learned mean average it and the learned spread
/// include it, as walking for minutes at that speed will.
pub fn waypoints_passes(axes: [&[f64]; 3], passes: usize) -> Vec<[f64; 3]> {
    let one = waypoints_over(axes);
    let mut w = one.clone();
    for pass in 1..passes.max(1) {
        if pass % 2 == 1 {
            w.extend(one.iter().rev().skip(1));
        } else {
            w.extend(one.iter().skip(1));
        }
    }
    w
}

/// The sequence over a grid as command keys lasting `total_s` seconds: 5 s
/// standing-start at zero speed (the gyro-bias calibration needs it), then for each
/// waypoint of [`waypoints_passes`] a ramp of 30% ([`RAMP_SHARE`]) and a hold of 70% of an
/// equal share of the remaining time.
pub fn gait_test_sequence_passes(
    total_s: f64,
    axes: [&[f64]; 3],
    passes: usize,
) -> Vec<CommandKey> {
    let w = waypoints_passes(axes, passes);
    let start = 5.0_f64.min(total_s / 10.0);
    let share = (total_s - start) / w.len() as f64;
    let mut keys = vec![
        CommandKey {
            t: 0.0,
            target: [0.0; 3],
        },
        CommandKey {
            t: start,
            target: [0.0; 3],
        },
    ];
    let mut t = start;
    for p in w {
        keys.push(CommandKey {
            t: t + RAMP_SHARE * share,
            target: p,
        });
        keys.push(CommandKey {
            t: t + share,
            target: p,
        });
        t += share;
    }
    keys
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequence_covers_the_grid_and_lasts_ten_minutes() {
        let k = gait_test_sequence(600.0);
        let last = k.last().map_or(0.0, |k| k.t);
        assert!((last - 600.0).abs() < 1e-9);
        assert!(k.windows(2).all(|w| w[1].t >= w[0].t));
        for (axis, points) in GRID_POINTS.iter().enumerate() {
            let lo = k
                .iter()
                .map(|c| c.target[axis])
                .fold(f64::INFINITY, f64::min);
            let hi = k
                .iter()
                .map(|c| c.target[axis])
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!([lo, hi], [points[0], points[points.len() - 1]]);
        }
        // Some key has all three components non-zero.
        assert!(k.iter().any(|c| c.target.iter().all(|v| *v != 0.0)));
    }

    #[test]
    fn later_passes_alternate_direction_and_stay_one_step_apart() {
        let one = waypoints();
        let three = waypoints_passes(GRID_POINTS, 3);
        assert_eq!(waypoints_passes(GRID_POINTS, 1), one);
        assert_eq!(waypoints_passes(GRID_POINTS, 0), one);
        assert_eq!(three.len(), 3 * one.len() - 2);
        // The second pass is the first reversed, the third the first again.
        let n = one.len();
        assert_eq!(three[n - 1], one[n - 1]);
        assert_eq!(three[n], one[n - 2]);
        assert_eq!(three[2 * n - 2], one[0]);
        assert_eq!(three[2 * n - 1], one[1]);
        assert_eq!(
            *three.last().expect("waypoints"),
            *one.last().expect("waypoints")
        );
        // No waypoint repeats its predecessor (no hold of twice the length).
        assert!(three.windows(2).all(|p| p[0] != p[1]));
        // The keys still last the total.
        let k = gait_test_sequence_passes(600.0, GRID_POINTS, 3);
        assert!((k.last().map_or(0.0, |k| k.t) - 600.0).abs() < 1e-9);
    }

    #[test]
    fn every_grid_speed_is_a_waypoint_and_steps_are_one_grid_step() {
        let w = waypoints();
        for &x in GRID_POINTS[0] {
            for &y in GRID_POINTS[1] {
                for &t in GRID_POINTS[2] {
                    assert!(w.contains(&[x, y, t]), "{x} {y} {t}");
                }
            }
        }
        // In the serpentine part consecutive points differ in one component only.
        let n = GRID_POINTS.iter().map(|a| a.len()).product::<usize>();
        let tail = &w[w.len() - 1 - n..w.len() - 1];
        for p in tail.windows(2) {
            let changed = (0..3).filter(|&i| p[0][i] != p[1][i]).count();
            assert_eq!(changed, 1, "{:?} -> {:?}", p[0], p[1]);
        }
    }
}
