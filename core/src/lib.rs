//! # upright-core
//!
//! The skeleton of upright: the [`Robot`], [`Sensor`], [`InstabilityIndicator`] and
//! [`Reflex`] traits and the types they exchange; the plugin [`Registry`]; the RON
//! [`Scenario`] schema; and the control loop ([`Run`]) that drives a robot through
//! sensors, indicators and reflexes, records every signal and judges the run against
//! ground truth. No physics here: simulated robots live in `upright-robots`.
//!
//! Conventions everywhere: SI units; z up, x forward, y left; roll about x (positive
//! leaning right), pitch about y (positive leaning forward); gait target
//! `[v_x, v_y, v_θ]` normalised to [-1, 1].

pub mod angle;
pub mod command;
pub mod config;
pub mod config_patch;
pub mod disturbance;
pub mod error;
pub mod fall_direction;
pub mod ground_truth;
pub mod held_standing;
pub mod impact;
pub mod observation;
pub mod pipeline;
pub mod plugin;
pub mod protective;
pub mod readings;
pub mod recorder;
pub mod reflex_output;
pub mod registry;
pub mod robot;
pub mod run;
pub mod scenario;
pub mod scene;
pub mod scene_series;
pub mod signals;
pub mod step_request;
pub mod summary;
pub mod synthetic_robot;
pub mod tick_shared;

pub use command::{GaitTarget, MotionCommand, StepTarget};
pub use config::{ConfigError, ConfigSource, Validate};
pub use disturbance::{Disturbance, Push, Wall};
pub use error::{
    CoreError, FieldError, Location, PluginError, RegistryError, RobotError, ScenarioError,
};
pub use fall_direction::FallDirection;
pub use ground_truth::GroundTruth;
pub use impact::{Damage, ImpactSample, JointPeak};
pub use observation::{AttitudeEstimate, Observation};
pub use pipeline::Pipeline;
pub use plugin::{InitContext, InstabilityIndicator, Reflex, Sensor};
pub use protective::{ProtectiveFall, ProtectiveSupport};
pub use readings::{FootForceReading, GaitReading, ImuReading, RawReadings};
pub use recorder::TimeSeries;
pub use reflex_output::ReflexOutput;
pub use registry::{BuildContext, Built, PluginFactory, PluginKind, PluginRegistration, Registry};
pub use robot::{
    BodyKinematics, BodyPass, EveryPass, ImuInfo, Kinematics, Robot, RobotInfo, SoleGeometry,
};
pub use run::{PushTiming, Run, RunEnd};
pub use scenario::Scenario;
pub use scene::{AppliedPush, LinkShape, SceneLink, ShapeKind};
pub use scene_series::{PushMark, SceneSeries};
pub use signals::{SignalId, SignalLayout};
pub use step_request::{Leg, StepLimits, StepRequest};
pub use summary::RunSummary;
pub use tick_shared::TickShared;

/// Re-exported so plugin crates can register without naming `inventory` themselves.
pub use inventory;
/// Re-exported for plugin crates that use the math types of [`Kinematics`].
pub use nalgebra;
