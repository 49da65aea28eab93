//! The gait's tick ([`GaitEngine::step`]) and its modes: walking, the stop's
//! steps, stopped in double support, standing up and resuming.

use std::f64::consts::{PI, TAU};
use upright_core::angle::wrap_angle as wrap;

use upright_core::{Leg, MotionCommand, StepRequest, StepTarget};

use super::pattern::sub;
use super::{GaitEngine, GaitOutput, limit_combined_speed};

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Mode {
    /// Stepping.
    Walking,
    /// A stop was requested; its step is being made by `leg` (`armed` once that
    /// leg's swing has begun). `steps`: stop steps completed before this one.
    Stopping { leg: usize, armed: bool, steps: u32 },
    /// Phase frozen in double support.
    Stopped,
    /// Standing up before resuming.
    StandingUp,
}

impl GaitEngine {
    /// Advances the gait by `dt` seconds under `cmd` and returns the posture.
    ///
    /// A step request (`cmd.step`, or the following step of the last one while no
    /// request comes) places and times the requested leg's step: while walking the
    /// gait walks on from there; while stopping it is the stop's step, and the stop
    /// freezes at its touchdown unless the request names a following step; a
    /// stopped or standing-up gait asked for a step steps again.
    pub fn step(&mut self, cmd: &MotionCommand, dt: f64) -> GaitOutput {
        let cmd = cmd.sanitized();
        self.since_requested += dt;
        let target = limit_combined_speed(cmd.scaled_target(), self.p.combined_speed_limit);
        let sigma = self.p.sigma();
        let req = if self.p.steps.enabled {
            cmd.step.or(self.pending)
        } else {
            None
        };
        match self.mode {
            Mode::Walking => {
                for (i, s) in self.speed.iter_mut().enumerate() {
                    let lim = self.p.accel_limit[i] * dt;
                    *s += (target[i] - *s).clamp(-lim, lim);
                }
                self.amplitude = if self.ramp_s > 0.0 {
                    (self.amplitude + dt / self.ramp_s).min(1.0)
                } else {
                    1.0
                };
                self.follow_request(req.as_ref());
                self.advance_phase(dt, req.as_ref());
                if cmd.stop && (req.is_none() || !self.p.steps.defer_stop) {
                    self.begin_stop(cmd.step_target.as_ref(), req.as_ref());
                }
            }
            Mode::Stopping { leg, armed, steps } => {
                let was = self.leg_phase(leg);
                let mine = req.filter(|r| r.leg.index() == leg);
                self.follow_request(mine.as_ref());
                self.advance_phase(dt, mine.as_ref());
                let now = self.leg_phase(leg);
                let swing_now = now.abs() < sigma;
                let armed = armed || swing_now;
                if mine.is_none() {
                    if let Some(t) = cmd.step_target {
                        self.track_target(leg, &t);
                    }
                    self.latch_if_swinging(leg);
                }
                if armed && !swing_now && was < sigma && now >= sigma {
                    // Touchdown of the stop's step.
                    let steps = steps + 1;
                    let placed = match &mut self.place[leg] {
                        Some(pl) => {
                            pl.landed = true;
                            true
                        }
                        None => false,
                    };
                    let following = mine.and_then(|r| r.following);
                    if let Some(f) = following {
                        // The request asks for another step: the other leg steps.
                        self.pending = Some(StepRequest {
                            leg: Leg::from_index(1 - leg),
                            landing: f,
                            touchdown_in: None,
                            following: None,
                        });
                        self.mode = Mode::Stopping {
                            leg: 1 - leg,
                            armed: false,
                            steps,
                        };
                    } else if placed
                        && mine.is_none()
                        && (self.shortfall[0] > self.p.stop.step_tolerance[0]
                            || self.shortfall[1] > self.p.stop.step_tolerance[1])
                        && steps < self.p.stop.max_steps
                    {
                        // The target was out of this leg's reach: the other leg
                        // steps too.
                        self.start_placement(1 - leg, -1.0);
                        self.mode = Mode::Stopping {
                            leg: 1 - leg,
                            armed: false,
                            steps,
                        };
                    } else {
                        // Freeze the phase there.
                        self.theta = if leg == 0 { sigma } else { wrap(sigma + PI) };
                        self.mode = Mode::Stopped;
                        self.in_swing = [false; 2];
                        self.rate = 1.0;
                    }
                } else {
                    self.mode = Mode::Stopping { leg, armed, steps };
                }
            }
            Mode::Stopped | Mode::StandingUp if req.is_some() => {
                // A step asked of a stopped gait: step again (the stop goes on and
                // freezes at that step's touchdown), with the weight shift back.
                let leg = req.map_or(0, |r| r.leg.index());
                self.dynamic = 1.0;
                self.mode = Mode::Stopping {
                    leg,
                    armed: false,
                    steps: self.stop_steps(),
                };
                if self.place[leg].is_none_or(|p| p.landed) {
                    self.start_placement(leg, -1.0);
                }
                self.follow_request(req.as_ref());
                self.advance_phase(dt, req.as_ref());
            }
            Mode::Stopped => {
                self.dynamic = (self.dynamic - dt / self.p.stop.shift_blend_s).max(0.0);
                let rate = dt / self.p.stop.crouch_blend_s;
                self.crouch += (cmd.crouch - self.crouch).clamp(-rate, rate);
                if !cmd.stop {
                    self.mode = Mode::StandingUp;
                }
            }
            Mode::StandingUp => {
                self.dynamic = (self.dynamic - dt / self.p.stop.shift_blend_s).max(0.0);
                let rate = dt / self.p.stop.crouch_blend_s;
                self.crouch = (self.crouch - rate).max(0.0);
                if cmd.stop {
                    self.mode = Mode::Stopped;
                } else if self.crouch <= 0.0 {
                    self.resume();
                }
            }
        }
        self.posture()
    }

