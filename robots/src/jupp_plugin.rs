//! The `jupp` robot plugin: typed config, factory and registration.

use std::path::Path;

use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{
    BuildContext, ConfigError, FieldError, PluginFactory, PluginRegistration, Robot, Validate,
};

use crate::gait_engine::GaitParams;
use crate::jupp_description::{JUPP_RON, JUPP_URDF, JuppDescription, OP3_RON, OP3_URDF};
use crate::jupp_robot::{JuppOptions, JuppRobot};

/// Config of the `jupp` robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JuppConfig {
    /// Sensor noise, bias, drift and quantisation on (default `true`). Off gives
    /// ideal sensors (range limits and bandwidth stay).
    pub noise: bool,
    /// Foot force sensors present (default `true`).
    pub foot_sensors: bool,
    /// Report accelerometer z and the yaw gyro too, in place of the description's
    /// `imu.z_axes` (default `None`: the description's; Jupp's is `false`, the
    /// paper's robot having a dual-axis accelerometer and two gyros). An override
    /// that differs from the description changes `model_key`: the attitude model is
    /// learned on what the fusion makes of the IMU.
    pub imu_z_axes: Option<bool>,
    /// RON description file, relative to the scenario's directory (default `None`:
    /// the embedded `robots/data/jupp.ron`).
    pub description: Option<String>,
    /// URDF file, relative to the scenario's directory (default `None`: the embedded
    /// `robots/data/jupp.urdf`).
    pub urdf: Option<String>,
    /// Gait parameters replacing the description's (default `None`). Fields left out
    /// take the values of `GaitParams::default()`, which are those of the embedded
    /// description. A gait whose walking differs from the description's changes
    /// `model_key` (the `stop` parameters do not: they do not change the walking).
    pub gait: Option<GaitParams>,
    /// rapier solver iterations per physics step (default 1; each costs about one
    /// step's time more).
    pub solver_iterations: usize,
    /// rapier internal PGS iterations per solver iteration (default 8).
    pub pgs_iterations: usize,
    /// Tilt from vertical beyond which the robot counts as fallen, rad (default 1.0).
    pub fall_tilt: f64,
}

impl Default for JuppConfig {
    fn default() -> Self {
        let o = JuppOptions::default();
        Self {
            noise: o.noise,
            foot_sensors: o.foot_sensors,
            imu_z_axes: None,
            description: None,
            urdf: None,
            gait: None,
            solver_iterations: o.solver_iterations,
            pgs_iterations: o.pgs_iterations,
            fall_tilt: o.fall_tilt,
        }
    }
}

impl Validate for JuppConfig {
    /// Checks the solver iterations ([1, 64]), `fall_tilt` ([0.1, 3] rad) and the
    /// gait override ([`GaitParams`]'s rules, under `gait.`).
    fn validate(&self) -> Result<(), FieldError> {
        check::in_range(
            "solver_iterations",
            self.solver_iterations as f64,
            1.0,
            64.0,
        )?;
        check::in_range("pgs_iterations", self.pgs_iterations as f64, 1.0, 64.0)?;
        check::in_range("fall_tilt", self.fall_tilt, 0.1, 3.0)?;
        if let Some(g) = &self.gait {
            g.validate().map_err(|e| e.within("gait"))?;
        }
        Ok(())
    }
}

fn read(base: &Path, rel: &str, field: &str) -> Result<(String, String), ConfigError> {
    let path = base.join(rel);
    std::fs::read_to_string(&path)
        .map(|t| (t, path.display().to_string()))
        .map_err(|e| ConfigError::Other(format!("field `{field}`: {}: {e}", path.display())))
}

/// A short stable hash (FNV-1a) for model keys.
fn fnv(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A shipped robot: the description and URDF a robot type builds from when the
/// config names no files of its own.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// The RON description's text and the name errors give it.
    pub ron: (&'static str, &'static str),
    /// The URDF's text and the name errors give it.
    pub urdf: (&'static str, &'static str),
}

/// Jupp: `robots/data/jupp.ron` and `jupp.urdf`.
pub const JUPP: Preset = Preset {
    ron: (JUPP_RON, "<embedded jupp.ron>"),
    urdf: (JUPP_URDF, "<embedded jupp.urdf>"),
};

/// The ROBOTIS OP3: `robots/data/op3.ron` and `op3.urdf`.
pub const OP3: Preset = Preset {
    ron: (OP3_RON, "<embedded op3.ron>"),
    urdf: (OP3_URDF, "<embedded op3.urdf>"),
};

/// The shipped robots, by their robot type name.
pub const PRESETS: [(&str, Preset); 2] = [("jupp", JUPP), ("op3", OP3)];

impl JuppConfig {
    /// Builds Jupp, or the robot the config's files describe.
    ///
    /// # Errors
    /// [`ConfigError::Other`] naming the file and field at fault.
    pub fn build_robot(&self, ctx: &BuildContext<'_>) -> Result<JuppRobot, ConfigError> {
        self.build_preset(ctx, JUPP)
    }

