//! Incremental learning of the attitude model from a gait test sequence (docs/method.md
//! §3.1–3.2, eqns 1–10).
//!
//! Per control tick, [`AttitudeLearner::observe`] takes the raw readings (gait phase,
//! speed, walking flag, period counter) and the attitude estimate. Each clean finished
//! gait period (see [`crate::gait_period`]) is resampled onto `bins` phase bins, its
//! symmetric case is decided against the current model mean (eqns 7–10) and it is
//! mapped to case s1 (eqns 5–6); then it is added to the up to 8 support models around
//! the period's average speed `v̄` with their tri-linear weights `p` (eqn 3). Per
//! support model only the running sums `Σp`, `Σp²`, and per sensor and bin `Σp·s`,
//! `Σp·s²` are kept: memory does not grow with the length of the sequence.
//!
//! [`AttitudeLearner::finish`] reduces the sums per model and bin:
//!
//! ```text
//! μ      = Σp s / Σp                                             (1)
//! μ̂      = the order-M_mean Fourier series of μ, evaluated at the bins
//! σ²     = N/(N−1) · ( Σp s² / Σp − μ̂ (2μ − μ̂) ),  clamped ≥ 0        (4)
//! ```
//!
//! and fits the Fourier series of μ and σ. *(reading)* With unequal weights `N` is the
//! effective number of periods `(Σp)² / Σp²`, which equals the count for equal
//! weights (the paper's `N`).
//!
//! Models with no data, or too little to estimate a spread (`N ≤ 1`), copy the nearest
//! learned model (grid-index distance) and are marked `Filled`; models below
//! `min_weight` are marked `Sparse`. [`AttitudeLearner::report`] lists both.

use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{AttitudeEstimate, FieldError, Observation, RawReadings, Validate};

use crate::attitude_error::AttitudeError;
use crate::attitude_model::{
    AttitudeModel, LearningMetadata, MAX_ORDER, ModelStatus, PerSensor, Plane, SENSOR_COUNT,
    SENSOR_NAMES, SensorSeries, SeriesOrders, SupportModel, paper_orders,
};
use crate::case_alignment::{BinnedModel, align_cases};
use crate::fourier_series;
use crate::gait_period::{PeriodLimits, PeriodTracker, SkipReason};
use crate::speed_grid::SpeedGrid;
use crate::symmetry::{CaseCompare, SymmetryFilter, case_evidence_with, mirror_all, mirror_into};

/// Most support speeds a learner's grid may have (the product of its three axes'
/// lengths): 1000, a 10 × 10 × 10 grid, about 17 times the paper's 60. The learner
/// keeps per support speed 8 sums of `bins` values (up to 256 KB at 4096 bins) and the
/// test sequence walks every support speed, so a grid of a million speeds would only
/// exhaust the memory (an abort) before learning anything.
pub const MAX_SUPPORT_SPEEDS: usize = 1000;

/// Configuration of the learner (also the `learning` section a scenario for
/// `upright learn` may carry).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerConfig {
    /// Support speeds (default: the paper's 60, in our axis order).
    pub grid: SpeedGrid,
    /// Fourier orders (mean, std) per sensor (default: the paper's).
    pub orders: PerSensor<SeriesOrders>,
    /// Phase bins each period is resampled to (even, > 2 × the highest order;
    /// default 64).
    pub bins: usize,
    /// Apply symmetry elimination (eqns 5–10; default true).
    pub symmetry_elimination: bool,
    /// γ of eqn (10), in [0, 1) (default 0.25).
    pub symmetry_gamma: f64,
    /// Total weight (in whole periods) below which a support model is reported as
    /// having too little data (default 10).
    pub min_weight: f64,
    /// What counts as a clean period.
    pub period: PeriodLimits,
    /// What counts as a period of sustained walking (the speed held for a while).
    pub steady: SteadyLimits,
    /// What the case decision compares (default the paper's, everything; see
    /// [`CaseCompare`]). Recorded in the model, whose detector then decides the same way.
    pub case_compare: CaseCompare,
    /// Put the support models into one mirror case after learning (see
    /// [`crate::case_alignment`]; default true; false is the paper's learning).
    pub align_cases: bool,
    /// Seed of the learning run, only recorded in the model file.
    pub seed: Option<u64>,
    /// Free text recorded in the model file.
    pub note: String,
}

impl Default for LearnerConfig {
    fn default() -> Self {
        Self {
            grid: SpeedGrid::default(),
            orders: paper_orders(),
            bins: 64,
            symmetry_elimination: true,
            symmetry_gamma: 0.25,
            min_weight: 10.0,
            period: PeriodLimits::default(),
            steady: SteadyLimits::default(),
            case_compare: CaseCompare::Everything,
            align_cases: true,
            seed: None,
            note: String::new(),
        }
    }
}

impl Validate for LearnerConfig {
    fn validate(&self) -> Result<(), FieldError> {
        self.grid.validate().map_err(|e| match e {
            AttitudeError::Grid { axis, reason } => {
                let value = match axis.as_str() {
                    "v_x" => &self.grid.v_x,
                    "v_y" => &self.grid.v_y,
                    _ => &self.grid.v_theta,
                };
                FieldError::new(format!("grid.{axis}"), value, reason)
            }
            other => FieldError::new("grid", &self.grid, other.to_string()),
        })?;
        let [nx, ny, nt] = self.grid.axes().map(<[f64]>::len);
        let speeds = nx.saturating_mul(ny).saturating_mul(nt);
        if speeds > MAX_SUPPORT_SPEEDS {
            return Err(FieldError::new(
                "grid",
                speeds,
                format!("{nx} × {ny} × {nt} support speeds; at most {MAX_SUPPORT_SPEEDS} in all"),
            ));
        }
        let mut highest = 0;
        for (i, name) in SENSOR_NAMES.iter().enumerate() {
            let o = self.orders.get(i);
            for (what, v) in [("mean", o.mean), ("std", o.std)] {
                if v > MAX_ORDER {
                    return Err(FieldError::new(
                        format!("orders.{name}.{what}"),
                        v,
                        format!("must be at most {MAX_ORDER}"),
                    ));
                }
                highest = highest.max(v);
            }
        }
        if !self.bins.is_multiple_of(2) || self.bins <= 2 * highest || self.bins > 4096 {
            return Err(FieldError::new(
                "bins",
                self.bins,
                format!(
                    "must be even, greater than twice the highest order ({}) and at most 4096",
                    2 * highest
                ),
            ));
        }
        check::in_range("symmetry_gamma", self.symmetry_gamma, 0.0, 0.999)?;
        check::non_negative("min_weight", self.min_weight)?;
        self.steady.validate("steady.")?;
        self.period.validate("period.")
    }
}

