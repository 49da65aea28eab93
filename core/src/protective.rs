//! A protective fall: what a reflex asks of the robot once a fall can no longer be
//! prevented, and what a robot says it can do of it.
//!
//! The request ([`ProtectiveFall`], in [`crate::MotionCommand::protective`]) names the
//! direction the robot is predicted to fall in and how stiff its servos should be.
//! A robot that honours it ([`crate::RobotInfo::protective`]) stops whatever its gait
//! does, takes its own protective pose for that direction (arms to take the impact
//! or tucked, knees bent, head away from the ground: the robot knows its body), and
//! holds its servos at `stiffness` times their normal stiffness. Overrides every
//! other request ([`crate::ReflexOutput::combine`]).

use serde::{Deserialize, Serialize};

use crate::fall_direction::FallDirection;

/// A request to fall safely (module doc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProtectiveFall {
    /// The direction the robot is predicted to fall in.
    pub direction: FallDirection,
    /// Servo stiffness as a share of the normal, in [0, 1]: 1 holds the pose stiffly,
    /// 0 relaxes the servos completely (just before impact).
    pub stiffness: f64,
}

impl ProtectiveFall {
    /// Whether the request can be honoured: `stiffness` finite and in [0, 1].
    pub fn is_valid(&self) -> bool {
        (0.0..=1.0).contains(&self.stiffness)
    }

    /// Tie-break key between two requests of equal activation: the more relaxed
    /// first (it is nearer the impact), then the direction's order.
    pub(crate) fn key(&self) -> (f64, FallDirection) {
        (-self.stiffness, self.direction)
    }
}

/// What a robot can do of [`ProtectiveFall`] requests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProtectiveSupport {
    /// It takes a protective pose for each direction.
    pub poses: bool,
    /// It lowers its servos' stiffness as asked.
    pub relax: bool,
}
