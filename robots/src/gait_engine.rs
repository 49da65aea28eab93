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

use std::f64::consts::{PI, TAU};
use upright_core::angle::wrap_angle as wrap;

use serde::{Deserialize, Serialize};
use upright_core::{GaitReading, Leg, MotionCommand, StepLimits, StepRequest, StepTarget};

use crate::leg_ik::LegInterface;

/// Parameters of the stop and crouch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopParams {
    /// Length of the last step relative to a normal step (default 1.75: at command
    /// v_x = 0.5 it caught every 0.4 N·s front push, where 1.0–1.5 and 2.0 did not;
    /// measurements: docs/jupp.md, "StopParams::last_step_factor").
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
    /// Time to crouch from depth 0 to 1 (and to stand up again), s (default 1.0: a
    /// faster crouch throws the robot; at 0.4 s a stop fell more often than walking on;
    /// measurements: docs/jupp.md, "StopParams::crouch_blend_s").
    pub crouch_blend_s: f64,
    /// Time to blend the lateral weight shift out after the stop's touchdown, s
    /// (default 0.25).
    pub shift_blend_s: f64,
    /// With a step target in the command (`MotionCommand::step_target`, a shift of
    /// the step from the capture point's deviation): the smallest lateral distance
    /// between the sole centres the step may make, so the legs never cross, m
    /// (default 0.07; the soles are 6 cm wide, the hips 7.4 cm apart).
    pub min_foot_gap: f64,
    /// With a step target: the largest distance the stepping sole may land ahead of
    /// or behind the standing one, m (default 0.12; a normal step at command 0.5 is
    /// 4.5 cm).
    pub max_step_x: f64,
    /// With a step target: the largest lateral distance between the sole centres, m
    /// (default 0.16).
    pub max_step_y: f64,
    /// With a step target: how many steps a stop may take (default 2). After each
    /// touchdown the stop continues with the other leg while the target could not be
    /// reached by more than `step_tolerance` (the legs would have crossed, or the
    /// step was longer than allowed), up to this many steps; then the gait stops.
    pub max_steps: u32,
    /// Shortfall of a step towards its target, `[sagittal, lateral]`, beyond which a
    /// further step follows, m (default `[0.03, 0.03]`).
    pub step_tolerance: [f64; 2],
    /// With a step target: each step follows the target only until its swing
    /// begins, then keeps it (default true). While the swing leg moves, the
    /// whole-body capture point moves with it (the legs are a third of Jupp's
    /// mass), so following it during the swing feeds the step back on itself.
    pub latch_target: bool,
}

impl Default for StopParams {
    fn default() -> Self {
        Self {
            last_step_factor: 1.75,
            late_swing_limit: 0.5,
            crouch_extension: 0.15,
            crouch_trunk_pitch: 0.3,
            crouch_waist_share: 0.5,
            crouch_blend_s: 1.0,
            shift_blend_s: 0.25,
            min_foot_gap: 0.07,
            max_step_x: 0.12,
            max_step_y: 0.16,
            max_steps: 2,
            step_tolerance: [0.03, 0.03],
            latch_target: true,
        }
    }
}

