//! The attitude model (docs/method.md §3): per support speed and per sensor of
//! S = {φ_l, φ̇_l, φ_s, φ̇_s}, Fourier series over the gait phase of the mean μ and the
//! standard deviation σ; tri-linear interpolation of the coefficients between support
//! speeds ([`AttitudeModel::interpolate_into`]); cheap per-tick evaluation of the
//! interpolated model ([`SpeedModel::eval`]).
//!
//! Units: tilts in rad, rates in rad/s (the frames and signs of
//! [`upright_core::AttitudeEstimate`]); phase Θ in rad, [-π, π); speeds normalised.

use serde::{Deserialize, Serialize};

use crate::symmetry::CaseCompare;

use crate::fourier_series::{self, Phase, coefficient_count};
use crate::speed_grid::SpeedGrid;

/// Number of attitude sensors in S.
pub const SENSOR_COUNT: usize = 4;

/// Names of the sensors of S, in the order `[φ_l, φ̇_l, φ_s, φ̇_s]` used by every array
/// here (and by [`upright_core::AttitudeEstimate::as_array`]).
pub const SENSOR_NAMES: [&str; SENSOR_COUNT] = ["roll", "roll_rate", "pitch", "pitch_rate"];

/// Highest Fourier order accepted for a series.
pub const MAX_ORDER: usize = 32;

/// The two planes of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// Lateral plane (roll): φ_l, φ̇_l.
    Lateral,
    /// Sagittal plane (pitch): φ_s, φ̇_s.
    Sagittal,
}

impl Plane {
    /// Plane of sensor `i` (0, 1 lateral; 2, 3 sagittal).
    pub fn of_sensor(i: usize) -> Self {
        if i < 2 { Self::Lateral } else { Self::Sagittal }
    }

    /// Sign of the symmetric-case mirror in this plane: eqn (5) lateral
    /// `s1(Θ) ≈ −s2(Θ + π)`, eqn (6) sagittal `s1(Θ) ≈ s2(Θ + π)`.
    pub fn mirror_sign(self) -> f64 {
        match self {
            Self::Lateral => -1.0,
            Self::Sagittal => 1.0,
        }
    }
}

/// One value per sensor of S, with named fields for readable files.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerSensor<T> {
    /// Lateral tilt φ_l.
    pub roll: T,
    /// Lateral tilt rate φ̇_l.
    pub roll_rate: T,
    /// Sagittal tilt φ_s.
    pub pitch: T,
    /// Sagittal tilt rate φ̇_s.
    pub pitch_rate: T,
}

impl<T> PerSensor<T> {
    /// Builds one from a function of the sensor index.
    pub fn from_fn(mut f: impl FnMut(usize) -> T) -> Self {
        Self {
            roll: f(0),
            roll_rate: f(1),
            pitch: f(2),
            pitch_rate: f(3),
        }
    }

    /// The value of sensor `i` (0..4 in the order of [`SENSOR_NAMES`]).
    ///
    /// # Panics
    /// If `i ≥ 4`.
    pub fn get(&self, i: usize) -> &T {
        match i {
            0 => &self.roll,
            1 => &self.roll_rate,
            2 => &self.pitch,
            3 => &self.pitch_rate,
            _ => panic!("sensor index {i} out of range"),
        }
    }

    /// Mutable access to sensor `i`.
    ///
    /// # Panics
    /// If `i ≥ 4`.
    pub fn get_mut(&mut self, i: usize) -> &mut T {
        match i {
            0 => &mut self.roll,
            1 => &mut self.roll_rate,
            2 => &mut self.pitch,
            3 => &mut self.pitch_rate,
            _ => panic!("sensor index {i} out of range"),
        }
    }
}

/// Fourier orders (highest harmonic M) of one sensor's mean and std series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesOrders {
    /// Order of the mean series.
    pub mean: usize,
    /// Order of the standard-deviation series.
    pub std: usize,
}

/// The paper's orders (docs/method.md §3): φ_l (4, 6), φ̇_l (4, 7), φ_s (5, 6), φ̇_s (5, 7).
pub fn paper_orders() -> PerSensor<SeriesOrders> {
    let o = |mean, std| SeriesOrders { mean, std };
    PerSensor {
        roll: o(4, 6),
        roll_rate: o(4, 7),
        pitch: o(5, 6),
        pitch_rate: o(5, 7),
    }
}

