//! `zmp`: the ZMP instability indicator of the paper's comparison (docs/method.md §5).
//!
//! The ZMP is taken as the **centre of pressure measured by the foot force sensors**:
//! the normal-force-weighted mean of both soles' CoPs, each moved from its sole frame
//! into the ground frame H with the forward kinematics of the measured joint angles
//! and the attitude estimate ([`crate::ground_frame`]). (The paper's simulator used
//! the contact forces of the physics engine; on flat ground and without slipping the
//! two agree up to the sensor model.) Its input is the signed distance of that point
//! to the closest edge of the estimated support polygon ([`crate::support_estimate`],
//! positive inside), mapped by the margin sigmoid ([`crate::margin_sigmoid`]: the
//! paper's eqn 11b with the deviation replaced by the lack of margin) and filtered by
//! eqn 13 ([`crate::instability_filter::RecursiveFilter`]), with ζ and γ converted
//! from the paper's 12 ms tick to the actual control period.
//!
//! Because the CoP and the polygon come from the same kinematics and attitude, errors
//! of both move them together and largely cancel in the distance.
//!
//! Signals (besides `<id>.tau`): `<id>.distance` (m, positive inside; NaN when no sole
//! is loaded), `<id>.cop_x`, `<id>.cop_y` (m, in H), `<id>.tau_prime` (τ' before the
//! filter) and `<id>.contact` (bit 0 left, bit 1 right, +4 decided geometrically).

use std::sync::Arc;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, FootForceReading, InitContext, InstabilityIndicator, Kinematics,
    Observation, PluginError, PluginFactory, PluginRegistration, SoleGeometry,
};

use crate::ground_support::with_ground_support;
use crate::instability_filter::{FilterRates, RecursiveFilter};
use crate::margin_sigmoid::MarginSigmoid;
use crate::support_estimate::{SupportConfig, SupportEstimate};

/// Config of `zmp`. The sigmoid defaults are ours (the paper swept them and gives no
/// values): τ' = ½ when the CoP is 1 mm inside the border, 0.56 on it, 0.10 at 1 cm.
/// On Jupp the force-sensor CoP sits on the border of the (1-cm-clipped) polygon in
/// about a third of the walking ticks, because the soles roll; these defaults gave
/// 0.5 % false alarms (τ > ½ while walking undisturbed) and 420 ms forewarn before a
/// 25° tilt after a felling push in `scenarios/zmp_capture_point.ron`, where
/// threshold 5 mm gave 67 % and 0 mm (slope 1 mm) 0 % with 180 ms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZmpConfig {
    /// Margin at which τ' = ½, m (default 0.001).
    pub threshold: f64,
    /// Sigmoid slope, m (default 0.004).
    pub slope: f64,
    /// Rise gain ζ of eqn 13 per `reference_dt`, in (0, 1] (default 0.15, the paper's).
    pub zeta: f64,
    /// Decay factor γ of eqn 13 per `reference_dt`, in [0, 1) (default 0.91, the
    /// paper's); the paper requires γ > 1 − ζ (rise faster than fall).
    pub gamma: f64,
    /// Control period ζ and γ are given for, s (default 0.012, the paper's tick); they
    /// are converted to the actual control period keeping both time constants.
    pub reference_dt: f64,
    /// τ' once no sole has been loaded for `unloaded_after` (the robot is lifted or
    /// lying on the ground), in [0, 1] (default 1). Shorter unloaded spells (Jupp's
    /// soles both lose contact for a tick or two at push-off) and the ticks before the
    /// first loaded one count as "no evidence": τ decays by γ.
    pub unloaded_tau: f64,
    /// How long no sole must be loaded before `unloaded_tau` applies, s (default 0.1).
    pub unloaded_after: f64,
    /// The support polygon.
    pub support: SupportConfig,
}

impl Default for ZmpConfig {
    fn default() -> Self {
        Self {
            threshold: 0.001,
            slope: 0.004,
            zeta: FilterRates::PAPER.zeta,
            gamma: FilterRates::PAPER.gamma,
            reference_dt: FilterRates::PAPER.reference_dt,
            unloaded_tau: 1.0,
            unloaded_after: 0.1,
            support: SupportConfig::default(),
        }
    }
}

