//! Where and when a capture step lands: the linear inverted pendulum's divergent
//! component of motion (the capture point) carried to the touchdown.
//!
//! While one foot stands, the capture point ξ of the LIPM moves away from the
//! centre of pressure p as `ξ(t) − p = (ξ(0) − p)·e^{ωt}`, ω = sqrt(g/z). A push
//! changes ξ by a deviation δ (measured against the value ξ has at the same gait
//! phase in undisturbed walking, so the gait's own swing of ξ cancels), and δ grows
//! by the same factor: at a touchdown `T` from now it is `δ·e^{ωT}`. A foot that lands
//! shifted by that much from its undisturbed landing point puts ξ where the gait
//! expects it relative to the new stance foot, so the gait walks on undisturbed from
//! there: one step captures the push (Pratt et al. 2006; Koolen et al. 2012, the
//! N-step capturability with N = 1), if the shifted landing is within reach.
//!
//! When it is not, the landing is clamped and the rest is left to the next step of
//! the other leg, as early as the gait can: a push towards the standing leg (the
//! swing foot would have to cross it: a short quick step beside it, then a wide one
//! with the other leg; the crossing case of Missura and Behnke's capture steps) or
//! one too large for one step. Stepping earlier also lets δ grow less, so a step
//! that cannot reach at the gait's own timing is planned at the earliest touchdown.

use serde::{Deserialize, Serialize};
use upright_core::config::{Validate, check};
use upright_core::{FieldError, Leg, StepLimits, StepRequest};

/// Config of the capture-step planner (part of `capture_step`'s config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanConfig {
    /// Predicted deviation at the touchdown, `[sagittal, lateral]`, m, below which
    /// the gait's own step captures the robot and no step is asked for (default
    /// `[0.03, 0.02]`: about three times the largest deviation the estimate shows in
    /// undisturbed walking on Jupp, see docs/experiments.md).
    pub threshold: [f64; 2],
    /// Share of the predicted deviation the step is shifted by, `[sagittal,
    /// lateral]` (default `[1.0, 1.0]`: the LIPM's deadbeat step).
    pub gain: [f64; 2],
    /// Time a foot needs between touchdowns besides its swing (the double support),
    /// s, for predicting the following step (default 0.03).
    pub double_support_s: f64,
}

impl Default for PlanConfig {
    fn default() -> Self {
        Self {
            threshold: [0.03, 0.02],
            gain: [1.0, 1.0],
            double_support_s: 0.03,
        }
    }
}

impl Validate for PlanConfig {
    fn validate(&self) -> Result<(), FieldError> {
        for k in 0..2 {
            check::in_range(&format!("plan.threshold[{k}]"), self.threshold[k], 0.0, 1.0)?;
            check::in_range(&format!("plan.gain[{k}]"), self.gain[k], 0.0, 5.0)?;
        }
        check::in_range("plan.double_support_s", self.double_support_s, 0.0, 1.0)
    }
}

/// What the planner knows about the coming step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSituation {
    /// The stepping leg (swinging now, or next to swing).
    pub leg: Leg,
    /// Time to its touchdown at the gait's own timing, s.
    pub time_to_touchdown: f64,
    /// Time to its touchdown at the fastest swing the robot allows, s.
    pub earliest_touchdown: f64,
    /// Capture-point deviation from undisturbed walking now, `[x, y]` in H, m.
    pub deviation: [f64; 2],
    /// Undisturbed landing point of the stepping sole relative to the standing one,
    /// H, m.
    pub nominal_landing: [f64; 2],
    /// Undisturbed landing point of the other leg's following step relative to this
    /// step's landing, H, m.
    pub nominal_following: [f64; 2],
    /// Pendulum constant ω = sqrt(g / z), 1/s.
    pub omega: f64,
}

/// Why a step is asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanKind {
    /// One shifted step reaches: the robot is captured by it.
    Single = 1,
    /// The swing foot would have to cross the standing one: a short quick step
    /// beside it, the other leg to step out next.
    Crossing = 2,
    /// Beyond one step's reach: the longest step now, as early as possible, and more.
    Several = 3,
}

/// A planned capture step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// The request for the gait.
    pub request: StepRequest,
    /// Why.
    pub kind: PlanKind,
    /// The deviation predicted at the planned touchdown, H, m.
    pub predicted: [f64; 2],
}

