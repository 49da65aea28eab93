//! When a pushed robot that a reflex has stopped is *held standing*: a settled outcome,
//! so that a trial can end there instead of running out its time.
//!
//! A reflex that stops the gait and crouches keeps its activation up for seconds
//! (crouch, wait for standstill, stand up), so the robot never counts as "stable" by
//! [`crate::Run::end_when_stable_for`] (which needs every reflex idle and the trunk
//! within 10° of upright, and a crouch leans it further). Yet once the robot stands
//! still on its feet with its capture point inside the support polygon, the push is
//! over: the linear inverted pendulum's unstable mode grows as `exp(ω₀ t)` with
//! `ω₀ = √(g / z_com)` (about 5.7 s⁻¹ for Jupp, 1/ω₀ ≈ 0.17 s), so a robot that stays
//! still for many `1/ω₀` is not balanced on an edge but statically stable. How long
//! it must stay so is the caller's choice ([`crate::Run::end_when_held_for`]); the
//! experiments' default (2 s) also outlasts a reflex's stand-up from its crouch, in
//! which a robot at rest in the crouch can still fall.
//!
//! Judged on ground truth only (it decides when a *trial* ends; no plugin sees it).

use crate::ground_truth::GroundTruth;

/// Standard gravity, m/s² (as the plugins' pendulum models use it).
const G: f64 = 9.81;

/// The thresholds of [`is_held_standing`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeldStanding {
    /// Largest trunk roll/pitch rate magnitude, rad/s. 0.5: the lower end of walking
    /// sway rates (0.5–1 rad/s), above a reflex's stand-up from a crouch (about
    /// 0.25 rad/s on Jupp: 20° of lean undone in 1.44 s), so a robot rising from its
    /// crouch still counts, one tumbling in place does not. Stillness itself is the
    /// CoM's: its speed and its capture point below.
    pub max_trunk_rate: f64,
    /// Largest horizontal centre-of-mass speed, m/s. 0.05: a capture-point lead of
    /// about 9 mm at Jupp's CoM height, under a tenth of its sole's length.
    pub max_com_speed: f64,
    /// Smallest distance of the instantaneous capture point inside the true support
    /// polygon, m. 0.01: clear of the polygon's edge by more than the capture-point
    /// lead the speed limit allows.
    pub min_capture_margin: f64,
}

impl Default for HeldStanding {
    fn default() -> Self {
        Self {
            max_trunk_rate: 0.5,
            max_com_speed: 0.05,
            min_capture_margin: 0.01,
        }
    }
}

/// True when the robot stands on its feet with its CoM at rest: the gait is not stepping
/// (`walking` false), the robot has not fallen (`truth.fallen`: no trunk, head, pelvis
/// or arm on the ground), the trunk's roll and
/// pitch rates and the CoM's horizontal speed are within the limits, and the
/// instantaneous capture point `com + v / ω₀` lies inside `polygon` (ground plane,
/// world frame, counter-clockwise, as [`crate::Robot::support_polygon`]) by at least
/// `min_capture_margin`. An empty polygon (in the air, or unknown) is never held.
/// Other contacts (`truth.body_contact`: a knee or a foot's edge touching in a deep
/// crouch, as on Jupp) are allowed: they add support, and the polygon of the soles
/// alone that the capture point must lie in is then the stricter test.
pub fn is_held_standing(
    walking: bool,
    truth: &GroundTruth,
    polygon: &[[f64; 2]],
    limits: &HeldStanding,
) -> bool {
    if walking || truth.fallen || polygon.len() < 3 {
        return false;
    }
    if truth.roll_rate.hypot(truth.pitch_rate) >= limits.max_trunk_rate {
        return false;
    }
    let [vx, vy, _] = truth.com_velocity;
    if vx.hypot(vy) >= limits.max_com_speed {
        return false;
    }
    let height = truth.com[2];
    if height.is_nan() || height <= 0.0 {
        return false;
    }
    let omega = (G / height).sqrt();
    let capture = [truth.com[0] + vx / omega, truth.com[1] + vy / omega];
    polygon_margin(polygon, capture) >= limits.min_capture_margin
}

