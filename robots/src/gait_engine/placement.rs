//! Step placement: the corrections that land a targeted stop step or a requested
//! step where asked ([`Placement`]), and the leg geometry they use
//! ([`StepGeometry`]).

use std::f64::consts::{PI, TAU};
use upright_core::angle::wrap_angle as wrap;

use upright_core::{StepRequest, StepTarget};

use super::{GaitEngine, Mode, landed_weight};
use crate::leg_ik::LegInterface;

/// The leg geometry the gait needs to turn a step target (m, in the level frame) into
/// leg angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepGeometry {
    /// Hip–ankle length of the straight leg, m.
    pub leg_length: f64,
    /// Lateral position of the left `[0]` and right `[1]` hip point relative to the
    /// pelvis, m (y left).
    pub hip_y: [f64; 2],
}

impl Default for StepGeometry {
    /// Jupp's (`data/jupp.urdf`).
    fn default() -> Self {
        Self {
            leg_length: 0.26,
            hip_y: [0.037, -0.037],
        }
    }
}

/// A leg's placement correction for a targeted stop step, rad added to the pattern's
/// leg pitch and roll.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Placement {
    /// Correction when this step began (the previous step's, if any).
    pub(super) from: [f64; 2],
    /// Correction at touchdown (updated from the target each tick of the swing).
    pub(super) goal: [f64; 2],
    /// Swing coordinate at which the blend from `from` to `goal` began.
    pub(super) s0: f64,
    /// The foot has landed: the correction is `goal`.
    pub(super) landed: bool,
    /// The target is no longer followed.
    pub(super) latched: bool,
    /// A step request's step made while walking: at touchdown its correction
    /// becomes the leg's offset (kept while the foot stands, blended out during its
    /// next swing).
    pub(super) requested: bool,
}

impl Placement {
    /// The correction at swing coordinate `s` and swing progress `progress` (< 0 in
    /// support) of its leg: `from` before the swing, blended to `goal` from `s0` on,
    /// `goal` once landed or when the gait is not stepping.
    pub(super) fn at(&self, s: f64, progress: f64, stepping: bool) -> [f64; 2] {
        let w = if self.landed || !stepping {
            1.0
        } else if progress >= 0.0 && self.s0 < 1.0 {
            ((s - self.s0) / (1.0 - self.s0)).clamp(0.0, 1.0)
        } else if progress >= 0.0 {
            1.0
        } else {
            0.0
        };
        [0, 1].map(|k| self.from[k] + w * (self.goal[k] - self.from[k]))
    }
}

impl GaitEngine {
    /// Places and times the step `req` asks for (nothing, and the gait's own timing,
    /// for `None`). The landing is followed until
    /// [`StepParams::replan_until`](super::StepParams::replan_until) of the swing,
    /// each change blended in from the correction the foot has then, so the foot
    /// moves smoothly; the phase rate is set so that the touchdown comes
    /// `touchdown_in` from now, within the step-time limits.
    pub(super) fn follow_request(&mut self, req: Option<&StepRequest>) {
        self.rate = 1.0;
        let Some(r) = req else {
            return;
        };
        let leg = r.leg.index();
        let sigma = self.p.sigma();
        let psi = self.leg_phase(leg);
        let swinging = psi.abs() < sigma;
        let other_swinging = self.leg_phase(1 - leg).abs() < sigma;
        let progress = if swinging {
            (psi + sigma) / (2.0 * sigma)
        } else {
            0.0
        };
        let walking = matches!(self.mode, Mode::Walking);
        if self.place[leg].is_none_or(|p| p.landed) {
            let from = self.place[leg].map_or([0.0; 2], |p| p.goal);
            let s0 = if swinging {
                self.leg_pattern(leg).0
            } else {
                -1.0
            };
            self.place[leg] = Some(Placement {
                from,
                goal: from,
                s0,
                landed: false,
                latched: false,
                requested: walking,
            });
        }
        if progress <= self.p.steps.replan_until {
            let goal = self.landing_goal(leg, r.landing);
            let now = self.correction_now(leg);
            let s_now = self.leg_pattern(leg).0;
            if let Some(p) = &mut self.place[leg]
                && p.goal != goal
            {
                if swinging {
                    p.from = now;
                    p.s0 = s_now;
                }
                p.goal = goal;
                p.latched = true;
            }
        }
        let Some(t) = r.touchdown_in else {
            return;
        };
        // Phase left to the touchdown of the requested leg.
        let left = if swinging {
            sigma - psi
        } else if other_swinging {
            return;
        } else {
            (-sigma - psi).rem_euclid(TAU) + 2.0 * sigma
        };
        let own = TAU * self.p.frequency_hz;
        let swing_s = 2.0 * sigma / own;
        let hi = swing_s / self.p.steps.min_step_time;
        let lo = swing_s / self.p.steps.max_step_time;
        self.rate = (left / (own * t.max(1e-6))).clamp(lo, hi);
    }

    /// The correction (leg pitch, leg roll) leg `side`'s placement gives now.
    fn correction_now(&self, side: usize) -> [f64; 2] {
        let Some(p) = &self.place[side] else {
            return [0.0; 2];
        };
        let (s, _, _, progress) = self.leg_pattern(side);
        p.at(s, progress, self.stepping())
    }

    /// Starts a targeted step of leg `side` whose blend begins at swing coordinate
    /// `s0`, from the correction the leg has now.
    pub(super) fn start_placement(&mut self, side: usize, s0: f64) {
        let from = self.place[side].map_or([0.0; 2], |p| p.goal);
        self.place[side] = Some(Placement {
            from,
            goal: from,
            s0,
            landed: false,
            latched: false,
            requested: false,
        });
    }

