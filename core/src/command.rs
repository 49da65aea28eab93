//! The motion command the control loop sends to the robot's gait each tick.

use serde::{Deserialize, Serialize};

use crate::protective::ProtectiveFall;
use crate::step_request::StepRequest;

/// Gait target vector, normalised: each component in [-1, 1], 1 being the robot's
/// maximal speed on that axis (the robot's description says what that is in SI).
///
/// Axis order is robotics order, `[v_x, v_y, v_θ]`: x forward (sagittal), y left
/// (lateral), θ turning left (counter-clockwise seen from above). The paper writes
/// its support speeds lateral × sagittal × rotational; the paper's speed
/// `(0, 0.5, 0)` is our `[0.5, 0, 0]`.
pub type GaitTarget = [f64; 3];

/// Parses a gait target written `"v_x,v_y,v_θ"` (three finite numbers, spaces
/// allowed; no range check). The error says which part is wrong.
///
/// # Errors
/// A part that is not a finite number, or not three parts.
pub fn parse_gait_target(s: &str) -> Result<GaitTarget, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{x:?} is not a finite number"))
        })
        .collect::<Result<_, _>>()?;
    <[f64; 3]>::try_from(v.as_slice())
        .map_err(|_| format!("expected three numbers v_x,v_y,v_θ, got {}", v.len()))
}

/// Parses a list of gait targets `"x,y,t;x,y,t;…"` (empty entries skipped), naming
/// the entry at fault.
///
/// # Errors
/// The first entry [`parse_gait_target`] refuses.
pub fn parse_gait_targets(list: &str) -> Result<Vec<GaitTarget>, String> {
    list.split(';')
        .filter(|p| !p.trim().is_empty())
        .map(|p| parse_gait_target(p).map_err(|e| format!("speed {:?}: {e}", p.trim())))
        .collect()
}

/// Where a stop's step should land, as asked by a reflex (e.g. from the capture point).
///
/// A *shift* of the landing point of the stepping foot's sole centre from the place
/// the gait would choose by itself for that step (on Jupp: the normal step made
/// `StopParams::last_step_factor` longer), `[x, y]` in the ground frame H of the
/// estimators (z up along gravity, x the trunk's heading projected on the ground,
/// y to its left), m. A shift relative to the gait's own step keeps what the gait
/// knows about a good stop stance (on Jupp the crouched stand needs the feet about
/// 6 cm apart sagittally) and lets the reflex say only how the disturbance moved
/// the capture point; it is also insensitive to the trunk's tilt to first order
/// (both legs tilt with the trunk), which a trunk-relative point is not.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepTarget {
    /// Shift of the stepping foot's landing point, `[x, y]` in H, m (x forward,
    /// y left).
    pub shift: [f64; 2],
}

impl StepTarget {
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.shift.iter().all(|v| v.is_finite())
    }
}

/// What the gait should do during the next control tick.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionCommand {
    /// Desired gait target vector, normalised, in [-1, 1]³ (see [`GaitTarget`]).
    pub target: GaitTarget,
    /// Factor applied to `target`, in [0, 1]; 1 leaves the speed unchanged. The
    /// slow-down reflex lowers it to at most 0.5.
    pub speed_scale: f64,
    /// When true the gait finishes its current step, places the feet for a stand and
    /// stops stepping; walking resumes when it turns false again.
    pub stop: bool,
    /// Crouch depth while stopped, in [0, 1]: 0 upright stand, 1 the robot's deepest
    /// crouch (legs shortened, trunk bent forward). Ignored while walking.
    pub crouch: f64,
    /// How to shift the steps of a stop from the gait's own placement (see
    /// [`StepTarget`]); `None` (default) lets the gait place them by itself, as
    /// before this field existed. Read only while `stop` is true and the gait is
    /// still stepping; on Jupp each step latches the value it finds when its swing
    /// begins (see `StopParams`). Non-finite targets count as `None`.
    #[serde(default)]
    pub step_target: Option<StepTarget>,
    /// Where and when the current or next swing foot should land (see
    /// [`StepRequest`]), while walking or stopping; `None` (default): the gait's own
    /// steps. Honoured by robots whose `RobotInfo::stepping` is set; with `stop`
    /// the stop begins once no step is requested any more (the requested steps
    /// first; on Jupp, `GaitParams::steps.defer_stop`). Invalid requests count as
    /// `None`.
    #[serde(default)]
    pub step: Option<StepRequest>,
    /// A protective fall (see [`ProtectiveFall`]): the robot stops its gait, takes its
    /// protective pose for the direction and holds its servos at the asked stiffness.
    /// Honoured by robots whose `RobotInfo::protective` is set; `None` (default): no
    /// protective fall. Invalid requests count as `None`.
    #[serde(default)]
    pub protective: Option<ProtectiveFall>,
}

