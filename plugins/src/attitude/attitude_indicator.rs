//! `attitude`: the paper's attitude-model instability indicator (docs/method.md §3.3) as an
//! [`InstabilityIndicator`] plugin. The math is in [`crate::attitude_detector`].
//!
//! It needs an attitude estimate in [`Observation::attitude`], i.e. a sensor such as
//! `attitude_fusion` listed in the scenario; without one every tick is an
//! `input_fault` and τ stays 0.
//!
//! **Model.** `model` is the path of a model file (see
//! [`crate::attitude_model_file`]), relative to the scenario's directory. Without it
//! the robot's shipped default ([`crate::default_model_text`]) is used, and it is an
//! error if none ships yet. The model's `model_key` must equal the robot's.
//!
//! **Control rate.** `zeta` and `gamma` are per-tick constants of a control period of
//! `reference_dt` seconds (the paper's 0.012 s, docs/method.md §0). At another control period
//! `dt` the filter uses `1 − ζ' = (1 − ζ)^(dt/reference_dt)` and
//! `γ' = γ^(dt/reference_dt)`, which keeps both time constants (73.8 ms rise, 127 ms
//! decay for the paper's values); see [`crate::instability_filter`].

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, InstabilityIndicator, Observation, PluginError,
    PluginFactory, PluginRegistration,
};

use crate::attitude_detector::{AttitudeDetector, DetectorOutput, DetectorParams, PlaneNorm};
use crate::attitude_model::AttitudeModel;
use crate::attitude_model_file::default_model;
use crate::gait_period::PeriodLimits;
use crate::instability_filter::{FilterRates, Sigmoid};

/// Extra signals of `attitude` (τ itself is `<id>.tau`).
pub const SIGNALS: [&str; 15] = [
    "delta_roll",
    "delta_roll_rate",
    "delta_pitch",
    "delta_pitch_rate",
    "delta_l",
    "delta_s",
    "tau_l",
    "tau_s",
    "tau_inst",
    "case",
    "p_s2",
    "input_fault",
    "standing",
    "tilt_offset_roll",
    "tilt_offset_pitch",
];

/// Config of `attitude`; defaults are the paper's values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeIndicatorConfig {
    /// Model file, relative to the scenario's directory; `None`: the robot's shipped
    /// default model.
    pub model: Option<PathBuf>,
    /// Sigmoid threshold a, in σ (default 3).
    pub a: f64,
    /// Sigmoid slope b, in σ (default 1.4).
    pub b: f64,
    /// Rise gain ζ per `reference_dt` tick, (0, 1] (default 0.15).
    pub zeta: f64,
    /// Decay factor γ per `reference_dt` tick, (0, 1), > 1 − ζ (default 0.91).
    pub gamma: f64,
    /// Control period ζ and γ are given for, s (default 0.012, the paper's).
    pub reference_dt: f64,
    /// Floor of the model σ for the tilts φ_l, φ_s, rad (default 0.002 ≈ 0.11°).
    pub sigma_min_tilt: f64,
    /// Floor of the model σ for the rates φ̇_l, φ̇_s, rad/s (default 0.01 ≈ 0.57°/s).
    pub sigma_min_rate: f64,
    /// How a plane's tilt and rate deviations combine (default `Euclidean`).
    pub plane_norm: PlaneNorm,
    /// Decide the symmetric case after each period and apply it to the next
    /// (default true).
    pub symmetry_elimination: bool,
    /// γ of eqn (10), [0, 1) (default 0.25).
    pub symmetry_gamma: f64,
    /// Phase bins for the case decision (even, ≥ 4; default 64).
    pub bins: usize,
    /// What counts as a clean gait period for the case decision.
    pub period: PeriodLimits,
    /// Gait periods after stepping (re)starts during which only the tilt rates are
    /// compared (with the model's phase average), while the gait ramps in and the
    /// detection re-initialises (default 3: the gait ramps in over 1.5 s = 2.6 periods
    /// after a stop; see `attitude_detector`).
    pub resume_periods: u32,
    /// Time constant of the tilt-offset tracking, s (default 30; 0 turns it off; see
    /// `attitude_detector`, "Tilt offset"). With T > 0 the detector follows a slow
    /// offset of the measured tilts from the model means (the accelerometer's bias
    /// random walk since learning) with a first-order filter of time constant T,
    /// updated only while walking on the periodic model with τ below 0.5, and compares
    /// the tilts less that offset.
    pub tilt_offset_time_constant: f64,
}

