//! Omnidirectional open-loop gait after Behnke, "Online trajectory generation for
//! omnidirectional biped walking" (ICRA 2006).
//!
//! A gait phase Θ ∈ [-π, π) advances at the gait frequency. Θ = 0 is the middle of the
//! right single support (left leg swinging), Θ = ±π the middle of the left single
//! support, Θ = ±π/2 double support. Each leg has a leg phase ψ (ψ = Θ for the left
//! leg, ψ = Θ − π for the right) and is in swing while |ψ| < σ, σ = `swing_ratio`·π/2.
//!
//! Per leg the engine produces a [`LegInterface`] from motion primitives:
//! - *lateral weight shift*: both leg rolls `lateral_shift·cos(Θ + shift_phase)`;
//! - *swing-leg shortening*: extension `shortening·½(1 + cos(πψ/σ))` during swing;
//! - *loading*: extension `loading·sin(π·support progress)` during support;
//! - *swing and linear return*: a swing coordinate s goes from −1 to +1 as
//!   `sin(πψ/2σ)` during swing and back linearly during support; leg pitch, roll and
//!   yaw are `s` times the step amplitudes times the gait speed (lateral and turning
//!   steps are offset outward so the feet do not cross).
//!
//! The commanded speed is acceleration-limited per axis, and the stepping amplitude
//! and speed are ramped in from standstill over `start_ramp_s`.
//!
//! Stop (for the stop-walk reflex, see [`StopParams`]): the engine makes the last
//! step `last_step_factor` longer, waits for that step's touchdown, freezes the
//! phase there (double support), blends the weight shift out and crouches by the
//! commanded depth. When the stop is released it stands up, then resumes stepping
//! from the frozen phase with the amplitude and speed ramped in over
//! `resume_ramp_s`; each foot moves from where it stood to the gait pattern during
//! its first swing.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};
use upright_core::{GaitReading, MotionCommand};

use crate::leg_ik::LegInterface;

/// Parameters of the stop and crouch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopParams {
    /// Length of the last step relative to a normal step (default 1.75). Measured
    /// with the `stop_probe` example (walking at command v_x = 0.5, stop with crouch 1
    /// from the push on, falls out of 20): trunk_front 0.4 N·s: none 14, factor
    /// 1.0/1.25/1.5/1.75/2.0 → 20/17/17/0/6; trunk_front 0.45: none 20, 1.5/1.75/2.0 →
    /// 20/15/14; trunk_rear 0.45: none 7, → 11/4/3; trunk_left 0.4: none 11, no factor
    /// below 11 (a sagittal stop cannot catch a sideways push).
    pub last_step_factor: f64,
    /// A swing further along than this fraction when the stop arrives finishes as a
    /// normal step and the *next* swing is the last step (default 0.5).
    pub late_swing_limit: f64,
    /// Extra leg extension (relative shortening) at crouch depth 1 (default 0.15, i.e.
    /// 3.9 cm of the 26 cm leg).
    pub crouch_extension: f64,
    /// Trunk pitch forward relative to the ground at crouch depth 1, rad (default 0.3).
    pub crouch_trunk_pitch: f64,
    /// Share of the crouch trunk pitch made by the trunk joint (the rest by the hips),
    /// in [0, 1] (default 0.5).
    pub crouch_waist_share: f64,
    /// Time to crouch from depth 0 to 1 (and to stand up again), s (default 0.4).
    pub crouch_blend_s: f64,
    /// Time to blend the lateral weight shift out after the stop's touchdown, s
    /// (default 0.25).
    pub shift_blend_s: f64,
}

impl Default for StopParams {
    fn default() -> Self {
        Self {
            last_step_factor: 1.75,
            late_swing_limit: 0.5,
            crouch_extension: 0.15,
            crouch_trunk_pitch: 0.3,
            crouch_waist_share: 0.5,
            crouch_blend_s: 0.4,
            shift_blend_s: 0.25,
        }
    }
}