    /// The pattern's posture of leg `side` at gait phase `theta` with the current
    /// speed, amplitude and dynamic scale, without stop corrections or offsets.
    fn pattern_at(&self, theta: f64, side: usize) -> LegInterface {
        let mut g = self.clone();
        g.theta = theta;
        g.extra = None;
        g.place = [None; 2];
        g.offsets = [LegInterface::default(); 2];
        g.legs_now()[side]
    }

    /// Sole centre of a leg posture relative to the pelvis, level frame, m (x, y).
    fn sole_xy(&self, side: usize, li: &LegInterface) -> [f64; 2] {
        let l = self.geom.leg_length * (1.0 - li.extension);
        [
            -l * li.leg_pitch.sin() * li.leg_roll.cos(),
            self.geom.hip_y[side] + l * li.leg_roll.sin(),
        ]
    }

    /// Updates the touchdown correction of stepping leg `leg` so that its sole lands
    /// shifted by the target from where the gait would put it (the normal step made
    /// `last_step_factor` longer), clamped to the allowed step relative to the
    /// standing foot, and records the shortfall. Does nothing once the step's target
    /// is latched.
    pub(super) fn track_target(&mut self, leg: usize, t: &StepTarget) {
        if !t.is_finite() || self.place[leg].is_none_or(|p| p.landed || p.latched) {
            return;
        }
        let st = 1 - leg;
        let sigma = self.p.sigma();
        let theta_td = if leg == 0 { sigma } else { wrap(sigma + PI) };
        let mut stance = self.pattern_at(theta_td, st);
        if let Some(p) = self.place[st] {
            stance.leg_pitch += p.goal[0];
            stance.leg_roll += p.goal[1];
        }
        let swing = self.pattern_at(theta_td, leg);
        let nominal = LegInterface {
            leg_pitch: swing.leg_pitch * self.p.stop.last_step_factor,
            ..swing
        };
        let stance_xy = self.sole_xy(st, &stance);
        let nominal_xy = self.sole_xy(leg, &nominal);
        let want = [
            nominal_xy[0] + t.shift[0] - stance_xy[0],
            nominal_xy[1] + t.shift[1] - stance_xy[1],
        ];
        let (goal, shortfall) = self.goal_for(leg, &swing, stance_xy, want);
        self.shortfall = shortfall;
        if let Some(p) = &mut self.place[leg] {
            p.goal = goal;
        }
    }

    /// The touchdown correction (leg pitch, leg roll added to the pattern's `swing`
    /// posture at touchdown) that lands leg `leg`'s sole at `want` from the standing
    /// sole at `stance_xy` (pelvis level frame), clamped to the allowed step (never
    /// across the standing foot), and the shortfall towards `want`, m.
    fn goal_for(
        &self,
        leg: usize,
        swing: &LegInterface,
        stance_xy: [f64; 2],
        want: [f64; 2],
    ) -> ([f64; 2], [f64; 2]) {
        let stop = &self.p.stop;
        let dx = want[0].clamp(-stop.max_step_x, stop.max_step_x);
        // Left of the standing foot for the left leg, right of it for the right one.
        let sgn = if leg == 0 { 1.0 } else { -1.0 };
        let dy = sgn * (sgn * want[1]).clamp(stop.min_foot_gap, stop.max_step_y);
        let shortfall = [(want[0] - dx).abs(), (want[1] - dy).abs()];
        let l = self.geom.leg_length * (1.0 - swing.extension);
        let x = stance_xy[0] + dx;
        let y = stance_xy[1] + dy - self.geom.hip_y[leg];
        let roll = (y / l).clamp(-0.95, 0.95).asin();
        let pitch = (-x / (l * roll.cos())).clamp(-0.95, 0.95).asin();
        ([pitch - swing.leg_pitch, roll - swing.leg_roll], shortfall)
    }

    /// The touchdown correction of leg `leg` for a requested landing point relative
    /// to the standing sole (H taken as the pelvis level frame, the trunk's heading),
    /// m; records the shortfall.
    fn landing_goal(&mut self, leg: usize, landing: [f64; 2]) -> [f64; 2] {
        let st = 1 - leg;
        let sigma = self.p.sigma();
        let theta_td = if leg == 0 { sigma } else { wrap(sigma + PI) };
        let mut stance = self.pattern_at(theta_td, st);
        let o = self.offsets[st];
        stance.leg_pitch += o.leg_pitch;
        stance.leg_roll += o.leg_roll;
        if let Some(c) = self.landed[st] {
            let mut g = self.clone();
            g.theta = theta_td;
            let w = landed_weight(g.leg_pattern(st).0);
            stance.leg_pitch += w * c[0];
            stance.leg_roll += w * c[1];
        }
        if let Some(p) = self.place[st] {
            stance.leg_pitch += p.goal[0];
            stance.leg_roll += p.goal[1];
        }
        let swing = self.pattern_at(theta_td, leg);
        let stance_xy = self.sole_xy(st, &stance);
        let (goal, shortfall) = self.goal_for(leg, &swing, stance_xy, landing);
        self.shortfall = shortfall;
        goal
    }

    /// Latches the target of stepping leg `leg` once its swing has begun (with
    /// `StopParams::latch_target`).
    pub(super) fn latch_if_swinging(&mut self, leg: usize) {
        let swinging = self.leg_phase(leg).abs() < self.p.sigma();
        if let Some(p) = &mut self.place[leg]
            && self.p.stop.latch_target
            && swinging
            && !p.landed
        {
            p.latched = true;
        }
    }
}
