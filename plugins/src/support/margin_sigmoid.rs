//! The instability sigmoid applied to a stability *margin* (a signed distance to the
//! border of the support polygon, positive inside), for the ZMP indicator and the
//! capture-point check.
//!
//! Eqn 11b maps a deviation that *grows* with instability, `τ' = 1 / (1 + exp(−(|δ| − a)
//! / b))`. A margin *shrinks* with instability, so the deviation is the lack of
//! margin, `−d`, and the threshold is `−d₀`:
//!
//! ```text
//! τ' = 1 / (1 + exp(−(−d − (−d₀)) / b)) = 1 / (1 + exp((d − d₀) / b))
//! ```
//!
//! `τ' = ½` at `d = d₀` (the `threshold`, m, which may be negative: outside the
//! polygon), rising towards 1 as `d` falls below it, with slope `b` (m). No absolute
//! value: a point deep inside the polygon is stable, one far outside is not.

/// `τ' = 1 / (1 + exp((d − threshold) / slope))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarginSigmoid {
    /// Margin at which τ' = ½, m.
    pub threshold: f64,
    /// Slope, m (> 0): τ' goes from 0.27 to 0.73 over `2·slope` around the threshold.
    pub slope: f64,
}

impl MarginSigmoid {
    /// τ' of margin `d` (m). `d = −∞` gives 1, `+∞` gives 0, NaN gives NaN.
    pub fn eval(&self, d: f64) -> f64 {
        let x = (d - self.threshold) / self.slope;
        if x.is_nan() {
            return f64::NAN;
        }
        1.0 / (1.0 + x.exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_with_the_margin() {
        let s = MarginSigmoid {
            threshold: 0.01,
            slope: 0.005,
        };
        assert!((s.eval(0.01) - 0.5).abs() < 1e-12);
        assert!(s.eval(0.05) < 0.001);
        assert!(s.eval(-0.03) > 0.999);
        assert!(s.eval(0.0) > s.eval(0.02));
        assert_eq!(s.eval(f64::NEG_INFINITY), 1.0);
        assert_eq!(s.eval(f64::INFINITY), 0.0);
        assert!(s.eval(f64::NAN).is_nan());
        // Same shape as eqn 11b with δ = −d, a = −threshold.
        let b: f64 = 0.005;
        for d in [-0.02f64, 0.0, 0.013] {
            let eqn11b = 1.0 / (1.0 + (-((-d) - (-0.01)) / b).exp());
            assert!((s.eval(d) - eqn11b).abs() < 1e-12);
        }
    }
}
