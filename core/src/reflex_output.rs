//! What one reflex asks of the gait in one tick, and the rule that combines several.

use crate::command::{MotionCommand, StepTarget};
use crate::protective::ProtectiveFall;
use crate::step_request::StepRequest;

/// One reflex's request for one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReflexOutput {
    /// Activation in [0, 1] (0: idle), recorded as `"<id>.activation"`.
    pub activation: f64,
    /// Phase of the reflex's activation profile (0: idle; reflex-specific numbering,
    /// e.g. 1–4 for slow-down, 1–5 for stop-walk), recorded as `"<id>.phase"`.
    pub phase: u8,
    /// Factor for the gait target speed, in [0, 1]; 1 means no change.
    pub speed_scale: f64,
    /// Lowest speed factor this reflex allows the others to ask for, in [0, 1]; 0
    /// (default) allows any. A reflex that needs the gait's speed (the stop-walk
    /// reflex while it defers a stop for a robot pushed forward, which recovers by
    /// stepping on) raises it.
    pub speed_floor: f64,
    /// Request to stop walking and stand.
    pub stop: bool,
    /// Crouch depth in [0, 1] requested while stopped.
    pub crouch: f64,
    /// Where the steps of the stop should land (see [`StepTarget`]); only read with
    /// `stop`. `None`: the gait places them by itself.
    pub step_target: Option<StepTarget>,
    /// Where and when the current or next swing foot should land (see
    /// [`StepRequest`]); asked while walking or stopping. `None`: no request.
    pub step: Option<StepRequest>,
    /// A protective fall (see [`ProtectiveFall`]); overrides every other request.
    /// `None`: no request.
    pub protective: Option<ProtectiveFall>,
}

impl ReflexOutput {
    /// A reflex that asks for nothing.
    pub const IDLE: Self = Self {
        activation: 0.0,
        phase: 0,
        speed_scale: 1.0,
        speed_floor: 0.0,
        stop: false,
        crouch: 0.0,
        step_target: None,
        step: None,
        protective: None,
    };

    /// Combines the requests of several reflexes into `cmd`, whose `target` is the
    /// scenario's gait target.
    ///
    /// The rule, independent of the order the reflexes are listed in:
    /// - `speed_scale` is the smallest scale any reflex asks for (the most cautious
    ///   wins), but not below the highest `speed_floor` any reflex sets (a reflex
    ///   that needs the speed to recover wins over one that slows down);
    /// - the robot stops if any reflex asks it to stop; a stop overrides every speed
    ///   scale, since a stopped gait has no speed;
    /// - the crouch depth is the deepest asked for by a reflex that asks to stop;
    /// - the step target is that of the most activated reflex that asks to stop and
    ///   gives a finite target (on equal activation, the one asking for the larger
    ///   shift, then the one further forward, then further left, so the order of
    ///   the list does not matter); a reflex that does not stop cannot place a step;
    /// - when every stop request has been released the gait walks again at
    ///   `target × speed_scale`, so a stop reflex that ramps its own scale back up
    ///   (stop-walk phase 5) and a slow-down still active both hold the speed down,
    ///   whichever is lower;
    /// - the step request is that of the most activated reflex that makes a valid
    ///   one, stopping or not (on equal activation, [`StepRequest::key`] decides); a
    ///   step request neither stops the robot nor cancels a stop: the requested
    ///   steps come first, then the stop (the robot's gait defers it);
    /// - a protective fall overrides everything: if any reflex asks for a valid one,
    ///   the command carries that of the most activated (on equal activation the
    ///   more relaxed, then [`crate::FallDirection`]'s order), stops, asks for no
    ///   step, no step target, no crouch and speed 0. A fall that can no longer be
    ///   prevented is not helped by a step or a crouch, and a reflex that still
    ///   asked for one must not pull the robot out of its protective pose.
    ///
    /// Non-finite requests are ignored (treated as idle).
    pub fn combine(outputs: &[ReflexOutput], cmd: &mut MotionCommand) {
        let mut scale: f64 = 1.0;
        let mut floor: f64 = 0.0;
        let mut stop = false;
        let mut crouch: f64 = 0.0;
        let mut target: Option<(f64, StepTarget)> = None;
        let mut step: Option<(f64, StepRequest)> = None;
        let mut protective: Option<(f64, ProtectiveFall)> = None;
        for o in outputs {
            if let Some(p) = o.protective.filter(ProtectiveFall::is_valid) {
                let a = if o.activation.is_finite() {
                    o.activation
                } else {
                    0.0
                };
                let better = match &protective {
                    None => true,
                    Some((b, q)) => (a, p.key()) > (*b, q.key()),
                };
                if better {
                    protective = Some((a, p));
                }
            }
            if let Some(r) = o.step.filter(StepRequest::is_valid) {
                let a = if o.activation.is_finite() {
                    o.activation
                } else {
                    0.0
                };
                let better = match &step {
                    None => true,
                    Some((b, u)) => (a, r.key()) > (*b, u.key()),
                };
                if better {
                    step = Some((a, r));
                }
            }
            if o.speed_scale.is_finite() {
                scale = scale.min(o.speed_scale.clamp(0.0, 1.0));
            }
            if o.speed_floor.is_finite() {
                floor = floor.max(o.speed_floor.clamp(0.0, 1.0));
            }
            if o.stop {
                stop = true;
                if o.crouch.is_finite() {
                    crouch = crouch.max(o.crouch.clamp(0.0, 1.0));
                }
                if let Some(t) = o.step_target.filter(StepTarget::is_finite) {
                    let a = if o.activation.is_finite() {
                        o.activation
                    } else {
                        0.0
                    };
                    let better = match &target {
                        None => true,
                        Some((b, u)) => (a, step_key(&t)) > (*b, step_key(u)),
                    };
                    if better {
                        target = Some((a, t));
                    }
                }
            }
        }
        cmd.speed_scale = scale.max(floor);
        cmd.stop = stop;
        cmd.crouch = crouch;
        cmd.step_target = target.map(|(_, t)| t);
        cmd.step = step.map(|(_, r)| r);
        cmd.protective = protective.map(|(_, p)| p);
        if cmd.protective.is_some() {
            cmd.stop = true;
            cmd.speed_scale = 0.0;
            cmd.crouch = 0.0;
            cmd.step_target = None;
            cmd.step = None;
        }
    }
}

