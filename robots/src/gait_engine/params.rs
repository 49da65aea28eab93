//! The gait's parameters ([`GaitParams`], with the stop's [`StopParams`] and the
//! step requests' [`StepParams`]): their defaults and checks.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use upright_core::StepLimits;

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
    /// Trunk pitch forward relative to the ground at crouch depth 1, rad (default 0:
    /// a crouch lowers the CoM and should not move it over the feet; Jupp's leg
    /// shortening keeps the hips over the ankles, so a lean is what moves it, 3 cm
    /// towards the toes of the 10 cm sole at 0.3 rad, measured standing. With
    /// 0.3, sagittal pushes walking backward fell twice as often as without
    /// reaction; measurements: docs/jupp.md, "StopParams::crouch_trunk_pitch").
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
            crouch_trunk_pitch: 0.0,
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

    pub(super) fn sigma(&self) -> f64 {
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