/// Signed distance of `p` to the border of the convex, counter-clockwise `polygon`,
/// m: positive inside, negative outside (the distance to the nearest edge's line,
/// which is exact inside and a lower bound of the depth outside). `-inf` for fewer
/// than three vertices; NaN coordinates give NaN.
pub fn polygon_margin(polygon: &[[f64; 2]], p: [f64; 2]) -> f64 {
    if polygon.len() < 3 {
        return f64::NEG_INFINITY;
    }
    let mut margin = f64::INFINITY;
    for (i, a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        if len == 0.0 {
            continue;
        }
        // Left of a counter-clockwise edge is inside.
        let d = (ex * (p[1] - a[1]) - ey * (p[0] - a[0])) / len;
        if d.is_nan() {
            return f64::NAN;
        }
        margin = margin.min(d);
    }
    margin
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<[f64; 2]> {
        vec![[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
    }

    fn still() -> GroundTruth {
        GroundTruth {
            com: [0.0, 0.0, 0.3],
            ..GroundTruth::default()
        }
    }

    #[test]
    fn margin_is_the_distance_to_the_nearest_edge() {
        let sq = square();
        assert!((polygon_margin(&sq, [0.0, 0.0]) - 0.1).abs() < 1e-12);
        assert!((polygon_margin(&sq, [0.07, 0.0]) - 0.03).abs() < 1e-12);
        assert!((polygon_margin(&sq, [0.15, 0.0]) + 0.05).abs() < 1e-12);
        assert_eq!(polygon_margin(&sq[..2], [0.0, 0.0]), f64::NEG_INFINITY);
        assert!(polygon_margin(&sq, [f64::NAN, 0.0]).is_nan());
    }

    #[test]
    fn a_still_robot_over_its_feet_is_held() {
        let l = HeldStanding::default();
        assert!(is_held_standing(false, &still(), &square(), &l));
    }

    #[test]
    fn each_condition_alone_breaks_it() {
        let l = HeldStanding::default();
        let sq = square();
        assert!(!is_held_standing(true, &still(), &sq, &l), "walking");
        assert!(
            !is_held_standing(false, &still(), &sq[..2], &l),
            "no polygon"
        );
        let mut t = still();
        t.body_contact = true;
        assert!(
            is_held_standing(false, &t, &sq, &l),
            "a knee down adds support"
        );
        let mut t = still();
        t.fallen = true;
        assert!(!is_held_standing(false, &t, &sq, &l), "fallen");
        let mut t = still();
        t.pitch_rate = 0.6;
        assert!(!is_held_standing(false, &t, &sq, &l), "trunk rotating");
        let mut t = still();
        t.com_velocity = [0.0, 0.06, 0.0];
        assert!(!is_held_standing(false, &t, &sq, &l), "CoM moving");
        let mut t = still();
        t.com = [0.095, 0.0, 0.3];
        assert!(!is_held_standing(false, &t, &sq, &l), "CoM at the edge");
        let mut t = still();
        t.com = [0.0, 0.0, f64::NAN];
        assert!(!is_held_standing(false, &t, &sq, &l), "unknown height");
    }

    #[test]
    fn the_capture_point_not_the_com_must_be_inside() {
        let l = HeldStanding::default();
        // CoM 2.5 cm inside, moving out at 0.04 m/s: the capture point leads by
        // 0.04 / √(9.81 / 0.3) ≈ 7 mm, leaving 1.8 cm: held. At 8.5 cm from the
        // centre it leaves 8 mm < 1 cm: not held.
        let mut t = still();
        t.com = [0.075, 0.0, 0.3];
        t.com_velocity = [0.04, 0.0, 0.0];
        assert!(is_held_standing(false, &t, &square(), &l));
        t.com = [0.085, 0.0, 0.3];
        assert!(!is_held_standing(false, &t, &square(), &l));
    }
}
