//! The plugin pipeline of one control tick: sensors → indicators → reflexes → command.

use std::ops::Range;
use std::path::Path;

use crate::command::{GaitTarget, MotionCommand};
use crate::error::PluginError;
use crate::ground_truth::GroundTruth;
use crate::observation::Observation;
use crate::plugin::{InitContext, InstabilityIndicator, Reflex, Sensor};
use crate::readings::RawReadings;
use crate::reflex_output::ReflexOutput;
use crate::robot::{BodyPass, EveryPass, RobotInfo};
use crate::signals::SignalLayout;
use crate::tick_shared::TickShared;

/// Signals the pipeline itself publishes, before any plugin's: the raw readings and
/// the previous tick's command. Names are `raw.*` and `cmd.*`.
pub const BUILTIN_SIGNALS: [&str; 15] = [
    "raw.accel_x",
    "raw.accel_y",
    "raw.gyro_roll",
    "raw.gyro_pitch",
    "raw.gait_phase",
    "raw.gait_v_x",
    "raw.gait_v_y",
    "raw.gait_v_theta",
    "raw.walking",
    "cmd.target_x",
    "cmd.target_y",
    "cmd.target_theta",
    "cmd.speed_scale",
    "cmd.stop",
    "cmd.crouch",
];

#[derive(Clone)]
struct Stage<P> {
    id: String,
    plugin: P,
    /// Where the stage's own signals (τ/fault or activation/phase first, then the
    /// plugin's extra signals) live in the signal vector.
    range: Range<usize>,
    /// Last finite output (indicators: τ), used when a plugin returns NaN.
    last_valid: f64,
}

/// A wired pipeline of plugins. `Clone` copies every plugin's state, so a trial can
/// branch from a steady walking state.
#[derive(Clone)]
pub struct Pipeline {
    sensors: Vec<Stage<Box<dyn Sensor>>>,
    indicators: Vec<Stage<Box<dyn InstabilityIndicator>>>,
    reflexes: Vec<Stage<Box<dyn Reflex>>>,
    layout: SignalLayout,
    obs: Observation,
    scratch: Vec<f64>,
    reflex_outputs: Vec<ReflexOutput>,
    command: MotionCommand,
    /// This run's evaluator of the robot's kinematics ([`crate::Kinematics::body_pass`], else
    /// [`EveryPass`]) when some plugin reads [`Observation::body`].
    body_pass: Option<Box<dyn BodyPass>>,
}

impl Pipeline {
    /// Wires plugins (with their scenario ids) for a robot and calls each plugin's
    /// `init`.
    ///
    /// # Errors
    /// The first plugin's [`PluginError`] from `init`.
    pub fn new(
        robot: &RobotInfo,
        control_dt: f64,
        base_dir: &Path,
        sensors: Vec<(String, Box<dyn Sensor>)>,
        indicators: Vec<(String, Box<dyn InstabilityIndicator>)>,
        reflexes: Vec<(String, Box<dyn Reflex>)>,
    ) -> Result<Self, PluginError> {
        let mut layout = SignalLayout::default();
        for name in BUILTIN_SIGNALS {
            let (prefix, local) = name.split_once('.').unwrap_or(("raw", name));
            layout.push_plugin(prefix, &[local.to_string()]);
        }
        let sensors: Vec<_> = sensors
            .into_iter()
            .map(|(id, p)| {
                let range = layout.push_plugin(&id, &p.signal_names());
                Stage {
                    id,
                    plugin: p,
                    range,
                    last_valid: 0.0,
                }
            })
            .collect();
        let indicators: Vec<_> = indicators
            .into_iter()
            .map(|(id, p)| {
                let mut local = vec!["tau".to_string(), "fault".to_string()];
                local.extend(p.signal_names());
                let range = layout.push_plugin(&id, &local);
                Stage {
                    id,
                    plugin: p,
                    range,
                    last_valid: 0.0,
                }
            })
            .collect();
        let reflexes: Vec<_> = reflexes
            .into_iter()
            .map(|(id, p)| {
                let mut local = vec!["activation".to_string(), "phase".to_string()];
                local.extend(p.signal_names());
                let range = layout.push_plugin(&id, &local);
                Stage {
                    id,
                    plugin: p,
                    range,
                    last_valid: 0.0,
                }
            })
            .collect();
        let indicator_ids: Vec<String> = indicators.iter().map(|s| s.id.clone()).collect();
        let wants_body = indicators.iter().any(|s| s.plugin.uses_body_kinematics())
            || reflexes.iter().any(|s| s.plugin.uses_body_kinematics());
        let mut pipeline = Self {
            obs: Observation {
                dt: control_dt,
                tau: vec![0.0; indicators.len()],
                signals: vec![0.0; layout.len()],
                shared: TickShared::sharing(),
                ..Observation::default()
            },
            scratch: Vec::with_capacity(layout.len()),
            reflex_outputs: vec![ReflexOutput::IDLE; reflexes.len()],
            sensors,
            indicators,
            reflexes,
            layout,
            command: MotionCommand::default(),
            body_pass: robot.kinematics.as_ref().filter(|_| wants_body).map(|k| {
                k.body_pass()
                    .unwrap_or_else(|| Box::new(EveryPass(k.clone())))
            }),
        };
        let layout = pipeline.layout.clone();
        macro_rules! init_all {
            ($stages:expr) => {
                for s in $stages.iter_mut() {
                    let ctx = InitContext {
                        plugin_id: &s.id,
                        robot,
                        control_dt,
                        layout: &layout,
                        indicator_ids: &indicator_ids,
                        base_dir,
                    };
                    s.plugin.init(&ctx)?;
                }
            };
        }
        init_all!(pipeline.sensors);
        init_all!(pipeline.indicators);
        init_all!(pipeline.reflexes);
        Ok(pipeline)
    }

