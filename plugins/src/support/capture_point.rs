//! `capture_point`: the capture point of the linear inverted pendulum (Pratt et al.
//! 2006) and its signed distance to the support polygon, the paper's *dynamic
//! stability* (docs/method.md §4.3), from the robot's own sensing.
//!
//! `cp = x_com + ẋ_com · sqrt(z / g)`, with the CoM state from
//! [`crate::com_estimator`] (kinematics of the measured joint angles, attitude, IMU)
//! and the support polygon from [`crate::support_estimate`], both in the ground frame
//! H. The dynamic stability `d` (m, positive inside) is published as
//! `<id>.dynamic_stability` for the stop-walk reflex's dynamic crouch: inside, stopping
//! can stabilise the robot; outside, it cannot (a step or a protective reaction is
//! needed). τ says how much the latter holds: `τ' = 1 / (1 + exp((d − threshold) /
//! slope))` ([`crate::margin_sigmoid`]), through the eqn-13 filter.
//!
//! Note that while walking the capture point leaves the single-support polygon in
//! every step (the swing foot lands near it): τ is meant as "stopping now cannot
//! suffice", not as a fall alarm during undisturbed walking.
//!
//! Signals (besides `<id>.tau`), all in H (origin at the trunk, z up, x the trunk's
//! heading): `dynamic_stability` (m), `cp_x`, `cp_y` (m), `com_x`, `com_y` (m),
//! `com_height` (m above the ground plane), `com_vx`, `com_vy`, `com_vz` (m/s),
//! `tau_prime`, `contact` (bit 0 left, bit 1 right, +4 geometric), `attitude_source`
//! (0 fusion, 1 accelerometer, 2 assumed upright), `sole_l_x`, `sole_l_y`,
//! `sole_r_x`, `sole_r_y` (the sole centres, m, from the measured joint angles; the
//! stop-walk reflex places its steps from the capture point relative to them).

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, InstabilityIndicator, Kinematics, Observation,
    PluginError, PluginFactory, PluginRegistration, SoleGeometry,
};

use crate::com_estimator::{ComEstimate, ComEstimator, ComEstimatorConfig};
use crate::ground_frame::AttitudeSource;
use crate::ground_support::with_ground_support;
use crate::instability_filter::{FilterRates, RecursiveFilter};
use crate::margin_sigmoid::MarginSigmoid;
use crate::support_estimate::{SupportConfig, SupportEstimate};
use crate::support_polygon::SupportPolygon;

/// The capture point of the linear inverted pendulum, m: `x + v · sqrt(z / g)` per
/// horizontal axis, for CoM position `x` (m), velocity `v` (m/s), pendulum height `z`
/// (m, > 0) and gravity `g` (m/s²). A non-positive `z` is treated as 0 (the capture
/// point is the CoM).
pub fn capture_point(x: [f64; 2], v: [f64; 2], z: f64, g: f64) -> [f64; 2] {
    let k = (z.max(0.0) / g).sqrt();
    [x[0] + v[0] * k, x[1] + v[1] * k]
}

/// Capture point and dynamic stability of one CoM state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CaptureState {
    /// Capture point, m (x, y).
    pub capture_point: [f64; 2],
    /// Its signed distance to the support polygon's border, m (positive inside; −∞
    /// for an empty polygon).
    pub dynamic_stability: f64,
}

/// Capture point of a CoM state over a support polygon (same horizontal frame).
pub fn dynamic_stability(
    com: [f64; 2],
    velocity: [f64; 2],
    height: f64,
    gravity: f64,
    polygon: &SupportPolygon,
) -> CaptureState {
    let cp = capture_point(com, velocity, height, gravity);
    CaptureState {
        capture_point: cp,
        dynamic_stability: polygon.signed_distance(cp),
    }
}

/// Which height the pendulum of the capture point has.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PendulumHeight {
    /// The estimated CoM height above the estimated ground plane.
    Estimated,
    /// `RobotInfo::com_height`, the robot's nominal CoM height while walking.
    Nominal,
    /// A fixed height, m.
    Fixed(f64),
}

