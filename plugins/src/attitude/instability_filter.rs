//! The instability sigmoid (eqn 11b) and the recursive filter with two time constants
//! (eqn 13), shared by every indicator that maps a deviation to τ ∈ [0, 1] the paper's
//! way (the attitude indicator; the ZMP indicator of docs/method.md §5 may reuse them).
//!
//! The filter constants ζ and γ are per-tick factors of the paper's 12 ms control tick
//! (docs/method.md §0). [`FilterRates::at_dt`] converts them to another control period so
//! that both time constants stay the same:
//!
//! ```text
//! 1 − ζ' = (1 − ζ)^(dt / dt_ref),     γ' = γ^(dt / dt_ref)
//! ```
//!
//! i.e. the rise time constant `−dt_ref / ln(1 − ζ)` (73.8 ms for ζ = 0.15) and the
//! decay time constant `−dt_ref / ln γ` (127 ms for γ = 0.91) are kept. The condition
//! `γ > 1 − ζ` (rise faster than fall) survives the conversion.

/// Sigmoid of a deviation: `τ' = 1 / (1 + exp(−(|δ| − a) / b))` (eqn 11b, the reading
/// of docs/method.md §3.3). `τ' = ½` at `|δ| = a`; `τ'(0) = 1/(1 + e^{a/b})` (0.105 for the
/// paper's a = 3, b = 1.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sigmoid {
    /// Threshold a (deviation at which τ' = ½), in units of σ.
    pub a: f64,
    /// Slope b, in units of σ (> 0).
    pub b: f64,
}

impl Sigmoid {
    /// τ' of deviation `delta` (its absolute value is used). NaN gives NaN; ±∞ gives 1.
    pub fn eval(&self, delta: f64) -> f64 {
        let x = (delta.abs() - self.a) / self.b;
        if x.is_nan() {
            return f64::NAN;
        }
        1.0 / (1.0 + (-x).exp())
    }
}

/// ζ and γ as given for a reference control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterRates {
    /// Rise gain ζ per reference tick, in (0, 1].
    pub zeta: f64,
    /// Decay factor γ per reference tick, in (0, 1), with γ > 1 − ζ.
    pub gamma: f64,
    /// The control period ζ and γ were given for, s (the paper's 0.012).
    pub reference_dt: f64,
}

impl FilterRates {
    /// The paper's ζ = 0.15, γ = 0.91 at 12 ms.
    pub const PAPER: Self = Self {
        zeta: 0.15,
        gamma: 0.91,
        reference_dt: 0.012,
    };

    /// `(ζ', γ')` for control period `dt` (s), keeping both time constants.
    pub fn at_dt(&self, dt: f64) -> (f64, f64) {
        let r = dt / self.reference_dt;
        let zeta = 1.0 - (1.0 - self.zeta).powf(r);
        let gamma = self.gamma.powf(r);
        (zeta, gamma)
    }

    /// Time constant of the rise, s: `−dt_ref / ln(1 − ζ)` (0 for ζ = 1).
    pub fn rise_time_constant(&self) -> f64 {
        if self.zeta >= 1.0 {
            0.0
        } else {
            -self.reference_dt / (1.0 - self.zeta).ln()
        }
    }

    /// Time constant of the decay, s: `−dt_ref / ln γ`.
    pub fn decay_time_constant(&self) -> f64 {
        -self.reference_dt / self.gamma.ln()
    }
}

/// `τ_t = max(ζ τ'_t + (1 − ζ) τ_{t−1}, γ τ_{t−1})` (eqn 13), with per-tick ζ and γ
/// already converted to the control period. τ stays in [0, 1]: τ' is clamped to
/// [0, 1], and a NaN τ' (no evidence this tick) lets τ decay by γ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecursiveFilter {
    zeta: f64,
    gamma: f64,
    tau: f64,
}

impl RecursiveFilter {
    /// A filter at τ = 0 with per-tick `zeta` and `gamma`.
    pub fn new(zeta: f64, gamma: f64) -> Self {
        Self {
            zeta: zeta.clamp(0.0, 1.0),
            gamma: gamma.clamp(0.0, 1.0),
            tau: 0.0,
        }
    }

