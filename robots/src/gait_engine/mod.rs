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
//! The commanded speed is first limited in its combined size (|v_x| + |v_y| + |v_θ|
//! at most `combined_speed_limit`, see [`limit_combined_speed`]), then
//! acceleration-limited per axis, and the stepping amplitude and speed are ramped in
//! from standstill over `start_ramp_s`.
//!
//! Stop (for the stop-walk reflex, see [`StopParams`]): the engine makes the last
//! step `last_step_factor` longer, waits for that step's touchdown, freezes the
//! phase there (double support), blends the weight shift out and crouches by the
//! commanded depth. When the stop is released it stands up, then resumes stepping
//! from the frozen phase with the amplitude and speed ramped in over
//! `resume_ramp_s`; each foot moves from where it stood to the gait pattern during
//! its first swing.

// Where what is: `params` (the parameters, their defaults and checks), `pattern`
// (the phase and the legs' motion primitives, the posture), `placement` (the
// corrections of targeted and requested steps), `stop` (the tick: walking,
// stopping, stopped, standing up); the tests in `walk_tests` and `stop_tests`.
mod params;
mod pattern;
mod placement;
mod stop;
#[cfg(test)]
mod stop_tests;
#[cfg(test)]
mod walk_tests;

use std::f64::consts::PI;

use upright_core::{GaitReading, StepRequest};

use crate::leg_ik::LegInterface;

pub use params::{GaitParams, StepParams, StopParams};
use pattern::landed_weight;
use placement::Placement;
pub use placement::StepGeometry;
use stop::Mode;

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
    geom: StepGeometry,
    /// Placement corrections of a targeted stop, per leg.
    place: [Option<Placement>; 2],
    /// Shortfall of the last targeted stop step towards its target, m (x, y).
    shortfall: [f64; 2],
    /// Factor on the phase rate from a step request's timing (1: the gait's own).
    rate: f64,
    /// The step following a requested step (`StepRequest::following`), for the other
    /// leg, landing relative to the new stance sole; used while no request comes.
    pending: Option<StepRequest>,
    /// Touchdowns of steps placed by a request since the start.
    requested_steps: u64,
    /// Per leg, the correction (leg pitch, leg roll) of a requested step that landed
    /// while walking, blended out linearly over the leg's support (see
    /// [`landed_weight`]).
    landed: [Option<[f64; 2]>; 2],
    /// Time since a requested step last landed, s (infinite: none yet).
    since_requested: f64,
}

/// The normalised speed target `target` (v_x, v_y, v_θ, each in [-1, 1], 1 =
/// [`GaitParams::max_speed`]) limited in its combined size: if
/// |v_x| + |v_y| + |v_θ| exceeds `limit` (dimensionless, see
/// [`GaitParams::combined_speed_limit`]), all three components are scaled by the
/// same factor `limit / (|v_x| + |v_y| + |v_θ|)`, which keeps the direction of
/// walking and the path's curvature; otherwise `target` is returned unchanged.
pub fn limit_combined_speed(target: [f64; 3], limit: f64) -> [f64; 3] {
    let sum = target[0].abs() + target[1].abs() + target[2].abs();
    if sum > limit {
        let k = limit / sum;
        target.map(|v| v * k)
    } else {
        target
    }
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
            geom: StepGeometry::default(),
            place: [None; 2],
            shortfall: [0.0; 2],
            rate: 1.0,
            pending: None,
            requested_steps: 0,
            landed: [None; 2],
            since_requested: f64::INFINITY,
        }
    }

    /// Touchdowns of steps placed by a step request since the start.
    pub fn requested_steps(&self) -> u64 {
        self.requested_steps
    }

    /// Sets the leg geometry used to place targeted stop steps (default: Jupp's).
    pub fn set_geometry(&mut self, g: StepGeometry) {
        self.geom = g;
    }

    /// The leg geometry used to place targeted stop steps.
    pub fn geometry(&self) -> StepGeometry {
        self.geom
    }

    /// The leg making the step of a stop in progress (0 left, 1 right), if any.
    pub fn stop_leg(&self) -> Option<usize> {
        match self.mode {
            Mode::Stopping { leg, .. } => Some(leg),
            _ => None,
        }
    }

    /// Number of steps of the current (or last) stop made towards a step target.
    pub fn stop_steps(&self) -> u32 {
        match self.mode {
            Mode::Stopping { steps, .. } => steps,
            _ => self.place.iter().flatten().filter(|p| p.landed).count() as u32,
        }
    }

    /// How far the last targeted stop step fell short of its target, m (x, y).
    pub fn step_shortfall(&self) -> [f64; 2] {
        self.shortfall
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
}
