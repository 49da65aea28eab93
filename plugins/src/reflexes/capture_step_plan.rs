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
//! N-step capturability with N = 1), if the shifted landing is within reach. A real
//! foot is not a point: its centre of pressure moves towards the push, so the
//! growth is carried with the deviation's measured rate ([`predict`]), and the step
//! is shifted by a share of it ([`PlanConfig::gain`]).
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

/// What to do when the swing foot would have to cross the standing one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Crossing {
    /// Let the gait's own step land and plan the next step of the other leg (the
    /// one on the side the capture point goes to) when its swing comes.
    Wait,
    /// A short quick step beside the standing foot, the other leg to follow.
    QuickStep,
}

/// Config of the capture-step planner (part of `capture_step`'s config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanConfig {
    /// Predicted deviation at the touchdown, `[sagittal, lateral]`, m, below which
    /// the gait's own step captures the robot and no step is asked for (default
    /// `[0.03, 0.02]`: about three times the largest deviation the estimate shows in
    /// undisturbed walking on Jupp, 8 mm sagittal and 6.5 mm lateral).
    pub threshold: [f64; 2],
    /// Share of the predicted deviation the step is shifted by, `[sagittal,
    /// lateral]` (default `[0.5, 0.5]`; 1 is the point-mass pendulum's deadbeat
    /// step, which on Jupp overshoots: the body's own recovery through the ankles
    /// and the gait's weight shift takes part of the deviation back after the
    /// touchdown: of 72 sideways pushes at command 0.5, 14 fell at 0.5 and 56 at 1;
    /// measurements: docs/jupp.md, "PlanConfig::gain", and
    /// examples/capture_step/README.md).
    pub gain: [f64; 2],
    /// Time a foot needs between touchdowns besides its swing (the double support),
    /// s, for predicting the following step (default 0.03).
    pub double_support_s: f64,
    /// The crossing case (default `Wait`).
    pub crossing: Crossing,
}

