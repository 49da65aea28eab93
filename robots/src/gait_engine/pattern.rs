//! The gait pattern: the phase and the legs' motion primitives (weight shift,
//! shortening, loading, swing and return), the stop's longer last step and the
//! posture.

use std::f64::consts::{PI, TAU};
use upright_core::angle::wrap_angle as wrap;

use upright_core::StepRequest;

use super::{GaitEngine, GaitOutput, Mode};
use crate::leg_ik::LegInterface;

/// Weight of a landed requested step's correction at swing coordinate `s` of the
/// standing leg (1 at its touchdown, `s` = 1; 0 at its lift-off, `s` = −1): the
/// correction placed the foot where the capture point goes, relative to where the
/// body was; once the body stands over it the stance leg goes back to the gait's
/// pattern, so the pelvis is not held off the new stance foot by the correction.
pub(super) fn landed_weight(s: f64) -> f64 {
    (0.5 * (1.0 + s)).clamp(0.0, 1.0)
}

pub(super) fn sub(a: &LegInterface, b: &LegInterface) -> LegInterface {
    LegInterface {
        extension: a.extension - b.extension,
        leg_roll: a.leg_roll - b.leg_roll,
        leg_pitch: a.leg_pitch - b.leg_pitch,
        leg_yaw: a.leg_yaw - b.leg_yaw,
        foot_roll: a.foot_roll - b.foot_roll,
        foot_pitch: a.foot_pitch - b.foot_pitch,
    }
}

fn add_scaled(a: &mut LegInterface, b: &LegInterface, k: f64) {
    a.extension += k * b.extension;
    a.leg_roll += k * b.leg_roll;
    a.leg_pitch += k * b.leg_pitch;
    a.leg_yaw += k * b.leg_yaw;
    a.foot_roll += k * b.foot_roll;
    a.foot_pitch += k * b.foot_pitch;
}

impl GaitEngine {
    /// Leg phase ψ of leg `side` (0 left, 1 right).
    pub fn leg_phase(&self, side: usize) -> f64 {
        if side == 0 {
            self.theta
        } else {
            wrap(self.theta - PI)
        }
    }

    /// Whether leg `side` is in its swing phase.
    pub fn swinging(&self, side: usize) -> bool {
        self.stepping() && self.leg_phase(side).abs() < self.p.sigma()
    }

    pub(super) fn stepping(&self) -> bool {
        matches!(self.mode, Mode::Walking | Mode::Stopping { .. })
    }

    pub(super) fn advance_phase(&mut self, dt: f64, req: Option<&StepRequest>) {
        let next = self.theta + TAU * self.p.frequency_hz * dt * self.rate;
        if next >= PI {
            self.period += 1;
        }
        self.theta = wrap(next);
        // Offsets of a leg are gone once it has swung.
        let sigma = self.p.sigma();
        let stopping = matches!(self.mode, Mode::Stopping { .. });
        for side in 0..2 {
            let sw = self.leg_phase(side).abs() < sigma;
            if sw && !self.in_swing[side] {
                self.landed[side] = None;
            }
            if self.in_swing[side] && !sw {
                self.offsets[side] = LegInterface::default();
                if let Some((leg, _)) = self.extra
                    && leg == side
                    && !stopping
                {
                    self.extra = None;
                }
                if let Some(p) = &mut self.place[side]
                    && p.requested
                {
                    // A requested step landed: while walking its correction stays
                    // as the leg's offset until the leg's next swing.
                    self.requested_steps += 1;
                    self.since_requested = 0.0;
                    if stopping {
                        p.landed = true;
                    } else {
                        self.landed[side] = Some(p.goal);
                    }
                }
                if self.pending.is_some_and(|q| q.leg.index() == side) {
                    self.pending = None;
                }
                if let Some(r) = req
                    && r.leg.index() == side
                    && !stopping
                {
                    self.pending = r.following.map(|f| StepRequest {
                        leg: r.leg.other(),
                        landing: f,
                        touchdown_in: None,
                        following: None,
                    });
                }
                if !stopping {
                    self.place[side] = None;
                }
            }
            self.in_swing[side] = sw;
        }
    }

