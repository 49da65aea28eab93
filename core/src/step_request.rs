//! Step requests: a reflex asks the gait where and when the current or next swing
//! foot lands, while walking as well as while stopping, and the robot says within
//! which limits it honours such requests.

use serde::{Deserialize, Serialize};

/// A leg of a biped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Leg {
    /// The left leg (index 0 in `[left, right]` arrays).
    Left,
    /// The right leg (index 1).
    Right,
}

impl Leg {
    /// Index in `[left, right]` arrays: 0 left, 1 right.
    pub fn index(self) -> usize {
        match self {
            Leg::Left => 0,
            Leg::Right => 1,
        }
    }

    /// The leg of index `i` (0 left, anything else right).
    pub fn from_index(i: usize) -> Self {
        if i == 0 { Leg::Left } else { Leg::Right }
    }

    /// The other leg.
    pub fn other(self) -> Self {
        match self {
            Leg::Left => Leg::Right,
            Leg::Right => Leg::Left,
        }
    }

    /// +1 for the left leg, −1 for the right: the sign of "outward" along y (left).
    pub fn side_sign(self) -> f64 {
        match self {
            Leg::Left => 1.0,
            Leg::Right => -1.0,
        }
    }
}

/// Where and when one swing foot should land, as asked by a reflex.
///
/// `landing` is the sole centre of the stepping foot at touchdown relative to the sole
/// centre of the standing foot, `[x, y]` in the ground frame H of the estimators
/// (z up along gravity, x the trunk's heading on the ground, y to its left), m. The
/// stance sole does not move while the other foot swings, so this is a fixed point on
/// the ground. A robot clamps it to its [`StepLimits`] (the legs never cross: the
/// lateral distance is at least `min_width` on the stepping leg's side).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRequest {
    /// The stepping leg: the one swinging now, or the one whose swing comes next.
    pub leg: Leg,
    /// Landing point of the stepping sole relative to the standing sole, H, m.
    pub landing: [f64; 2],
    /// Time from now to the touchdown, s; `None`: the gait's own timing. Clamped by
    /// the robot to what it can do ([`StepLimits::min_step_time`] for a step that
    /// begins now, [`StepLimits::max_step_time`]).
    #[serde(default)]
    pub touchdown_in: Option<f64>,
    /// The step after this one (the other leg), its landing relative to this step's
    /// landing point, H, m; used by the gait when this step lands before the reflex
    /// has sent a new request (e.g. within a control tick), and to keep stepping
    /// instead of freezing when a stop is under way. `None`: no following step asked.
    #[serde(default)]
    pub following: Option<[f64; 2]>,
}

impl StepRequest {
    /// Whether every number is finite (and the time, if given, not negative).
    pub fn is_valid(&self) -> bool {
        self.landing.iter().all(|v| v.is_finite())
            && self.touchdown_in.is_none_or(|t| t.is_finite() && t >= 0.0)
            && self
                .following
                .is_none_or(|f| f.iter().all(|v| v.is_finite()))
    }

    /// Tie-break key between requests of equally activated reflexes: the longer
    /// landing vector, then further forward, then further left, then the earlier
    /// touchdown, then the left leg (so the order of the reflex list never matters).
    pub fn key(&self) -> (f64, f64, f64, f64, u8) {
        (
            self.landing[0].hypot(self.landing[1]),
            self.landing[0],
            self.landing[1],
            -self.touchdown_in.unwrap_or(f64::INFINITY),
            u8::from(self.leg == Leg::Left),
        )
    }
}

/// What a robot's gait can do with a [`StepRequest`]; reported in
/// `RobotInfo::stepping` (`None`: the robot ignores step requests).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepLimits {
    /// Largest distance the stepping sole may land ahead of or behind the standing
    /// one, m.
    pub max_length: f64,
    /// Smallest lateral distance between the sole centres, on the stepping leg's
    /// side, m: closer, the legs would touch.
    pub min_width: f64,
    /// Largest lateral distance between the sole centres, m.
    pub max_width: f64,
    /// Shortest swing the gait can make, from lift-off to touchdown, s.
    pub min_step_time: f64,
    /// Longest swing the gait makes when asked to land later, s.
    pub max_step_time: f64,
    /// Share of a step (half a gait period) during which the swing foot is in the
    /// air at the gait's own timing, in (0, 1]: with the gait phase convention of
    /// `GaitReading` (the left leg swings while |Θ| < share·π/2, the right one while
    /// |Θ − π| < share·π/2), a reflex knows from Θ which foot swings and when it
    /// lands.
    pub swing_share: f64,
}

