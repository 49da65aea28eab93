//! Real Fourier series over the gait phase Θ ∈ [-π, π): fitting from uniformly spaced
//! phase bins and cheap evaluation with a sin/cos recurrence.
//!
//! A series of order `M` has `2M + 1` coefficients laid out as
//! `[a_0, a_1, b_1, a_2, b_2, …, a_M, b_M]` and stands for
//!
//! ```text
//! f(Θ) = a_0 + Σ_{k=1..M} ( a_k cos kΘ + b_k sin kΘ )
//! ```
//!
//! The paper's "coefficients (c_0, …, c_M)" are the complex form of the same thing:
//! `c_0 = a_0`, `c_k = (a_k − i b_k)/2`.

use std::f64::consts::{PI, TAU};

/// Number of coefficients of a series of order `order`: `2·order + 1`.
pub const fn coefficient_count(order: usize) -> usize {
    2 * order + 1
}

/// Order of a series with `len` coefficients (`len` must be odd).
pub const fn order_of(len: usize) -> usize {
    len.saturating_sub(1) / 2
}

/// Phase of the centre of bin `j` of `bins` uniform bins over [-π, π), rad:
/// `-π + (j + ½)·2π/bins`.
pub fn bin_centre(j: usize, bins: usize) -> f64 {
    -PI + (j as f64 + 0.5) * TAU / bins as f64
}

/// Least-squares fit (for `order < bins / 2` an exact discrete Fourier projection) of
/// a series of order `order` to `values[j]` sampled at the bin centres
/// [`bin_centre`]`(j, values.len())`. Writes `2·order + 1` coefficients into `out`.
///
/// Requires `values.len() > 2·order` (checked by the callers' configs); if it is not,
/// the harmonics at and above the Nyquist limit are set to zero.
pub fn fit_into(values: &[f64], order: usize, out: &mut [f64]) {
    let n = values.len();
    debug_assert_eq!(out.len(), coefficient_count(order));
    out.iter_mut().for_each(|c| *c = 0.0);
    if n == 0 {
        return;
    }
    let inv = 1.0 / n as f64;
    out[0] = values.iter().sum::<f64>() * inv;
    // Harmonics of each bin centre by recurrence over k, bin by bin.
    for (j, &v) in values.iter().enumerate() {
        let theta = bin_centre(j, n);
        let (s1, c1) = theta.sin_cos();
        let (mut s, mut c) = (s1, c1);
        for k in 1..=order {
            if 2 * k >= n {
                break;
            }
            out[2 * k - 1] += 2.0 * inv * v * c;
            out[2 * k] += 2.0 * inv * v * s;
            let c_next = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = c_next;
        }
    }
}

/// Fits a series of order `order` to bin values (see [`fit_into`]).
pub fn fit(values: &[f64], order: usize) -> Vec<f64> {
    let mut out = vec![0.0; coefficient_count(order)];
    fit_into(values, order, &mut out);
    out
}

/// `cos Θ` and `sin Θ` of one phase, from which [`eval_with`] builds the harmonics
/// by recurrence. Compute once per tick, use for every series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// cos Θ.
    pub cos: f64,
    /// sin Θ.
    pub sin: f64,
}

impl Phase {
    /// The phase Θ, rad (any real; periodic).
    pub fn new(theta: f64) -> Self {
        let (sin, cos) = theta.sin_cos();
        Self { cos, sin }
    }
}

/// Value of the series `coeffs` at `phase` (one `sin_cos` shared by all series, then
/// two multiplications and two additions per harmonic). No allocation.
pub fn eval_with(coeffs: &[f64], phase: Phase) -> f64 {
    let Some((&a0, rest)) = coeffs.split_first() else {
        return 0.0;
    };
    let (c1, s1) = (phase.cos, phase.sin);
    let (mut c, mut s) = (c1, s1);
    let mut acc = a0;
    for ab in rest.chunks_exact(2) {
        acc += ab[0] * c + ab[1] * s;
        let c_next = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = c_next;
    }
    acc
}

/// Value of the series `coeffs` at phase `theta`, rad.
pub fn eval(coeffs: &[f64], theta: f64) -> f64 {
    eval_with(coeffs, Phase::new(theta))
}

/// Coefficients of `Θ ↦ sign · f(Θ + π)` from those of `f`, in place: harmonic `k` is
/// multiplied by `sign · (−1)^k`. This is the symmetric-case mirror of eqns (5)–(6)
/// applied to a whole series (`sign = −1` lateral, `+1` sagittal).
pub fn shift_by_pi(coeffs: &mut [f64], sign: f64) {
    if let Some(a0) = coeffs.first_mut() {
        *a0 *= sign;
    }
    for k in 1..=order_of(coeffs.len()) {
        let f = if k % 2 == 0 { sign } else { -sign };
        coeffs[2 * k - 1] *= f;
        coeffs[2 * k] *= f;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(coeffs: &[f64], bins: usize) -> Vec<f64> {
        (0..bins)
            .map(|j| eval(coeffs, bin_centre(j, bins)))
            .collect()
    }

    #[test]
    fn known_coefficients_are_recovered() {
        let c = [0.3, 1.0, -0.5, 0.25, 0.125, 0.0, -0.07, 0.02, 0.01];
        let got = fit(&sample(&c, 64), 4);
        for (g, w) in got.iter().zip(c) {
            assert!((g - w).abs() < 1e-12, "{got:?} vs {c:?}");
        }
    }

    #[test]
    fn higher_harmonics_are_dropped_not_aliased() {
        // Order-2 fit of a signal with a 5th harmonic: the low coefficients stay.
        let c = [0.1, 0.4, 0.2, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.9, -0.8];
        let got = fit(&sample(&c, 32), 2);
        for (g, w) in got.iter().zip(&c[..5]) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
    }

    #[test]
    fn recurrence_matches_direct_evaluation() {
        let c = [
            0.2, -1.0, 0.3, 0.5, 0.7, -0.2, 0.1, 0.05, -0.4, 0.3, 0.2, 0.1, 0.01, 0.02, 0.03,
        ];
        for i in 0..100 {
            let th = -PI + i as f64 * 0.0628;
            let mut direct = c[0];
            for k in 1..=7 {
                direct += c[2 * k - 1] * (k as f64 * th).cos() + c[2 * k] * (k as f64 * th).sin();
            }
            assert!((eval(&c, th) - direct).abs() < 1e-12);
        }
    }

    #[test]
    fn shift_by_pi_mirrors_the_series() {
        let c = [0.2, -1.0, 0.3, 0.5, 0.7, -0.2, 0.1];
        for sign in [-1.0, 1.0] {
            let mut m = c;
            shift_by_pi(&mut m, sign);
            for i in 0..50 {
                let th = -3.0 + 0.12 * i as f64;
                let want = sign * eval(&c, th + PI);
                assert!((eval(&m, th) - want).abs() < 1e-12);
            }
        }
    }
}
