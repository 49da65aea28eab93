//! The `Robot` trait: something that advances time under a motion command and yields
//! raw readings. A physically simulated humanoid and a replayed log are both robots.

use std::fmt::Debug;
use std::sync::Arc;

use dyn_clone::DynClone;
use nalgebra::Isometry3;

use crate::command::MotionCommand;
use crate::disturbance::Disturbance;
use crate::error::RobotError;
use crate::ground_truth::GroundTruth;
use crate::impact::ImpactSample;
use crate::readings::RawReadings;
use crate::scene::{AppliedPush, SceneLink};

/// Forward kinematics of a robot from its *measured* joint angles, which is what a
/// real robot can compute on board. Frames: the trunk frame of [`crate::readings`].
pub trait Kinematics: Send + Sync + Debug {
    /// Whole-body centre of mass in the trunk frame, m, for joint angles `q` (rad, in
    /// the order of [`RobotInfo::joint_names`]).
    fn com_in_trunk(&self, q: &[f64]) -> [f64; 3];
    /// Poses of the left and right sole frames in the trunk frame. A sole frame has
    /// its origin at the centre of the sole's bottom face, x forward, z out of the
    /// foot (up when the foot is flat).
    fn soles_in_trunk(&self, q: &[f64]) -> [Isometry3<f64>; 2];
    /// Both at once, from one forward-kinematics pass: the centre of mass and the
    /// left and right sole poses, trunk frame. The default calls the two methods;
    /// robots should override it to share the pass (it runs every control tick).
    fn body_in_trunk(&self, q: &[f64]) -> BodyKinematics {
        BodyKinematics {
            com: self.com_in_trunk(q),
            soles: self.soles_in_trunk(q),
        }
    }
    /// A run's own evaluator of [`Kinematics::body_in_trunk`], which may keep what it
    /// needs from one tick to the next (e.g. the link poses whose joint angles did
    /// not change); `None` (the default) if the robot has none, and the
    /// [`crate::Pipeline`] evaluates with [`EveryPass`] instead.
    fn body_pass(&self) -> Option<Box<dyn BodyPass>> {
        None
    }
}

/// The [`BodyPass`] of a robot without its own: [`Kinematics::body_in_trunk`] at
/// every call, nothing kept.
#[derive(Clone, Debug)]
pub struct EveryPass(pub Arc<dyn Kinematics>);

impl BodyPass for EveryPass {
    fn body(&mut self, q: &[f64]) -> BodyKinematics {
        self.0.body_in_trunk(q)
    }
}

/// A run's evaluator of a robot's body kinematics, owned by its
/// [`crate::Pipeline`] (created by [`Kinematics::body_pass`]): per-run state, so
/// that what it keeps between ticks is neither shared between runs nor hidden in a
/// thread. Its results are those of [`Kinematics::body_in_trunk`] for the same
/// angles, bit for bit, whatever it kept; a clone (a trial branching from a warm
/// state) evaluates exactly as its original.
pub trait BodyPass: DynClone + Send + Debug {
    /// The centre of mass and the sole poses for joint angles `q` (rad, in the order
    /// of [`RobotInfo::joint_names`]), trunk frame.
    fn body(&mut self, q: &[f64]) -> BodyKinematics;
}

dyn_clone::clone_trait_object!(BodyPass);

/// The result of [`Kinematics::body_in_trunk`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyKinematics {
    /// Whole-body centre of mass in the trunk frame, m.
    pub com: [f64; 3],
    /// Left and right sole frames in the trunk frame.
    pub soles: [Isometry3<f64>; 2],
}

/// Size of a rectangular sole, centred on its sole frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoleGeometry {
    /// Length along sole x, m.
    pub length: f64,
    /// Width along sole y, m.
    pub width: f64,
}

/// What a robot tells of its trunk IMU: the ranges it reads within (readings at a
/// range's end are saturated). Which axes it has the readings show
/// ([`crate::ImuReading::accel_z`], [`crate::ImuReading::gyro_yaw`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuInfo {
    /// Accelerometer range, ± this per axis, m/s².
    pub accel_range: f64,
    /// Gyro range, ± this per axis, rad/s.
    pub gyro_range: f64,
}