impl Default for AttitudeIndicatorConfig {
    fn default() -> Self {
        Self {
            model: None,
            a: 3.0,
            b: 1.4,
            zeta: FilterRates::PAPER.zeta,
            gamma: FilterRates::PAPER.gamma,
            reference_dt: FilterRates::PAPER.reference_dt,
            sigma_min_tilt: 0.002,
            sigma_min_rate: 0.01,
            plane_norm: PlaneNorm::Euclidean,
            symmetry_elimination: true,
            symmetry_gamma: 0.25,
            bins: 64,
            period: PeriodLimits::default(),
            resume_periods: 3,
            tilt_offset_time_constant: 30.0,
        }
    }
}

impl Validate for AttitudeIndicatorConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("a", self.a)?;
        check::positive("b", self.b)?;
        if !(self.zeta.is_finite() && self.zeta > 0.0 && self.zeta <= 1.0) {
            return Err(FieldError::new("zeta", self.zeta, "must lie in (0, 1]"));
        }
        check::in_open_range("gamma", self.gamma, 0.0, 1.0)?;
        if self.gamma <= 1.0 - self.zeta {
            return Err(FieldError::new(
                "gamma",
                self.gamma,
                format!(
                    "must be greater than 1 − zeta = {} so that τ rises faster than it falls",
                    1.0 - self.zeta
                ),
            ));
        }
        check::positive("reference_dt", self.reference_dt)?;
        check::positive("sigma_min_tilt", self.sigma_min_tilt)?;
        check::positive("sigma_min_rate", self.sigma_min_rate)?;
        check::in_range("symmetry_gamma", self.symmetry_gamma, 0.0, 0.999)?;
        if self.bins < 4 || !self.bins.is_multiple_of(2) || self.bins > 4096 {
            return Err(FieldError::new(
                "bins",
                self.bins,
                "must be even, in [4, 4096]",
            ));
        }
        check::non_negative("tilt_offset_time_constant", self.tilt_offset_time_constant)?;
        self.period.validate("period.")
    }
}

impl AttitudeIndicatorConfig {
    /// Detector parameters for control period `dt` (s).
    pub fn detector_params(&self, dt: f64) -> DetectorParams {
        let (zeta, gamma) = FilterRates {
            zeta: self.zeta,
            gamma: self.gamma,
            reference_dt: self.reference_dt,
        }
        .at_dt(dt);
        DetectorParams {
            sigma_min: [
                self.sigma_min_tilt,
                self.sigma_min_rate,
                self.sigma_min_tilt,
                self.sigma_min_rate,
            ],
            sigmoid: Sigmoid {
                a: self.a,
                b: self.b,
            },
            zeta,
            gamma,
            plane_norm: self.plane_norm,
            symmetry_elimination: self.symmetry_elimination,
            symmetry_gamma: self.symmetry_gamma,
            bins: self.bins,
            period: self.period.clone(),
            resume_periods: self.resume_periods,
            tilt_offset_gain: if self.tilt_offset_time_constant > 0.0 {
                (dt / self.tilt_offset_time_constant).min(1.0)
            } else {
                0.0
            },
        }
    }
}

/// The `attitude` indicator plugin.
#[derive(Clone, Debug)]
pub struct AttitudeIndicator {
    cfg: AttitudeIndicatorConfig,
    /// Model loaded at build time from the config's path, if any.
    model: Option<Arc<AttitudeModel>>,
    detector: Option<AttitudeDetector>,
    last: DetectorOutput,
}