impl Default for PlanConfig {
    fn default() -> Self {
        Self {
            threshold: [0.03, 0.02],
            gain: [0.5, 0.5],
            double_support_s: 0.03,
            crossing: Crossing::Wait,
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
    /// Its rate of change, m/s (measured over the last few control ticks).
    pub deviation_rate: [f64; 2],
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

/// The deviation `t` from now (s, ≥ 0) of a capture-point deviation `d` (m) that
/// changes at `rate` (m/s) now, by the pendulum: `ξ̇ = ω(ξ − p)` gives the
/// centre-of-pressure offset the robot effectively has, `δp = d − ḋ/ω`, so
/// `d(t) = δp + (d − δp)·e^{ωt} = d + (ḋ/ω)(e^{ωt} − 1)`. With the measured rate
/// instead of an assumed foot, the prediction includes what the ankles and the gait
/// already do against the push: a deviation the robot is taking back (ḋ against
/// d) is predicted to shrink. `ω` ≤ 0 falls back to the linear `d + ḋ·t`.
pub fn predict(d: [f64; 2], rate: [f64; 2], omega: f64, t: f64) -> [f64; 2] {
    let t = t.max(0.0);
    let k = if omega > 0.0 {
        ((omega * t).exp() - 1.0) / omega
    } else {
        t
    };
    [0, 1].map(|i| d[i] + rate[i] * k)
}

/// The capture step for `s`, or `None` when the predicted deviation at the gait's
/// own touchdown is below the threshold (the gait's own step captures the robot).
pub fn plan_step(s: &StepSituation, limits: &StepLimits, cfg: &PlanConfig) -> Option<Plan> {
    let grow = |t: f64| (s.omega * t.max(0.0)).exp();
    let at = |t: f64| predict(s.deviation, s.deviation_rate, s.omega, t);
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
    // Waiting, a step never lands closer to the standing foot than the gait's own
    // (nor than the robot's minimum): an inward deviation is the other leg's.
    let inner = match cfg.crossing {
        Crossing::Wait => limits.min_width.max(sgn * s.nominal_landing[1]),
        Crossing::QuickStep => limits.min_width,
    };
    let crosses = |w: [f64; 2]| sgn * w[1] < inner;
    if cfg.crossing == Crossing::Wait && crosses(want(own)) {
        // The lateral part waits for the other leg; the sagittal part, if any, is
        // taken by this step at the gait's own timing.
        if own[0].abs() < cfg.threshold[0] {
            return None;
        }
        let w = want([own[0], 0.0]);
        return Some(Plan {
            request: StepRequest {
                leg: s.leg,
                landing: [
                    w[0].clamp(-limits.max_length, limits.max_length),
                    sgn * (sgn * w[1]).clamp(inner, limits.max_width.max(inner)),
                ],
                touchdown_in: None,
                following: None,
            },
            kind: PlanKind::Single,
            predicted: own,
        });
    }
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

    /// The pendulum's deadbeat planner (gain 1), quick steps in the crossing case.
    fn theory() -> PlanConfig {
        PlanConfig {
            gain: [1.0, 1.0],
            crossing: Crossing::QuickStep,
            ..PlanConfig::default()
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
            deviation_rate: dev.map(|d| 5.7 * d),
            nominal_landing: [0.04, y],
            nominal_following: [0.04, -y],
            omega: 5.7,
        }
    }

    #[test]
    fn small_deviations_leave_the_gait_alone() {
        let p = plan_step(&situation([0.002, -0.001], Leg::Left), &limits(), &theory());
        assert_eq!(p, None);
    }

    #[test]
    fn without_a_threshold_a_vanished_deviation_plans_the_undisturbed_landing() {
        // What `capture_step`'s `follow_back` re-plans with: no threshold, so a
        // deviation back at zero asks for the gait's own landing (with the default
        // `Wait`, an inward deviation too, as no step lands inward of it).
        let cfg = PlanConfig {
            threshold: [0.0; 2],
            ..PlanConfig::default()
        };
        for leg in [Leg::Left, Leg::Right] {
            for dev in [[0.0, 0.0], [0.0, -leg.side_sign() * 0.002]] {
                let s = situation(dev, leg);
                let p = plan_step(&s, &limits(), &cfg).expect("a plan");
                assert_eq!(p.request.landing, s.nominal_landing, "{leg:?} {dev:?}");
                assert_eq!(p.request.touchdown_in, None);
            }
        }
    }

    #[test]
    fn a_push_towards_the_swing_side_steps_out_wider_at_the_gait_timing() {
        // Pushed left while the left leg swings: 1 cm now, e^{5.7·0.2} = 3.13 at the
        // touchdown.
        let p =
            plan_step(&situation([0.0, 0.01], Leg::Left), &limits(), &theory()).expect("a step");
        assert_eq!(p.kind, PlanKind::Single);
        let grown = 0.01 * (5.7f64 * 0.2).exp();
        assert!(
            (p.request.landing[1] - (0.09 + grown)).abs() < 1e-12,
            "{p:?}"
        );
        assert_eq!(p.request.touchdown_in, None);
        assert_eq!(p.request.following, None);
    }

    #[test]
    fn a_push_towards_the_stance_side_never_crosses_and_asks_the_other_leg() {
        // Pushed left while the right leg swings (left stands): the right foot may
        // come no closer than the minimum width, early, and the left one steps out.
        for dev in [0.01, 0.03, 0.1] {
            let p = plan_step(&situation([0.0, dev], Leg::Right), &limits(), &theory())
                .expect("a step");
            let y = p.request.landing[1];
            assert!(
                y <= -limits().min_width + 1e-12,
                "dev {dev}: landing {y} crosses"
            );
            if dev * (5.7f64 * 0.12).exp() > 0.09 - 0.07 {
                assert_eq!(p.kind, PlanKind::Crossing, "dev {dev}");
                assert_eq!(p.request.touchdown_in, Some(0.12));
                let f = p.request.following.expect("the left leg steps next");
                assert!(
                    f[1] > 0.09,
                    "dev {dev}: the left foot steps out wider: {f:?}"
                );
            }
        }
    }

    #[test]
    fn waiting_in_the_crossing_case_leaves_the_lateral_part_to_the_other_leg() {
        let wait = PlanConfig {
            crossing: Crossing::Wait,
            ..theory()
        };
        // Pushed left while the right leg swings: nothing asked of the right leg...
        assert_eq!(
            plan_step(&situation([0.0, 0.02], Leg::Right), &limits(), &wait),
            None
        );
        // ...unless there is a sagittal part, which it takes at its own timing,
        // beside the standing foot at most.
        let p = plan_step(&situation([0.02, 0.05], Leg::Right), &limits(), &wait).expect("x");
        assert!(
            p.request.landing[0] > 0.04 && p.request.landing[1] <= -0.07,
            "{p:?}"
        );
        assert_eq!(p.request.touchdown_in, None);
        // The left leg, next, steps out.
        let p = plan_step(&situation([0.0, 0.02], Leg::Left), &limits(), &wait).expect("y");
        assert!(p.request.landing[1] > 0.09);
    }

    #[test]
    fn the_prediction_follows_the_pendulum_and_the_measured_rate() {
        // A point foot: rate ω·d, so d·e^{ωt}.
        let d = predict([0.01, -0.02], [0.057, -0.114], 5.7, 0.2);
        let g = (5.7f64 * 0.2).exp();
        assert!((d[0] - 0.01 * g).abs() < 1e-12 && (d[1] + 0.02 * g).abs() < 1e-12);
        // A deviation being taken back shrinks; no rate, no change.
        assert!(predict([0.02, 0.0], [-0.1, 0.0], 5.7, 0.1)[0] < 0.02);
        assert_eq!(predict([0.02, 0.0], [0.0, 0.0], 5.7, 0.3), [0.02, 0.0]);
        assert_eq!(
            predict([0.02, 0.0], [0.1, 0.0], 0.0, 0.3)[0],
            0.02 + 0.1 * 0.3
        );
    }

    #[test]
    fn a_push_from_behind_steps_longer_and_earlier_when_out_of_reach() {
        // 1 cm forward: 3.1 cm more step at the own timing, within reach.
        let p =
            plan_step(&situation([0.01, 0.0], Leg::Left), &limits(), &theory()).expect("a step");
        assert_eq!(p.kind, PlanKind::Single);
        assert!(p.request.landing[0] > 0.07);
        // 4 cm forward: beyond reach at the own timing (16.5 cm), within it when
        // the foot lands at the earliest (11.9 cm): an earlier, longer step.
        let p =
            plan_step(&situation([0.04, 0.0], Leg::Left), &limits(), &theory()).expect("a step");
        assert_eq!(p.kind, PlanKind::Single);
        assert_eq!(p.request.touchdown_in, Some(0.12));
        assert!((p.request.landing[0] - (0.04 + 0.04 * (5.7f64 * 0.12).exp())).abs() < 1e-12);
        // 6 cm: beyond reach even then: the longest step, as early as possible,
        // and the other leg to follow further forward.
        let p =
            plan_step(&situation([0.06, 0.0], Leg::Left), &limits(), &theory()).expect("a step");
        assert_eq!(p.kind, PlanKind::Several);
        assert_eq!(p.request.touchdown_in, Some(0.12));
        assert_eq!(p.request.landing[0], 0.12);
        assert!(p.request.following.expect("next")[0] > 0.04);
    }

    #[test]
    fn a_push_from_the_front_steps_shorter_or_back() {
        let p =
            plan_step(&situation([-0.015, 0.0], Leg::Right), &limits(), &theory()).expect("a step");
        assert!(p.request.landing[0] < 0.0, "{p:?}");
        assert!(p.request.landing[1] <= -0.07);
    }
}