impl Default for MotionCommand {
    fn default() -> Self {
        Self {
            target: [0.0; 3],
            speed_scale: 1.0,
            stop: false,
            crouch: 0.0,
            step_target: None,
            step: None,
            protective: None,
        }
    }
}

impl MotionCommand {
    /// A command to walk at `target` with no reflex applied.
    pub fn walk(target: GaitTarget) -> Self {
        Self {
            target,
            ..Self::default()
        }
    }

    /// The gait target after the speed scale, each component clamped to [-1, 1].
    pub fn scaled_target(&self) -> GaitTarget {
        let s = sanitize_unit(self.speed_scale, 1.0);
        self.target
            .map(|v| (sanitize_signed(v) * s).clamp(-1.0, 1.0))
    }

    /// The same command with every field forced into its documented range; NaN in
    /// any field falls back to the safe value (zero speed, scale 1, no crouch, no
    /// step target).
    pub fn sanitized(&self) -> Self {
        Self {
            target: self.target.map(sanitize_signed),
            speed_scale: sanitize_unit(self.speed_scale, 1.0),
            stop: self.stop,
            crouch: sanitize_unit(self.crouch, 0.0),
            step_target: self.step_target.filter(StepTarget::is_finite),
            step: self.step.filter(StepRequest::is_valid),
            protective: self.protective.filter(ProtectiveFall::is_valid),
        }
    }
}

fn sanitize_signed(v: f64) -> f64 {
    if v.is_finite() {
        v.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

fn sanitize_unit(v: f64, fallback: f64) -> f64 {
    if v.is_finite() {
        v.clamp(0.0, 1.0)
    } else {
        fallback
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn gait_targets_parse_with_errors_that_name_the_part() {
        assert_eq!(parse_gait_target(" 0.5, -0.25 ,1"), Ok([0.5, -0.25, 1.0]));
        assert_eq!(
            parse_gait_targets("0,0,0; ;-0.3,0.25,1;"),
            Ok(vec![[0.0; 3], [-0.3, 0.25, 1.0]])
        );
        let e = parse_gait_targets("0,0,0;0.5,x,0").expect_err("bad part");
        assert!(e.contains("\"0.5,x,0\"") && e.contains("\"x\""), "{e}");
        assert!(parse_gait_target("1,2").expect_err("two").contains("got 2"));
        assert!(parse_gait_target("inf,0,0").is_err());
    }

    use super::*;

    #[test]
    fn scaled_target_applies_scale_and_clamps() {
        let c = MotionCommand {
            target: [0.8, -2.0, f64::NAN],
            speed_scale: 0.5,
            ..MotionCommand::default()
        };
        assert_eq!(c.scaled_target(), [0.4, -0.5, 0.0]);
    }

    #[test]
    fn sanitized_replaces_nan() {
        let c = MotionCommand {
            target: [0.1, 0.2, 0.3],
            speed_scale: f64::NAN,
            stop: true,
            crouch: 7.0,
            step_target: Some(StepTarget {
                shift: [0.1, f64::NAN],
            }),
            step: None,
            protective: Some(ProtectiveFall {
                direction: crate::FallDirection::Left,
                stiffness: f64::NAN,
            }),
        }
        .sanitized();
        assert_eq!(c.speed_scale, 1.0);
        assert_eq!(c.crouch, 1.0);
        assert!(c.stop);
        assert_eq!(c.step_target, None);
        assert_eq!(c.protective, None, "a NaN stiffness is no request");
        let t = Some(StepTarget {
            shift: [0.03, -0.02],
        });
        let c = MotionCommand {
            step_target: t,
            ..MotionCommand::default()
        };
        assert_eq!(c.sanitized().step_target, t);
    }

    #[test]
    fn old_command_files_without_a_step_target_still_parse() {
        let c: MotionCommand =
            ron::from_str("(target: (0.5, 0.0, 0.0), speed_scale: 1.0, stop: false, crouch: 0.0)")
                .expect("parses");
        assert_eq!(c, MotionCommand::walk([0.5, 0.0, 0.0]));
    }
}