/// Config of `capture_point`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CapturePointConfig {
    /// Pendulum height of the LIPM (default `Estimated`).
    pub height: PendulumHeight,
    /// Dynamic stability at which τ' = ½, m (default −0.02: the capture point 2 cm
    /// outside the polygon; on Jupp walking at command 0.6 the capture point is
    /// outside by up to 2 cm in 5 % of the ticks).
    pub threshold: f64,
    /// Sigmoid slope, m (default 0.005).
    pub slope: f64,
    /// Rise gain ζ of eqn 13 per `reference_dt`, in (0, 1] (default 0.15).
    pub zeta: f64,
    /// Decay factor γ of eqn 13 per `reference_dt`, in [0, 1) (default 0.91).
    pub gamma: f64,
    /// Control period ζ and γ are given for, s (default 0.012); converted to the
    /// actual control period keeping both time constants.
    pub reference_dt: f64,
    /// The CoM estimator.
    pub estimator: ComEstimatorConfig,
    /// The support polygon.
    pub support: SupportConfig,
}

impl Default for CapturePointConfig {
    fn default() -> Self {
        Self {
            height: PendulumHeight::Estimated,
            threshold: -0.02,
            slope: 0.005,
            zeta: FilterRates::PAPER.zeta,
            gamma: FilterRates::PAPER.gamma,
            reference_dt: FilterRates::PAPER.reference_dt,
            estimator: ComEstimatorConfig::default(),
            support: SupportConfig::default(),
        }
    }
}

impl Validate for CapturePointConfig {
    fn validate(&self) -> Result<(), FieldError> {
        if let PendulumHeight::Fixed(z) = self.height {
            check::positive("height", z)?;
        }
        if !self.threshold.is_finite() {
            return Err(FieldError::new(
                "threshold",
                self.threshold,
                "must be finite",
            ));
        }
        check::positive("slope", self.slope)?;
        crate::zmp::check_filter(self.zeta, self.gamma, self.reference_dt)?;
        self.estimator.validate_with_prefix("estimator.")?;
        self.support.validate_with_prefix("support.")
    }
}

/// What the capture-point check computed in its last tick (H frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CapturePointEstimate {
    /// The CoM estimate.
    pub com: ComEstimate,
    /// The support estimate.
    pub support: SupportEstimate,
    /// The capture point and its dynamic stability.
    pub capture: CaptureState,
    /// The pendulum height used, m.
    pub pendulum_height: f64,
    /// τ' before the filter.
    pub tau_prime: f64,
    /// τ after the filter.
    pub tau: f64,
    /// False if this tick's inputs were unusable (the values are the last valid ones).
    pub valid: bool,
    /// Where the attitude came from.
    pub attitude_source: Option<AttitudeSource>,
    /// Sole centres `[left, right]` in H, m (x, y), from the measured joint angles.
    pub soles: [[f64; 2]; 2],
}

/// The indicator.
#[derive(Clone, Debug)]
pub struct CapturePointIndicator {
    cfg: CapturePointConfig,
    sigmoid: MarginSigmoid,
    filter: RecursiveFilter,
    estimator: ComEstimator,
    kinematics: Option<Arc<dyn Kinematics>>,
    sole: SoleGeometry,
    nominal_height: f64,
    has_feet: bool,
    state: CapturePointEstimate,
}

impl CapturePointIndicator {
    /// An indicator with this config (call `init` before use).
    pub fn new(cfg: CapturePointConfig) -> Self {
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
            estimator: ComEstimator::new(cfg.estimator.clone(), cfg.reference_dt),
            cfg,
            kinematics: None,
            sole: SoleGeometry {
                length: 0.0,
                width: 0.0,
            },
            nominal_height: 0.0,
            has_feet: false,
            state: CapturePointEstimate::default(),
        }
    }

    /// The last tick's estimate.
    pub fn estimate(&self) -> &CapturePointEstimate {
        &self.state
    }

    /// One tick of the estimation; returns τ' (NaN when the inputs are unusable).
    fn tau_prime(&mut self, obs: &Observation) -> f64 {
        let Some(kin) = &self.kinematics else {
            return f64::NAN;
        };
        let q = &obs.raw.joint_positions;
        if !q.iter().all(|v| v.is_finite()) {
            return f64::NAN;
        }
        let body = obs.body.unwrap_or_else(|| kin.body_in_trunk(q));
        let feet = if self.has_feet {
            obs.raw.feet.as_ref()
        } else {
            None
        };
        let (estimator, state) = (&mut self.estimator, &mut self.state);
        let (use_imu, gravity) = (self.cfg.estimator.use_imu, self.cfg.estimator.gravity);
        let found =
            with_ground_support(obs, &body.soles, self.sole, feet, &self.cfg.support, |g| {
                let frame = &g.frame;
                state.attitude_source = Some(frame.source);
                state.soles = g.soles.map(|s| [s.translation.x, s.translation.y]);
                let support = g.support.as_ref()?;
                let accel = if use_imu {
                    frame.linear_acceleration(&obs.raw.imu, gravity)
                } else {
                    None
                };
                let com = estimator.update(frame, body.com, &g.soles, support, accel)?;
                state.support = *support;
                Some(com)
            });
        let Some(com) = found else {
            return f64::NAN;
        };
        let z = match self.cfg.height {
            PendulumHeight::Estimated => com.height,
            PendulumHeight::Nominal => self.nominal_height,
            PendulumHeight::Fixed(z) => z,
        };
        let capture = dynamic_stability(
            [com.com.x, com.com.y],
            [com.velocity.x, com.velocity.y],
            z,
            self.cfg.estimator.gravity,
            &self.state.support.polygon,
        );
        self.state.com = com;
        self.state.capture = capture;
        self.state.pendulum_height = z;
        self.state.valid = true;
        self.sigmoid.eval(capture.dynamic_stability)
    }
}

