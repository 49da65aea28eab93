//! Ground truth: what the simulator knows and the robot does not. Only used to judge a
//! run (falls, forewarn times, estimation errors); never shown to plugins.

use serde::{Deserialize, Serialize};

/// The true state of the robot at one instant. World frame: z up, x and y on the ground;
/// the trunk's attitude is given as roll and pitch relative to gravity (the frames and
/// signs of [`crate::readings`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// Time, s.
    pub t: f64,
    /// True trunk roll relative to gravity, rad (positive: leaning right).
    pub roll: f64,
    /// True trunk pitch relative to gravity, rad (positive: leaning forward).
    pub pitch: f64,
    /// Angle between the trunk's z axis and the world's vertical, rad, in [0, π].
    pub tilt: f64,
    /// True trunk roll rate (body frame, about trunk x), rad/s.
    pub roll_rate: f64,
    /// True trunk pitch rate (body frame, about trunk y), rad/s.
    pub pitch_rate: f64,
    /// Whole-body centre of mass, world frame, m.
    pub com: [f64; 3],
    /// Whole-body centre-of-mass velocity, world frame, m/s.
    pub com_velocity: [f64; 3],
    /// Centre of pressure of all ground contacts on the ground plane, world frame, m;
    /// `None` when nothing touches the ground.
    pub cop: Option<[f64; 2]>,
    /// Height of the trunk origin above the ground, m.
    pub trunk_height: f64,
    /// Trunk origin position, world frame, m (NaN if unknown).
    pub trunk_position: [f64; 3],
    /// Trunk heading: angle of the trunk's x axis projected on the ground, about the
    /// world z axis, rad (positive: turned left; NaN if unknown).
    pub trunk_yaw: f64,
    /// The robot's own judgement of a fall (see the robot's documentation); the run's
    /// judge also applies the scenario's tilt limit.
    pub fallen: bool,
    /// Whether any part other than the soles touches the ground.
    pub body_contact: bool,
    /// Smallest distance between the two legs' collision shapes, m: negative when
    /// they overlap (by that depth), infinite where the robot does not say.
    #[serde(default = "infinite")]
    pub legs_distance: f64,
    /// The IMU's true gyro bias `[roll, pitch]`, rad/s, where the robot simulates one
    /// (NaN if unknown): for judging a bias estimate, never visible to plugins.
    pub gyro_bias: [f64; 2],
}

/// Why a simulated trial cannot be counted as a result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InvalidState {
    /// Simulation time at which the state was found invalid, s.
    pub t: f64,
    /// Human-readable reason, e.g. "trunk position is NaN".
    pub reason: String,
}

fn infinite() -> f64 {
    f64::INFINITY
}