/// Range checks shared with the capture-point config: ζ, γ and the reference tick.
pub(crate) fn check_filter(zeta: f64, gamma: f64, reference_dt: f64) -> Result<(), FieldError> {
    check::in_range("zeta", zeta, 0.0, 1.0)?;
    if zeta <= 0.0 {
        return Err(FieldError::new("zeta", zeta, "must lie in (0, 1]"));
    }
    check::in_range("gamma", gamma, 0.0, 1.0)?;
    if gamma >= 1.0 {
        return Err(FieldError::new("gamma", gamma, "must lie in [0, 1)"));
    }
    check::positive("reference_dt", reference_dt)
}

impl Validate for ZmpConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if !self.threshold.is_finite() {
            return Err(FieldError::new(
                "threshold",
                self.threshold,
                "must be finite",
            ));
        }
        check::positive("slope", self.slope)?;
        check_filter(self.zeta, self.gamma, self.reference_dt)?;
        check::in_range("unloaded_tau", self.unloaded_tau, 0.0, 1.0)?;
        check::in_range("unloaded_after", self.unloaded_after, 0.0, 60.0)?;
        self.support.validate_with_prefix("support.")
    }
}

/// Combined centre of pressure of both soles on the ground, m (x, y in the frame of
/// `soles`), from the sole-frame readings: `Σ Fᵢ·pᵢ / Σ Fᵢ` over soles with a positive
/// finite force. `None` if the total force is below `min_force` (N) or not finite.
pub fn combined_cop(
    soles: &[nalgebra::Isometry3<f64>; 2],
    feet: &[FootForceReading; 2],
    min_force: f64,
) -> Option<[f64; 2]> {
    let mut total = 0.0;
    let mut sum = [0.0; 2];
    for (pose, f) in soles.iter().zip(feet) {
        let n = f.normal_force;
        if !(n.is_finite() && n > 0.0 && f.cop_x.is_finite() && f.cop_y.is_finite()) {
            continue;
        }
        let p = pose * Point3::new(f.cop_x, f.cop_y, 0.0);
        total += n;
        sum[0] += n * p.x;
        sum[1] += n * p.y;
    }
    let cop = [sum[0] / total, sum[1] / total];
    (total > 0.0 && total >= min_force && cop.iter().all(|v| v.is_finite())).then_some(cop)
}

/// What the ZMP indicator computed in its last tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZmpState {
    /// The support estimate (H).
    pub support: SupportEstimate,
    /// Combined CoP in H, m, if any sole is loaded.
    pub cop: Option<[f64; 2]>,
    /// Signed distance of the CoP to the polygon's border, m (NaN without CoP).
    pub distance: f64,
    /// τ' before the filter.
    pub tau_prime: f64,
    /// τ after the filter.
    pub tau: f64,
}

/// The indicator.
#[derive(Clone, Debug)]
pub struct ZmpIndicator {
    cfg: ZmpConfig,
    sigmoid: MarginSigmoid,
    filter: RecursiveFilter,
    kinematics: Option<Arc<dyn Kinematics>>,
    sole: SoleGeometry,
    loaded_once: bool,
    unloaded_for: f64,
    dt: f64,
    state: ZmpState,
}

impl ZmpIndicator {
    /// An indicator with this config (call `init` before use).
    pub fn new(cfg: ZmpConfig) -> Self {
        let rates = FilterRates {
            zeta: cfg.zeta,
            gamma: cfg.gamma,
            reference_dt: cfg.reference_dt,
        };
        Self {
            sigmoid: MarginSigmoid {
                threshold: cfg.threshold,
                slope: cfg.slope,
            },
            filter: RecursiveFilter::for_dt(rates, cfg.reference_dt),
            cfg,
            kinematics: None,
            sole: SoleGeometry {
                length: 0.0,
                width: 0.0,
            },
            loaded_once: false,
            unloaded_for: 0.0,
            dt: FilterRates::PAPER.reference_dt,
            state: ZmpState::default(),
        }
    }

    /// The last tick's results.
    pub fn state(&self) -> &ZmpState {
        &self.state
    }