impl InstabilityIndicator for CapturePointIndicator {
    fn signal_names(&self) -> Vec<String> {
        [
            "dynamic_stability",
            "cp_x",
            "cp_y",
            "com_x",
            "com_y",
            "com_height",
            "com_vx",
            "com_vy",
            "com_vz",
            "tau_prime",
            "contact",
            "attitude_source",
            "sole_l_x",
            "sole_l_y",
            "sole_r_x",
            "sole_r_y",
        ]
        .map(String::from)
        .to_vec()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        let robot = ctx.robot;
        let Some(kin) = robot.kinematics.clone() else {
            return Err(ctx.error(format!(
                "the capture point needs the forward kinematics of robot `{}` (RobotInfo::kinematics is None)",
                robot.name
            )));
        };
        let Some(sole) = robot.sole else {
            return Err(ctx.error(format!(
                "the capture point needs the sole size of robot `{}` (RobotInfo::sole is None)",
                robot.name
            )));
        };
        if self.cfg.height == PendulumHeight::Nominal
            && robot.com_height.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return Err(ctx.error(format!(
                "height: Nominal needs RobotInfo::com_height > 0, robot `{}` has {}",
                robot.name, robot.com_height
            )));
        }
        if !(ctx.control_dt.is_finite() && ctx.control_dt > 0.0) {
            return Err(ctx.error(format!("control period {} s is not usable", ctx.control_dt)));
        }
        self.kinematics = Some(kin);
        self.sole = sole;
        self.nominal_height = robot.com_height;
        self.has_feet = robot.has_foot_forces;
        let rates = FilterRates {
            zeta: self.cfg.zeta,
            gamma: self.cfg.gamma,
            reference_dt: self.cfg.reference_dt,
        };
        self.filter = RecursiveFilter::for_dt(rates, ctx.control_dt);
        self.estimator = ComEstimator::new(self.cfg.estimator.clone(), ctx.control_dt);
        Ok(())
    }

    fn uses_body_kinematics(&self) -> bool {
        true
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64 {
        self.state.valid = false;
        let tp = self.tau_prime(obs);
        self.state.tau_prime = tp;
        self.state.tau = self.filter.step(tp);
        let s = &self.state;
        let (c, v) = (s.com.com, s.com.velocity);
        let vals = [
            s.capture.dynamic_stability,
            s.capture.capture_point[0],
            s.capture.capture_point[1],
            c.x,
            c.y,
            s.com.height,
            v.x,
            v.y,
            v.z,
            tp,
            s.support.contact_code(),
            s.attitude_source.map_or(f64::NAN, AttitudeSource::code),
            s.soles[0][0],
            s.soles[0][1],
            s.soles[1][0],
            s.soles[1][1],
        ];
        for (o, v) in out.iter_mut().zip(vals) {
            *o = v;
        }
        s.tau
    }
}

/// Factory of `capture_point`.
pub struct CapturePointFactory;

impl PluginFactory for CapturePointFactory {
    const NAME: &'static str = "capture_point";
    const DESCRIPTION: &'static str = "capture point (LIPM) from kinematics, attitude and IMU; publishes its distance to the support polygon as `<id>.dynamic_stability`";
    type Config = CapturePointConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(
        cfg: CapturePointConfig,
        _ctx: &BuildContext<'_>,
    ) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(CapturePointIndicator::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<CapturePointFactory>());

#[cfg(test)]
mod tests {
    use super::*;