    /// Swing coordinate s ∈ [-1, 1] (−1: foot furthest back), lift and load of a leg.
    pub(super) fn leg_pattern(&self, side: usize) -> (f64, f64, f64, f64) {
        let sigma = self.p.sigma();
        let psi = self.leg_phase(side);
        if psi.abs() < sigma {
            let u = psi / sigma;
            let s = (PI / 2.0 * u).sin();
            let lift = 0.5 * (1.0 + (PI * u).cos());
            (s, lift, 0.0, 0.5 * (u + 1.0))
        } else {
            let q = (psi - sigma).rem_euclid(TAU) / (TAU - 2.0 * sigma);
            (1.0 - 2.0 * q, 0.0, (PI * q).sin(), -1.0)
        }
    }

    pub(super) fn legs_now(&self) -> [LegInterface; 2] {
        let v = self.effective_speed_for_pattern();
        let a = match self.mode {
            Mode::Walking => self.amplitude,
            _ => 1.0,
        };
        let dynamic = a * self.dynamic;
        let stepping = self.stepping();
        let shift = dynamic * self.p.lateral_shift * (self.theta + self.p.shift_phase).cos();
        let stop = &self.p.stop;
        [0, 1].map(|side| {
            let sgn = if side == 0 { 1.0 } else { -1.0 };
            let (mut s, lift, load, progress) = self.leg_pattern(side);
            let mut corr = [0.0; 2];
            if let Some(p) = &self.place[side] {
                corr = p.at(s, progress, stepping);
            }
            if let Some((leg, s0)) = self.extra
                && leg == side
                && (progress >= 0.0 || !stepping)
            {
                let f = stop.last_step_factor;
                let w = if s0 < 1.0 {
                    ((s - s0) / (1.0 - s0)).max(0.0)
                } else {
                    1.0
                };
                s += (f - 1.0) * w;
            }
            let (lift, load) = if stepping { (lift, load) } else { (0.0, load) };
            let ay = self.p.step_y * v[1];
            let ayaw = self.p.step_yaw * v[2];
            let mut li = LegInterface {
                extension: self.p.stand_extension
                    + self.crouch * stop.crouch_extension
                    + dynamic * (self.p.shortening * lift + self.p.loading * load),
                leg_roll: shift + s * ay + sgn * self.p.lateral_spread * ay.abs() + corr[1],
                leg_pitch: -s * self.p.step_x * v[0] + corr[0],
                leg_yaw: s * ayaw + sgn * self.p.turn_spread * ayaw.abs(),
                foot_roll: 0.0,
                foot_pitch: 0.0,
            };
            let o = self.offsets[side];
            let k = if progress >= 0.0 && stepping {
                0.5 * (1.0 + (PI * progress).cos())
            } else {
                1.0
            };
            add_scaled(&mut li, &o, k);
            if let Some(c) = self.landed[side]
                && progress < 0.0
            {
                let w = landed_weight(s);
                li.leg_pitch += w * c[0];
                li.leg_roll += w * c[1];
            }
            li
        })
    }

    fn effective_speed_for_pattern(&self) -> [f64; 3] {
        match self.mode {
            Mode::Walking => self.speed.map(|v| v * self.amplitude),
            _ => self.held_speed,
        }
    }

    /// The posture for the current state.
    pub fn posture(&self) -> GaitOutput {
        let legs = self.legs_now();
        let v = self.effective_speed_for_pattern();
        let stop = &self.p.stop;
        let lean =
            self.p.trunk_lean + self.p.lean_per_vx * v[0] + self.crouch * stop.crouch_trunk_pitch;
        let trunk_joint = self.crouch * stop.crouch_trunk_pitch * stop.crouch_waist_share;
        let (s_l, ..) = self.leg_pattern(0);
        let (s_r, ..) = self.leg_pattern(1);
        let swing = if self.stepping() {
            self.p.arm_swing * v[0]
        } else {
            0.0
        };
        let arms = [
            [-swing * s_r, self.p.arm_roll, self.p.elbow],
            [-swing * s_l, -self.p.arm_roll, self.p.elbow],
        ];
        GaitOutput {
            legs,
            lean,
            trunk_joint,
            arms,
        }
    }
}