    /// Names of all signals, in the order of [`Pipeline::signals`].
    pub fn layout(&self) -> &SignalLayout {
        &self.layout
    }

    /// Values of all signals after the last tick.
    pub fn signals(&self) -> &[f64] {
        &self.obs.signals
    }

    /// The observation of the last tick.
    pub fn observation(&self) -> &Observation {
        &self.obs
    }

    /// Ids of the indicators, in order.
    pub fn indicator_ids(&self) -> impl Iterator<Item = &str> {
        self.indicators.iter().map(|s| s.id.as_str())
    }

    /// Ids of the reflexes, in order.
    pub fn reflex_ids(&self) -> impl Iterator<Item = &str> {
        self.reflexes.iter().map(|s| s.id.as_str())
    }

    /// τ of each indicator after the last tick.
    pub fn tau(&self) -> &[f64] {
        &self.obs.tau
    }

    /// Each reflex's output after the last tick.
    pub fn reflex_outputs(&self) -> &[ReflexOutput] {
        &self.reflex_outputs
    }

    /// Forces the reflex with this id to trigger (see [`Reflex::force_trigger`]).
    /// Returns false if there is no such reflex.
    pub fn force_reflex(&mut self, id: &str) -> bool {
        match self.reflexes.iter_mut().find(|s| s.id == id) {
            Some(s) => {
                s.plugin.force_trigger();
                true
            }
            None => false,
        }
    }

    /// Whether any indicator is an oracle (reads ground truth).
    pub fn has_oracles(&self) -> bool {
        self.indicators.iter().any(|s| s.plugin.is_oracle())
    }

    /// Runs one control tick on `raw` with the scenario's gait `target` and returns
    /// the command for the robot. Oracle indicators get no ground truth this way
    /// (see [`Pipeline::tick_with_truth`]).
    pub fn tick(&mut self, tick: u64, raw: &RawReadings, target: GaitTarget) -> MotionCommand {
        self.tick_with_truth(tick, raw, target, None)
    }

    /// [`Pipeline::tick`], giving oracle indicators the ground truth and the true
    /// support polygon of this tick. Other plugins never see it.
    pub fn tick_with_truth(
        &mut self,
        tick: u64,
        raw: &RawReadings,
        target: GaitTarget,
        truth: Option<(&GroundTruth, &[[f64; 2]])>,
    ) -> MotionCommand {
        let obs = &mut self.obs;
        obs.tick = tick;
        obs.t = raw.t;
        obs.raw.clone_from(raw);
        obs.shared.next_generation();
        obs.body = self
            .body_pass
            .as_mut()
            .map(|pass| pass.body(&raw.joint_positions));
        obs.attitude = None;
        obs.last_command = self.command;
        write_builtin(&mut obs.signals, raw, &self.command);

        for s in &mut self.sensors {
            self.scratch.clear();
            self.scratch.resize(s.range.len(), 0.0);
            s.plugin.update(obs, &mut self.scratch);
            obs.signals[s.range.clone()].copy_from_slice(&self.scratch);
        }
        // The sensors have written the attitude estimate: values shared from here
        // on are derived from it.
        obs.shared.next_generation();
        for (i, s) in self.indicators.iter_mut().enumerate() {
            self.scratch.clear();
            self.scratch.resize(s.range.len() - 2, 0.0);
            if let Some((t, poly)) = truth
                && s.plugin.is_oracle()
            {
                s.plugin.observe_truth(t, poly);
            }
            let tau = s.plugin.update(obs, &mut self.scratch);
            let fault = !tau.is_finite();
            let tau = if fault {
                s.last_valid
            } else {
                tau.clamp(0.0, 1.0)
            };
            s.last_valid = tau;
            obs.tau[i] = tau;
            let r = s.range.start;
            obs.signals[r] = tau;
            obs.signals[r + 1] = f64::from(u8::from(fault));
            obs.signals[r + 2..s.range.end].copy_from_slice(&self.scratch);
        }
        for (i, s) in self.reflexes.iter_mut().enumerate() {
            self.scratch.clear();
            self.scratch.resize(s.range.len() - 2, 0.0);
            let mut out = s.plugin.update(obs, &mut self.scratch);
            if !out.activation.is_finite() {
                out = ReflexOutput::IDLE;
            }
            out.activation = out.activation.clamp(0.0, 1.0);
            self.reflex_outputs[i] = out;
            let r = s.range.start;
            obs.signals[r] = out.activation;
            obs.signals[r + 1] = f64::from(out.phase);
            obs.signals[r + 2..s.range.end].copy_from_slice(&self.scratch);
        }
        let mut cmd = MotionCommand::walk(target).sanitized();
        ReflexOutput::combine(&self.reflex_outputs, &mut cmd);
        self.command = cmd;
        cmd
    }
}

fn write_builtin(sig: &mut [f64], raw: &RawReadings, cmd: &MotionCommand) {
    let v = [
        raw.imu.accel_x,
        raw.imu.accel_y,
        raw.imu.gyro_roll,
        raw.imu.gyro_pitch,
        raw.gait.phase,
        raw.gait.speed[0],
        raw.gait.speed[1],
        raw.gait.speed[2],
        f64::from(u8::from(raw.gait.walking)),
        cmd.target[0],
        cmd.target[1],
        cmd.target[2],
        cmd.speed_scale,
        f64::from(u8::from(cmd.stop)),
        cmd.crouch,
    ];
    sig[..v.len()].copy_from_slice(&v);
}
