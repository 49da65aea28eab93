//! Symmetry elimination (docs/method.md §3.2, eqns 5–10): which of the two mirror cases
//! s1, s2 a gait period is in, and mapping a period to case s1.
//!
//! Mirror of a period resampled on `n` (even) uniform phase bins, per plane:
//! lateral `s1(Θ) = −s2(Θ + π)` (eqn 5), sagittal `s1(Θ) = s2(Θ + π)` (eqn 6); a shift
//! by π is a shift by `n/2` bins. The mirror is its own inverse.

use serde::{Deserialize, Serialize};

use crate::attitude_model::{Plane, SENSOR_COUNT};

/// What of a period the case decision (eqn 7) compares with the model mean.
///
/// The lateral mirror flips the roll's sign, so the roll's mean over the period weighs
/// in the decision as much as its course over the phase. That mean is also where the
/// attitude estimate's slow error sits (an accelerometer bias, the fusion's wander of
/// some tenths of a degree): where the two cases' roll means differ by no more than
/// that, the error decides the case, and a period judged in the wrong case deviates by
/// its whole mirror difference (the OP3 walking backward and turning, 4% of the ticks
/// false alarms, results/op3/case_compare/). `TiltShapes` gives up the tilts' means as
/// evidence and decides by their course over the phase and by the rates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CaseCompare {
    /// Every bin as it is (the paper's eqn 7).
    #[default]
    Everything,
    /// The tilts (roll, pitch) each less its mean over the period, in the data and in
    /// the model mean alike; the rates as they are.
    TiltShapes,
}

impl CaseCompare {
    /// The part of sensor `i`'s bins that is not compared: their mean for a tilt under
    /// `TiltShapes`, else 0.
    fn offset(self, i: usize, bins: &[f64]) -> f64 {
        match self {
            // The tilts are the even sensors (roll 0, pitch 2).
            Self::TiltShapes if i.is_multiple_of(2) && !bins.is_empty() => {
                bins.iter().sum::<f64>() / bins.len() as f64
            }
            _ => 0.0,
        }
    }
}

/// Writes the mirror of one sensor's bins into `out`: `out[j] = sign · s[(j + n/2) mod
/// n]` with the plane's sign (−1 lateral, +1 sagittal).
pub fn mirror_into(bins: &[f64], plane: Plane, out: &mut [f64]) {
    let n = bins.len();
    let sign = plane.mirror_sign();
    for (j, o) in out.iter_mut().enumerate().take(n) {
        *o = sign * bins[(j + n / 2) % n];
    }
}

/// Mirrors every sensor's bins in place (sensors 0, 1 lateral; 2, 3 sagittal).
/// `scratch` must have the bins' length.
pub fn mirror_all(bins: &mut [Vec<f64>; SENSOR_COUNT], scratch: &mut [f64]) {
    for (i, b) in bins.iter_mut().enumerate() {
        let n = b.len();
        mirror_into(b, Plane::of_sensor(i), scratch);
        b.copy_from_slice(&scratch[..n]);
    }
}

/// Mean square difference of two bin vectors (over the shorter length).
pub(crate) fn mse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / n as f64
}

/// Mean square error between the mirror of `data` and `mean`, without storing it.
pub(crate) fn mse_mirrored(data: &[f64], plane: Plane, mean: &[f64]) -> f64 {
    mse_mirrored_less(data, 0.0, plane, mean, 0.0)
}

/// Mean square difference of `a − ca` and `b − cb` (over the shorter length).
fn mse_less(a: &[f64], ca: f64, b: &[f64], cb: f64) -> f64 {
    let n = a.len().min(b.len()).max(1);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - ca - (y - cb)).powi(2))
        .sum::<f64>()
        / n as f64
}

/// Mean square error between the mirror of `data − cd` and `mean − cm`.
fn mse_mirrored_less(data: &[f64], cd: f64, plane: Plane, mean: &[f64], cm: f64) -> f64 {
    let n = data.len();
    let sign = plane.mirror_sign();
    let mut acc = 0.0;
    for (j, m) in mean.iter().enumerate().take(n) {
        let d = sign * (data[(j + n / 2) % n] - cd) - (m - cm);
        acc += d * d;
    }
    acc / n.max(1) as f64
}

/// The evidence of one period for case s2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseEvidence {
    /// `P_x,s2 = 1 − P_x,s1` per sensor, eqn (7).
    pub sensor_p_s2: [f64; SENSOR_COUNT],
    /// `P_l,s2` and `P_s,s2`, eqn (8).
    pub plane_p_s2: [f64; 2],
    /// `P_s2` of the period, eqn (9); `None` if no sensor carried any certainty
    /// (all certainty weights 0, e.g. a perfectly symmetric gait).
    pub p_s2: Option<f64>,
}