/// Parameters of the gait engine. Angles in rad, extensions relative to the full leg
/// length, speeds normalised (1 = [`GaitParams::max_speed`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitParams {
    /// Gait frequency (gait periods per second, two steps each), Hz.
    pub frequency_hz: f64,
    /// Swing duration as a share of half a period (1: no double support).
    pub swing_ratio: f64,
    /// Leg extension when standing and walking (knees bent), relative.
    pub stand_extension: f64,
    /// Amplitude of the lateral weight shift, rad of leg roll.
    pub lateral_shift: f64,
    /// Phase lead of the weight shift, rad.
    pub shift_phase: f64,
    /// Swing-leg shortening amplitude, relative extension.
    pub shortening: f64,
    /// Support-leg loading amplitude, relative extension.
    pub loading: f64,
    /// Leg pitch amplitude at full forward command, rad (half the stride angle).
    pub step_x: f64,
    /// Leg roll amplitude at full sideways command, rad.
    pub step_y: f64,
    /// Leg yaw amplitude at full turning command, rad.
    pub step_yaw: f64,
    /// Outward offset of the lateral steps, as a share of their amplitude (1: the
    /// feet never come closer than when standing).
    pub lateral_spread: f64,
    /// Outward (toe-out) offset of the turning steps, as a share of their amplitude.
    pub turn_spread: f64,
    /// Trunk lean forward while walking, rad.
    pub trunk_lean: f64,
    /// Extra trunk lean per unit forward command, rad.
    pub lean_per_vx: f64,
    /// Arm swing amplitude per unit forward command, rad of shoulder pitch.
    pub arm_swing: f64,
    /// Shoulder roll outward, rad.
    pub arm_roll: f64,
    /// Elbow angle, rad (negative bends the forearm forward).
    pub elbow: f64,
    /// Maximal rate of change of the commanded normalised speed per axis, 1/s.
    pub accel_limit: [f64; 3],
    /// Ramp of stepping amplitude and speed from standstill, s.
    pub start_ramp_s: f64,
    /// Ramp of stepping amplitude and speed when resuming after a stop, s.
    pub resume_ramp_s: f64,
    /// Speeds reached at command 1 (measured, see the crate docs): m/s forward, m/s
    /// left, rad/s turning left. Reported as `RobotInfo::max_speed`.
    pub max_speed: [f64; 3],
    /// Stop and crouch.
    pub stop: StopParams,
}

impl Default for GaitParams {
    fn default() -> Self {
        Self {
            frequency_hz: 1.75,
            swing_ratio: 0.9,
            stand_extension: 0.1,
            lateral_shift: 0.065,
            shift_phase: 0.0,
            shortening: 0.10,
            loading: 0.01,
            step_x: 0.21,
            step_y: 0.08,
            step_yaw: 0.2,
            lateral_spread: 1.0,
            turn_spread: 0.0,
            trunk_lean: 0.05,
            lean_per_vx: 0.05,
            arm_swing: 0.0,
            arm_roll: 0.12,
            elbow: -0.4,
            accel_limit: [0.5, 0.5, 1.0],
            start_ramp_s: 3.0,
            resume_ramp_s: 1.5,
            max_speed: [0.26, 0.09, 0.69],
            stop: StopParams::default(),
        }
    }
}