    /// The per-tick (ζ, γ) in use.
    pub fn filter_gains(&self) -> (f64, f64) {
        (self.filter.zeta(), self.filter.gamma())
    }

    fn tau_prime(&mut self, obs: &Observation) -> f64 {
        let (Some(kin), Some(feet)) = (&self.kinematics, obs.raw.feet.as_ref()) else {
            return f64::NAN;
        };
        let q = &obs.raw.joint_positions;
        if !q.iter().all(|v| v.is_finite()) {
            return f64::NAN;
        }
        let soles_trunk = obs.body.map_or_else(|| kin.soles_in_trunk(q), |b| b.soles);
        let (sole, contact_force) = (self.sole, self.cfg.support.contact_force.max(1e-9));
        let state = &mut self.state;
        let found = with_ground_support(
            obs,
            &soles_trunk,
            sole,
            Some(feet),
            &self.cfg.support,
            |g| {
                let support = g.support.as_ref()?;
                state.support = *support;
                let cop = combined_cop(&g.soles, feet, contact_force);
                state.cop = cop;
                Some(cop.map(|c| support.polygon.signed_distance(c)))
            },
        );
        let Some(distance) = found else {
            return f64::NAN;
        };
        match distance {
            Some(d) => {
                self.loaded_once = true;
                self.unloaded_for = 0.0;
                self.state.distance = d;
                self.sigmoid.eval(d)
            }
            None if self.loaded_once => {
                self.unloaded_for += self.dt;
                if self.unloaded_for >= self.cfg.unloaded_after - 1e-9 {
                    self.cfg.unloaded_tau
                } else {
                    f64::NAN
                }
            }
            None => f64::NAN,
        }
    }
}

impl InstabilityIndicator for ZmpIndicator {
    fn signal_names(&self) -> Vec<String> {
        ["distance", "cop_x", "cop_y", "tau_prime", "contact"]
            .map(String::from)
            .to_vec()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        let robot = ctx.robot;
        if !robot.has_foot_forces {
            return Err(ctx.error(format!(
                "the ZMP indicator needs foot force sensors, and robot `{}` has none",
                robot.name
            )));
        }
        let Some(kin) = robot.kinematics.clone() else {
            return Err(ctx.error(format!(
                "the ZMP indicator needs the forward kinematics of robot `{}` (RobotInfo::kinematics is None)",
                robot.name
            )));
        };
        let Some(sole) = robot.sole else {
            return Err(ctx.error(format!(
                "the ZMP indicator needs the sole size of robot `{}` (RobotInfo::sole is None)",
                robot.name
            )));
        };
        self.kinematics = Some(kin);
        self.sole = sole;
        let rates = FilterRates {
            zeta: self.cfg.zeta,
            gamma: self.cfg.gamma,
            reference_dt: self.cfg.reference_dt,
        };
        self.filter = RecursiveFilter::for_dt(rates, ctx.control_dt);
        self.loaded_once = false;
        self.unloaded_for = 0.0;
        self.dt = ctx.control_dt;
        Ok(())
    }

    fn uses_body_kinematics(&self) -> bool {
        true
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64 {
        self.state.cop = None;
        self.state.distance = f64::NAN;
        let tp = self.tau_prime(obs);
        self.state.tau_prime = tp;
        self.state.tau = self.filter.step(tp);
        let s = &self.state;
        let vals = [
            s.distance,
            s.cop.map_or(f64::NAN, |c| c[0]),
            s.cop.map_or(f64::NAN, |c| c[1]),
            s.tau_prime,
            s.support.contact_code(),
        ];
        for (o, v) in out.iter_mut().zip(vals) {
            *o = v;
        }
        s.tau
    }
}

/// Factory of `zmp`.
pub struct ZmpFactory;

impl PluginFactory for ZmpFactory {
    const NAME: &'static str = "zmp";
    const DESCRIPTION: &'static str = "ZMP indicator: force-sensor CoP's distance to the estimated support polygon, through the paper's sigmoid and eqn-13 filter";
    type Config = ZmpConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(cfg: ZmpConfig, _ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(ZmpIndicator::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<ZmpFactory>());
