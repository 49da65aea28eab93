//! The gait's parameters ([`GaitParams`], with the stop's [`StopParams`] and the
//! step requests' [`StepParams`]): their defaults and checks.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, StepLimits, Validate};

/// Parameters of the stop and crouch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StopParams {
    /// Length of the last step relative to a normal step (default 1.75: at command
    /// v_x = 0.5 it caught every 0.4 N·s front push, where 1.0–1.5 and 2.0 did not;
    /// measurements: docs/jupp.md, "StopParams::last_step_factor"). In [0, 3].
    pub last_step_factor: f64,
    /// A swing further along than this fraction when the stop arrives finishes as a
    /// normal step and the *next* swing is the last step (default 0.5); in [0, 1].
    pub late_swing_limit: f64,
    /// Extra leg extension (relative shortening) at crouch depth 1 (default 0.15, i.e.
    /// 3.9 cm of the 26 cm leg); in [0, 0.4].
    pub crouch_extension: f64,
    /// Trunk pitch forward relative to the ground at crouch depth 1, rad (default 0:
    /// a crouch lowers the CoM and should not move it over the feet; Jupp's leg
    /// shortening keeps the hips over the ankles, so a lean is what moves it, 3 cm
    /// towards the toes of the 10 cm sole at 0.3 rad, measured standing. With
    /// 0.3, sagittal pushes walking backward fell twice as often as without
    /// reaction; measurements: docs/jupp.md, "StopParams::crouch_trunk_pitch").
    /// In [−0.5, 1].
    pub crouch_trunk_pitch: f64,
    /// Share of the crouch trunk pitch made by the trunk joint (the rest by the hips),
    /// in [0, 1] (default 0.5).
    pub crouch_waist_share: f64,
    /// Time to crouch from depth 0 to 1 (and to stand up again), s (default 1.0: a
    /// faster crouch throws the robot; at 0.4 s a stop fell more often than walking on;
    /// measurements: docs/jupp.md, "StopParams::crouch_blend_s"). Finite, > 0.
    pub crouch_blend_s: f64,
    /// Time to blend the lateral weight shift out after the stop's touchdown, s
    /// (default 0.25); finite, > 0.
    pub shift_blend_s: f64,
    /// With a step target in the command (`MotionCommand::step_target`, a shift of
    /// the step from the capture point's deviation): the smallest lateral distance
    /// between the sole centres the step may make, so the legs never cross, m
    /// (default 0.07; the soles are 6 cm wide, the hips 7.4 cm apart); in [0, 0.5].
    pub min_foot_gap: f64,
    /// With a step target: the largest distance the stepping sole may land ahead of
    /// or behind the standing one, m (default 0.12; a normal step at command 0.5 is
    /// 4.5 cm); in [0, 0.5].
    pub max_step_x: f64,
    /// With a step target: the largest lateral distance between the sole centres, m
    /// (default 0.16); in [0, 0.5] and ≥ [`StopParams::min_foot_gap`].
    pub max_step_y: f64,
    /// With a step target: how many steps a stop may take (default 2; in [1, 10]). After each
    /// touchdown the stop continues with the other leg while the target could not be
    /// reached by more than `step_tolerance` (the legs would have crossed, or the
    /// step was longer than allowed), up to this many steps; then the gait stops.
    pub max_steps: u32,
    /// Shortfall of a step towards its target, `[sagittal, lateral]`, beyond which a
    /// further step follows, m (default `[0.03, 0.03]`); each in [0, 1].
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
    /// gait's own steps; a chosen bound, not yet measured against the servos). In
    /// (0, s], s being the gait's own swing `swing_ratio / (2 · frequency_hz)`.
    pub min_step_time: f64,
    /// Longest swing when a request asks to land later, s (default 0.4, a chosen
    /// bound; the capture step never asks for a later touchdown). In [s, 5], s being
    /// the gait's own swing `swing_ratio / (2 · frequency_hz)`.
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
    /// (default 0.5, about two steps); in [0, 60].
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
    /// Gait frequency (gait periods per second, two steps each), Hz; in (0.1, 10).
    pub frequency_hz: f64,
    /// Swing duration as a share of half a period (1: no double support); in (0.1, 1].
    pub swing_ratio: f64,
    /// Leg extension when standing and walking (knees bent), relative; in [0, 0.5].
    pub stand_extension: f64,
    /// Amplitude of the lateral weight shift, rad of leg roll; in [0, 0.5].
    pub lateral_shift: f64,
    /// Phase lead of the weight shift, rad; in (−2, 2).
    pub shift_phase: f64,
    /// Swing-leg shortening amplitude, relative extension; in [0, 0.4].
    pub shortening: f64,
    /// Support-leg loading amplitude, relative extension; in [0, 0.2].
    pub loading: f64,
    /// Leg pitch amplitude at full forward command, rad (half the stride angle); in
    /// [0, 0.8].
    pub step_x: f64,
    /// Leg roll amplitude at full sideways command, rad; in [0, 0.5].
    pub step_y: f64,
    /// Leg yaw amplitude at full turning command, rad; in [0, 0.8].
    pub step_yaw: f64,
    /// Outward offset of the lateral steps, as a share of their amplitude (1: the
    /// feet never come closer than when standing); in [0, 1].
    pub lateral_spread: f64,
    /// Outward (toe-out) offset of the turning steps, as a share of their amplitude;
    /// in [0, 1].
    pub turn_spread: f64,
    /// Trunk lean forward while walking, rad; in (−2, 2).
    pub trunk_lean: f64,
    /// Extra trunk lean per unit forward command, rad; in (−2, 2).
    pub lean_per_vx: f64,
    /// Arm swing amplitude per unit forward command, rad of shoulder pitch; in (−2, 2).
    pub arm_swing: f64,
    /// Shoulder roll outward, rad; in (−2, 2).
    pub arm_roll: f64,
    /// Elbow angle, rad (negative bends the forearm forward); in (−2, 2).
    pub elbow: f64,
    /// Maximal rate of change of the commanded normalised speed per axis, 1/s; each
    /// finite, > 0.
    pub accel_limit: [f64; 3],
    /// Ramp of stepping amplitude and speed from standstill, s; in [0, 60].
    pub start_ramp_s: f64,
    /// Ramp of stepping amplitude and speed when resuming after a stop, s; in [0, 60].
    pub resume_ramp_s: f64,
    /// Speeds reached at command 1, measured over 12 s of steady walking: m/s forward,
    /// m/s left, rad/s turning left. Reported as `RobotInfo::max_speed` (measurements:
    /// docs/jupp.md, "Speed at full command"). Each finite, > 0, but the turning rate
    /// of a robot without hip yaw joints, which is 0.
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