/// How the gait honours step requests (`MotionCommand::step`, from a capture-step
/// reflex). The lateral and sagittal reach are those of the stop's targeted steps
/// ([`StopParams::min_foot_gap`], [`StopParams::max_step_x`],
/// [`StopParams::max_step_y`]), so no step of either kind crosses the legs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepParams {
    /// Honour step requests at all (default true; false: `RobotInfo::stepping` is
    /// `None` and requests are ignored).
    pub enabled: bool,
    /// Shortest swing, lift-off to touchdown, s (default 0.16: the nominal swing at
    /// 1.75 Hz is 0.257 s, so the legs move at most 1.6 times as fast as in the
    /// gait's own steps; a chosen bound, not yet measured against the servos).
    pub min_step_time: f64,
    /// Longest swing when a request asks to land later, s (default 0.4, a chosen
    /// bound; the capture step never asks for a later touchdown).
    pub max_step_time: f64,
    /// A request that changes the landing point is followed until this share of the
    /// swing, in [0, 1] (default 0.8); later the landing is kept, so the foot never
    /// jumps just before touchdown.
    pub replan_until: f64,
    /// A stop asked for while a step is requested begins only once no step is
    /// requested any more (the capture steps first, then the stop's own steps;
    /// default true). False: the requested step is the stop's step.
    pub defer_stop: bool,
    /// A stop that begins within this time after a requested step landed makes
    /// the gait's own step, neither longer nor shifted by the stop's target, s
    /// (default 0.5, about two steps).
    pub plain_stop_after_s: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        Self {
            enabled: true,
            min_step_time: 0.16,
            max_step_time: 0.4,
            replan_until: 0.8,
            defer_stop: true,
            plain_stop_after_s: 0.5,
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
    /// Speeds reached at command 1, measured over 12 s of steady walking: m/s forward,
    /// m/s left, rad/s turning left. Reported as `RobotInfo::max_speed` (measurements:
    /// docs/jupp.md, "Speed at full command").
    pub max_speed: [f64; 3],
    /// Largest combined normalised speed |v_x| + |v_y| + |v_θ| the gait walks at
    /// (dimensionless, each component in units of [`GaitParams::max_speed`]; default
    /// 1.6, i.e. 0.26 m/s, 0.09 m/s and 0.69 rad/s each count 1). A target beyond it
    /// (after the command's speed scale) is scaled down uniformly onto the limit, so
    /// the walking direction and the path's curvature stay those commanded; a target
    /// inside is used unchanged, bit for bit. The gait reading reports the limited
    /// speed, i.e. the speed the robot walks. In (0, 3]; 3 never limits, as each
    /// component is at most 1.
    ///
    /// Why 1.6: without a limit the support grid's corners (0.5, 0.25, 1) and
    /// (0.5, −0.25, −1) (sum 1.75) fall from a growing lateral rocking; with it they
    /// walk 10 min, and of the support grid it limits only the four corners
    /// (0.5, ±0.25, ±1) (measurements: docs/jupp.md, "GaitParams::combined_speed_limit").
    pub combined_speed_limit: f64,
    /// Stop and crouch.
    pub stop: StopParams,
    /// Step requests.
    pub steps: StepParams,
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
            combined_speed_limit: 1.6,
            stop: StopParams::default(),
            steps: StepParams::default(),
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
        for (n, v, lo, hi) in [
            ("stop.min_foot_gap", self.stop.min_foot_gap, 0.0, 0.5),
            ("stop.max_step_x", self.stop.max_step_x, 0.0, 0.5),
            ("stop.max_step_y", self.stop.max_step_y, 0.0, 0.5),
            (
                "stop.step_tolerance[0]",
                self.stop.step_tolerance[0],
                0.0,
                1.0,
            ),
            (
                "stop.step_tolerance[1]",
                self.stop.step_tolerance[1],
                0.0,
                1.0,
            ),
            ("stop.max_steps", f64::from(self.stop.max_steps), 1.0, 10.0),
        ] {
            if !(fin(v) && v >= lo && v <= hi) {
                return bad(n, v);
            }
        }
        let st = &self.steps;
        let swing = self.swing_ratio / (2.0 * self.frequency_hz);
        if !(fin(st.min_step_time) && st.min_step_time > 0.0 && st.min_step_time <= swing) {
            return Err((
                "steps.min_step_time".into(),
                format!(
                    "{} is out of range: must be in (0, {swing:.3}] s, the gait's own swing",
                    st.min_step_time
                ),
            ));
        }
        if !(fin(st.max_step_time) && st.max_step_time >= swing && st.max_step_time <= 5.0) {
            return Err((
                "steps.max_step_time".into(),
                format!(
                    "{} is out of range: must be in [{swing:.3}, 5] s (at least the gait's own swing)",
                    st.max_step_time
                ),
            ));
        }
        if !(fin(st.replan_until) && (0.0..=1.0).contains(&st.replan_until)) {
            return bad("steps.replan_until", st.replan_until);
        }
        if !(fin(st.plain_stop_after_s) && (0.0..=60.0).contains(&st.plain_stop_after_s)) {
            return bad("steps.plain_stop_after_s", st.plain_stop_after_s);
        }
        if self.stop.max_step_y < self.stop.min_foot_gap {
            return bad("stop.max_step_y", self.stop.max_step_y);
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
        let l = self.combined_speed_limit;
        if !(fin(l) && l > 0.0 && l <= 3.0) {
            return Err((
                "combined_speed_limit".to_string(),
                format!(
                    "{l} is out of range: the largest |v_x| + |v_y| + |v_θ| (normalised) \
                     must be in (0, 3] (3: no limit)"
                ),
            ));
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

    /// What the gait does with step requests, for `RobotInfo::stepping` (`None`
    /// with `steps.enabled` false).
    pub fn step_limits(&self) -> Option<StepLimits> {
        self.steps.enabled.then_some(StepLimits {
            max_length: self.stop.max_step_x,
            min_width: self.stop.min_foot_gap,
            max_width: self.stop.max_step_y,
            min_step_time: self.steps.min_step_time,
            max_step_time: self.steps.max_step_time,
            swing_share: self.swing_ratio,
        })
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
struct Placement {
    /// Correction when this step began (the previous step's, if any).
    from: [f64; 2],
    /// Correction at touchdown (updated from the target each tick of the swing).
    goal: [f64; 2],
    /// Swing coordinate at which the blend from `from` to `goal` began.
    s0: f64,
    /// The foot has landed: the correction is `goal`.
    landed: bool,
    /// The target is no longer followed.
    latched: bool,
    /// A step request's step made while walking: at touchdown its correction
    /// becomes the leg's offset (kept while the foot stands, blended out during its
    /// next swing).
    requested: bool,
}

impl Placement {
    /// The correction at swing coordinate `s` and swing progress `progress` (< 0 in
    /// support) of its leg: `from` before the swing, blended to `goal` from `s0` on,
    /// `goal` once landed or when the gait is not stepping.
    fn at(&self, s: f64, progress: f64, stepping: bool) -> [f64; 2] {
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

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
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

/// Weight of a landed requested step's correction at swing coordinate `s` of the
/// standing leg (1 at its touchdown, `s` = 1; 0 at its lift-off, `s` = −1): the
/// correction placed the foot where the capture point goes, relative to where the
/// body was; once the body stands over it the stance leg goes back to the gait's
/// pattern, so the pelvis is not held off the new stance foot by the correction.
fn landed_weight(s: f64) -> f64 {
    (0.5 * (1.0 + s)).clamp(0.0, 1.0)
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

    /// Places and times the step `req` asks for (nothing, and the gait's own timing,
    /// for `None`). The landing is followed until [`StepParams::replan_until`] of
    /// the swing, each change blended in from the correction the foot has then, so
    /// the foot moves smoothly; the phase rate is set so that the touchdown comes
    /// `touchdown_in` from now, within the step-time limits.
    fn follow_request(&mut self, req: Option<&StepRequest>) {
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

    fn advance_phase(&mut self, dt: f64, req: Option<&StepRequest>) {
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
    /// Starts a targeted step of leg `side` whose blend begins at swing coordinate
    /// `s0`, from the correction the leg has now.
    fn start_placement(&mut self, side: usize, s0: f64) {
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
    fn track_target(&mut self, leg: usize, t: &StepTarget) {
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
    fn latch_if_swinging(&mut self, leg: usize) {
        let swinging = self.leg_phase(leg).abs() < self.p.sigma();
        if let Some(p) = &mut self.place[leg]
            && self.p.stop.latch_target
            && swinging
            && !p.landed
        {
            p.latched = true;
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
    fn combined_speed_limit_scales_only_targets_beyond_it() {
        let lim = GaitParams::default().combined_speed_limit;
        assert_eq!(lim, 1.6);
        // Inside (or on) the limit: unchanged, bit for bit. Every support-grid speed
        // but the four corners (0.5, ±0.25, ±1), and the single-axis maxima.
        for vx in [-0.3, 0.0, 0.25, 0.5] {
            for vy in [-0.25, 0.0, 0.25] {
                for vt in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                    let v = [vx, vy, vt];
                    let out = limit_combined_speed(v, lim);
                    if vx == 0.5 && vy != 0.0 && vt.abs() == 1.0 {
                        continue;
                    }
                    assert_eq!(out.map(f64::to_bits), v.map(f64::to_bits), "{v:?}");
                }
            }
        }
        for v in [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.6, 0.0, 0.9],
        ] {
            assert_eq!(limit_combined_speed(v, lim), v);
        }
        // Beyond it: scaled uniformly onto the limit (direction kept), signs kept.
        for v in [
            [0.5, 0.25, 1.0],
            [0.5, -0.25, -1.0],
            [0.5, 0.25, -1.0],
            [-0.5, -0.25, 1.0],
            [1.0, 1.0, 1.0],
        ] {
            let out = limit_combined_speed(v, lim);
            let sum: f64 = out.iter().map(|c| c.abs()).sum();
            assert!((sum - lim).abs() < 1e-12, "{v:?} -> {out:?}");
            let k = lim / v.iter().map(|c| c.abs()).sum::<f64>();
            for i in 0..3 {
                assert!((out[i] - k * v[i]).abs() < 1e-15, "{v:?} -> {out:?}");
            }
        }
        let c = limit_combined_speed([0.5, 0.25, 1.0], lim);
        assert!((c[0] - 0.5 * 1.6 / 1.75).abs() < 1e-15);
        // 3 never limits.
        assert_eq!(
            limit_combined_speed([1.0, -1.0, 1.0], 3.0),
            [1.0, -1.0, 1.0]
        );
    }

    #[test]
    fn gait_walks_and_reports_the_limited_speed() {
        let p = GaitParams {
            start_ramp_s: 0.0,
            ..GaitParams::default()
        };
        let lim = p.combined_speed_limit;
        let mut g = GaitEngine::new(p);
        let corner = MotionCommand::walk([0.5, -0.25, -1.0]);
        for _ in 0..1000 {
            g.step(&corner, 0.012);
        }
        let k = lim / 1.75;
        let r = g.reading().speed;
        for (i, want) in [0.5 * k, -0.25 * k, -k].into_iter().enumerate() {
            assert!((r[i] - want).abs() < 1e-12, "{r:?}");
        }
        // The same posture as commanding the limited speed directly.
        let mut h = GaitEngine::new(p);
        let scaled = MotionCommand::walk(limit_combined_speed([0.5, -0.25, -1.0], lim));
        for _ in 0..1000 {
            h.step(&scaled, 0.012);
        }
        assert_eq!(g.posture(), h.posture());
        // A reflex's speed scale applies first: half the corner is inside the limit.
        let mut s = GaitEngine::new(p);
        let slow = MotionCommand {
            speed_scale: 0.5,
            ..corner
        };
        for _ in 0..1000 {
            s.step(&slow, 0.012);
        }
        let r = s.reading().speed;
        for (i, want) in [0.25, -0.125, -0.5].into_iter().enumerate() {
            assert!((r[i] - want).abs() < 1e-12, "{r:?}");
        }
        // Inside the limit the gait is the unlimited one, bit for bit.
        let unlimited = GaitParams {
            combined_speed_limit: 3.0,
            ..p
        };
        for v in [
            [0.5, 0.0, 0.0],
            [0.25, 0.0, 0.0],
            [0.5, 0.0, 1.0],
            [-0.3, 0.25, -1.0],
        ] {
            let (mut a, mut b) = (GaitEngine::new(p), GaitEngine::new(unlimited));
            let cmd = MotionCommand::walk(v);
            for _ in 0..500 {
                assert_eq!(a.step(&cmd, 0.012), b.step(&cmd, 0.012), "{v:?}");
            }
            assert_eq!(a.reading(), b.reading());
        }
    }

    #[test]
    fn bad_combined_speed_limit_is_rejected() {
        for l in [0.0, -1.0, 3.5, f64::NAN, f64::INFINITY] {
            let p = GaitParams {
                combined_speed_limit: l,
                ..GaitParams::default()
            };
            let (field, msg) = p.check().expect_err("bad limit accepted");
            assert_eq!(field, "combined_speed_limit");
            assert!(msg.contains("(0, 3]"), "{msg}");
        }
        for l in [0.5, 1.6, 3.0] {
            let p = GaitParams {
                combined_speed_limit: l,
                ..GaitParams::default()
            };
            assert_eq!(p.check(), Ok(()));
        }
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
        for _ in 0..150 {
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

    /// Sole centre of a leg in the level frame from its leg interface, by the full
    /// rotation chain of the leg IK (independent of the engine's own placement math).
    fn sole_of(g: &GaitEngine, side: usize, li: &LegInterface) -> [f64; 2] {
        use crate::leg_ik::{rot_x, rot_y, rot_z};
        let geo = g.geometry();
        let l = geo.leg_length * (1.0 - li.extension);
        let a = rot_z(li.leg_yaw)
            * rot_y(li.leg_pitch)
            * rot_x(li.leg_roll)
            * nalgebra::Vector3::new(0.0, 0.0, -l);
        [a.x, a.y + geo.hip_y[side]]
    }

    /// Walks 5 s at v_x = 0.5, then stops with `shift` (None: the gait's own
    /// placement); returns (left − right sole offset when stopped, stop steps).
    fn stop_with(shift: Option<[f64; 2]>, start: usize) -> ([f64; 2], u32) {
        let mut g = GaitEngine::new(GaitParams::default());
        let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
        for _ in 0..(400 + start) {
            g.step(&walk, 0.012);
        }
        let stop = MotionCommand {
            stop: true,
            step_target: shift.map(|shift| StepTarget { shift }),
            ..walk
        };
        for _ in 0..100 {
            g.step(&stop, 0.012);
        }
        assert!(g.stopped());
        let out = g.posture();
        let l = sole_of(&g, 0, &out.legs[0]);
        let r = sole_of(&g, 1, &out.legs[1]);
        ([l[0] - r[0], l[1] - r[1]], g.stop_steps())
    }

    /// Walks 5 s at v_x = 0.5, then sends `req(leg)` for the leg whose swing comes
    /// next (from double support) until that leg's touchdown; returns the landing
    /// (stepping sole minus standing sole, level frame) and the swing's duration, s.
    fn requested_step(req: impl Fn(Leg) -> StepRequest, stop: bool) -> (GaitEngine, [f64; 2], f64) {
        let dt = 0.012;
        let mut g = GaitEngine::new(GaitParams::default());
        let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
        for _ in 0..400 {
            g.step(&walk, dt);
        }
        // To double support.
        while g.swinging(0) || g.swinging(1) {
            g.step(&walk, dt);
        }
        let leg = if (-g.p.sigma() - g.leg_phase(0)).rem_euclid(TAU)
            < (-g.p.sigma() - g.leg_phase(1)).rem_euclid(TAU)
        {
            Leg::Left
        } else {
            Leg::Right
        };
        let i = leg.index();
        let cmd = MotionCommand {
            step: Some(req(leg)),
            stop,
            ..walk
        };
        let (mut lifted, mut swing_s) = (false, 0.0);
        for _ in 0..200 {
            let out = g.step(&cmd, dt);
            if g.swinging(i) {
                lifted = true;
                swing_s += dt;
            } else if lifted {
                let a = sole_of(&g, i, &out.legs[i]);
                let b = sole_of(&g, 1 - i, &out.legs[1 - i]);
                return (g, [a[0] - b[0], a[1] - b[1]], swing_s);
            }
        }
        panic!("no touchdown");
    }

    #[test]
    fn a_requested_step_lands_where_asked_and_the_gait_walks_on() {
        for y in [0.09, 0.12, 0.15] {
            let (g, landing, _) = requested_step(
                |leg| StepRequest {
                    leg,
                    landing: [0.06, leg.side_sign() * y],
                    touchdown_in: None,
                    following: None,
                },
                false,
            );
            let want = [0.06, if landing[1] > 0.0 { y } else { -y }];
            assert!(
                (landing[0] - want[0]).abs() < 2e-3,
                "{landing:?} for {want:?}"
            );
            assert!(
                (landing[1] - want[1]).abs() < 2e-3,
                "{landing:?} for {want:?}"
            );
            assert!(g.reading().walking);
            assert_eq!(g.requested_steps(), 1);
        }
    }

    #[test]
    fn a_requested_landing_never_crosses_the_standing_foot() {
        let min = StopParams::default().min_foot_gap;
        for y in [0.05, 0.0, -0.1] {
            let (_, landing, _) = requested_step(
                |leg| StepRequest {
                    leg,
                    landing: [0.0, leg.side_sign() * y],
                    touchdown_in: None,
                    following: None,
                },
                false,
            );
            assert!(landing[1].abs() >= min - 2e-3, "y {y}: gap {}", landing[1]);
        }
    }

    #[test]
    fn a_requested_early_touchdown_shortens_the_swing_within_the_limit() {
        let own = GaitParams::default().swing_ratio / (2.0 * GaitParams::default().frequency_hz);
        let (_, _, plain) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.0, leg.side_sign() * 0.09],
                touchdown_in: None,
                following: None,
            },
            false,
        );
        assert!((plain - own).abs() < 0.025, "{plain} vs {own}");
        let (_, _, quick) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.0, leg.side_sign() * 0.09],
                touchdown_in: Some(0.0),
                following: None,
            },
            false,
        );
        let min = StepParams::default().min_step_time;
        assert!((quick - min).abs() < 0.025, "{quick} vs the shortest {min}");
        let (_, _, slow) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.0, leg.side_sign() * 0.09],
                touchdown_in: Some(0.35),
                following: None,
            },
            false,
        );
        assert!(slow > own + 0.05, "{slow} vs {own}");
    }

    #[test]
    fn a_stop_waits_for_the_requested_step_then_stops() {
        let (mut g, landing, _) = requested_step(
            |leg| StepRequest {
                leg,
                landing: [0.0, leg.side_sign() * 0.12],
                touchdown_in: None,
                following: None,
            },
            true,
        );
        assert!((landing[1].abs() - 0.12).abs() < 2e-3, "{landing:?}");
        // The stop began after the requested step landed; it stops within a step.
        let stop = MotionCommand {
            stop: true,
            ..MotionCommand::walk([0.5, 0.0, 0.0])
        };
        for _ in 0..60 {
            g.step(&stop, 0.012);
        }
        assert!(g.stopped());
    }

    #[test]
    fn a_stop_right_after_a_requested_step_makes_the_gaits_own_step() {
        let request = |leg: Leg| StepRequest {
            leg,
            landing: [0.0, leg.side_sign() * 0.12],
            touchdown_in: None,
            following: None,
        };
        let walk = MotionCommand::walk([0.5, 0.0, 0.0]);
        let stop = MotionCommand {
            stop: true,
            step_target: Some(StepTarget { shift: [0.0, 0.05] }),
            ..walk
        };
        // Within `plain_stop_after_s` of the requested touchdown: no longer last
        // step, no shift towards the stop's target.
        let (mut g, _, _) = requested_step(request, false);
        g.step(&stop, 0.012);
        assert!(matches!(g.mode, Mode::Stopping { .. }));
        assert_eq!(g.extra, None);
        assert!(
            g.place.iter().flatten().all(|p| p.requested),
            "{:?}",
            g.place
        );
        // A second later the stop places its step as before.
        let (mut g, _, _) = requested_step(request, false);
        for _ in 0..90 {
            g.step(&walk, 0.012);
        }
        g.step(&stop, 0.012);
        assert!(
            g.place.iter().flatten().any(|p| !p.requested),
            "{:?}",
            g.place
        );
    }

    #[test]
    fn targeted_stop_step_lands_where_asked() {
        // Stops requested at several gait phases (both legs making the step).
        for start in [0, 7, 15, 30] {
            let (own, _) = stop_with(None, start);
            let (zero, steps) = stop_with(Some([0.0, 0.0]), start);
            // A zero shift is the gait's own stop step, which is longer than a normal
            // step: at v_x = 0.5 the feet end about 6 cm apart.
            assert!((own[0] - zero[0]).abs() < 1e-3 && (own[1] - zero[1]).abs() < 1e-3);
            assert!((0.05..0.08).contains(&own[0].abs()), "{own:?}");
            assert_eq!(steps, 1);
            // The stepping foot is the front one; shift it 2 cm further forward and
            // 3 cm outward (away from the standing foot).
            let front_is_left = own[0] > 0.0;
            let out = if front_is_left { 0.03 } else { -0.03 };
            let (moved, steps) = stop_with(Some([0.02, out]), start);
            let sgn = if front_is_left { 1.0 } else { -1.0 };
            let dx = sgn * (moved[0] - own[0]);
            let dy = moved[1] - own[1];
            assert!((dx - 0.02).abs() < 2e-3, "start {start}: dx {dx}");
            assert!((dy - 0.03).abs() < 2e-3, "start {start}: dy {dy}");
            assert_eq!(steps, 1, "reachable: one step");
        }
    }

    #[test]
    fn unreachable_lateral_target_keeps_the_legs_apart_and_takes_a_second_step() {
        for start in [0, 15] {
            let (own, _) = stop_with(None, start);
            let front_is_left = own[0] > 0.0;
            // Asked to land 10 cm inward, i.e. across the standing foot.
            let inward = if front_is_left { -0.1 } else { 0.1 };
            let (p, steps) = stop_with(Some([0.0, inward]), start);
            let gap = p[1];
            let min = StopParams::default().min_foot_gap;
            assert!(gap >= min - 2e-3, "legs crossed: gap {gap}");
            assert_eq!(steps, 2, "the other leg stepped out too");
            // The shift is a direction in the ground frame: the second foot steps
            // out that way (away from the first), wide.
            assert!(gap > 0.12, "gap {gap}");
        }
    }
}