impl AttitudeIndicator {
    /// An indicator with a validated config and an already loaded model (`None`: use
    /// the robot's default at init).
    pub fn new(cfg: AttitudeIndicatorConfig, model: Option<Arc<AttitudeModel>>) -> Self {
        Self {
            cfg,
            model,
            detector: None,
            last: DetectorOutput::default(),
        }
    }

    /// The detector (after init).
    pub fn detector(&self) -> Option<&AttitudeDetector> {
        self.detector.as_ref()
    }

    /// The last tick's full output.
    pub fn last_output(&self) -> &DetectorOutput {
        &self.last
    }
}

/// Resolves `model` against `base_dir` (an absolute path stays as it is).
pub fn resolve_model_path(base_dir: &Path, model: &Path) -> PathBuf {
    base_dir.join(model)
}

impl InstabilityIndicator for AttitudeIndicator {
    fn signal_names(&self) -> Vec<String> {
        SIGNALS.iter().map(|s| s.to_string()).collect()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        let key = &ctx.robot.model_key;
        let model = match &self.model {
            Some(m) => {
                if &m.model_key != key {
                    let path = self
                        .cfg
                        .model
                        .as_deref()
                        .map(|p| resolve_model_path(ctx.base_dir, p).display().to_string())
                        .unwrap_or_default();
                    return Err(ctx.error(format!(
                        "attitude model {path} was learned for robot model_key `{}`, but robot `{}` has model_key `{key}`; learn a model for this robot with `upright learn`",
                        m.model_key, ctx.robot.name
                    )));
                }
                m.clone()
            }
            None => match &self.cfg.model {
                // Built without the factory: load the configured file now.
                Some(p) => Arc::new(
                    AttitudeModel::load(&resolve_model_path(ctx.base_dir, p), key)
                        .map_err(|e| ctx.error(e.to_string()))?,
                ),
                None => Arc::new(default_model(key).map_err(|e| ctx.error(e.to_string()))?),
            },
        };
        if !(ctx.control_dt.is_finite() && ctx.control_dt > 0.0) {
            return Err(ctx.error(format!("control period {} s is not usable", ctx.control_dt)));
        }
        self.detector = Some(AttitudeDetector::new(
            model,
            self.cfg.detector_params(ctx.control_dt),
            ctx.control_dt,
        ));
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64 {
        let Some(d) = self.detector.as_mut() else {
            return 0.0;
        };
        let o = d.step(&obs.raw.gait, obs.attitude.as_ref());
        self.last = o;
        let finite_or_zero = |x: f64| if x.is_finite() { x } else { 0.0 };
        let values = [
            o.delta[0],
            o.delta[1],
            o.delta[2],
            o.delta[3],
            o.delta_plane[0],
            o.delta_plane[1],
            o.tau_plane[0],
            o.tau_plane[1],
            finite_or_zero(o.tau_inst),
            f64::from(u8::from(o.mirrored)),
            o.p_s2,
            f64::from(u8::from(o.input_fault)),
            f64::from(u8::from(!o.walking)),
            o.tilt_offset[0],
            o.tilt_offset[1],
        ];
        for (slot, v) in out.iter_mut().zip(values) {
            *slot = if v.is_nan() {
                0.0
            } else {
                v.clamp(-1e300, 1e300)
            };
        }
        o.tau
    }
}

/// Factory of `attitude`.
pub struct AttitudeIndicatorFactory;

impl PluginFactory for AttitudeIndicatorFactory {
    const NAME: &'static str = "attitude";
    const DESCRIPTION: &'static str = "attitude-model instability: deviation of trunk tilt and rate from the learned gait-phase model (the paper's indicator)";
    type Config = AttitudeIndicatorConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(
        config: AttitudeIndicatorConfig,
        ctx: &BuildContext<'_>,
    ) -> Result<Self::Output, ConfigError> {
        let model = match &config.model {
            Some(p) => {
                let path = resolve_model_path(ctx.base_dir, p);
                let m = AttitudeModel::load_any(&path)
                    .map_err(|e| ConfigError::Other(format!("field `model`: {e}")))?;
                Some(Arc::new(m))
            }
            None => None,
        };
        Ok(Box::new(AttitudeIndicator::new(config, model)))
    }
}