impl GaitParams {
    /// Checks every field; returns the offending field and a message.
    ///
    /// # Errors
    /// The first bad field.
    pub fn check(&self) -> Result<(), (String, String)> {
        let bad = |f: &str, v: f64| Err((f.to_string(), format!("{v} is out of range")));
        let fin = |v: f64| v.is_finite();
        if !(fin(self.frequency_hz) && self.frequency_hz > 0.1 && self.frequency_hz < 10.0) {
            return bad("frequency_hz", self.frequency_hz);
        }
        if !(fin(self.swing_ratio) && self.swing_ratio > 0.1 && self.swing_ratio <= 1.0) {
            return bad("swing_ratio", self.swing_ratio);
        }
        for (n, v, lo, hi) in [
            ("stand_extension", self.stand_extension, 0.0, 0.5),
            ("lateral_shift", self.lateral_shift, 0.0, 0.5),
            ("shortening", self.shortening, 0.0, 0.4),
            ("loading", self.loading, 0.0, 0.2),
            ("step_x", self.step_x, 0.0, 0.8),
            ("step_y", self.step_y, 0.0, 0.5),
            ("step_yaw", self.step_yaw, 0.0, 0.8),
            ("lateral_spread", self.lateral_spread, 0.0, 1.0),
            ("turn_spread", self.turn_spread, 0.0, 1.0),
            ("start_ramp_s", self.start_ramp_s, 0.0, 60.0),
            ("resume_ramp_s", self.resume_ramp_s, 0.0, 60.0),
            (
                "stop.last_step_factor",
                self.stop.last_step_factor,
                0.0,
                3.0,
            ),
            (
                "stop.late_swing_limit",
                self.stop.late_swing_limit,
                0.0,
                1.0,
            ),
            (
                "stop.crouch_extension",
                self.stop.crouch_extension,
                0.0,
                0.4,
            ),
            (
                "stop.crouch_trunk_pitch",
                self.stop.crouch_trunk_pitch,
                -0.5,
                1.0,
            ),
            (
                "stop.crouch_waist_share",
                self.stop.crouch_waist_share,
                0.0,
                1.0,
            ),
        ] {
            if !(fin(v) && v >= lo && v <= hi) {
                return bad(n, v);
            }
        }
        for (n, v) in [
            ("stop.crouch_blend_s", self.stop.crouch_blend_s),
            ("stop.shift_blend_s", self.stop.shift_blend_s),
        ] {
            if !(fin(v) && v > 0.0) {
                return bad(n, v);
            }
        }
        for (i, v) in self.accel_limit.iter().enumerate() {
            if !(fin(*v) && *v > 0.0) {
                return bad(&format!("accel_limit[{i}]"), *v);
            }
        }
        for (i, v) in self.max_speed.iter().enumerate() {
            if !(fin(*v) && *v > 0.0) {
                return bad(&format!("max_speed[{i}]"), *v);
            }
        }
        for (n, v) in [
            ("shift_phase", self.shift_phase),
            ("trunk_lean", self.trunk_lean),
            ("lean_per_vx", self.lean_per_vx),
            ("arm_swing", self.arm_swing),
            ("arm_roll", self.arm_roll),
            ("elbow", self.elbow),
        ] {
            if !(fin(v) && v.abs() < 2.0) {
                return bad(n, v);
            }
        }
        Ok(())
    }

    fn sigma(&self) -> f64 {
        self.swing_ratio * PI / 2.0
    }
}

/// What the gait engine commands for one control tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GaitOutput {
    /// Leg interfaces, `[left, right]`.
    pub legs: [LegInterface; 2],
    /// Trunk pitch forward relative to the level frame, rad.
    pub lean: f64,
    /// Trunk joint angle, rad.
    pub trunk_joint: f64,
    /// Arm joints `[shoulder pitch, shoulder roll, elbow]`, `[left, right]`, rad.
    pub arms: [[f64; 3]; 2],
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    /// Stepping. `stop_leg`: the leg making the last step of a requested stop.
    Walking,
    /// A stop was requested; the last step is being made by `leg`.
    Stopping { leg: usize, armed: bool },
    /// Phase frozen in double support.
    Stopped,
    /// Standing up before resuming.
    StandingUp,
}