impl Validate for GaitParams {
    /// Checks every field against the range its doc comment states (and
    /// `stop.max_step_y` ≥ `stop.min_foot_gap`); the field path is inside the gait
    /// (`stop.max_step_y`).
    fn validate(&self) -> Result<(), FieldError> {
        let fin = |v: f64| v.is_finite();
        check::in_open_range("frequency_hz", self.frequency_hz, 0.1, 10.0)?;
        if !(fin(self.swing_ratio) && self.swing_ratio > 0.1 && self.swing_ratio <= 1.0) {
            return Err(FieldError::new(
                "swing_ratio",
                self.swing_ratio,
                "must lie in (0.1, 1] (1: no double support)",
            ));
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
        ] {
            check::in_range(n, v, lo, hi)?;
        }
        if !(1..=10).contains(&self.stop.max_steps) {
            return Err(FieldError::new(
                "stop.max_steps",
                self.stop.max_steps,
                "must lie in [1, 10]",
            ));
        }
        let st = &self.steps;
        // The gait's own swing, s; printed rounded towards the accepted side, so a
        // refused value is never inside the range the message states.
        let swing = self.swing_ratio / (2.0 * self.frequency_hz);
        if !(fin(st.min_step_time) && st.min_step_time > 0.0 && st.min_step_time <= swing) {
            return Err(FieldError::new(
                "steps.min_step_time",
                st.min_step_time,
                format!(
                    "must lie in (0, {}] s, the gait's own swing \
                     (swing_ratio / (2 · frequency_hz))",
                    (swing * 1000.0).floor() / 1000.0
                ),
            ));
        }
        if !(fin(st.max_step_time) && st.max_step_time >= swing && st.max_step_time <= 5.0) {
            return Err(FieldError::new(
                "steps.max_step_time",
                st.max_step_time,
                format!(
                    "must lie in [{}, 5] s, at least the gait's own swing \
                     (swing_ratio / (2 · frequency_hz))",
                    (swing * 1000.0).ceil() / 1000.0
                ),
            ));
        }
        check::in_range("steps.replan_until", st.replan_until, 0.0, 1.0)?;
        check::in_range("steps.plain_stop_after_s", st.plain_stop_after_s, 0.0, 60.0)?;
        if self.stop.max_step_y < self.stop.min_foot_gap {
            return Err(FieldError::new(
                "stop.max_step_y",
                self.stop.max_step_y,
                format!("must be ≥ stop.min_foot_gap ({})", self.stop.min_foot_gap),
            ));
        }
        check::positive("stop.crouch_blend_s", self.stop.crouch_blend_s)?;
        check::positive("stop.shift_blend_s", self.stop.shift_blend_s)?;
        for (i, v) in self.accel_limit.iter().enumerate() {
            check::positive(&format!("accel_limit[{i}]"), *v)?;
        }
        for (i, v) in self.max_speed.iter().enumerate().take(2) {
            check::positive(&format!("max_speed[{i}]"), *v)?;
        }
        // 0 for a robot that cannot turn (legs without hip yaw joints).
        check::non_negative("max_speed[2]", self.max_speed[2])?;
        let l = self.combined_speed_limit;
        if !(fin(l) && l > 0.0 && l <= 3.0) {
            return Err(FieldError::new(
                "combined_speed_limit",
                l,
                "must lie in (0, 3]: the largest normalised |v_x| + |v_y| + |v_θ| \
                 (3: no limit)",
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
            check::in_open_range(n, v, -2.0, 2.0)?;
        }
        Ok(())
    }
}

impl GaitParams {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The default gait with one change.
    fn with(change: impl FnOnce(&mut GaitParams)) -> GaitParams {
        let mut p = GaitParams::default();
        change(&mut p);
        p
    }

    #[test]
    fn the_default_gait_is_valid() {
        assert_eq!(GaitParams::default().validate(), Ok(()));
    }

    #[test]
    fn a_value_out_of_its_range_names_the_field_and_the_range() {
        let e = with(|p| p.step_y = 0.7).validate().expect_err("0.7 > 0.5");
        assert_eq!(
            (e.field.as_str(), e.value.as_str(), e.reason.as_str()),
            ("step_y", "0.7", "must lie in [0, 0.5]")
        );
        let e = with(|p| p.stop.crouch_extension = -0.1)
            .validate()
            .expect_err("negative");
        assert_eq!(e.field, "stop.crouch_extension");
        assert_eq!(e.reason, "must lie in [0, 0.4]");
        let e = with(|p| p.stop.step_tolerance[1] = f64::NAN)
            .validate()
            .expect_err("NaN");
        assert_eq!(e.field, "stop.step_tolerance[1]");
        let e = with(|p| p.stop.max_steps = 0)
            .validate()
            .expect_err("no step");
        assert_eq!(
            (e.field.as_str(), e.value.as_str(), e.reason.as_str()),
            ("stop.max_steps", "0", "must lie in [1, 10]")
        );
        let e = with(|p| p.accel_limit[2] = 0.0)
            .validate()
            .expect_err("zero");
        assert_eq!(e.field, "accel_limit[2]");
        assert_eq!(e.reason, "must be a finite number > 0");
        let e = with(|p| p.elbow = -2.0)
            .validate()
            .expect_err("|elbow| ≥ 2");
        assert_eq!(
            (e.field.as_str(), e.reason.as_str()),
            ("elbow", "must lie in (-2, 2)")
        );
    }

    #[test]
    fn strict_bounds_refuse_the_bound_and_accept_just_inside() {
        for (f, ok) in [(0.1, false), (10.0, false), (0.1001, true), (9.99, true)] {
            let r = with(|p| {
                p.frequency_hz = f;
                // Step times the gait's swing at this frequency allows.
                p.steps.min_step_time = p.swing_ratio / (2.0 * f);
                p.steps.max_step_time = p.swing_ratio / (2.0 * f);
            })
            .validate();
            assert_eq!(r.is_ok(), ok, "frequency_hz {f}: {r:?}");
            if let Err(e) = r {
                assert_eq!(
                    (e.field.as_str(), e.reason.as_str()),
                    ("frequency_hz", "must lie in (0.1, 10)")
                );
            }
        }
        for (s, ok) in [(0.1, false), (1.0, true), (1.01, false)] {
            let r = with(|p| {
                p.swing_ratio = s;
                p.steps.min_step_time = 0.02;
            })
            .validate();
            assert_eq!(r.is_ok(), ok, "swing_ratio {s}: {r:?}");
            if let Err(e) = r {
                assert_eq!(e.field, "swing_ratio");
                assert!(e.reason.starts_with("must lie in (0.1, 1]"), "{e}");
            }
        }
    }

    #[test]
    fn step_times_are_bounded_by_the_gaits_own_swing() {
        // Default swing: 0.9 / (2 · 1.75) = 0.2571 s.
        let e = with(|p| p.steps.min_step_time = 0.3)
            .validate()
            .expect_err("longer than the swing");
        assert_eq!(e.field, "steps.min_step_time");
        assert_eq!(e.value, "0.3");
        assert!(
            e.reason
                .starts_with("must lie in (0, 0.257] s, the gait's own swing"),
            "{e}"
        );
        let e = with(|p| p.steps.max_step_time = 0.2)
            .validate()
            .expect_err("shorter than the swing");
        assert_eq!(e.field, "steps.max_step_time");
        assert!(
            e.reason
                .starts_with("must lie in [0.258, 5] s, at least the gait's own swing"),
            "{e}"
        );
        let swing = 0.9 / 3.5;
        let p = with(|p| {
            p.steps.min_step_time = swing;
            p.steps.max_step_time = swing;
        });
        assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn the_widest_step_must_not_be_narrower_than_the_narrowest() {
        let e = with(|p| p.stop.max_step_y = 0.05)
            .validate()
            .expect_err("below the gap");
        assert_eq!(
            e.to_string(),
            "field `stop.max_step_y` = 0.05: must be ≥ stop.min_foot_gap (0.07)"
        );
        let p = with(|p| p.stop.max_step_y = 0.07);
        assert_eq!(p.validate(), Ok(()));
    }
}