/// When a clean period counts as sustained walking at its speed, and is learned.
///
/// The walk right after a change of speed is not the walk at that speed held: the
/// trunk takes a few steps to settle. A period is learned only if each of the
/// `periods` clean periods just before it (consecutive, none skipped) had an average
/// gait speed within `tolerance` of its own in every component. During the test
/// sequence's ramps the speed changes by more than that per period, so only the holds
/// are learned, each at its support speed; the models between support speeds are
/// the tri-linear interpolation of those, as in detection. `periods: 0` learns every
/// clean period (the ramps too).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SteadyLimits {
    /// Clean periods before this one that must have had the same speed (default 0:
    /// every clean period is learned, the paper's way; 12 = 6.9 s at Jupp's 1.75 Hz
    /// lets the attitude fusion's gyro-bias calibration settle, which takes 5–10 s
    /// after a change of speed, `examples/fusion_settle.rs`; at most
    /// [`SteadyLimits::MAX_PERIODS`]).
    pub periods: usize,
    /// Largest difference of average speed per component, normalised (default 0.01).
    pub tolerance: f64,
}

impl Default for SteadyLimits {
    fn default() -> Self {
        Self {
            periods: 0,
            tolerance: 0.01,
        }
    }
}

impl SteadyLimits {
    /// Most `periods` accepted (sizes the learner's history).
    pub const MAX_PERIODS: usize = 64;

    /// Range checks; `prefix` is prepended to field names (e.g. `"steady."`).
    ///
    /// # Errors
    /// The first bad field.
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        if self.periods > Self::MAX_PERIODS {
            return Err(FieldError::new(
                format!("{prefix}periods"),
                self.periods,
                format!("must be at most {}", Self::MAX_PERIODS),
            ));
        }
        check::non_negative(&format!("{prefix}tolerance"), self.tolerance)
    }
}

/// The last clean periods' average speeds, oldest first (fixed capacity).
#[derive(Clone, Debug)]
struct SpeedHistory {
    speeds: [[f64; 3]; SteadyLimits::MAX_PERIODS],
    len: usize,
}

impl Default for SpeedHistory {
    fn default() -> Self {
        Self {
            speeds: [[0.0; 3]; SteadyLimits::MAX_PERIODS],
            len: 0,
        }
    }
}

impl SpeedHistory {
    /// Whether the last `n` speeds are known and each within `tol` of `v`.
    fn steady(&self, n: usize, tol: f64, v: [f64; 3]) -> bool {
        self.len >= n
            && self.speeds[self.len - n..self.len]
                .iter()
                .all(|s| (0..3).all(|k| (s[k] - v[k]).abs() <= tol))
    }

    /// Appends `v`, keeping the last `n`.
    fn push(&mut self, n: usize, v: [f64; 3]) {
        if n == 0 {
            return;
        }
        if self.len == n {
            self.speeds.copy_within(1..n, 0);
            self.len -= 1;
        }
        self.speeds[self.len] = v;
        self.len += 1;
    }

    fn clear(&mut self) {
        self.len = 0;
    }
}

/// Running sums of one support model.
#[derive(Clone, Debug)]
struct Accumulator {
    sum_p: f64,
    sum_p2: f64,
    periods: u64,
    sum_ps: [Vec<f64>; SENSOR_COUNT],
    sum_ps2: [Vec<f64>; SENSOR_COUNT],
}

impl Accumulator {
    fn new(bins: usize) -> Self {
        Self {
            sum_p: 0.0,
            sum_p2: 0.0,
            periods: 0,
            sum_ps: std::array::from_fn(|_| vec![0.0; bins]),
            sum_ps2: std::array::from_fn(|_| vec![0.0; bins]),
        }
    }

    fn add(&mut self, p: f64, data: &[Vec<f64>; SENSOR_COUNT]) {
        self.sum_p += p;
        self.sum_p2 += p * p;
        self.periods += 1;
        for ((ps, ps2), d) in self.sum_ps.iter_mut().zip(&mut self.sum_ps2).zip(data) {
            for ((a, a2), s) in ps.iter_mut().zip(ps2.iter_mut()).zip(d) {
                *a += p * s;
                *a2 += p * s * s;
            }
        }
    }

    /// Effective number of periods `(Σp)² / Σp²`.
    fn n_eff(&self) -> f64 {
        if self.sum_p2 > 0.0 {
            self.sum_p * self.sum_p / self.sum_p2
        } else {
            0.0
        }
    }

    /// Maps the sums to the other mirror case (eqns 5–6): a shift by half a period,
    /// and for the lateral sensors' `Σp·s` a change of sign (`Σp·s²` keeps it).
    fn mirror(&mut self, scratch: &mut [f64]) {
        for i in 0..SENSOR_COUNT {
            let n = self.sum_ps[i].len();
            mirror_into(&self.sum_ps[i], Plane::of_sensor(i), scratch);
            self.sum_ps[i].copy_from_slice(&scratch[..n]);
            mirror_into(&self.sum_ps2[i], Plane::Sagittal, scratch);
            self.sum_ps2[i].copy_from_slice(&scratch[..n]);
        }
    }