impl StepLimits {
    /// The stepping leg at gait phase `theta` (rad), if a foot is in the air at the
    /// gait's own timing, and the phase left until its touchdown, rad.
    pub fn swing_at(&self, theta: f64) -> Option<(Leg, f64)> {
        let sigma = self.swing_share * std::f64::consts::FRAC_PI_2;
        let left = crate::angle::wrap_angle(theta);
        let right = crate::angle::wrap_angle(theta - std::f64::consts::PI);
        if left.abs() < sigma {
            Some((Leg::Left, sigma - left))
        } else if right.abs() < sigma {
            Some((Leg::Right, sigma - right))
        } else {
            None
        }
    }

    /// The leg whose swing comes next at gait phase `theta` (the swinging one if a
    /// foot is in the air), and the phase until that swing begins (0 if it has), rad.
    pub fn next_swing(&self, theta: f64) -> (Leg, f64) {
        use std::f64::consts::{FRAC_PI_2, PI, TAU};
        if let Some((leg, _)) = self.swing_at(theta) {
            return (leg, 0.0);
        }
        let sigma = self.swing_share * FRAC_PI_2;
        let to_start = |psi: f64| (-sigma - crate::angle::wrap_angle(psi)).rem_euclid(TAU);
        let (l, r) = (to_start(theta), to_start(theta - PI));
        if l <= r {
            (Leg::Left, l)
        } else {
            (Leg::Right, r)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn limits() -> StepLimits {
        StepLimits {
            max_length: 0.12,
            min_width: 0.07,
            max_width: 0.16,
            min_step_time: 0.12,
            max_step_time: 0.4,
            swing_share: 0.9,
        }
    }

    #[test]
    fn the_swinging_leg_follows_the_phase_convention() {
        let l = limits();
        let sigma = 0.9 * FRAC_PI_2;
        let (leg, left) = l.swing_at(0.0).expect("left swings at 0");
        assert_eq!(leg, Leg::Left);
        assert!((left - sigma).abs() < 1e-12);
        assert_eq!(l.swing_at(PI - 0.1).map(|s| s.0), Some(Leg::Right));
        assert_eq!(l.swing_at(-PI + 0.1).map(|s| s.0), Some(Leg::Right));
        // Double support around ±π/2.
        assert_eq!(l.swing_at(FRAC_PI_2), None);
        assert_eq!(l.swing_at(-FRAC_PI_2), None);
        // After the left touchdown (Θ just past σ) the right leg is next.
        let (next, wait) = l.next_swing(FRAC_PI_2);
        assert_eq!(next, Leg::Right);
        assert!((wait - (PI - sigma - FRAC_PI_2)).abs() < 1e-12, "{wait}");
        assert_eq!(l.next_swing(-FRAC_PI_2).0, Leg::Left);
        assert_eq!(l.next_swing(0.3), (Leg::Left, 0.0));
    }

    #[test]
    fn requests_are_checked_and_keyed() {
        let r = StepRequest {
            leg: Leg::Left,
            landing: [0.02, 0.1],
            touchdown_in: Some(0.1),
            following: None,
        };
        assert!(r.is_valid());
        assert!(
            !StepRequest {
                touchdown_in: Some(-1.0),
                ..r
            }
            .is_valid()
        );
        assert!(
            !StepRequest {
                following: Some([f64::NAN, 0.0]),
                ..r
            }
            .is_valid()
        );
        let wider = StepRequest {
            landing: [0.02, 0.12],
            ..r
        };
        assert!(wider.key() > r.key());
        assert_eq!(Leg::Left.other(), Leg::Right);
        assert_eq!(Leg::from_index(1), Leg::Right);
    }
}