/// Static facts about a robot that plugins may use.
#[derive(Clone, Debug)]
pub struct RobotInfo {
    /// Robot name, e.g. `"jupp"`.
    pub name: String,
    /// Identifies the robot's body and gait for learned models: a model learned on
    /// one `model_key` is refused by a robot with another.
    pub model_key: String,
    /// Joint names in the order of [`RawReadings::joint_positions`].
    pub joint_names: Vec<String>,
    /// Names of the points a [`crate::disturbance::Push`] may act on.
    pub push_points: Vec<String>,
    /// Whether [`RawReadings::feet`] is filled.
    pub has_foot_forces: bool,
    /// Sole size, if the robot has rectangular soles.
    pub sole: Option<SoleGeometry>,
    /// Forward kinematics from measured joint angles, if available.
    pub kinematics: Option<Arc<dyn Kinematics>>,
    /// Speeds reached at normalised command 1 on each axis: m/s forward, m/s left,
    /// rad/s turning left.
    pub max_speed: [f64; 3],
    /// Nominal gait frequency (gait periods per second, two steps each), Hz.
    pub gait_frequency: f64,
    /// Nominal height of the centre of mass above the ground while walking, m.
    pub com_height: f64,
    /// Whether and within which limits the gait honours
    /// [`crate::MotionCommand::step`] requests (`None`: it ignores them).
    pub stepping: Option<crate::step_request::StepLimits>,
    /// Whether and how the robot honours [`crate::MotionCommand::protective`]
    /// requests (`None`: it ignores them).
    pub protective: Option<crate::protective::ProtectiveSupport>,
    /// The trunk IMU's ranges, if the robot knows them (`None`: unknown, e.g.
    /// a replayed log that does not say).
    pub imu: Option<ImuInfo>,
}

/// A robot the control loop can drive.
///
/// Each call to [`Robot::step`] advances the robot by one control tick (the duration
/// given when it was built); afterwards [`Robot::readings`] holds the sensor readings
/// at the end of that tick. Implementations must be deterministic: the same
/// construction, seed and commands give the same readings bit for bit. `Clone` (via
/// [`dyn_clone`]) copies the complete state, so a trial can branch from a snapshot.
pub trait Robot: DynClone + Send {
    /// Static facts about this robot.
    fn info(&self) -> &RobotInfo;

    /// Sensor readings at the current time.
    fn readings(&self) -> &RawReadings;

    /// The true state, for judging only.
    fn ground_truth(&self) -> GroundTruth;

    /// The true support polygon (world frame, ground plane, counter-clockwise), for
    /// judging only. Empty if unknown or in the air.
    fn support_polygon(&self) -> Vec<[f64; 2]> {
        Vec::new()
    }

    /// Advances one control tick under `cmd`.
    ///
    /// # Errors
    /// [`RobotError::Diverged`] if the simulation state became invalid (the trial must
    /// not be counted), [`RobotError::EndOfData`] when a replayed log is exhausted.
    fn step(&mut self, cmd: &MotionCommand) -> Result<(), RobotError>;

    /// Applies a disturbance now (a push starts now and lasts its duration).
    ///
    /// # Errors
    /// [`RobotError::Unsupported`] if this robot cannot be disturbed this way, or
    /// [`RobotError::UnknownPushPoint`].
    fn apply(&mut self, disturbance: &Disturbance) -> Result<(), RobotError>;

    /// Re-seeds the sensor noise, so that trials branched from one snapshot see
    /// independent noise. Robots without noise ignore it.
    fn reseed(&mut self, _seed: u64) {}

    /// The robot's links and their collision shapes, each in its link's frame, for
    /// drawing the run in 3D ([`crate::scene`]). Static: the same at every call.
    /// Empty (the default) for a robot without a body to draw (a replayed log).
    /// Ground truth: for visualisation only, never shown to plugins.
    fn scene_links(&self) -> Vec<SceneLink> {
        Vec::new()
    }

    /// The world poses of the links of [`Robot::scene_links`] now: clears `out` and
    /// fills it with one pose per link, in the same order (world frame, ground truth,
    /// for visualisation only). Called per tick only while a run records its scene;
    /// the default leaves `out` empty.
    fn link_poses(&self, out: &mut Vec<Isometry3<f64>>) {
        out.clear();
    }

    /// The push this robot is applying, or was just given by [`Robot::apply`] and
    /// applies from the next [`Robot::step`] on: where and with what force (world
    /// frame; ground truth, for visualisation only). `None` (the default) when no
    /// push is acting or the robot does not say.
    fn active_push(&self) -> Option<AppliedPush> {
        None
    }

    /// What the user should know about the robot's data source, one line each, for
    /// the run's summary (`RunSummary::source_notes`): a replayed recording's gaps,
    /// rate changes and uncovered stretches. Empty (the default) for simulated
    /// robots.
    fn source_notes(&self) -> Vec<String> {
        Vec::new()
    }

    /// For a robot replaying a recording: the time its data ends, s since the run's
    /// start (a run cannot go past it: [`Robot::step`] then gives
    /// [`RobotError::EndOfData`]). `None` (the default) for a robot without an end,
    /// a simulated one. A single run records no more ticks than this allows.
    fn data_end_s(&self) -> Option<f64> {
        None
    }

    /// The last control tick's impact peaks ([`crate::impact`]: contact force on
    /// the top links, trunk acceleration, first touch, joint torques and speeds;
    /// ground truth, for the judge only). `None` (the default) for a robot that does
    /// not measure them.
    fn impact(&self) -> Option<&ImpactSample> {
        None
    }
}

dyn_clone::clone_trait_object!(Robot);
