//! The gait test sequence for learning the attitude model (method.md §3.1): one speed
//! component at a time up to its limits, then two at a time, then all three, with
//! the speed changing continuously (linear ramps between waypoints; the control
//! loop's `target_at` interpolates linearly between keys).

use upright_core::scenario::CommandKey;

/// Limits of the support grid, normalised: `[min, max]` per axis (x forward, y left,
/// θ turning left).
pub const GRID_LIMITS: [[f64; 2]; 3] = [[-0.3, 0.5], [-0.25, 0.25], [-1.0, 1.0]];

/// The waypoints of the sequence, in order (each visited, then held).
pub fn waypoints() -> Vec<[f64; 3]> {
    let [x, y, t] = GRID_LIMITS;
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
        let (la, lb) = (GRID_LIMITS[a], GRID_LIMITS[b]);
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
    // (3) all three: the corners of the box.
    for vx in [x[1], x[0]] {
        for vy in [y[1], y[0]] {
            for vt in [t[1], t[0]] {
                w.push([vx, vy, vt]);
            }
        }
    }
    w.push([0.0; 3]);
    w
}

/// The sequence as command keys lasting `total_s` seconds (600 s for the standard
/// 10-minute sequence): 5 s standing-start at zero speed, then for each waypoint a
/// ramp of 40% and a hold of 60% of an equal share of the remaining time.
pub fn gait_test_sequence(total_s: f64) -> Vec<CommandKey> {
    let w = waypoints();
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
            t: t + 0.4 * share,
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
        for axis in 0..3 {
            let lo = k
                .iter()
                .map(|c| c.target[axis])
                .fold(f64::INFINITY, f64::min);
            let hi = k
                .iter()
                .map(|c| c.target[axis])
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!([lo, hi], GRID_LIMITS[axis]);
        }
        // Some key has all three components non-zero.
        assert!(k.iter().any(|c| c.target.iter().all(|v| *v != 0.0)));
    }
}