    fn begin_stop(&mut self, target: Option<&StepTarget>, req: Option<&StepRequest>) {
        let sigma = self.p.sigma();
        // A requested step in flight is kept (its correction must not jump).
        let in_flight = self.place.map(|p| p.filter(|p| p.requested && !p.landed));
        self.place = in_flight;
        self.shortfall = [0.0; 2];
        self.held_speed = self.effective_speed();
        let mut chosen = None;
        for side in 0..2 {
            let psi = self.leg_phase(side);
            if psi.abs() < sigma {
                let progress = (psi + sigma) / (2.0 * sigma);
                if progress < self.p.stop.late_swing_limit
                    || req.is_some_and(|r| r.leg.index() == side)
                {
                    chosen = Some((side, (PI / 2.0 * psi / sigma).sin(), true));
                } else {
                    chosen = Some((1 - side, -1.0, false));
                }
            }
        }
        let (leg, s0, armed) = chosen.unwrap_or_else(|| {
            // Double support: the requested leg, else the leg whose swing starts next.
            let to_start = |side: usize| (-sigma - self.leg_phase(side)).rem_euclid(TAU);
            let leg = match req {
                Some(r) => r.leg.index(),
                None if to_start(0) < to_start(1) => 0,
                None => 1,
            };
            (leg, -1.0, false)
        });
        self.mode = Mode::Stopping {
            leg,
            armed,
            steps: 0,
        };
        if req.is_some_and(|r| r.leg.index() == leg) {
            self.extra = None;
            if self.place[leg].is_none() {
                self.start_placement(leg, s0);
            }
            return;
        }
        if self.since_requested < self.p.steps.plain_stop_after_s {
            // Right after a requested step the stop's step is the gait's own: the
            // requested step has placed the feet for the push already, and a
            // longer or shifted step would add to it.
            return;
        }
        match target {
            Some(t) => {
                self.extra = None;
                self.start_placement(leg, s0);
                self.track_target(leg, t);
                self.latch_if_swinging(leg);
            }
            None => self.extra = Some((leg, s0)),
        }
    }

    fn resume(&mut self) {
        let frozen = self.legs_now();
        self.mode = Mode::Walking;
        self.speed = [0.0; 3];
        self.amplitude = 0.0;
        self.ramp_s = self.p.resume_ramp_s;
        self.dynamic = 1.0;
        self.extra = None;
        self.place = [None; 2];
        self.landed = [None; 2];
        self.held_speed = [0.0; 3];
        let plain = self.legs_now();
        self.offsets = [sub(&frozen[0], &plain[0]), sub(&frozen[1], &plain[1])];
        let sigma = self.p.sigma();
        self.in_swing = [0, 1].map(|s| self.leg_phase(s).abs() < sigma);
    }
}