    /// Builds the robot of `preset`, with the config's description and URDF files in
    /// place of the preset's where it names them.
    ///
    /// # Errors
    /// [`ConfigError::Other`] naming the file and field at fault.
    pub fn build_preset(
        &self,
        ctx: &BuildContext<'_>,
        preset: Preset,
    ) -> Result<JuppRobot, ConfigError> {
        let (ron_text, ron_file) = match &self.description {
            Some(p) => read(ctx.base_dir, p, "description")?,
            None => (preset.ron.0.to_string(), preset.ron.1.to_string()),
        };
        let (urdf_text, urdf_file) = match &self.urdf {
            Some(p) => read(ctx.base_dir, p, "urdf")?,
            None => (preset.urdf.0.to_string(), preset.urdf.1.to_string()),
        };
        let mut desc = JuppDescription::parse(&ron_text, &ron_file)
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        let mut key = desc.model_key.clone();
        if let Some(g) = self.gait {
            // The stop does not change the walking the attitude model was learned
            // on: only the walking parameters make a new model key.
            let walking = GaitParams {
                stop: desc.gait.stop,
                ..g
            };
            if walking != desc.gait {
                key = format!(
                    "{key}-gait{:016x}",
                    fnv(&ron::to_string(&g).unwrap_or_default())
                );
            }
            // Applied either way: an override of the stop alone is an override too.
            desc.gait = g;
        }
        if let Some(z) = self.imu_z_axes.filter(|&z| z != desc.imu.z_axes) {
            key = format!("{key}-imu{}", if z { "3" } else { "2" });
            desc.imu.z_axes = z;
        }
        let ratio = ctx.control_dt / ctx.physics_dt;
        if !(ratio.is_finite() && ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-6) {
            return Err(ConfigError::Other(format!(
                "physics_dt {} must divide control_dt {}",
                ctx.physics_dt, ctx.control_dt
            )));
        }
        let opts = JuppOptions {
            seed: ctx.seed,
            control_dt: ctx.control_dt,
            physics_dt: ctx.physics_dt,
            noise: self.noise,
            foot_sensors: self.foot_sensors,
            solver_iterations: self.solver_iterations,
            pgs_iterations: self.pgs_iterations,
            fall_tilt: self.fall_tilt,
            ..JuppOptions::default()
        };
        let mut r = JuppRobot::new(desc, &urdf_text, &urdf_file, opts)
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        r.set_model_key(key);
        Ok(r)
    }
}

/// A factory of a shipped robot: robot type `$name` builds `$preset` (or the files
/// its config names instead), with the config of `jupp`.
macro_rules! preset_factory {
    ($(#[$doc:meta])* $factory:ident, $name:literal, $description:literal, $preset:expr) => {
        $(#[$doc])*
        pub struct $factory;

        impl PluginFactory for $factory {
            const NAME: &'static str = $name;
            const DESCRIPTION: &'static str = $description;
            type Config = JuppConfig;
            type Output = Box<dyn Robot>;

            fn build(config: JuppConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
                Ok(Box::new(config.build_preset(ctx, $preset)?))
            }
        }

        inventory::submit!(PluginRegistration::of::<$factory>());
    };
}

preset_factory!(
    /// Factory of the `jupp` robot.
    JuppFactory,
    "jupp",
    "simulated Jupp KidSize humanoid (rapier3d multibody, 19 servos, Behnke gait, trunk IMU, foot sensors)",
    JUPP
);

preset_factory!(
    /// Factory of the `op3` robot: the same simulated humanoid as `jupp`, built from
    /// the OP3's description.
    Op3Factory,
    "op3",
    "simulated ROBOTIS OP3 (rapier3d multibody, 20 servos, Behnke gait, trunk IMU, foot sensors; built from its published figures)",
    OP3
);

/// Factory of the `humanoid` robot: any URDF biped, from the config's `description`
/// and `urdf` files (docs/adding_a_robot.md); its config is `jupp`'s, both files
/// required.
pub struct HumanoidFactory;

impl PluginFactory for HumanoidFactory {
    const NAME: &'static str = "humanoid";
    const DESCRIPTION: &'static str = "simulated URDF biped of your own: `description` (RON) and `urdf` files required (see docs/adding_a_robot.md)";
    type Config = JuppConfig;
    type Output = Box<dyn Robot>;

    fn build(config: JuppConfig, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        let missing = match (&config.description, &config.urdf) {
            (Some(_), Some(_)) => None,
            (None, Some(_)) => Some("field `description`"),
            (Some(_), None) => Some("field `urdf`"),
            (None, None) => Some("fields `description` and `urdf`"),
        };
        if let Some(missing) = missing {
            return Err(ConfigError::Other(format!(
                "robot type `humanoid` needs its robot's files: {missing} missing (the RON \
                 description and the URDF, relative to the scenario; see \
                 docs/adding_a_robot.md)"
            )));
        }
        Ok(Box::new(config.build_preset(ctx, JUPP)?))
    }
}

inventory::submit!(PluginRegistration::of::<HumanoidFactory>());
