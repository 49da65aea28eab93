//! The plugin traits: [`Sensor`], [`InstabilityIndicator`], [`Reflex`], and the context
//! they are wired with.

use std::path::Path;

use dyn_clone::DynClone;

use crate::error::PluginError;
use crate::ground_truth::GroundTruth;
use crate::observation::Observation;
use crate::reflex_output::ReflexOutput;
use crate::robot::RobotInfo;
use crate::signals::{SignalId, SignalLayout};

/// What a plugin may look up while it is wired into a pipeline, before the first tick.
#[derive(Clone, Copy, Debug)]
pub struct InitContext<'a> {
    /// The plugin's id in the scenario.
    pub plugin_id: &'a str,
    /// The robot the pipeline runs on.
    pub robot: &'a RobotInfo,
    /// Control period, s.
    pub control_dt: f64,
    /// Every signal of the pipeline.
    pub layout: &'a SignalLayout,
    /// Ids of the pipeline's indicators, in order (the order of
    /// [`Observation::tau`]).
    pub indicator_ids: &'a [String],
    /// Directory that relative paths in the plugin's config are resolved against (the
    /// scenario file's directory).
    pub base_dir: &'a Path,
}

impl InitContext<'_> {
    /// Resolves a signal by full name, e.g. `"cp.dynamic_stability"`.
    ///
    /// # Errors
    /// If there is no such signal; the message lists the available ones.
    pub fn signal(&self, name: &str) -> Result<SignalId, PluginError> {
        self.layout.resolve(self.plugin_id, name)
    }

    /// Index into [`Observation::tau`] of the indicator with scenario id `id`.
    ///
    /// # Errors
    /// If there is no such indicator; the message lists the pipeline's indicators.
    pub fn indicator(&self, id: &str) -> Result<usize, PluginError> {
        self.indicator_ids
            .iter()
            .position(|i| i == id)
            .ok_or_else(|| {
                PluginError::new(
                    self.plugin_id,
                    format!(
                        "no indicator with id `{id}` in this scenario; indicators: [{}]",
                        self.indicator_ids.join(", ")
                    ),
                )
            })
    }

    /// Builds a [`PluginError`] for this plugin.
    pub fn error(&self, message: impl Into<String>) -> PluginError {
        PluginError::new(self.plugin_id, message)
    }
}

/// Turns raw readings into derived signals, e.g. attitude fusion. Runs first each tick.
pub trait Sensor: DynClone + Send {
    /// Names of the signals this sensor publishes (without the id prefix), in the
    /// order [`Sensor::update`] writes them to `out`.
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Wires the sensor into a pipeline; called once before the first tick.
    ///
    /// # Errors
    /// If the robot lacks what the sensor needs.
    fn init(&mut self, _ctx: &InitContext<'_>) -> Result<(), PluginError> {
        Ok(())
    }

    /// One tick: reads `obs.raw`, may fill derived fields such as `obs.attitude`, and
    /// writes its published signals to `out` (length = number of signal names).
    fn update(&mut self, obs: &mut Observation, out: &mut [f64]);
}

/// Computes an instability τ ∈ [0, 1] each tick: 0 stable, 1 maximal instability.
pub trait InstabilityIndicator: DynClone + Send {
    /// Names of the extra signals this indicator publishes (τ itself is always
    /// published as `"<id>.tau"`).
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Wires the indicator into a pipeline; called once before the first tick.
    ///
    /// # Errors
    /// If what the indicator needs is missing (a model for another robot, no foot
    /// force sensors, no attitude sensor).
    fn init(&mut self, _ctx: &InitContext<'_>) -> Result<(), PluginError> {
        Ok(())
    }

    /// One tick: returns τ ∈ [0, 1] and writes the extra signals to `out`. A τ
    /// outside [0, 1] is clamped by the control loop; a NaN is replaced by the last
    /// valid value and flagged in `"<id>.fault"`.
    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64;

    /// Whether this indicator reads [`Observation::body`]; if any plugin does, the
    /// pipeline computes the forward kinematics once per tick for all of them.
    fn uses_body_kinematics(&self) -> bool {
        false
    }

    /// True for an *oracle*: a comparison indicator that reads the simulator's ground
    /// truth through [`InstabilityIndicator::observe_truth`], which no real robot
    /// could. Oracles are marked as such in `upright list`; use them only to compare.
    fn is_oracle(&self) -> bool {
        false
    }

    /// Oracles only: the ground truth and the true support polygon (world frame,
    /// ground plane) of this tick, given just before [`InstabilityIndicator::update`]
    /// when the robot can tell (a simulator). Never called for other indicators.
    fn observe_truth(&mut self, _truth: &GroundTruth, _support_polygon: &[[f64; 2]]) {}
}

/// Reacts to instability by adjusting the motion command.
pub trait Reflex: DynClone + Send {
    /// Names of the extra signals this reflex publishes (activation and phase are
    /// always published as `"<id>.activation"` and `"<id>.phase"`).
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Wires the reflex into a pipeline; called once before the first tick.
    ///
    /// # Errors
    /// If a referenced indicator or signal is missing.
    fn init(&mut self, _ctx: &InitContext<'_>) -> Result<(), PluginError> {
        Ok(())
    }

    /// One tick: returns what the reflex asks of the gait; writes the extra signals to
    /// `out`. Several reflexes' outputs are combined by [`ReflexOutput::combine`].
    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> ReflexOutput;

    /// Whether this reflex reads [`Observation::body`] (see
    /// [`InstabilityIndicator::uses_body_kinematics`]).
    fn uses_body_kinematics(&self) -> bool {
        false
    }

    /// Starts the reflex now regardless of the indicators (the paper's forced stop
    /// before a scheduled push). Reflexes that cannot be forced ignore it.
    fn force_trigger(&mut self) {}
}

dyn_clone::clone_trait_object!(Sensor);
dyn_clone::clone_trait_object!(InstabilityIndicator);
dyn_clone::clone_trait_object!(Reflex);