    /// The model in bins for [`align_cases`]: μ per bin and the variance averaged
    /// over the bins; `None` without data.
    fn binned(&self) -> Option<BinnedModel> {
        if self.sum_p.is_nan() || self.sum_p <= 0.0 {
            return None;
        }
        let mean: [Vec<f64>; SENSOR_COUNT] =
            std::array::from_fn(|i| self.sum_ps[i].iter().map(|s| s / self.sum_p).collect());
        let variance = std::array::from_fn(|i| {
            let n = mean[i].len().max(1) as f64;
            mean[i]
                .iter()
                .zip(&self.sum_ps2[i])
                .map(|(m, s2)| (s2 / self.sum_p - m * m).max(0.0))
                .sum::<f64>()
                / n
        });
        Some(BinnedModel {
            mean,
            variance,
            weight: self.sum_p,
        })
    }

    /// μ per bin of sensor `i` (eqn 1), into `out`.
    fn mean_into(&self, i: usize, out: &mut [f64]) {
        for (o, s) in out.iter_mut().zip(&self.sum_ps[i]) {
            *o = s / self.sum_p;
        }
    }
}

/// What happened to the period that ended at a tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PeriodOutcome {
    /// No period ended at this tick.
    InProgress,
    /// A clean period was accumulated; `mirrored` if it was in case s2 and mapped.
    Used {
        /// Whether the period was mirrored to case s1.
        mirrored: bool,
        /// Its average speed, normalised.
        speed: [f64; 3],
    },
    /// A period ended but was not clean.
    Skipped(SkipReason),
    /// A clean period, not learned: the speed had not been held long enough (see
    /// [`SteadyLimits`]).
    Unsteady {
        /// Its average speed, normalised.
        speed: [f64; 3],
    },
}

/// Data collected for one support model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelReport {
    /// Flat index in the grid.
    pub index: usize,
    /// Support speed `[v_x, v_y, v_θ]`, normalised.
    pub speed: [f64; 3],
    /// Total weight Σp (whole periods).
    pub weight: f64,
    /// Periods that contributed with a non-zero weight.
    pub periods: u64,
    /// Effective number of periods `(Σp)²/Σp²`.
    pub effective_periods: f64,
    /// Whether `weight ≥ min_weight`.
    pub sufficient: bool,
}

/// Progress and data coverage of a learning run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LearnReport {
    /// Samples observed.
    pub ticks: u64,
    /// Time covered by the samples, s.
    pub duration_s: f64,
    /// Gait periods that ended.
    pub periods_seen: u64,
    /// Periods accumulated.
    pub periods_used: u64,
    /// Periods accumulated after mirroring (case s2).
    pub mirrored_periods: u64,
    /// Clean periods not learned because the speed was not held (see
    /// [`SteadyLimits`]).
    pub unsteady_periods: u64,
    /// Skipped periods per reason (name, count), every reason listed.
    pub skipped: Vec<(String, u64)>,
    /// The threshold used for `sufficient`.
    pub min_weight: f64,
    /// One entry per support model, in grid order.
    pub models: Vec<ModelReport>,
}

impl LearnReport {
    /// Support models with too little data (`weight < min_weight`).
    pub fn insufficient(&self) -> impl Iterator<Item = &ModelReport> {
        self.models.iter().filter(|m| !m.sufficient)
    }
}

/// The incremental learner. See the module documentation.
#[derive(Clone, Debug)]
pub struct AttitudeLearner {
    cfg: LearnerConfig,
    model_key: String,
    tracker: PeriodTracker,
    acc: Vec<Accumulator>,
    symmetry: SymmetryFilter,
    ticks: u64,
    first_t: Option<f64>,
    last_t: f64,
    periods_seen: u64,
    periods_used: u64,
    mirrored: u64,
    unsteady: u64,
    history: SpeedHistory,
    skipped: [u64; SkipReason::ALL.len()],
    data: [Vec<f64>; SENSOR_COUNT],
    mean: [Vec<f64>; SENSOR_COUNT],
    scratch: Vec<f64>,
}