/// The capture step for `s`, or `None` when the predicted deviation at the gait's
/// own touchdown is below the threshold (the gait's own step captures the robot).
pub fn plan_step(s: &StepSituation, limits: &StepLimits, cfg: &PlanConfig) -> Option<Plan> {
    let grow = |t: f64| (s.omega * t.max(0.0)).exp();
    let at = |t: f64| s.deviation.map(|d| d * grow(t));
    let own = at(s.time_to_touchdown);
    if own[0].abs() < cfg.threshold[0] && own[1].abs() < cfg.threshold[1] {
        return None;
    }
    let want = |pred: [f64; 2]| {
        [
            s.nominal_landing[0] + cfg.gain[0] * pred[0],
            s.nominal_landing[1] + cfg.gain[1] * pred[1],
        ]
    };
    let sgn = s.leg.side_sign();
    let reach = |w: [f64; 2]| {
        w[0].abs() <= limits.max_length
            && sgn * w[1] >= limits.min_width
            && sgn * w[1] <= limits.max_width
    };
    let (mut t, mut pred) = (Some(s.time_to_touchdown), own);
    if !reach(want(own)) {
        t = Some(s.earliest_touchdown.min(s.time_to_touchdown));
        pred = at(s.earliest_touchdown.min(s.time_to_touchdown));
    }
    let w = want(pred);
    let landing = [
        w[0].clamp(-limits.max_length, limits.max_length),
        sgn * (sgn * w[1]).clamp(limits.min_width, limits.max_width),
    ];
    let kind = if reach(w) {
        PlanKind::Single
    } else if sgn * w[1] < limits.min_width {
        PlanKind::Crossing
    } else {
        PlanKind::Several
    };
    let following = (kind != PlanKind::Single).then(|| {
        // What this step leaves, carried through the other leg's fastest step.
        let g = grow(limits.min_step_time + cfg.double_support_s);
        [0, 1].map(|k| s.nominal_following[k] + cfg.gain[k] * (w[k] - landing[k]) * g)
    });
    if kind == PlanKind::Single && t == Some(s.time_to_touchdown) {
        t = None;
    }
    Some(Plan {
        request: StepRequest {
            leg: s.leg,
            landing,
            touchdown_in: t,
            following,
        },
        kind,
        predicted: pred,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> StepLimits {
        StepLimits {
            max_length: 0.12,
            min_width: 0.07,
            max_width: 0.16,
            min_step_time: 0.16,
            max_step_time: 0.4,
            swing_share: 0.9,
        }
    }

    /// Left leg stepping, 0.2 s before its own touchdown, nominal 4 cm ahead and
    /// 9 cm to the left.
    fn situation(dev: [f64; 2], leg: Leg) -> StepSituation {
        let y = leg.side_sign() * 0.09;
        StepSituation {
            leg,
            time_to_touchdown: 0.2,
            earliest_touchdown: 0.12,
            deviation: dev,
            nominal_landing: [0.04, y],
            nominal_following: [0.04, -y],
            omega: 5.7,
        }
    }

    #[test]
    fn small_deviations_leave_the_gait_alone() {
        let p = plan_step(&situation([0.002, -0.001], Leg::Left), &limits(), &PlanConfig::default());
        assert_eq!(p, None);
    }

    #[test]
    fn a_push_towards_the_swing_side_steps_out_wider_at_the_gait_timing() {
        // Pushed left while the left leg swings: 1 cm now, e^{5.7·0.2} = 3.13 at the
        // touchdown.
        let p = plan_step(&situation([0.0, 0.01], Leg::Left), &limits(), &PlanConfig::default())
            .expect("a step");
        assert_eq!(p.kind, PlanKind::Single);
        let grown = 0.01 * (5.7f64 * 0.2).exp();
        assert!((p.request.landing[1] - (0.09 + grown)).abs() < 1e-12, "{p:?}");
        assert_eq!(p.request.touchdown_in, None);
        assert_eq!(p.request.following, None);
    }

    #[test]
    fn a_push_towards_the_stance_side_never_crosses_and_asks_the_other_leg() {
        // Pushed left while the right leg swings (left stands): the right foot may
        // come no closer than the minimum width, early, and the left one steps out.
        for dev in [0.005, 0.01, 0.03, 0.1] {
            let p = plan_step(&situation([0.0, dev], Leg::Right), &limits(), &PlanConfig::default())
                .expect("a step");
            let y = p.request.landing[1];
            assert!(y <= -limits().min_width + 1e-12, "dev {dev}: landing {y} crosses");
            if dev * (5.7f64 * 0.12).exp() > 0.09 - 0.07 {
                assert_eq!(p.kind, PlanKind::Crossing, "dev {dev}");
                assert_eq!(p.request.touchdown_in, Some(0.12));
                let f = p.request.following.expect("the left leg steps next");
                assert!(f[1] > 0.09, "dev {dev}: the left foot steps out wider: {f:?}");
            }
        }
    }

    #[test]
    fn a_push_from_behind_steps_longer_and_earlier_when_out_of_reach() {
        // 1 cm forward: 3.1 cm more step at the own timing, within reach.
        let p = plan_step(&situation([0.01, 0.0], Leg::Left), &limits(), &PlanConfig::default())
            .expect("a step");
        assert_eq!(p.kind, PlanKind::Single);
        assert!(p.request.landing[0] > 0.07);
        // 4 cm forward: beyond reach at the own timing, so as early as possible
        // and as long as allowed, the other leg to follow.
        let p = plan_step(&situation([0.04, 0.0], Leg::Left), &limits(), &PlanConfig::default())
            .expect("a step");
        assert_eq!(p.kind, PlanKind::Several);
        assert_eq!(p.request.touchdown_in, Some(0.12));
        assert_eq!(p.request.landing[0], 0.12);
        assert!(p.request.following.expect("next")[0] > 0.04);
    }

    #[test]
    fn a_push_from_the_front_steps_shorter_or_back() {
        let p = plan_step(&situation([-0.015, 0.0], Leg::Right), &limits(), &PlanConfig::default())
            .expect("a step");
        assert!(p.request.landing[0] < 0.0, "{p:?}");
        assert!(p.request.landing[1] <= -0.07);
    }
}
