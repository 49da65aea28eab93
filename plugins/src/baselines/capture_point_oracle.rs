//! `capture_point_oracle`: the capture point and dynamic stability computed from the
//! simulator's **ground truth** — the true CoM state and the true support polygon —
//! for comparison with [`crate::capture_point`] and for the estimation-error figures.
//!
//! This is an oracle: nothing a real robot could compute. The plain function
//! [`capture_point_oracle`] serves tests and estimation-error figures; the indicator
//! plugin of the same name gets the truth through the core's oracle hook
//! (`InstabilityIndicator::observe_truth`), is marked as an oracle in `upright list`,
//! and exists only to compare the estimated capture point with the true one.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, GroundTruth, InitContext, InstabilityIndicator, Observation,
    PluginError, PluginFactory, PluginRegistration,
};

use crate::capture_point::{CaptureState, dynamic_stability};
use crate::instability_filter::{FilterRates, RecursiveFilter};
use crate::margin_sigmoid::MarginSigmoid;
use crate::support_polygon::SupportPolygon;

/// The true capture-point state of one instant (world frame, ground plane z = 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OracleCapture {
    /// True CoM, m.
    pub com: [f64; 3],
    /// True CoM velocity, m/s.
    pub com_velocity: [f64; 3],
    /// True support polygon (the robot's own definition, e.g. for Jupp the parts of
    /// the soles within 1 cm of the ground), counter-clockwise, m.
    pub polygon: SupportPolygon,
    /// Capture point (with the true CoM height as pendulum height) and its signed
    /// distance to the true polygon (−∞ when nothing touches the ground).
    pub capture: CaptureState,
}

/// The oracle's capture point from ground truth. `polygon` is
/// `Robot::support_polygon()` (world frame; any vertex order: the hull is taken).
pub fn capture_point_oracle(
    truth: &GroundTruth,
    polygon: &[[f64; 2]],
    gravity: f64,
) -> OracleCapture {
    let polygon = SupportPolygon::hull(polygon);
    let c = truth.com;
    let v = truth.com_velocity;
    OracleCapture {
        com: c,
        com_velocity: v,
        polygon,
        capture: dynamic_stability([c[0], c[1]], [v[0], v[1]], c[2], gravity, &polygon),
    }
}

/// Config of the `capture_point_oracle` indicator (the same sigmoid and filter as
/// `capture_point`, applied to the true dynamic stability).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CapturePointOracleConfig {
    /// Dynamic stability at which τ' = ½, m (default −0.02).
    pub threshold: f64,
    /// Sigmoid slope, m (default 0.005).
    pub slope: f64,
    /// ζ of eqn 13 per `reference_dt` (default 0.15).
    pub zeta: f64,
    /// γ of eqn 13 per `reference_dt` (default 0.91).
    pub gamma: f64,
    /// Control period ζ and γ are given for, s (default 0.012).
    pub reference_dt: f64,
    /// Gravity, m/s² (default 9.81).
    pub gravity: f64,
}

impl Default for CapturePointOracleConfig {
    fn default() -> Self {
        Self {
            threshold: -0.02,
            slope: 0.005,
            zeta: FilterRates::PAPER.zeta,
            gamma: FilterRates::PAPER.gamma,
            reference_dt: FilterRates::PAPER.reference_dt,
            gravity: 9.81,
        }
    }
}

impl Validate for CapturePointOracleConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("slope", self.slope)?;
        if !self.threshold.is_finite() {
            return Err(FieldError::new(
                "threshold",
                self.threshold,
                "must be finite",
            ));
        }
        check::in_range("zeta", self.zeta, 1e-9, 1.0)?;
        check::in_range("gamma", self.gamma, 0.0, 1.0 - 1e-9)?;
        check::positive("reference_dt", self.reference_dt)?;
        check::positive("gravity", self.gravity)
    }
}

/// The oracle indicator.
#[derive(Clone, Debug)]
pub struct CapturePointOracleIndicator {
    cfg: CapturePointOracleConfig,
    filter: RecursiveFilter,
    last: Option<OracleCapture>,
}

/// Signals of `capture_point_oracle`.
pub const ORACLE_SIGNALS: [&str; 4] = ["dynamic_stability", "cp_x", "cp_y", "tau_prime"];

impl InstabilityIndicator for CapturePointOracleIndicator {
    fn signal_names(&self) -> Vec<String> {
        ORACLE_SIGNALS.iter().map(|s| s.to_string()).collect()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        let rates = FilterRates {
            zeta: self.cfg.zeta,
            gamma: self.cfg.gamma,
            reference_dt: self.cfg.reference_dt,
        };
        self.filter = RecursiveFilter::for_dt(rates, ctx.control_dt);
        Ok(())
    }

    fn is_oracle(&self) -> bool {
        true
    }

    fn observe_truth(&mut self, truth: &GroundTruth, support_polygon: &[[f64; 2]]) {
        self.last = Some(capture_point_oracle(
            truth,
            support_polygon,
            self.cfg.gravity,
        ));
    }

    fn update(&mut self, _obs: &Observation, out: &mut [f64]) -> f64 {
        let Some(o) = self.last.take() else {
            out.fill(f64::NAN);
            return self.filter.step(f64::NAN);
        };
        let d = o.capture.dynamic_stability;
        let sigmoid = MarginSigmoid {
            threshold: self.cfg.threshold,
            slope: self.cfg.slope,
        };
        let tp = sigmoid.eval(d);
        let vals = [
            d,
            o.capture.capture_point[0],
            o.capture.capture_point[1],
            tp,
        ];
        for (x, v) in out.iter_mut().zip(vals) {
            *x = v;
        }
        self.filter.step(tp)
    }
}

/// Factory of `capture_point_oracle`.
pub struct CapturePointOracleFactory;

impl PluginFactory for CapturePointOracleFactory {
    const NAME: &'static str = "capture_point_oracle";
    const DESCRIPTION: &'static str = "ORACLE: the capture point from the simulator's true CoM and support polygon, for comparison with `capture_point`";
    const ORACLE: bool = true;
    type Config = CapturePointOracleConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(
        cfg: CapturePointOracleConfig,
        _ctx: &BuildContext<'_>,
    ) -> Result<Self::Output, ConfigError> {
        let rates = FilterRates {
            zeta: cfg.zeta,
            gamma: cfg.gamma,
            reference_dt: cfg.reference_dt,
        };
        Ok(Box::new(CapturePointOracleIndicator {
            filter: RecursiveFilter::for_dt(rates, rates.reference_dt),
            cfg,
            last: None,
        }))
    }
}

inventory::submit!(PluginRegistration::of::<CapturePointOracleFactory>());

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oracle_uses_the_true_state_and_polygon() {
        let truth = GroundTruth {
            com: [0.0, 0.0, 0.25],
            com_velocity: [0.2, 0.0, 0.0],
            ..GroundTruth::default()
        };
        let poly = [[-0.05, -0.03], [0.05, 0.03], [0.05, -0.03], [-0.05, 0.03]];
        let o = capture_point_oracle(&truth, &poly, 9.81);
        let cp = 0.2 * (0.25f64 / 9.81).sqrt();
        assert!((o.capture.capture_point[0] - cp).abs() < 1e-12);
        assert!((o.capture.dynamic_stability - (0.05 - cp).min(0.03)).abs() < 1e-12);
        let o = capture_point_oracle(&truth, &[], 9.81);
        assert_eq!(o.capture.dynamic_stability, f64::NEG_INFINITY);
    }
}
