//! Disturbances a scenario applies to a robot: pushes and walls.

use serde::{Deserialize, Serialize};

/// A push: a force held for a short window on a named point of the robot.
///
/// The robot's description names its push points (for Jupp: `trunk_front`,
/// `trunk_rear`, `trunk_left`, `trunk_right`, `arm_front`, `arm_rear`). A point's name
/// says where the pusher touches the robot; the force points into the body, so a push
/// at `trunk_front` drives the trunk backward (−x).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Push {
    /// Name of the push point.
    pub point: String,
    /// Impulse magnitude, N·s (force × duration).
    pub impulse: f64,
    /// How long the force is held, s; the force is `impulse / duration`. The paper
    /// applied its force during a single physics step.
    #[serde(default = "Push::default_duration")]
    pub duration: f64,
}

impl Push {
    /// Default push duration: 10 ms (fall thresholds did not change between 1 and
    /// 50 ms at the same impulse, `shared/design.md`).
    pub fn default_duration() -> f64 {
        0.01
    }
}

/// A fixed wall the robot may walk into: a box standing on the ground, placed
/// relative to the robot's trunk position and heading at the moment it is applied
/// (at the start of a run: the start position and initial heading).
///
/// The wall face crosses the heading line `distance` ahead of the trunk. Its normal,
/// pointing back at the robot, is `(−cos a, +sin a)` in the heading frame (x ahead,
/// y left) with `a = angle_deg`: for `a > 0` the face looks towards the robot's left,
/// and the wall is nearer on the robot's right.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Distance along the robot's heading from the trunk to the point where the wall
    /// face crosses the heading line, m.
    pub distance: f64,
    /// Angle between the wall face's normal and the robot's heading, degrees; 0 walks
    /// head-on into the wall, positive turns the wall face towards the left.
    pub angle_deg: f64,
    /// Wall height, m.
    #[serde(default = "Wall::default_height")]
    pub height: f64,
}

impl Wall {
    /// Default wall height, m: well above a 0.6 m robot.
    pub fn default_height() -> f64 {
        1.0
    }
}

/// Something done to the robot from outside.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Disturbance {
    /// A push (see [`Push`]).
    Push(Push),
    /// A wall placed in the world (see [`Wall`]).
    Wall(Wall),
}