impl AttitudeLearner {
    /// A learner for the robot with `model_key`, driven at control period
    /// `control_dt` (s; sizes the period buffer).
    ///
    /// # Errors
    /// [`AttitudeError::Invalid`] naming the bad config field.
    pub fn new(
        model_key: impl Into<String>,
        config: LearnerConfig,
        control_dt: f64,
    ) -> Result<Self, AttitudeError> {
        config.validate().map_err(|e| AttitudeError::Invalid {
            path: "<learner config>".into(),
            reason: e.to_string(),
        })?;
        check::positive("control_dt", control_dt).map_err(|e| AttitudeError::Invalid {
            path: "<learner config>".into(),
            reason: e.to_string(),
        })?;
        let bins = config.bins;
        Ok(Self {
            tracker: PeriodTracker::new(config.period.clone(), bins, control_dt),
            acc: vec![Accumulator::new(bins); config.grid.len()],
            symmetry: SymmetryFilter::new(config.symmetry_gamma),
            model_key: model_key.into(),
            ticks: 0,
            first_t: None,
            last_t: 0.0,
            periods_seen: 0,
            periods_used: 0,
            mirrored: 0,
            unsteady: 0,
            history: SpeedHistory::default(),
            skipped: [0; SkipReason::ALL.len()],
            data: std::array::from_fn(|_| vec![0.0; bins]),
            mean: std::array::from_fn(|_| vec![0.0; bins]),
            scratch: vec![0.0; bins],
            cfg: config,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &LearnerConfig {
        &self.cfg
    }

    /// Feeds one control tick. `attitude` is the estimate of the fusion sensor for
    /// this tick. Returns what happened to a period that ended here.
    pub fn observe(&mut self, raw: &RawReadings, attitude: &AttitudeEstimate) -> PeriodOutcome {
        self.observe_opt(raw, Some(attitude))
    }

    /// Feeds one control tick of a pipeline: its raw readings and the attitude the
    /// fusion sensor wrote (`None` makes the current period unusable). For a
    /// [`upright_core::Run`]: `learner.observe_observation(run.pipeline().observation())`
    /// after each `run.step()`.
    pub fn observe_observation(&mut self, obs: &Observation) -> PeriodOutcome {
        self.observe_opt(&obs.raw, obs.attitude.as_ref())
    }

    /// Like [`AttitudeLearner::observe`], with the attitude optional.
    pub fn observe_opt(
        &mut self,
        raw: &RawReadings,
        attitude: Option<&AttitudeEstimate>,
    ) -> PeriodOutcome {
        self.ticks += 1;
        if raw.t.is_finite() {
            self.first_t.get_or_insert(raw.t);
            self.last_t = raw.t;
        }
        let ev = self
            .tracker
            .push(&raw.gait, attitude.map(AttitudeEstimate::as_array));
        match ev.finished {
            None => PeriodOutcome::InProgress,
            Some(Err(reason)) => {
                self.periods_seen += 1;
                self.history.clear();
                if let Some(k) = SkipReason::ALL.iter().position(|r| *r == reason) {
                    self.skipped[k] += 1;
                }
                PeriodOutcome::Skipped(reason)
            }
            Some(Ok(())) => {
                self.periods_seen += 1;
                let speed = self.tracker.finished().speed;
                let n = self.cfg.steady.periods;
                let steady = self.history.steady(n, self.cfg.steady.tolerance, speed);
                self.history.push(n, speed);
                if steady {
                    self.accumulate_finished()
                } else {
                    self.unsteady += 1;
                    PeriodOutcome::Unsteady { speed }
                }
            }
        }
    }

    fn accumulate_finished(&mut self) -> PeriodOutcome {
        let fp = self.tracker.finished();
        let speed = fp.speed;
        for (d, b) in self.data.iter_mut().zip(&fp.bins) {
            d.copy_from_slice(b);
        }
        let corners = self.cfg.grid.corners(speed);
        let mut mirrored = false;
        if self.cfg.symmetry_elimination {
            // The current model mean at v̄: weighted over the corners with data.
            let mut total = 0.0;
            self.mean
                .iter_mut()
                .for_each(|m| m.iter_mut().for_each(|x| *x = 0.0));
            for &(j, w) in &corners.entries {
                let a = &self.acc[j];
                if w <= 0.0 || a.sum_p <= 0.0 {
                    continue;
                }
                total += w;
                for i in 0..SENSOR_COUNT {
                    for (m, s) in self.mean[i].iter_mut().zip(&a.sum_ps[i]) {
                        *m += w * s / a.sum_p;
                    }
                }
            }
            let evidence = if total > 1e-9 {
                self.mean
                    .iter_mut()
                    .for_each(|m| m.iter_mut().for_each(|x| *x /= total));
                case_evidence_with(&self.data, &self.mean, self.cfg.case_compare).p_s2
            } else {
                None
            };
            mirrored = self.symmetry.update(evidence);
            if mirrored {
                mirror_all(&mut self.data, &mut self.scratch);
                self.mirrored += 1;
            }
        }
        for &(j, w) in &corners.entries {
            if w > 0.0 {
                self.acc[j].add(w, &self.data);
            }
        }
        self.periods_used += 1;
        PeriodOutcome::Used { mirrored, speed }
    }

    /// Memory held by the learner's state, bytes: the running sums (per support model
    /// `2 · 4 · bins` values), the period buffer and scratch space. Fixed at
    /// construction; it does not grow with the length of the sequence.
    pub fn state_bytes(&self) -> usize {
        let vecs = |v: &[Vec<f64>]| v.iter().map(|x| x.capacity() * 8).sum::<usize>();
        std::mem::size_of::<Self>()
            + self.acc.capacity() * std::mem::size_of::<Accumulator>()
            + self
                .acc
                .iter()
                .map(|a| vecs(&a.sum_ps) + vecs(&a.sum_ps2))
                .sum::<usize>()
            + self.tracker.heap_bytes()
            + vecs(&self.data)
            + vecs(&self.mean)
            + self.scratch.capacity() * 8
    }

    /// Coverage so far.
    pub fn report(&self) -> LearnReport {
        LearnReport {
            ticks: self.ticks,
            duration_s: self.duration(),
            periods_seen: self.periods_seen,
            periods_used: self.periods_used,
            mirrored_periods: self.mirrored,
            unsteady_periods: self.unsteady,
            skipped: SkipReason::ALL
                .iter()
                .zip(self.skipped)
                .map(|(r, n)| (r.name().to_string(), n))
                .collect(),
            min_weight: self.cfg.min_weight,
            models: self
                .acc
                .iter()
                .enumerate()
                .map(|(j, a)| ModelReport {
                    index: j,
                    speed: self.cfg.grid.speed(j),
                    weight: a.sum_p,
                    periods: a.periods,
                    effective_periods: a.n_eff(),
                    sufficient: a.sum_p >= self.cfg.min_weight,
                })
                .collect(),
        }
    }

    fn duration(&self) -> f64 {
        self.first_t.map_or(0.0, |t0| (self.last_t - t0).max(0.0))
    }

    /// Reduces the sums to the model (can be called at any time; the learner keeps
    /// its state).
    ///
    /// # Errors
    /// [`AttitudeError::NoData`] if no support model could be learned.
    pub fn finish(&self) -> Result<AttitudeModel, AttitudeError> {
        let grid = &self.cfg.grid;
        let bins = self.cfg.bins;
        let mut mu = vec![0.0; bins];
        let mut sigma = vec![0.0; bins];
        // Case alignment (see `case_alignment`) on a copy: the learner keeps its sums.
        let mut acc = self.acc.clone();
        let mut realigned = 0;
        if self.cfg.symmetry_elimination && self.cfg.align_cases {
            let binned: Vec<Option<BinnedModel>> = acc.iter().map(Accumulator::binned).collect();
            let mut scratch = vec![0.0; bins];
            for (a, flip) in acc.iter_mut().zip(align_cases(grid, &binned)) {
                if flip {
                    a.mirror(&mut scratch);
                    realigned += 1;
                }
            }
        }
        let mut learned: Vec<Option<PerSensor<SensorSeries>>> = Vec::with_capacity(grid.len());
        for a in &acc {
            let n = a.n_eff();
            if a.sum_p <= 0.0 || n <= 1.0 + 1e-9 {
                learned.push(None);
                continue;
            }
            let correction = n / (n - 1.0);
            learned.push(Some(PerSensor::from_fn(|i| {
                let o = self.cfg.orders.get(i);
                a.mean_into(i, &mut mu);
                let mean = fourier_series::fit(&mu, o.mean);
                for (j, s) in sigma.iter_mut().enumerate() {
                    let mu_hat = fourier_series::eval(&mean, fourier_series::bin_centre(j, bins));
                    let second = a.sum_ps2[i][j] / a.sum_p;
                    let var = correction * (second - mu_hat * (2.0 * mu[j] - mu_hat));
                    *s = var.max(0.0).sqrt();
                }
                SensorSeries {
                    mean,
                    std: fourier_series::fit(&sigma, o.std),
                }
            })));
        }
        if learned.iter().all(Option::is_none) {
            return Err(AttitudeError::NoData {
                periods_seen: self.periods_seen,
                ticks: self.ticks,
            });
        }
        let models = (0..grid.len())
            .map(|j| {
                let a = &acc[j];
                let (status, sensors) = match &learned[j] {
                    Some(s) => (
                        if a.sum_p >= self.cfg.min_weight {
                            ModelStatus::Learned
                        } else {
                            ModelStatus::Sparse
                        },
                        s.clone(),
                    ),
                    None => {
                        let from = nearest_learned(grid, &learned, j);
                        let sensors = learned[from].clone().unwrap_or_default();
                        (ModelStatus::Filled { from }, sensors)
                    }
                };
                SupportModel {
                    speed: grid.speed(j),
                    weight: a.sum_p,
                    periods: a.periods,
                    status,
                    sensors,
                }
            })
            .collect();
        Ok(AttitudeModel {
            model_key: self.model_key.clone(),
            grid: grid.clone(),
            orders: self.cfg.orders.clone(),
            learning: LearningMetadata {
                seed: self.cfg.seed,
                ticks: self.ticks,
                duration_s: self.duration(),
                periods_seen: self.periods_seen,
                periods_used: self.periods_used,
                bins,
                symmetry_elimination: self.cfg.symmetry_elimination,
                symmetry_gamma: self.cfg.symmetry_gamma,
                mirrored_periods: self.mirrored,
                steady_periods: self.cfg.steady.periods,
                // Only meaningful (and written) when steadiness is required.
                steady_tolerance: if self.cfg.steady.periods > 0 {
                    self.cfg.steady.tolerance
                } else {
                    0.0
                },
                unsteady_periods: self.unsteady,
                cases_aligned: self.cfg.symmetry_elimination && self.cfg.align_cases,
                realigned_models: realigned,
                case_compare: if self.cfg.symmetry_elimination {
                    self.cfg.case_compare
                } else {
                    CaseCompare::Everything
                },
                min_weight: self.cfg.min_weight,
                note: self.cfg.note.clone(),
            },
            models,
        })
    }
}

/// Index of the learned model nearest to `j` in grid-index distance (ties: lowest
/// index). At least one model must be learned.
fn nearest_learned(
    grid: &SpeedGrid,
    learned: &[Option<PerSensor<SensorSeries>>],
    j: usize,
) -> usize {
    let at = grid.unflatten(j);
    let mut best = (usize::MAX, 0);
    for (k, l) in learned.iter().enumerate() {
        if l.is_none() {
            continue;
        }
        let bk = grid.unflatten(k);
        let d: usize = (0..3).map(|a| at[a].abs_diff(bk[a]).pow(2)).sum();
        if d < best.0 {
            best = (d, k);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{PI, TAU};

    use upright_core::GaitReading;

    use super::*;
    use crate::fourier_series::{bin_centre, eval};

    /// Deterministic pseudo-random numbers in [-1, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn small_grid() -> SpeedGrid {
        SpeedGrid {
            v_x: vec![0.0, 0.5],
            v_y: vec![0.0],
            v_theta: vec![0.0],
        }
    }

    /// Every clean period learned (no steadiness required), as the equations have it.
    fn config(grid: SpeedGrid, symmetry: bool) -> LearnerConfig {
        LearnerConfig {
            grid,
            symmetry_elimination: symmetry,
            min_weight: 3.0,
            steady: SteadyLimits {
                periods: 0,
                tolerance: 0.0,
            },
            ..LearnerConfig::default()
        }
    }

    /// Known per-sensor signals, a function of phase and forward speed.
    fn signal(th: f64, vx: f64) -> [f64; 4] {
        [
            0.04 * th.sin() + 0.01 * vx * (2.0 * th).cos() + 0.006,
            0.45 * th.cos() - 0.02 * (3.0 * th).sin(),
            0.01 * (2.0 * th).cos() + 0.02 * vx,
            -0.22 * (2.0 * th).sin() + 0.01 * (5.0 * th).cos(),
        ]
    }

    /// Drives the learner through `periods` gait periods at speed `vx` with `n` ticks
    /// per period, adding `noise` × uniform noise to each value; `mirror(k)` says
    /// whether period k is in case s2. Returns the per-period bins as the learner saw
    /// them (after its own resampling), via a parallel tracker.
    #[allow(clippy::too_many_arguments)]
    fn drive(
        l: &mut AttitudeLearner,
        state: &mut (f64, u64, f64),
        periods: usize,
        n: usize,
        vx: f64,
        noise: f64,
        rng: &mut Lcg,
        mirror: impl Fn(u64) -> bool,
    ) -> Vec<PeriodOutcome> {
        let step = TAU / n as f64;
        let mut out = Vec::new();
        for _ in 0..periods * n {
            let (phase, period, t) = *state;
            let mut v = if mirror(period) {
                let s = signal(phase + PI, vx);
                [-s[0], -s[1], s[2], s[3]]
            } else {
                signal(phase, vx)
            };
            for x in &mut v {
                *x += noise * rng.next();
            }
            let raw = RawReadings {
                t,
                gait: GaitReading {
                    phase,
                    speed: [vx, 0.0, 0.0],
                    walking: true,
                    period,
                },
                ..RawReadings::default()
            };
            let att = AttitudeEstimate {
                roll: v[0],
                roll_rate: v[1],
                pitch: v[2],
                pitch_rate: v[3],
            };
            let o = l.observe(&raw, &att);
            if o != PeriodOutcome::InProgress {
                out.push(o);
            }
            let mut next = phase + step;
            let mut p = period;
            if next >= PI {
                next -= TAU;
                p += 1;
            }
            *state = (next, p, t + 0.012);
        }
        out
    }

    #[test]
    fn known_signals_are_recovered_at_support_speeds() {
        let mut l = AttitudeLearner::new("k", config(small_grid(), true), 0.012).expect("learner");
        let mut rng = Lcg(7);
        let mut st = (-PI, 0, 0.0);
        drive(&mut l, &mut st, 30, 48, 0.0, 0.0, &mut rng, |_| false);
        drive(&mut l, &mut st, 30, 48, 0.5, 0.0, &mut rng, |_| false);
        let m = l.finish().expect("model");
        m.check().expect("consistent");
        for (j, vx) in [(0, 0.0), (1, 0.5)] {
            let sm = &m.models[j];
            assert_eq!(sm.status, ModelStatus::Learned);
            assert!(sm.weight >= 28.0, "{}", sm.weight);
            for k in 0..200 {
                let th = -PI + k as f64 * TAU / 200.0;
                let want = signal(th, vx);
                for i in 0..4 {
                    let got = eval(&sm.sensors.get(i).mean, th);
                    // Resampling a 48-sample period by linear interpolation.
                    let tol = [0.0005, 0.01, 0.0005, 0.01][i];
                    assert!(
                        (got - want[i]).abs() < tol,
                        "model {j} sensor {i} at {th}: {got} vs {}",
                        want[i]
                    );
                }
            }
            // Noise-free, perfectly repeated periods: σ ≈ 0 (resampling jitter only).
            assert!(
                sm.sensors.roll.std[0].abs() < 1e-3,
                "{:?}",
                sm.sensors.roll.std
            );
        }
        // The sharp known coefficients: roll a_0 = 0.006, b_1 = 0.04.
        let roll = &m.models[1].sensors.roll.mean;
        assert!(
            (roll[0] - 0.006).abs() < 1e-4 && (roll[2] - 0.04).abs() < 2e-4,
            "{roll:?}"
        );
    }

    #[test]
    fn only_periods_of_a_held_speed_are_learned() {
        let run = |steady: SteadyLimits| {
            let cfg = LearnerConfig {
                steady,
                ..config(small_grid(), false)
            };
            let mut l = AttitudeLearner::new("k", cfg, 0.012).expect("learner");
            let mut rng = Lcg(5);
            let mut st = (-PI, 0, 0.0);
            let mut out = drive(&mut l, &mut st, 12, 48, 0.0, 0.0, &mut rng, |_| false);
            // A ramp: a new speed every period.
            for k in 1..10 {
                let v = 0.05 * k as f64;
                out.extend(drive(&mut l, &mut st, 1, 48, v, 0.0, &mut rng, |_| false));
            }
            // Held at 0.5, with speed jitter inside the tolerance.
            for k in 0..12 {
                let v = 0.5 + if k % 2 == 0 { 0.004 } else { -0.004 };
                out.extend(drive(&mut l, &mut st, 1, 48, v, 0.0, &mut rng, |_| false));
            }
            (l.report(), out)
        };
        let two = SteadyLimits {
            periods: 2,
            tolerance: 0.01,
        };
        let (rep, out) = run(two);
        // 32 periods end (the last is still running), the first partial: 11 clean
        // at 0, 9 ramp, 11 held.
        assert_eq!(rep.periods_seen, 32);
        // Two per hold to settle, and the whole ramp.
        assert_eq!(rep.unsteady_periods, 2 + 9 + 2, "{out:?}");
        assert_eq!(rep.periods_used, 9 + 9);
        // Each support model has only its own speed's periods (the jitter below 0.5
        // moves 0.8% of such a period's weight to model 0).
        assert!(rep.models[0].weight >= 9.0 && rep.models[0].weight < 9.05);
        assert!(rep.models[1].weight > 8.95 && rep.models[1].weight <= 9.0);
        let first_used = out
            .iter()
            .position(|o| matches!(o, PeriodOutcome::Used { .. }))
            .expect("used");
        assert!(matches!(
            out[first_used - 1],
            PeriodOutcome::Unsteady { .. }
        ));
        // A tolerance below the jitter learns nothing at 0.5.
        let (tight, _) = run(SteadyLimits {
            periods: 2,
            tolerance: 0.001,
        });
        assert_eq!(tight.models[1].periods, 0);
        // periods 0: every clean period, the ramp spread over both models.
        let (all, _) = run(SteadyLimits {
            periods: 0,
            tolerance: 0.0,
        });
        assert_eq!(all.unsteady_periods, 0);
        assert_eq!(all.periods_used, 31);
        assert!(all.models[0].periods > 11 && all.models[1].periods > 12);
    }

    #[test]
    fn support_models_learned_in_opposite_cases_are_aligned() {
        // Model 0 learned in case s1, then model 1 from periods all in case s2. Only
        // steady periods are learned, so the period of the speed change (which has
        // weight on both models) is not compared with model 0: the symmetry filter
        // has nothing to compare model 1's first period with, and keeps its case.
        let run = |align: bool| {
            let cfg = LearnerConfig {
                align_cases: align,
                steady: SteadyLimits {
                    periods: 2,
                    tolerance: 0.01,
                },
                ..config(small_grid(), true)
            };
            let mut l = AttitudeLearner::new("k", cfg, 0.012).expect("learner");
            let mut rng = Lcg(9);
            let mut st = (-PI, 0, 0.0);
            drive(&mut l, &mut st, 40, 48, 0.0, 0.002, &mut rng, |_| false);
            let first = st.1;
            drive(&mut l, &mut st, 30, 48, 0.5, 0.002, &mut rng, move |k| {
                k >= first
            });
            l.finish().expect("model")
        };
        // Largest error of model 1's roll mean against the signal's own (case s1).
        let roll_error = |m: &AttitudeModel| {
            (0..100)
                .map(|k| {
                    let th = -PI + k as f64 * TAU / 100.0;
                    (eval(&m.models[1].sensors.roll.mean, th) - signal(th, 0.5)[0]).abs()
                })
                .fold(0.0, f64::max)
        };
        let aligned = run(true);
        assert!(aligned.learning.cases_aligned);
        assert_eq!(aligned.learning.realigned_models, 1);
        assert!(roll_error(&aligned) < 0.001, "{}", roll_error(&aligned));
        let unaligned = run(false);
        assert_eq!(unaligned.learning.realigned_models, 0);
        // The mirror differs by 0.01 cos 2Θ + 0.012 (the even harmonics and a_0).
        assert!(roll_error(&unaligned) > 0.015, "{}", roll_error(&unaligned));
        // The heavier model 0 (40 periods) is the reference: unchanged.
        assert_eq!(aligned.models[0], unaligned.models[0]);
    }

    #[test]
    fn incremental_sums_equal_a_batch_computation() {
        // Periods at speeds between the two support speeds, with noise; the batch
        // computation keeps every resampled period and uses eqns (1)–(3) directly.
        let mut cfg = config(small_grid(), false);
        cfg.bins = 32;
        let mut l = AttitudeLearner::new("k", cfg, 0.012).expect("learner");
        let mut rng = Lcg(11);
        let mut st = (-PI, 0, 0.0);
        let mut periods: Vec<([Vec<f64>; 4], f64)> = Vec::new();
        let mut shadow = PeriodTracker::new(PeriodLimits::default(), 32, 0.012);
        for (k, vx) in [0.1, 0.3, 0.45, 0.2, 0.05, 0.35, 0.15, 0.4]
            .iter()
            .cycle()
            .take(24)
            .enumerate()
        {
            // Drive one period, mirroring the ticks into a shadow tracker.
            let before = st;
            let mut rng2 = Lcg(rng.0);
            drive(&mut l, &mut st, 1, 40 + k % 5, *vx, 0.01, &mut rng, |_| {
                false
            });
            let mut s2 = before;
            let step = TAU / (40 + k % 5) as f64;
            for _ in 0..(40 + k % 5) {
                let (phase, period, _) = s2;
                let mut v = signal(phase, *vx);
                for x in &mut v {
                    *x += 0.01 * rng2.next();
                }
                let g = GaitReading {
                    phase,
                    speed: [*vx, 0.0, 0.0],
                    walking: true,
                    period,
                };
                if let Some(Ok(())) = shadow.push(&g, Some(v)).finished {
                    let f = shadow.finished();
                    periods.push((f.bins.clone(), f.speed[0]));
                }
                let mut next = phase + step;
                let mut p = period;
                if next >= PI {
                    next -= TAU;
                    p += 1;
                }
                s2 = (next, p, 0.0);
            }
        }
        assert!(periods.len() >= 20, "{}", periods.len());
        let m = l.finish().expect("model");
        for (j, v_j) in [(0usize, 0.0), (1, 0.5)] {
            let p: Vec<f64> = periods
                .iter()
                .map(|(_, v)| 1.0 - (v - v_j).abs() / 0.5)
                .collect();
            let sp: f64 = p.iter().sum();
            let sp2: f64 = p.iter().map(|x| x * x).sum();
            let n = sp * sp / sp2;
            assert!((m.models[j].weight - sp).abs() < 1e-9);
            for i in 0..4 {
                let o = m.orders.get(i);
                let mu: Vec<f64> = (0..32)
                    .map(|b| {
                        periods
                            .iter()
                            .zip(&p)
                            .map(|((s, _), w)| w * s[i][b])
                            .sum::<f64>()
                            / sp
                    })
                    .collect();
                let mean = fourier_series::fit(&mu, o.mean);
                let sigma: Vec<f64> = (0..32)
                    .map(|b| {
                        let mh = eval(&mean, bin_centre(b, 32));
                        let ss: f64 = periods
                            .iter()
                            .zip(&p)
                            .map(|((s, _), w)| w * (s[i][b] - mh).powi(2))
                            .sum();
                        (n / (n - 1.0) * ss / sp).sqrt()
                    })
                    .collect();
                let std = fourier_series::fit(&sigma, o.std);
                let got = m.models[j].sensors.get(i);
                for (a, b) in got.mean.iter().zip(&mean) {
                    assert!((a - b).abs() < 1e-12, "mean, model {j} sensor {i}");
                }
                for (a, b) in got.std.iter().zip(&std) {
                    assert!(
                        (a - b).abs() < 1e-9,
                        "std, model {j} sensor {i}: {a} vs {b}"
                    );
                }
                // And the noise (uniform ±0.01: σ = 0.0058) is what the std says.
                assert!(
                    (got.std[0] - 0.01 / 3f64.sqrt()).abs() < 0.0015,
                    "{}",
                    got.std[0]
                );
            }
        }
    }

    #[test]
    fn symmetry_elimination_keeps_the_model_sharp() {
        // Case switches every 7 periods. Without elimination the mean of the
        // asymmetric part is averaged away and the std blows up.
        let run = |symmetry: bool| {
            let mut l =
                AttitudeLearner::new("k", config(small_grid(), symmetry), 0.012).expect("learner");
            let mut rng = Lcg(3);
            let mut st = (-PI, 0, 0.0);
            drive(&mut l, &mut st, 60, 48, 0.5, 0.002, &mut rng, |k| {
                (k / 7) % 2 == 1
            });
            (l.finish().expect("model"), l.report())
        };
        let (with, rep) = run(true);
        let (without, _) = run(false);
        // With elimination the case-s1 roll mean (its cos 2Θ term) is recovered.
        let r = &with.models[1].sensors.roll;
        let want_cos2 = 0.01 * 0.5;
        assert!((r.mean[3] - want_cos2).abs() < 5e-4, "{:?}", r.mean);
        assert!(r.std[0] < 0.003, "with elimination σ̄ = {}", r.std[0]);
        assert!(rep.mirrored_periods >= 20, "{}", rep.mirrored_periods);
        let r = &without.models[1].sensors.roll;
        assert!(r.std[0] > 0.005, "without elimination σ̄ = {}", r.std[0]);
    }

    #[test]
    fn memory_does_not_grow_with_the_sequence() {
        let mut l = AttitudeLearner::new("k", LearnerConfig::default(), 0.012).expect("learner");
        let before = l.state_bytes();
        let mut rng = Lcg(2);
        let mut st = (-PI, 0, 0.0);
        drive(&mut l, &mut st, 50, 48, 0.3, 0.01, &mut rng, |k| k % 9 < 4);
        let after_50 = l.state_bytes();
        drive(&mut l, &mut st, 500, 48, 0.3, 0.01, &mut rng, |k| k % 9 < 4);
        assert_eq!(before, after_50);
        assert_eq!(before, l.state_bytes());
        // 549 of the 550 periods end (the last is still running), less the first
        // (partial).
        assert_eq!(l.report().periods_used, 548);
        // 60 models × 2 × 4 × 64 values ≈ 246 kB, plus a 5 s period buffer.
        eprintln!("learner state: {} bytes", l.state_bytes());
        assert!(l.state_bytes() < 400_000, "{}", l.state_bytes());
    }

    #[test]
    fn report_flags_models_with_too_little_data_and_fills_empty_ones() {
        let grid = SpeedGrid {
            v_x: vec![0.0, 0.5, 1.0],
            v_y: vec![0.0],
            v_theta: vec![0.0],
        };
        let mut l = AttitudeLearner::new("k", config(grid, true), 0.012).expect("learner");
        let mut rng = Lcg(5);
        let mut st = (-PI, 0, 0.0);
        drive(&mut l, &mut st, 20, 48, 0.0, 0.002, &mut rng, |_| false);
        drive(&mut l, &mut st, 3, 48, 0.4, 0.002, &mut rng, |_| false);
        let rep = l.report();
        let bad: Vec<usize> = rep.insufficient().map(|m| m.index).collect();
        assert_eq!(bad, vec![1, 2]);
        assert_eq!(rep.skipped[0], ("partial".to_string(), 1));
        let m = l.finish().expect("model");
        assert_eq!(m.models[0].status, ModelStatus::Learned);
        assert_eq!(m.models[1].status, ModelStatus::Sparse);
        assert_eq!(m.models[2].status, ModelStatus::Filled { from: 1 });
        assert_eq!(m.models[2].sensors, m.models[1].sensors);
    }

    #[test]
    fn no_data_is_an_error_and_bad_configs_name_the_field() {
        let l = AttitudeLearner::new("k", LearnerConfig::default(), 0.012).expect("learner");
        assert!(matches!(l.finish(), Err(AttitudeError::NoData { .. })));
        let cfg = LearnerConfig {
            bins: 12,
            ..LearnerConfig::default()
        };
        let e = AttitudeLearner::new("k", cfg, 0.012)
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("bins") && e.contains("12"), "{e}");
        let mut cfg = LearnerConfig::default();
        cfg.grid.v_theta = vec![1.0, 0.0];
        let e = cfg.validate().expect_err("must fail");
        assert_eq!(e.field, "grid.v_theta");
        let mut cfg = LearnerConfig::default();
        cfg.steady.periods = SteadyLimits::MAX_PERIODS + 1;
        let e = cfg.validate().expect_err("must fail");
        assert_eq!(e.field, "steady.periods");
        cfg.steady.periods = 3;
        cfg.steady.tolerance = f64::NAN;
        let e = cfg.validate().expect_err("must fail");
        assert_eq!(e.field, "steady.tolerance");
    }
}