/// Fourier coefficients of one sensor at one support speed (layout of
/// [`crate::fourier_series`]): mean μ(Θ) and standard deviation σ(Θ), in the sensor's
/// unit (rad or rad/s).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSeries {
    /// Coefficients of μ(Θ), `2·M_mean + 1` values.
    pub mean: Vec<f64>,
    /// Coefficients of σ(Θ), `2·M_std + 1` values.
    pub std: Vec<f64>,
}

/// How a support model's coefficients came about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelStatus {
    /// Learned from at least the configured minimum weight of data.
    Learned,
    /// Learned, but from less data than the configured minimum: use with care.
    Sparse,
    /// No usable data (weight 0, or too little to estimate a spread): the
    /// coefficients are copied from the nearest support model with data, `from`
    /// being its flat index.
    Filled {
        /// Flat index of the model copied.
        from: usize,
    },
}

/// The model of one support speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportModel {
    /// The support speed `[v_x, v_y, v_θ]`, normalised (must equal the grid's).
    pub speed: [f64; 3],
    /// Total interpolation weight Σp of the gait periods it was learned from (in
    /// "whole periods").
    pub weight: f64,
    /// Number of gait periods that contributed with a non-zero weight.
    pub periods: u64,
    /// Whether the data sufficed.
    pub status: ModelStatus,
    /// The coefficients per sensor.
    pub sensors: PerSensor<SensorSeries>,
}

/// How the model was learned; stored in the file for reproduction and review.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearningMetadata {
    /// Seed of the learning run (sensor noise of a simulated robot), if known.
    pub seed: Option<u64>,
    /// Control ticks observed.
    pub ticks: u64,
    /// Length of the learning sequence, s.
    pub duration_s: f64,
    /// Gait periods that ended during learning.
    pub periods_seen: u64,
    /// Gait periods used (clean and accumulated).
    pub periods_used: u64,
    /// Phase bins each period was resampled to.
    pub bins: usize,
    /// Whether symmetry elimination (eqns 5–10) was applied.
    pub symmetry_elimination: bool,
    /// Filter constant γ of eqn (10).
    pub symmetry_gamma: f64,
    /// Number of periods accumulated as mirrored (case s2 mapped to s1).
    pub mirrored_periods: u64,
    /// Clean periods before a learned one that must have had its speed
    /// (`LearnerConfig::steady`; 0: every clean period learned). Written only when
    /// not 0, like the four fields below when not 0 or false, so that a model learned
    /// without them reads as before.
    #[serde(skip_serializing_if = "is_default")]
    pub steady_periods: usize,
    /// Largest difference of average speed per component for a steady period.
    #[serde(skip_serializing_if = "is_default")]
    pub steady_tolerance: f64,
    /// Clean periods not learned because the speed was not held.
    #[serde(skip_serializing_if = "is_default")]
    pub unsteady_periods: u64,
    /// Whether the support models were put into one mirror case after learning
    /// (`upright_plugins::case_alignment`).
    #[serde(skip_serializing_if = "is_default")]
    pub cases_aligned: bool,
    /// Support models mirrored by that alignment.
    #[serde(skip_serializing_if = "is_default")]
    pub realigned_models: u64,
    /// What the case decision compared (`LearnerConfig::case_compare`). Not only a
    /// record: the detector decides a period's case the same way, so that a period
    /// reads as the case it was learned in. Written only when not the paper's.
    #[serde(skip_serializing_if = "is_default")]
    pub case_compare: CaseCompare,
    /// Minimum weight below which a support model is marked sparse.
    pub min_weight: f64,
    /// Free text (e.g. the command that produced the file).
    pub note: String,
}

/// Whether `v` is its type's default (serde: leave such optional fields out).
fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// A complete attitude model of one robot.
#[derive(Clone, Debug, PartialEq)]
pub struct AttitudeModel {
    /// The robot's [`upright_core::RobotInfo::model_key`] it was learned on.
    pub model_key: String,
    /// Support speeds.
    pub grid: SpeedGrid,
    /// Fourier orders per sensor.
    pub orders: PerSensor<SeriesOrders>,
    /// How it was learned.
    pub learning: LearningMetadata,
    /// One model per support speed, in the grid's flat order.
    pub models: Vec<SupportModel>,
}