    /// The LIPM `ẍ = ω² (x − p)` with the CoP fixed at `p`, ω = sqrt(g/z):
    /// `x(t) = p + (x₀ − p) cosh ωt + (v₀/ω) sinh ωt`.
    fn lipm(x0: f64, v0: f64, p: f64, w: f64, t: f64) -> (f64, f64) {
        let (c, s) = ((w * t).cosh(), (w * t).sinh());
        (p + (x0 - p) * c + v0 / w * s, (x0 - p) * w * s + v0 * c)
    }

    #[test]
    fn capture_point_is_where_the_lipm_comes_to_rest() {
        let (g, z): (f64, f64) = (9.81, 0.25);
        let w = (g / z).sqrt();
        for (x0, v0) in [(0.0, 0.3), (0.02, -0.2), (-0.05, 0.0), (0.01, 0.5)] {
            let cp = capture_point([x0, 0.0], [v0, 0.0], z, g)[0];
            // With the CoP at the capture point, the divergent part vanishes:
            // x(t) = cp + (x₀ − cp) e^{−ωt}, converging to cp and coming to rest.
            for t in [0.5, 1.0, 2.0, 4.0] {
                let (x, v) = lipm(x0, v0, cp, w, t);
                let expect = cp + (x0 - cp) * (-w * t).exp();
                assert!((x - expect).abs() < 1e-12 * (1.0 + (w * t).cosh()), "t {t}");
                // Rounding: the analytic form cancels terms of size cosh ωt.
                let tol = 1e-12 * (1.0 + (w * t).cosh());
                assert!(
                    v.abs() <= (x0 - cp).abs() * w * (-w * t).exp() + tol,
                    "t {t}: {v}"
                );
            }
            let (x, v) = lipm(x0, v0, cp, w, 4.0);
            assert!(
                (x - cp).abs() < 1e-6 && v.abs() < 1e-5,
                "rests at cp: {x} {v}"
            );
            // With the CoP anywhere else, the pendulum diverges (falls) away from it.
            for p in [cp - 0.01, cp + 0.01] {
                let (x, _) = lipm(x0, v0, p, w, 4.0);
                assert!(
                    (x - cp).abs() > 1.0,
                    "CoP {p} ≠ cp {cp}: diverges, x(4) = {x}"
                );
                // ... on the side of the capture point away from the CoP.
                assert_eq!((x - p).signum(), (cp - p).signum());
            }
        }
        // Per axis and in 2-D.
        let cp = capture_point([0.01, -0.02], [0.3, 0.1], z, g);
        let k = (z / g).sqrt();
        assert!((cp[0] - (0.01 + 0.3 * k)).abs() < 1e-15);
        assert!((cp[1] - (-0.02 + 0.1 * k)).abs() < 1e-15);
        // Degenerate height.
        assert_eq!(capture_point([1.0, 2.0], [3.0, 4.0], -1.0, g), [1.0, 2.0]);
    }

    #[test]
    fn dynamic_stability_of_a_pendulum_over_a_sole() {
        let sole =
            SupportPolygon::hull(&[[-0.05, -0.03], [0.05, -0.03], [0.05, 0.03], [-0.05, 0.03]]);
        let (g, z): (f64, f64) = (9.81, 0.25);
        let k = (z / g).sqrt();
        // At rest above the centre: the margin is the half width.
        let s = dynamic_stability([0.0, 0.0], [0.0, 0.0], z, g, &sole);
        assert!((s.dynamic_stability - 0.03).abs() < 1e-12);
        // Moving forward so that the capture point is exactly at the toe.
        let v = 0.05 / k;
        let s = dynamic_stability([0.0, 0.0], [v, 0.0], z, g, &sole);
        assert!(s.dynamic_stability.abs() < 1e-12);
        // Faster: outside by the excess.
        let s = dynamic_stability([0.0, 0.0], [v + 0.1, 0.0], z, g, &sole);
        assert!((s.dynamic_stability + 0.1 * k).abs() < 1e-12);
        // That pendulum, with its CoP at the toe (the best the sole can do), falls;
        // with v exactly at the limit it comes to rest over the toe.
        let w = 1.0 / k;
        let (x, _) = lipm(0.0, v + 0.1, 0.05, w, 3.0);
        assert!(x > 1.0);
        let (x, vv) = lipm(0.0, v, 0.05, w, 5.0);
        assert!((x - 0.05).abs() < 1e-4 && vv.abs() < 1e-3);
    }
}