inventory::submit!(PluginRegistration::of::<AttitudeIndicatorFactory>());

#[cfg(test)]
mod tests {
    use upright_core::config::{ConfigSource, parse_config};

    use super::*;

    #[test]
    fn both_plugins_are_registered_and_build_from_ron() {
        use upright_core::{PluginKind, Registry};
        let reg = Registry::global().expect("registry");
        let dir = std::env::temp_dir();
        let ctx = BuildContext {
            seed: 0,
            control_dt: 0.012,
            physics_dt: 0.001,
            base_dir: &dir,
        };
        let fusion = reg
            .find(PluginKind::Sensor, "attitude_fusion")
            .expect("fusion");
        assert!((fusion.build)(&ConfigSource::inline("(time_constant: 1.5)"), &ctx).is_ok());
        let e = (fusion.build)(&ConfigSource::inline("(time_constant: 0.0)"), &ctx)
            .err()
            .expect("bad");
        assert!(e.to_string().contains("time_constant"), "{e}");
        let att = reg
            .find(PluginKind::Indicator, "attitude")
            .expect("attitude");
        let e = (att.build)(
            &ConfigSource::inline("(model: \"no_such_model.ron\")"),
            &ctx,
        )
        .err()
        .expect("missing file");
        assert!(e.to_string().contains("no_such_model.ron"), "{e}");
        assert!((att.default_config)().contains("reference_dt"));
    }

    #[test]
    fn defaults_are_the_paper_values_and_valid() {
        let c = AttitudeIndicatorConfig::default();
        c.validate().expect("valid");
        assert_eq!(
            (c.a, c.b, c.zeta, c.gamma, c.reference_dt),
            (3.0, 1.4, 0.15, 0.91, 0.012)
        );
        let p = c.detector_params(0.012);
        assert!((p.zeta - 0.15).abs() < 1e-15 && (p.gamma - 0.91).abs() < 1e-15);
        let p = c.detector_params(0.001);
        assert!(p.zeta < 0.02 && p.gamma > 0.99);
    }

    #[test]
    fn range_checks_name_field_and_value() {
        let cases = [
            ("(a: 0.0)", "a"),
            ("(b: -1.0)", "b"),
            ("(zeta: 0.0)", "zeta"),
            ("(zeta: 1.5)", "zeta"),
            ("(gamma: 1.0)", "gamma"),
            ("(zeta: 0.05, gamma: 0.9)", "gamma"),
            ("(sigma_min_tilt: 0.0)", "sigma_min_tilt"),
            ("(sigma_min_rate: -0.1)", "sigma_min_rate"),
            ("(reference_dt: 0.0)", "reference_dt"),
            ("(bins: 7)", "bins"),
        ];
        for (text, field) in cases {
            match parse_config::<AttitudeIndicatorConfig>(&ConfigSource::inline(text)) {
                Err(ConfigError::Field(f)) => {
                    assert_eq!(f.field, field, "{text}");
                    assert!(!f.value.is_empty());
                }
                other => panic!("{text}: expected a field error, got {other:?}"),
            }
        }
        match parse_config::<AttitudeIndicatorConfig>(&ConfigSource::inline(
            "(zeta: 0.05, gamma: 0.9)",
        )) {
            Err(ConfigError::Field(f)) => {
                assert!(f.to_string().contains("0.9") && f.to_string().contains("0.95"))
            }
            other => panic!("{other:?}"),
        }
        match parse_config::<AttitudeIndicatorConfig>(&ConfigSource::inline("(tau_max: 1.0)")) {
            Err(ConfigError::Parse { message, .. }) => {
                assert!(message.contains("tau_max"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        let c: AttitudeIndicatorConfig = parse_config(&ConfigSource::inline(
            "(model: \"m.ron\", plane_norm: MaxAbs)",
        ))
        .expect("ok");
        assert_eq!(c.model.as_deref(), Some(Path::new("m.ron")));
        assert_eq!(c.plane_norm, PlaneNorm::MaxAbs);
    }
}
