//! What one reflex asks of the gait in one tick, and the rule that combines several.

use crate::command::MotionCommand;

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
    /// Request to stop walking and stand.
    pub stop: bool,
    /// Crouch depth in [0, 1] requested while stopped.
    pub crouch: f64,
}

impl ReflexOutput {
    /// A reflex that asks for nothing.
    pub const IDLE: Self = Self {
        activation: 0.0,
        phase: 0,
        speed_scale: 1.0,
        stop: false,
        crouch: 0.0,
    };

    /// Combines the requests of several reflexes into `cmd`, whose `target` is the
    /// scenario's gait target.
    ///
    /// The rule, independent of the order the reflexes are listed in:
    /// - `speed_scale` is the smallest scale any reflex asks for (the most cautious
    ///   wins);
    /// - the robot stops if any reflex asks it to stop; a stop overrides every speed
    ///   scale, since a stopped gait has no speed;
    /// - the crouch depth is the deepest asked for by a reflex that asks to stop;
    /// - when every stop request has been released the gait walks again at
    ///   `target × speed_scale`, so a stop reflex that ramps its own scale back up
    ///   (stop-walk phase 5) and a slow-down still active both hold the speed down,
    ///   whichever is lower.
    ///
    /// Non-finite requests are ignored (treated as idle).
    pub fn combine(outputs: &[ReflexOutput], cmd: &mut MotionCommand) {
        let mut scale: f64 = 1.0;
        let mut stop = false;
        let mut crouch: f64 = 0.0;
        for o in outputs {
            if o.speed_scale.is_finite() {
                scale = scale.min(o.speed_scale.clamp(0.0, 1.0));
            }
            if o.stop {
                stop = true;
                if o.crouch.is_finite() {
                    crouch = crouch.max(o.crouch.clamp(0.0, 1.0));
                }
            }
        }
        cmd.speed_scale = scale;
        cmd.stop = stop;
        cmd.crouch = crouch;
    }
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

    #[test]
    fn nan_requests_are_ignored() {
        let bad = out(f64::NAN, true, f64::NAN);
        let mut c = MotionCommand::walk([1.0, 0.0, 0.0]);
        ReflexOutput::combine(&[bad], &mut c);
        assert_eq!(c.speed_scale, 1.0);
        assert_eq!(c.crouch, 0.0);
        assert!(c.stop);
    }
}
