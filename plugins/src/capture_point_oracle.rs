//! `capture_point_oracle`: the capture point and dynamic stability computed from the
//! simulator's **ground truth** — the true CoM state and the true support polygon —
//! for comparison with [`crate::capture_point`] and for the estimation-error figures.
//!
//! This is an oracle: nothing a real robot could compute. Plugins cannot see ground
//! truth through `Observation`, so it is not a registered plugin but a plain function
//! the experiment runner and tests call with `Robot::ground_truth()` and
//! `Robot::support_polygon()` each tick.

use upright_core::GroundTruth;

use crate::capture_point::{CaptureState, dynamic_stability};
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