/// The gait engine's state.
#[derive(Clone, Debug)]
pub struct GaitEngine {
    p: GaitParams,
    theta: f64,
    period: u64,
    /// Accel-limited speed (normalised), before the amplitude ramp.
    speed: [f64; 3],
    /// Stepping amplitude and speed ramp, 0..1.
    amplitude: f64,
    ramp_s: f64,
    mode: Mode,
    /// Scale of the dynamic primitives (shift, shortening, loading), 0..1.
    dynamic: f64,
    crouch: f64,
    /// Last-step factor state: leg, swing coordinate at the stop request.
    extra: Option<(usize, f64)>,
    /// Speed held during the stop (normalised, effective).
    held_speed: [f64; 3],
    /// Per-leg offsets blended out during each leg's next swing.
    offsets: [LegInterface; 2],
    in_swing: [bool; 2],
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

fn sub(a: &LegInterface, b: &LegInterface) -> LegInterface {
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
    /// A standing gait engine at phase Θ = −π/2 (double support), about to walk.
    pub fn new(p: GaitParams) -> Self {
        Self {
            p,
            theta: -PI / 2.0,
            period: 0,
            speed: [0.0; 3],
            amplitude: 0.0,
            ramp_s: p.start_ramp_s,
            mode: Mode::Walking,
            dynamic: 1.0,
            crouch: 0.0,
            extra: None,
            held_speed: [0.0; 3],
            offsets: [LegInterface::default(); 2],
            in_swing: [false; 2],
        }
    }

    /// Replaces the parameters, keeping the state.
    pub fn set_params(&mut self, p: GaitParams) {
        self.p = p;
    }

    /// The parameters.
    pub fn params(&self) -> &GaitParams {
        &self.p
    }

    /// Gait phase Θ, rad.
    pub fn phase(&self) -> f64 {
        self.theta
    }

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

    fn stepping(&self) -> bool {
        matches!(self.mode, Mode::Walking | Mode::Stopping { .. })
    }

    /// Current crouch depth, 0..1.
    pub fn crouch(&self) -> f64 {
        self.crouch
    }

    /// Whether the gait is frozen in a stop (or standing up from it).
    pub fn stopped(&self) -> bool {
        matches!(self.mode, Mode::Stopped | Mode::StandingUp)
    }

    /// The effective normalised speed now commanded.
    pub fn effective_speed(&self) -> [f64; 3] {
        match self.mode {
            Mode::Walking => self.speed.map(|v| v * self.amplitude),
            Mode::Stopping { .. } => self.held_speed,
            Mode::Stopped | Mode::StandingUp => [0.0; 3],
        }
    }

    /// The gait's state as the robot reports it.
    pub fn reading(&self) -> GaitReading {
        GaitReading {
            phase: self.theta,
            speed: self.effective_speed(),
            walking: self.stepping(),
            period: self.period,
        }
    }

    /// Advances the gait by `dt` seconds under `cmd` and returns the posture.
    pub fn step(&mut self, cmd: &MotionCommand, dt: f64) -> GaitOutput {
        let cmd = cmd.sanitized();
        let target = cmd.scaled_target();
        let sigma = self.p.sigma();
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
                self.advance_phase(dt);
                if cmd.stop {
                    self.begin_stop();
                }
            }
            Mode::Stopping { leg, armed } => {
                let was = self.leg_phase(leg);
                self.advance_phase(dt);
                let now = self.leg_phase(leg);
                let swing_now = now.abs() < sigma;
                let mut armed = armed || swing_now;
                if armed && !swing_now && was < sigma && now >= sigma {
                    // Touchdown of the last step: freeze the phase there.
                    self.theta = if leg == 0 { sigma } else { wrap(sigma + PI) };
                    self.mode = Mode::Stopped;
                    self.in_swing = [false; 2];
                    armed = false;
                } else {
                    self.mode = Mode::Stopping { leg, armed };
                }
                let _ = armed;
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

    fn advance_phase(&mut self, dt: f64) {
        let next = self.theta + TAU * self.p.frequency_hz * dt;
        if next >= PI {
            self.period += 1;
        }
        self.theta = wrap(next);
        // Offsets of a leg are gone once it has swung.
        let sigma = self.p.sigma();
        for side in 0..2 {
            let sw = self.leg_phase(side).abs() < sigma;
            if self.in_swing[side] && !sw {
                self.offsets[side] = LegInterface::default();
                if let Some((leg, _)) = self.extra {
                    if leg == side && !matches!(self.mode, Mode::Stopping { .. }) {
                        self.extra = None;
                    }
                }
            }
            self.in_swing[side] = sw;
        }
    }

    fn begin_stop(&mut self) {
        let sigma = self.p.sigma();
        self.held_speed = self.effective_speed();
        let mut chosen = None;
        for side in 0..2 {
            let psi = self.leg_phase(side);
            if psi.abs() < sigma {
                let progress = (psi + sigma) / (2.0 * sigma);
                if progress < self.p.stop.late_swing_limit {
                    chosen = Some((side, (PI / 2.0 * psi / sigma).sin(), true));
                } else {
                    chosen = Some((1 - side, -1.0, false));
                }
            }
        }
        let (leg, s0, armed) = chosen.unwrap_or_else(|| {
            // Double support: the leg whose swing starts next.
            let to_start = |side: usize| (-sigma - self.leg_phase(side)).rem_euclid(TAU);
            let leg = if to_start(0) < to_start(1) { 0 } else { 1 };
            (leg, -1.0, false)
        });
        self.extra = Some((leg, s0));
        self.mode = Mode::Stopping { leg, armed };
    }

    fn resume(&mut self) {
        let frozen = self.legs_now();
        self.mode = Mode::Walking;
        self.speed = [0.0; 3];
        self.amplitude = 0.0;
        self.ramp_s = self.p.resume_ramp_s;
        self.dynamic = 1.0;
        self.extra = None;
        self.held_speed = [0.0; 3];
        let plain = self.legs_now();
        self.offsets = [sub(&frozen[0], &plain[0]), sub(&frozen[1], &plain[1])];
        let sigma = self.p.sigma();
        self.in_swing = [0, 1].map(|s| self.leg_phase(s).abs() < sigma);
    }

    /// Swing coordinate s ∈ [-1, 1] (−1: foot furthest back), lift and load of a leg.
    fn leg_pattern(&self, side: usize) -> (f64, f64, f64, f64) {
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

    fn legs_now(&self) -> [LegInterface; 2] {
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
            if let Some((leg, s0)) = self.extra {
                if leg == side && (progress >= 0.0 || !stepping) {
                    let f = stop.last_step_factor;
                    let w = if s0 < 1.0 {
                        ((s - s0) / (1.0 - s0)).max(0.0)
                    } else {
                        1.0
                    };
                    s += (f - 1.0) * w;
                }
            }
            let (lift, load) = if stepping { (lift, load) } else { (0.0, load) };
            let ay = self.p.step_y * v[1];
            let ayaw = self.p.step_yaw * v[2];
            let mut li = LegInterface {
                extension: self.p.stand_extension
                    + self.crouch * stop.crouch_extension
                    + dynamic * (self.p.shortening * lift + self.p.loading * load),
                leg_roll: shift + s * ay + sgn * self.p.lateral_spread * ay.abs(),
                leg_pitch: -s * self.p.step_x * v[0],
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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn stop_freezes_in_double_support_and_resumes() {
        let mut g = GaitEngine::new(GaitParams::default());
        let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
        for _ in 0..400 {
            g.step(&walk, 0.012);
        }
        let stop = MotionCommand {
            stop: true,
            crouch: 1.0,
            ..walk
        };
        for _ in 0..100 {
            g.step(&stop, 0.012);
        }
        let r = g.reading();
        assert!(!r.walking);
        assert!(!g.swinging(0) && !g.swinging(1));
        assert!((g.crouch() - 1.0).abs() < 1e-9);
        let out = g.posture();
        // Feet apart: one forward, one back.
        assert!(out.legs[0].leg_pitch * out.legs[1].leg_pitch < 0.0);
        for _ in 0..200 {
            g.step(&walk, 0.012);
        }
        assert!(g.reading().walking);
        assert_eq!(g.crouch(), 0.0);
    }
}
