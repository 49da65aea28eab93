//! The grid of support speeds and its tri-linear interpolation weights (docs/method.md §3).
//!
//! Axis order is ours, `[v_x forward, v_y left, v_θ turning left]`, each normalised to
//! [-1, 1]. The paper writes its grid lateral × sagittal × rotational; the paper's
//! `({-0.25, 0, 0.25}, {-0.3, 0, 0.25, 0.5}, {-1, -0.5, 0, 0.5, 1})` is our
//! `v_x ∈ {-0.3, 0, 0.25, 0.5}`, `v_y ∈ {-0.25, 0, 0.25}`, `v_θ ∈ {-1, -0.5, 0, 0.5, 1}`.

use serde::{Deserialize, Serialize};

use crate::attitude_error::AttitudeError;

/// Support speeds per axis; the support models are the Cartesian product, indexed
/// `(i_x · n_y + i_y) · n_θ + i_θ` (v_θ fastest).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedGrid {
    /// Forward speeds, normalised, strictly increasing.
    pub v_x: Vec<f64>,
    /// Leftward speeds, normalised, strictly increasing.
    pub v_y: Vec<f64>,
    /// Turning speeds (counter-clockwise), normalised, strictly increasing.
    pub v_theta: Vec<f64>,
}

impl Default for SpeedGrid {
    /// The paper's 4 × 3 × 5 = 60 support speeds.
    fn default() -> Self {
        Self {
            v_x: vec![-0.3, 0.0, 0.25, 0.5],
            v_y: vec![-0.25, 0.0, 0.25],
            v_theta: vec![-1.0, -0.5, 0.0, 0.5, 1.0],
        }
    }
}

/// The up to 8 support models around a speed and their tri-linear weights (they sum
/// to 1). Entries with weight 0 are included (fixed size, no allocation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corners {
    /// Flat model index and weight of each corner.
    pub entries: [(usize, f64); 8],
}

impl SpeedGrid {
    /// The axes as an array `[v_x, v_y, v_θ]`.
    pub fn axes(&self) -> [&[f64]; 3] {
        [&self.v_x, &self.v_y, &self.v_theta]
    }

    /// Number of support models.
    pub fn len(&self) -> usize {
        self.v_x.len() * self.v_y.len() * self.v_theta.len()
    }

    /// True if some axis is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks that every axis is non-empty, finite and strictly increasing.
    ///
    /// # Errors
    /// [`AttitudeError::Grid`] naming the axis.
    pub fn validate(&self) -> Result<(), AttitudeError> {
        for (name, axis) in ["v_x", "v_y", "v_theta"].iter().zip(self.axes()) {
            if axis.is_empty() {
                return Err(AttitudeError::Grid {
                    axis: (*name).into(),
                    reason: "needs at least one support speed".into(),
                });
            }
            if axis.iter().any(|v| !v.is_finite()) {
                return Err(AttitudeError::Grid {
                    axis: (*name).into(),
                    reason: format!("has a non-finite value: {axis:?}"),
                });
            }
            if axis.windows(2).any(|w| w[1] <= w[0]) {
                return Err(AttitudeError::Grid {
                    axis: (*name).into(),
                    reason: format!("must be strictly increasing: {axis:?}"),
                });
            }
        }
        Ok(())
    }

    /// Flat index of the model at per-axis indices `[i_x, i_y, i_θ]`.
    pub fn index(&self, i: [usize; 3]) -> usize {
        (i[0] * self.v_y.len() + i[1]) * self.v_theta.len() + i[2]
    }

    /// Per-axis indices of flat model `index`.
    pub fn unflatten(&self, index: usize) -> [usize; 3] {
        let nt = self.v_theta.len().max(1);
        let ny = self.v_y.len().max(1);
        [index / (ny * nt), (index / nt) % ny, index % nt]
    }

    /// The support speed `[v_x, v_y, v_θ]` of flat model `index`.
    pub fn speed(&self, index: usize) -> [f64; 3] {
        let i = self.unflatten(index);
        [self.v_x[i[0]], self.v_y[i[1]], self.v_theta[i[2]]]
    }