    /// A filter for control period `dt` from rates given at a reference period.
    pub fn for_dt(rates: FilterRates, dt: f64) -> Self {
        let (z, g) = rates.at_dt(dt);
        Self::new(z, g)
    }

    /// Per-tick ζ.
    pub fn zeta(&self) -> f64 {
        self.zeta
    }

    /// Per-tick γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The current τ.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// Sets τ back to 0.
    pub fn reset(&mut self) {
        self.tau = 0.0;
    }

    /// One tick with instantaneous instability `tau_inst`; returns the new τ.
    pub fn step(&mut self, tau_inst: f64) -> f64 {
        let decayed = self.gamma * self.tau;
        self.tau = if tau_inst.is_nan() {
            decayed
        } else {
            let x = tau_inst.clamp(0.0, 1.0);
            (self.zeta * x + (1.0 - self.zeta) * self.tau).max(decayed)
        };
        self.tau = self.tau.clamp(0.0, 1.0);
        self.tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigmoid_has_the_paper_shape() {
        let s = Sigmoid { a: 3.0, b: 1.4 };
        assert!((s.eval(3.0) - 0.5).abs() < 1e-12);
        assert!((s.eval(-3.0) - 0.5).abs() < 1e-12);
        assert!((s.eval(0.0) - 1.0 / (1.0 + (3.0f64 / 1.4).exp())).abs() < 1e-12);
        assert!(s.eval(10.0) > 0.99);
        assert_eq!(s.eval(f64::INFINITY), 1.0);
        assert!(s.eval(f64::NAN).is_nan());
    }

    #[test]
    fn filter_rises_faster_than_it_falls_and_stays_in_unit_interval() {
        let mut f = RecursiveFilter::new(0.15, 0.91);
        let mut rise = 0;
        while f.step(1.0) < 0.5 {
            rise += 1;
        }
        for _ in 0..1000 {
            f.step(1.0);
        }
        assert!(f.tau() <= 1.0 && f.tau() > 0.999);
        let mut fall = 0;
        while f.step(0.0) > 0.5 {
            fall += 1;
        }
        // Rise to ½: ln 0.5 / ln 0.85 ≈ 4.3 ticks; fall to ½: ln 0.5 / ln 0.91 ≈ 7.3.
        assert_eq!(rise, 4);
        assert_eq!(fall, 7);
        assert!(rise < fall);
        for x in [f64::NAN, -5.0, 7.0, f64::INFINITY, f64::NEG_INFINITY] {
            let t = f.step(x);
            assert!((0.0..=1.0).contains(&t), "{x} → {t}");
        }
    }

    #[test]
    fn conversion_to_another_rate_keeps_the_time_constants() {
        let paper = FilterRates::PAPER;
        for dt in [0.001, 0.005, 0.01, 0.024] {
            let (z, g) = paper.at_dt(dt);
            let conv = FilterRates {
                zeta: z,
                gamma: g,
                reference_dt: dt,
            };
            assert!((conv.rise_time_constant() - paper.rise_time_constant()).abs() < 1e-12);
            assert!((conv.decay_time_constant() - paper.decay_time_constant()).abs() < 1e-12);
            assert!(g > 1.0 - z, "γ > 1 − ζ must survive at dt = {dt}");
            // Same step response in wall time: after 0.12 s of τ' = 1 from 0, τ is
            // 1 − (1 − ζ)^(0.12/dt) at any rate.
            let mut f = RecursiveFilter::new(z, g);
            let n = (0.12 / dt).round() as usize;
            for _ in 0..n {
                f.step(1.0);
            }
            let want = 1.0 - 0.85f64.powf(10.0);
            assert!(
                (f.tau() - want).abs() < 1e-9,
                "dt {dt}: {} vs {want}",
                f.tau()
            );
        }
        assert!((paper.rise_time_constant() - 0.07384).abs() < 1e-4);
        assert!((paper.decay_time_constant() - 0.12728).abs() < 1e-4);
        let (z, g) = paper.at_dt(0.012);
        assert!((z - 0.15).abs() < 1e-15 && (g - 0.91).abs() < 1e-15);
    }
}