/// Probability that a period (`data`, the bins as observed) is in case s2 of the
/// model mean `mean` (bins, in case s1), eqns (7)–(9):
///
/// ```text
/// P_x,s1 = 1 − mse(s, μ) / (mse(s, μ) + mse(mirror(s), μ))            (7)
/// P_p,s2 = Σ_{x∈p} r_x P_x,s2 / Σ_{x∈p} r_x,   r_x = |0.5 − P_x|        (8)
/// P_s2   = (r_l P_l,s2 + r_s P_s,s2) / (r_l + r_s), r_p = |0.5 − P_p,s2| (9)
/// ```
///
/// A sensor whose two errors are both negligible (their sum below 10⁻⁹ of the mean
/// square of the model mean, or 0) gives ½ (no certainty): its data cannot tell the
/// cases apart. A zero total certainty in a plane gives ½ for that plane.
pub fn case_evidence(
    data: &[Vec<f64>; SENSOR_COUNT],
    mean: &[Vec<f64>; SENSOR_COUNT],
) -> CaseEvidence {
    case_evidence_with(data, mean, CaseCompare::Everything)
}

/// [`case_evidence`] comparing what `compare` says: with
/// [`CaseCompare::TiltShapes`] each tilt's data and model mean less their own means
/// over the period (the negligible-error scale is then the mean square of the model
/// mean less its mean).
pub fn case_evidence_with(
    data: &[Vec<f64>; SENSOR_COUNT],
    mean: &[Vec<f64>; SENSOR_COUNT],
    compare: CaseCompare,
) -> CaseEvidence {
    let mut sensor_p_s2 = [0.5; SENSOR_COUNT];
    for i in 0..SENSOR_COUNT {
        let plane = Plane::of_sensor(i);
        let (cd, cm) = (compare.offset(i, &data[i]), compare.offset(i, &mean[i]));
        let e1 = mse_less(&data[i], cd, &mean[i], cm);
        let e2 = mse_mirrored_less(&data[i], cd, plane, &mean[i], cm);
        let total = e1 + e2;
        let scale =
            mean[i].iter().map(|m| (m - cm).powi(2)).sum::<f64>() / mean[i].len().max(1) as f64;
        if total > 1e-9 * scale && total > 0.0 && total.is_finite() {
            // P_s1 = 1 − e1/total, so P_s2 = e1/total.
            sensor_p_s2[i] = e1 / total;
        }
    }
    let weighted = |ps: &[f64]| {
        let (mut num, mut den) = (0.0, 0.0);
        for &p in ps {
            let r = (0.5 - p).abs();
            num += r * p;
            den += r;
        }
        if den > 0.0 { num / den } else { 0.5 }
    };
    let plane_p_s2 = [weighted(&sensor_p_s2[0..2]), weighted(&sensor_p_s2[2..4])];
    let r: [f64; 2] = plane_p_s2.map(|p| (0.5 - p).abs());
    let den = r[0] + r[1];
    let p_s2 = (den > 0.0).then(|| (r[0] * plane_p_s2[0] + r[1] * plane_p_s2[1]) / den);
    CaseEvidence {
        sensor_p_s2,
        plane_p_s2,
        p_s2,
    }
}

/// The recursive filter of eqn (10), `P̄_k = γ P̄_{k−1} + (1 − γ) P_s2,k`, and the case
/// decision `P̄ > ½ ⇒ s2`. Starts in case s1 (`P̄ = 0`). A period without evidence
/// leaves `P̄` unchanged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetryFilter {
    gamma: f64,
    p_bar: f64,
}

impl SymmetryFilter {
    /// A filter with constant `gamma` ∈ [0, 1) (the paper's 0.25).
    pub fn new(gamma: f64) -> Self {
        Self {
            gamma: gamma.clamp(0.0, 1.0),
            p_bar: 0.0,
        }
    }

    /// Filtered probability of case s2.
    pub fn p_bar(&self) -> f64 {
        self.p_bar
    }

    /// Whether the current case is s2 (mirrored).
    pub fn mirrored(&self) -> bool {
        self.p_bar > 0.5
    }