    /// Tri-linear weights of the support models around `v` (normalised speed; a NaN
    /// component counts as 0, ±∞ as the end of the axis). Per axis, between neighbours
    /// `v_j ≤ v ≤ v_k`: weight `1 − |v − v_j| / (v_k − v_j)` for `v_j`, the rest for
    /// `v_k`; outside the axis' range the nearest support speed gets all the weight
    /// (clamp). The grid must be valid.
    pub fn corners(&self, v: [f64; 3]) -> Corners {
        let per_axis = [
            axis_weights(&self.v_x, v[0]),
            axis_weights(&self.v_y, v[1]),
            axis_weights(&self.v_theta, v[2]),
        ];
        let mut entries = [(0, 0.0); 8];
        for (n, e) in entries.iter_mut().enumerate() {
            let (bx, by, bt) = (n & 1, (n >> 1) & 1, (n >> 2) & 1);
            let (ix, wx) = per_axis[0][bx];
            let (iy, wy) = per_axis[1][by];
            let (it, wt) = per_axis[2][bt];
            *e = (self.index([ix, iy, it]), wx * wy * wt);
        }
        Corners { entries }
    }
}

/// The two neighbours on one axis and their weights.
fn axis_weights(axis: &[f64], v: f64) -> [(usize, f64); 2] {
    let v = if v.is_nan() { 0.0 } else { v };
    let n = axis.len();
    if n <= 1 || v <= axis[0] {
        return [(0, 1.0), (0, 0.0)];
    }
    if v >= axis[n - 1] {
        return [(n - 1, 1.0), (n - 1, 0.0)];
    }
    // First k with axis[k] > v; then axis[k-1] ≤ v < axis[k].
    let k = axis.partition_point(|&a| a <= v).clamp(1, n - 1);
    let (lo, hi) = (axis[k - 1], axis[k]);
    let w_hi = (v - lo) / (hi - lo);
    [(k - 1, 1.0 - w_hi), (k, w_hi)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weight_of(c: &Corners, index: usize) -> f64 {
        c.entries.iter().filter(|e| e.0 == index).map(|e| e.1).sum()
    }

    #[test]
    fn default_grid_has_sixty_models_in_our_axis_order() {
        let g = SpeedGrid::default();
        assert_eq!(g.len(), 60);
        g.validate().expect("valid");
        assert_eq!(g.speed(g.index([3, 1, 2])), [0.5, 0.0, 0.0]);
        for i in 0..g.len() {
            assert_eq!(g.index(g.unflatten(i)), i);
        }
    }

    #[test]
    fn weights_sum_to_one_and_are_exact_at_support_speeds() {
        let g = SpeedGrid::default();
        for i in 0..g.len() {
            let c = g.corners(g.speed(i));
            assert!((weight_of(&c, i) - 1.0).abs() < 1e-12);
        }
        let c = g.corners([0.1, -0.1, 0.7]);
        let total: f64 = c.entries.iter().map(|e| e.1).sum();
        assert!((total - 1.0).abs() < 1e-12);
        // v_x = 0.1 lies 0.4 of the way from 0 to 0.25.
        let w = weight_of(&c, g.index([1, 0, 3])) + weight_of(&c, g.index([1, 1, 3]));
        let w2 = weight_of(&c, g.index([1, 0, 4])) + weight_of(&c, g.index([1, 1, 4]));
        assert!(((w + w2) - 0.6).abs() < 1e-12, "{w} {w2}");
    }

    #[test]
    fn outside_the_grid_the_nearest_value_is_used() {
        let g = SpeedGrid::default();
        let c = g.corners([0.9, -1.0, 2.0]);
        assert!((weight_of(&c, g.index([3, 0, 4])) - 1.0).abs() < 1e-12);
        let c = g.corners([f64::NAN, f64::INFINITY, -0.25]);
        // NaN → 0; +inf → the top; -0.25 halfway between -0.5 and 0.
        assert!((weight_of(&c, g.index([1, 2, 1])) - 0.5).abs() < 1e-12);
        assert!((weight_of(&c, g.index([1, 2, 2])) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn invalid_grids_are_refused_naming_the_axis() {
        let mut g = SpeedGrid {
            v_y: vec![0.0, 0.0],
            ..SpeedGrid::default()
        };
        let e = g.validate().expect_err("must fail").to_string();
        assert!(e.contains("v_y") && e.contains("increasing"), "{e}");
        g.v_y = vec![];
        assert!(g.validate().is_err());
    }
}
