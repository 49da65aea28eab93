//! Which way a robot falls: the judge's record of a fall, and the direction a
//! protective reflex predicts and asks the robot to fall in.

use serde::{Deserialize, Serialize};

/// The direction of a fall: the axis the trunk leaned furthest along when it fell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FallDirection {
    /// Pitch positive: onto the front.
    Forward,
    /// Pitch negative: onto the back.
    Backward,
    /// Roll negative: onto the left side.
    Left,
    /// Roll positive: onto the right side.
    Right,
}

impl FallDirection {
    /// The direction of a trunk at `roll` and `pitch` relative to gravity, rad (the
    /// signs of [`crate::GroundTruth`]): along pitch if `|pitch| ≥ |roll|`, else along
    /// roll; `None` if either is not finite.
    pub fn of(roll: f64, pitch: f64) -> Option<Self> {
        if !(roll.is_finite() && pitch.is_finite()) {
            return None;
        }
        Some(if pitch.abs() >= roll.abs() {
            if pitch >= 0.0 {
                Self::Forward
            } else {
                Self::Backward
            }
        } else if roll > 0.0 {
            Self::Right
        } else {
            Self::Left
        })
    }

    /// Its name as in `trials.csv` (`forward`, `backward`, `left`, `right`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Forward => "forward",
            Self::Backward => "backward",
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}
