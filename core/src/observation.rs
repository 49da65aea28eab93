//! The observation: everything plugins may read in one control tick.

use crate::command::MotionCommand;
use crate::readings::RawReadings;
use crate::robot::BodyKinematics;
use crate::signals::SignalId;
use crate::tick_shared::TickShared;

/// Attitude estimate of the trunk, as produced by an attitude-fusion [`crate::Sensor`].
/// The paper's sensor set S = {φ_l, φ̇_l, φ_s, φ̇_s}.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AttitudeEstimate {
    /// Lateral tilt φ_l (roll), rad, positive leaning right.
    pub roll: f64,
    /// Its rate φ̇_l, rad/s.
    pub roll_rate: f64,
    /// Sagittal tilt φ_s (pitch), rad, positive leaning forward.
    pub pitch: f64,
    /// Its rate φ̇_s, rad/s.
    pub pitch_rate: f64,
}

impl AttitudeEstimate {
    /// The four values in the order `[φ_l, φ̇_l, φ_s, φ̇_s]`.
    pub fn as_array(&self) -> [f64; 4] {
        [self.roll, self.roll_rate, self.pitch, self.pitch_rate]
    }
}

/// What plugins see in one tick. Stages run in the order sensors → indicators →
/// reflexes; a plugin sees the values its stage's predecessors wrote this tick and,
/// for later stages, the values of the previous tick.
#[derive(Clone, Debug, Default)]
pub struct Observation {
    /// Control tick index since the start of the run.
    pub tick: u64,
    /// Time, s.
    pub t: f64,
    /// Control period, s.
    pub dt: f64,
    /// The robot's raw readings at `t`.
    pub raw: RawReadings,
    /// Forward kinematics of `raw.joint_positions` (centre of mass and sole poses in
    /// the trunk frame, m), computed once per tick by the [`crate::Pipeline`] when a
    /// plugin asks for it (`uses_body_kinematics`) and the robot has
    /// [`crate::RobotInfo::kinematics`]; `None` otherwise. Plugins that need it fall
    /// back to their own [`crate::Kinematics::body_in_trunk`] call when it is `None`
    /// (e.g. in observations built by hand). Sensed, not ground truth: it comes from
    /// the encoders.
    pub body: Option<BodyKinematics>,
    /// Trunk attitude, if an attitude-fusion sensor runs before the reader.
    pub attitude: Option<AttitudeEstimate>,
    /// Instability τ ∈ [0, 1] of each indicator, in the scenario's indicator order.
    pub tau: Vec<f64>,
    /// The command sent to the robot at the previous tick, after all reflexes.
    pub last_command: MotionCommand,
    /// Values of every published signal (see [`crate::SignalLayout`]).
    pub signals: Vec<f64>,
    /// Quantities several plugins derive from this tick's observation, computed once
    /// and lent to each (e.g. the ground frame and support of the ZMP and
    /// capture-point indicators). Shares only in a pipeline's observation; in one
    /// built by hand every request computes afresh ([`TickShared`]).
    pub shared: TickShared,
}

impl Observation {
    /// Value of a signal resolved at init time.
    pub fn signal(&self, id: SignalId) -> f64 {
        self.signals[id.0]
    }
}