/// Tie-break key of a step target: size of the shift, then x, then y.
fn step_key(t: &StepTarget) -> (f64, f64, f64) {
    (t.shift[0].hypot(t.shift[1]), t.shift[0], t.shift[1])
}

impl Default for ReflexOutput {
    fn default() -> Self {
        Self::IDLE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn out(scale: f64, stop: bool, crouch: f64) -> ReflexOutput {
        ReflexOutput {
            speed_scale: scale,
            stop,
            crouch,
            ..ReflexOutput::IDLE
        }
    }

    #[test]
    fn no_reflexes_leave_the_command_alone() {
        let mut c = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[], &mut c);
        assert_eq!(c, MotionCommand::walk([0.5, 0.0, 0.0]));
    }

    #[test]
    fn smallest_scale_wins_in_any_order() {
        let a = out(0.7, false, 0.0);
        let b = out(0.9, false, 0.0);
        let mut c1 = MotionCommand::walk([1.0, 0.0, 0.0]);
        let mut c2 = c1;
        ReflexOutput::combine(&[a, b], &mut c1);
        ReflexOutput::combine(&[b, a], &mut c2);
        assert_eq!(c1, c2);
        assert_eq!(c1.speed_scale, 0.7);
        assert!(!c1.stop);
    }

    #[test]
    fn stop_overrides_and_takes_deepest_crouch_of_stoppers() {
        let slow = out(0.5, false, 0.9); // crouch ignored: not stopping
        let stop = out(1.0, true, 0.4);
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[slow, stop], &mut c);
        assert!(c.stop);
        assert_eq!(c.crouch, 0.4);
    }

    #[test]
    fn after_release_the_lower_ramp_holds_speed() {
        let resuming_stop = out(0.3, false, 0.0);
        let slow = out(0.6, false, 0.0);
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[resuming_stop, slow], &mut c);
        assert!(!c.stop);
        assert_eq!(c.speed_scale, 0.3);
    }

    fn target(x: f64) -> Option<StepTarget> {
        Some(StepTarget { shift: [x, -0.01] })
    }

    #[test]
    fn step_target_comes_from_the_most_activated_stopper_in_any_order() {
        let a = ReflexOutput {
            activation: 0.9,
            step_target: target(0.05),
            ..out(1.0, true, 0.5)
        };
        let b = ReflexOutput {
            activation: 0.4,
            step_target: target(0.12),
            ..out(1.0, true, 0.5)
        };
        // Equal activation: the larger shift wins.
        let c = ReflexOutput {
            activation: 0.9,
            step_target: target(0.08),
            ..out(1.0, true, 0.5)
        };
        for list in [[a, b, c], [c, b, a], [b, c, a]] {
            let mut cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
            ReflexOutput::combine(&list, &mut cmd);
            assert_eq!(cmd.step_target, target(0.08));
        }
        let mut cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[a, b], &mut cmd);
        assert_eq!(cmd.step_target, target(0.05));
    }

    #[test]
    fn a_reflex_that_does_not_stop_cannot_place_steps() {
        let slow = ReflexOutput {
            activation: 1.0,
            step_target: target(0.1),
            ..out(0.5, false, 0.0)
        };
        let mut cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[slow], &mut cmd);
        assert_eq!(cmd.step_target, None);
        // A stopper without a target leaves the placement to the gait, and a
        // non-finite target is ignored.
        let stop = out(1.0, true, 0.5);
        let bad = ReflexOutput {
            step_target: Some(StepTarget {
                shift: [f64::NAN, 0.0],
            }),
            ..out(1.0, true, 0.5)
        };
        ReflexOutput::combine(&[slow, stop, bad], &mut cmd);
        assert!(cmd.stop);
        assert_eq!(cmd.step_target, None);
        // Released: the target goes with the stop.
        let mut cmd = MotionCommand {
            step_target: target(0.1),
            ..MotionCommand::walk([0.5, 0.0, 0.0])
        };
        ReflexOutput::combine(&[out(1.0, false, 0.0)], &mut cmd);
        assert_eq!(cmd.step_target, None);
    }

    #[test]
    fn a_speed_floor_overrides_slowing_down_but_not_a_stop() {
        let slow = out(0.5, false, 0.0);
        let needs_speed = ReflexOutput {
            speed_floor: 0.8,
            ..ReflexOutput::IDLE
        };
        for list in [[slow, needs_speed], [needs_speed, slow]] {
            let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
            ReflexOutput::combine(&list, &mut c);
            assert_eq!(c.speed_scale, 0.8);
            assert!(!c.stop);
        }
        // A floor above no slow-down changes nothing; a floor never speeds up.
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[needs_speed], &mut c);
        assert_eq!(c.speed_scale, 1.0);
        // A stop still stops.
        let stop = out(1.0, true, 0.3);
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[slow, needs_speed, stop], &mut c);
        assert!(c.stop);
        // NaN floors are ignored.
        let bad = ReflexOutput {
            speed_floor: f64::NAN,
            ..ReflexOutput::IDLE
        };
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[slow, bad], &mut c);
        assert_eq!(c.speed_scale, 0.5);
    }

    #[test]
    fn step_request_comes_from_the_most_activated_reflex_in_any_order() {
        use crate::step_request::Leg;
        let req = |y: f64| StepRequest {
            leg: Leg::Left,
            landing: [0.0, y],
            touchdown_in: Some(0.1),
            following: None,
        };
        let a = ReflexOutput {
            activation: 1.0,
            step: Some(req(0.1)),
            ..ReflexOutput::IDLE
        };
        let b = ReflexOutput {
            activation: 0.5,
            step: Some(req(0.14)),
            ..ReflexOutput::IDLE
        };
        let c = ReflexOutput {
            activation: 1.0,
            step: Some(req(0.12)),
            ..out(1.0, true, 0.5)
        };
        let bad = ReflexOutput {
            activation: 2.0,
            step: Some(req(f64::NAN)),
            ..ReflexOutput::IDLE
        };
        for list in [[a, b, c, bad], [bad, c, b, a], [b, bad, a, c]] {
            let mut cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
            ReflexOutput::combine(&list, &mut cmd);
            // Equal activation of a and c: the longer landing vector wins; the
            // stop of c still stops.
            assert_eq!(cmd.step, Some(req(0.12)));
            assert!(cmd.stop);
        }
        // A request without a stop walks on with the step.
        let mut cmd = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[b], &mut cmd);
        assert_eq!(cmd.step, Some(req(0.14)));
        assert!(!cmd.stop);
        ReflexOutput::combine(&[ReflexOutput::IDLE], &mut cmd);
        assert_eq!(cmd.step, None);
    }

    #[test]
    fn nan_requests_are_ignored() {
        let bad = out(f64::NAN, true, f64::NAN);
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[bad], &mut c);
        assert_eq!(c.speed_scale, 1.0);
        assert_eq!(c.crouch, 0.0);
        assert!(c.stop);
    }

    fn protect(activation: f64, direction: crate::FallDirection, stiffness: f64) -> ReflexOutput {
        ReflexOutput {
            activation,
            protective: Some(ProtectiveFall {
                direction,
                stiffness,
            }),
            ..ReflexOutput::IDLE
        }
    }

    #[test]
    fn a_protective_fall_overrides_everything_in_any_order() {
        use crate::FallDirection::{Backward, Left};
        let stepping = ReflexOutput {
            activation: 1.0,
            step_target: target(0.05),
            ..out(0.5, true, 0.8)
        };
        let weak = protect(0.4, Backward, 0.0);
        let strong = protect(0.9, Left, 1.0);
        let mut a = MotionCommand::walk([0.5, 0.0, 0.0]);
        let mut b = a;
        ReflexOutput::combine(&[stepping, weak, strong], &mut a);
        ReflexOutput::combine(&[strong, stepping, weak], &mut b);
        assert_eq!(a, b);
        assert_eq!(
            a.protective.map(|p| p.direction),
            Some(Left),
            "the most activated"
        );
        assert!(a.stop && a.speed_scale == 0.0 && a.crouch == 0.0);
        assert_eq!((a.step_target, a.step), (None, None));
        // On equal activation the more relaxed; an invalid request is no request.
        let relaxed = protect(0.9, Backward, 0.2);
        let bad = protect(1.0, Left, f64::NAN);
        let mut c = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[strong, bad, relaxed], &mut c);
        assert_eq!(c.protective.map(|p| p.direction), Some(Backward));
        let mut d = MotionCommand::walk([0.5, 0.0, 0.0]);
        ReflexOutput::combine(&[bad], &mut d);
        assert_eq!(d, MotionCommand::walk([0.5, 0.0, 0.0]));
    }
}