impl AttitudeModel {
    /// Checks internal consistency: the grid, one model per support speed with the
    /// grid's speed, coefficient counts matching the orders, finite values.
    ///
    /// # Errors
    /// A message naming the model index, sensor and series.
    pub fn check(&self) -> Result<(), String> {
        self.grid.validate().map_err(|e| e.to_string())?;
        for (i, name) in SENSOR_NAMES.iter().enumerate() {
            let o = self.orders.get(i);
            if o.mean > MAX_ORDER || o.std > MAX_ORDER {
                return Err(format!(
                    "orders of `{name}` ({}, {}) exceed the maximum {MAX_ORDER}",
                    o.mean, o.std
                ));
            }
        }
        if self.models.len() != self.grid.len() {
            return Err(format!(
                "{} support models for a grid of {} speeds",
                self.models.len(),
                self.grid.len()
            ));
        }
        for (j, m) in self.models.iter().enumerate() {
            let want = self.grid.speed(j);
            if m.speed.iter().zip(want).any(|(a, b)| (a - b).abs() > 1e-9) {
                return Err(format!(
                    "models[{j}] has speed {:?} but the grid's speed at that index is {want:?}",
                    m.speed
                ));
            }
            if !m.weight.is_finite() || m.weight < 0.0 {
                return Err(format!("models[{j}].weight = {} is not ≥ 0", m.weight));
            }
            for (i, name) in SENSOR_NAMES.iter().enumerate() {
                let s = m.sensors.get(i);
                let o = self.orders.get(i);
                for (what, c, order) in [("mean", &s.mean, o.mean), ("std", &s.std, o.std)] {
                    if c.len() != coefficient_count(order) {
                        return Err(format!(
                            "models[{j}].sensors.{name}.{what} has {} coefficients, order {order} needs {}",
                            c.len(),
                            coefficient_count(order)
                        ));
                    }
                    if let Some(x) = c.iter().find(|x| !x.is_finite()) {
                        return Err(format!(
                            "models[{j}].sensors.{name}.{what} has a non-finite coefficient {x}"
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// A zeroed [`SpeedModel`] with buffers sized for this model's orders.
    pub fn speed_model(&self) -> SpeedModel {
        SpeedModel::zeros(&self.orders)
    }

    /// Writes into `out` the model for gait speed `v` (normalised `[v_x, v_y, v_θ]`):
    /// the tri-linear interpolation of the coefficients of the 8 surrounding support
    /// models, the nearest grid value on an axis outside the grid. `out` must come
    /// from [`AttitudeModel::speed_model`]. No allocation.
    pub fn interpolate_into(&self, v: [f64; 3], out: &mut SpeedModel) {
        out.speed = v;
        for buf in out.mean.iter_mut().chain(out.std.iter_mut()) {
            buf.iter_mut().for_each(|c| *c = 0.0);
        }
        for &(j, w) in &self.grid.corners(v).entries {
            if w == 0.0 {
                continue;
            }
            let Some(m) = self.models.get(j) else {
                continue;
            };
            for i in 0..SENSOR_COUNT {
                let s = m.sensors.get(i);
                for (acc, c) in out.mean[i].iter_mut().zip(&s.mean) {
                    *acc += w * c;
                }
                for (acc, c) in out.std[i].iter_mut().zip(&s.std) {
                    *acc += w * c;
                }
            }
        }
    }

    /// The model for gait speed `v` (allocates; see [`AttitudeModel::interpolate_into`]).
    pub fn at_speed(&self, v: [f64; 3]) -> SpeedModel {
        let mut m = self.speed_model();
        self.interpolate_into(v, &mut m);
        m
    }
}

/// Mean and standard deviation of one sensor at one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanStd {
    /// Model mean μ, sensor unit.
    pub mean: f64,
    /// Model standard deviation σ, sensor unit (not floored here; may be ≤ 0 where
    /// the Fourier series undershoots).
    pub std: f64,
}

/// The model at one gait speed: interpolated coefficients, evaluated every tick.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedModel {
    /// Speed the coefficients were interpolated for, normalised.
    pub speed: [f64; 3],
    /// Mean coefficients per sensor.
    pub mean: [Vec<f64>; SENSOR_COUNT],
    /// Std coefficients per sensor.
    pub std: [Vec<f64>; SENSOR_COUNT],
}

impl SpeedModel {
    /// Zero coefficients sized for `orders`.
    pub fn zeros(orders: &PerSensor<SeriesOrders>) -> Self {
        Self {
            speed: [0.0; 3],
            mean: std::array::from_fn(|i| vec![0.0; coefficient_count(orders.get(i).mean)]),
            std: std::array::from_fn(|i| vec![0.0; coefficient_count(orders.get(i).std)]),
        }
    }

    /// μ and σ of every sensor at phase `theta` (rad). One `sin_cos`, then the
    /// recurrence of [`fourier_series::eval_with`]; no allocation.
    pub fn eval(&self, theta: f64) -> [MeanStd; SENSOR_COUNT] {
        let p = Phase::new(theta);
        std::array::from_fn(|i| MeanStd {
            mean: fourier_series::eval_with(&self.mean[i], p),
            std: fourier_series::eval_with(&self.std[i], p),
        })
    }

    /// μ and σ of every sensor at `theta` for symmetric case s2 (`mirrored`) or s1:
    /// in case s2 the data satisfy eqns (5)–(6) with the model in case s1, so
    /// `μ_s2(Θ) = sign · μ_s1(Θ + π)`, `σ_s2(Θ) = σ_s1(Θ + π)` (sign −1 lateral).
    pub fn eval_case(&self, theta: f64, mirrored: bool) -> [MeanStd; SENSOR_COUNT] {
        if !mirrored {
            return self.eval(theta);
        }
        let mut v = self.eval(theta + std::f64::consts::PI);
        for (i, ms) in v.iter_mut().enumerate() {
            ms.mean *= Plane::of_sensor(i).mirror_sign();
        }
        v
    }

    /// Phase-independent reference of sensor `i` for a robot that is not stepping:
    /// `μ̄ = a_0` of the mean, and `σ̄ = sqrt(mean_Θ σ² + mean_Θ (μ − μ̄)²)`, the total
    /// spread of the walking data (Parseval).
    pub fn phase_average(&self, i: usize) -> MeanStd {
        let power = |c: &[f64]| c.iter().skip(1).map(|x| x * x).sum::<f64>() * 0.5;
        let m = &self.mean[i];
        let s = &self.std[i];
        let s0 = s.first().copied().unwrap_or(0.0);
        MeanStd {
            mean: m.first().copied().unwrap_or(0.0),
            std: (s0 * s0 + power(s) + power(m)).sqrt(),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::fourier_series::eval;

    /// A model whose coefficients are affine in the speed: c = base + Σ_a slope_a v_a.
    pub(crate) fn affine_model(grid: SpeedGrid) -> AttitudeModel {
        let orders = paper_orders();
        let coeff = |v: [f64; 3], i: usize, k: usize, std: bool| {
            let base = if std { 0.05 } else { 0.0 };
            let k = k as f64;
            let i = i as f64;
            base + 0.01 * (1.0 + i) / (1.0 + k)
                + 0.02 * v[0] * (k + 1.0)
                + 0.03 * v[1] * (i - k)
                + 0.015 * v[2] * (1.0 + k * i).sin()
        };
        let models = (0..grid.len())
            .map(|j| {
                let v = grid.speed(j);
                SupportModel {
                    speed: v,
                    weight: 1.0,
                    periods: 1,
                    status: ModelStatus::Learned,
                    sensors: PerSensor::from_fn(|i| {
                        let o = orders.get(i);
                        SensorSeries {
                            mean: (0..coefficient_count(o.mean))
                                .map(|k| coeff(v, i, k, false))
                                .collect(),
                            std: (0..coefficient_count(o.std))
                                .map(|k| {
                                    if k == 0 {
                                        0.05
                                    } else {
                                        0.1 * coeff(v, i, k, true)
                                    }
                                })
                                .collect(),
                        }
                    }),
                }
            })
            .collect();
        let m = AttitudeModel {
            model_key: "test".into(),
            grid,
            orders,
            learning: LearningMetadata::default(),
            models,
        };
        m.check().expect("consistent");
        m
    }

    #[test]
    fn exact_at_support_speeds() {
        let model = affine_model(SpeedGrid::default());
        for j in [0, 7, 31, 59] {
            let sm = model.at_speed(model.grid.speed(j));
            for i in 0..SENSOR_COUNT {
                assert_eq!(sm.mean[i], model.models[j].sensors.get(i).mean);
                assert_eq!(sm.std[i], model.models[j].sensors.get(i).std);
            }
        }
    }

    #[test]
    fn interpolates_linearly_between_support_speeds() {
        let model = affine_model(SpeedGrid::default());
        // Along v_x between 0 and 0.25 (v_y = 0.1, v_θ = 0.3 also in between): an
        // affine function of the speed is reproduced exactly by tri-linear weights.
        let a = model.at_speed([0.0, 0.1, 0.3]);
        let b = model.at_speed([0.25, 0.1, 0.3]);
        for t in [0.2, 0.5, 0.9] {
            let m = model.at_speed([0.25 * t, 0.1, 0.3]);
            for i in 0..SENSOR_COUNT {
                for k in 0..m.mean[i].len() {
                    let want = (1.0 - t) * a.mean[i][k] + t * b.mean[i][k];
                    assert!((m.mean[i][k] - want).abs() < 1e-12);
                }
            }
        }
        // And the evaluated mean is linear in the speed too.
        let mid = model.at_speed([0.125, 0.1, 0.3]);
        for th in [-3.0, -1.0, 0.5, 2.5] {
            let want = 0.5 * (eval(&a.mean[2], th) + eval(&b.mean[2], th));
            assert!((mid.eval(th)[2].mean - want).abs() < 1e-12);
        }
    }

    #[test]
    fn clamps_outside_the_grid() {
        let model = affine_model(SpeedGrid::default());
        let inside = model.at_speed([0.5, -0.25, 1.0]);
        let outside = model.at_speed([0.9, -0.7, 3.0]);
        assert_eq!(inside.mean, outside.mean);
        assert_eq!(inside.std, outside.std);
        let inside = model.at_speed([-0.3, 0.1, 0.0]);
        let outside = model.at_speed([-1.0, 0.1, 0.0]);
        assert_eq!(inside.mean, outside.mean);
    }

    #[test]
    fn mirrored_case_evaluation_follows_eqns_5_and_6() {
        let model = affine_model(SpeedGrid::default());
        let sm = model.at_speed([0.2, 0.0, 0.0]);
        for th in [-2.0, 0.3, 1.7] {
            let m = sm.eval_case(th, true);
            let s = sm.eval(th + std::f64::consts::PI);
            assert!((m[0].mean + s[0].mean).abs() < 1e-12);
            assert!((m[1].mean + s[1].mean).abs() < 1e-12);
            assert!((m[2].mean - s[2].mean).abs() < 1e-12);
            assert!((m[0].std - s[0].std).abs() < 1e-12);
        }
    }

    #[test]
    fn phase_average_is_the_total_spread() {
        let model = affine_model(SpeedGrid::default());
        let sm = model.at_speed([0.2, 0.1, -0.4]);
        for i in 0..SENSOR_COUNT {
            let n = 4096;
            let (mut m, mut v) = (0.0, 0.0);
            for j in 0..n {
                let e = sm.eval(fourier_series::bin_centre(j, n))[i];
                m += e.mean;
                v += e.std * e.std + e.mean * e.mean;
            }
            m /= n as f64;
            v = v / n as f64 - m * m;
            let pa = sm.phase_average(i);
            assert!((pa.mean - m).abs() < 1e-12);
            assert!((pa.std - v.sqrt()).abs() < 1e-9, "{} {}", pa.std, v.sqrt());
        }
    }

    #[test]
    fn check_reports_inconsistencies() {
        let mut model = affine_model(SpeedGrid::default());
        model.models[3].sensors.pitch.std.pop();
        let e = model.check().expect_err("must fail");
        assert!(e.contains("models[3].sensors.pitch.std"), "{e}");
        let mut model = affine_model(SpeedGrid::default());
        model.models.pop();
        assert!(model.check().is_err());
    }
}