    /// One finished period with its evidence; returns the new case (true = s2).
    pub fn update(&mut self, p_s2: Option<f64>) -> bool {
        if let Some(p) = p_s2.filter(|p| p.is_finite()) {
            self.p_bar = self.gamma * self.p_bar + (1.0 - self.gamma) * p.clamp(0.0, 1.0);
        }
        self.mirrored()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fourier_series::bin_centre;

    /// An asymmetric gait in case s1: the roll swings right faster than left.
    fn asym(n: usize) -> [Vec<f64>; SENSOR_COUNT] {
        std::array::from_fn(|i| {
            (0..n)
                .map(|j| {
                    let th = bin_centre(j, n);
                    match i {
                        0 => 0.04 * th.sin() + 0.012 * (2.0 * th).sin() + 0.004,
                        1 => 0.4 * th.cos() + 0.25 * (2.0 * th).cos(),
                        2 => 0.01 * (2.0 * th).cos() + 0.004 * th.sin(),
                        _ => -0.2 * (2.0 * th).sin() + 0.05 * th.cos(),
                    }
                })
                .collect()
        })
    }

    #[test]
    fn mirror_is_an_involution_matching_eqns_5_and_6() {
        let n = 32;
        let s = asym(n);
        let mut m = s.clone();
        let mut scratch = vec![0.0; n];
        mirror_all(&mut m, &mut scratch);
        for j in 0..n {
            assert!((m[0][j] + s[0][(j + 16) % n]).abs() < 1e-15);
            assert!((m[2][j] - s[2][(j + 16) % n]).abs() < 1e-15);
        }
        mirror_all(&mut m, &mut scratch);
        assert_eq!(m, s);
    }

    #[test]
    fn mirrored_period_is_classified_as_the_other_case_and_mapped_back() {
        let n = 64;
        let model = asym(n);
        // A period in case s1 with a little noise-like perturbation.
        let mut p1 = model.clone();
        for (i, b) in p1.iter_mut().enumerate() {
            for (j, x) in b.iter_mut().enumerate() {
                *x += 0.002 * ((j * 7 + i * 3) as f64).sin();
            }
        }
        let e1 = case_evidence(&p1, &model);
        assert!(e1.p_s2.expect("evidence") < 0.2, "{e1:?}");
        // The same period in case s2.
        let mut p2 = p1.clone();
        let mut scratch = vec![0.0; n];
        mirror_all(&mut p2, &mut scratch);
        let e2 = case_evidence(&p2, &model);
        assert!(e2.p_s2.expect("evidence") > 0.8, "{e2:?}");
        // The filter switches to s2 after one such period (γ = 0.25) and mapping it
        // back restores the s1 data.
        let mut f = SymmetryFilter::new(0.25);
        assert!(!f.update(e1.p_s2));
        assert!(f.update(e2.p_s2));
        mirror_all(&mut p2, &mut scratch);
        for i in 0..SENSOR_COUNT {
            for j in 0..n {
                assert!((p2[i][j] - p1[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn a_roll_offset_decides_the_paper_s_case_but_not_the_tilt_shapes() {
        let n = 64;
        // The asymmetric gait, but its roll tells the cases apart mostly by its mean
        // (0.004 rad) and only a little by its course (the 0.002 sin 2Θ).
        let mut model = asym(n);
        for (j, x) in model[0].iter_mut().enumerate() {
            let th = bin_centre(j, n);
            *x = 0.04 * th.sin() + 0.002 * (2.0 * th).sin() + 0.004;
        }
        // A period in case s2 whose roll reads 0.006 rad high: a slow attitude error
        // larger than the model's roll mean.
        let mut p = model.clone();
        let mut scratch = vec![0.0; n];
        mirror_all(&mut p, &mut scratch);
        let exact = p.clone();
        p[0].iter_mut().for_each(|x| *x += 0.006);
        let paper = case_evidence(&p, &model);
        let shapes = case_evidence_with(&p, &model, CaseCompare::TiltShapes);
        assert!(paper.sensor_p_s2[0] < 0.5, "{paper:?}");
        assert!(shapes.sensor_p_s2[0] > 0.99, "{shapes:?}");
        assert!(shapes.p_s2.expect("evidence") > 0.9, "{shapes:?}");
        // The rates are compared as they are either way.
        assert_eq!(paper.sensor_p_s2[1], shapes.sensor_p_s2[1]);
        assert_eq!(paper.sensor_p_s2[3], shapes.sensor_p_s2[3]);
        // Without the offset both read case s2.
        for e in [
            case_evidence(&exact, &model),
            case_evidence_with(&exact, &model, CaseCompare::TiltShapes),
        ] {
            assert!(e.p_s2.expect("evidence") > 0.8, "{e:?}");
        }
    }

    #[test]
    fn symmetric_data_gives_no_evidence_and_keeps_the_case() {
        let n = 16;
        let sym: [Vec<f64>; SENSOR_COUNT] = std::array::from_fn(|i| {
            (0..n)
                .map(|j| {
                    let th = bin_centre(j, n);
                    if i < 2 { th.sin() } else { (2.0 * th).cos() }
                })
                .collect()
        });
        let e = case_evidence(&sym, &sym);
        assert_eq!(e.p_s2, None);
        let mut f = SymmetryFilter::new(0.25);
        f.update(Some(0.9));
        let before = f.p_bar();
        f.update(e.p_s2);
        assert_eq!(f.p_bar(), before);
        f.update(Some(f64::NAN));
        assert_eq!(f.p_bar(), before);
    }
}
