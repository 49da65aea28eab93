//! Instability detection with the attitude model (docs/method.md §3.3, eqns 11–13), the
//! state machine behind the `attitude` indicator plugin.
//!
//! Per tick, with Θ the gait phase:
//!
//! 1. At the first tick of each gait period (and whenever stepping starts), the model
//!    is interpolated once for the gait speed `v_0` of that tick
//!    ([`AttitudeModel::interpolate_into`]); the rest of the period only evaluates the
//!    series.
//! 2. When a clean period has finished, its symmetric case is decided as in learning
//!    (eqns 7–10, against the model mean of that period, comparing what the model was
//!    learned comparing, [`crate::symmetry::CaseCompare`]) and used for the *next*
//!    period: in case s2 the model is evaluated mirrored
//!    ([`SpeedModel::eval_case`]).
//! 3. `δ_x = (x − μ_x(Θ)) / max(σ_x(Θ), σ_min,x)` per sensor (11a); per plane
//!    `δ_l = ‖(δ_φl, δ_φ̇l)‖`, `δ_s = ‖(δ_φs, δ_φ̇s)‖` — *(reading)* the Euclidean norm by
//!    default, or the larger absolute value ([`PlaneNorm`]); `τ'_p = sig(δ_p)` (11b);
//!    `τ' = max(τ'_l, τ'_s)` (12); `τ = max(ζ τ' + (1 − ζ) τ_{t−1}, γ τ_{t−1})` (13).
//!
//! While the gait is not stepping (standing, stopped and crouched by a reflex) the
//! phase does not advance and the periodic model does not apply; nor does it during
//! the first `resume_periods` gait periods after stepping (re)starts, while the gait
//! ramps its amplitude in (the paper blocks the stop reflex then "to allow for
//! reinitialization of stability detection"). *(Reading, not in the paper:)* in these
//! ticks only the rates are compared, each with its phase average, `μ̄ = a_0` and
//! `σ̄ = sqrt(mean_Θ σ² + mean_Θ (μ − μ̄)²)` ([`SpeedModel::phase_average`]), the
//! spread of the walking data around its mean; the tilts are not compared (their
//! deviation measures the posture — a crouch leans the trunk forward — not motion),
//! so a robot standing still reads stable and a robot shaken while standing does not.
//!
//! A tick without a usable attitude (no estimate, NaN/∞, NaN phase) gives no evidence:
//! τ decays with γ and `input_fault` is set.
//!
//! **Tilt offset** *(not in the paper; off in `DetectorParams::default()`, on in the
//! `attitude` indicator's default config: `tilt_offset_time_constant` 30 s)*. An
//! accelerometer's bias wanders (Jupp's simulated one by a random walk of 0.2 mg/√s,
//! 0.57° of tilt after 40 minutes), so the tilts measured long after learning sit off
//! the model means by
//! an offset that no gait period explains. With `tilt_offset_gain` k > 0 (k = dt / T)
//! the detector keeps per tilt `o ← o + k (x − μ(Θ) − o)`, updated only in ticks
//! where the periodic model applies and the previous τ was below 0.5 (a push is not
//! learned as an offset), and uses `x − o` in (11a). It follows drift slower than T
//! and leaves everything faster (a fall takes about a second) to the detection.

use std::sync::Arc;

use serde::{Deserialize, Serialize};
use upright_core::{AttitudeEstimate, GaitReading};

use crate::attitude_model::{AttitudeModel, MeanStd, SENSOR_COUNT, SpeedModel};
use crate::fourier_series::{self, Phase, bin_centre};
use crate::gait_period::{PeriodLimits, PeriodTracker};
use crate::instability_filter::{RecursiveFilter, Sigmoid};
use crate::symmetry::{SymmetryFilter, case_evidence_with};

/// How the tilt and rate deviations of one plane are combined (docs/method.md §3.3 reads
/// the paper's "absolute value of the attitude deviation and attitude derivative
/// deviation" as a vector norm).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlaneNorm {
    /// `‖(δ_φ, δ_φ̇)‖₂` (default).
    #[default]
    Euclidean,
    /// `max(|δ_φ|, |δ_φ̇|)`.
    MaxAbs,
}

impl PlaneNorm {
    fn combine(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Euclidean => {
                let d = (a * a + b * b).sqrt();
                // `hypot` where the squares overflow (it is slower per tick).
                if d.is_finite() { d } else { a.hypot(b) }
            }
            Self::MaxAbs => a.abs().max(b.abs()),
        }
    }
}

/// Parameters of the detector, already converted to the control period.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectorParams {
    /// Floor of σ per sensor `[φ_l, φ̇_l, φ_s, φ̇_s]` (rad, rad/s, rad, rad/s), > 0.
    pub sigma_min: [f64; SENSOR_COUNT],
    /// The plane sigmoid (eqn 11b).
    pub sigmoid: Sigmoid,
    /// ζ per control tick.
    pub zeta: f64,
    /// γ per control tick.
    pub gamma: f64,
    /// Plane combination.
    pub plane_norm: PlaneNorm,
    /// Decide and apply the symmetric case (eqns 5–10).
    pub symmetry_elimination: bool,
    /// γ of eqn (10).
    pub symmetry_gamma: f64,
    /// Phase bins for the case decision (even).
    pub bins: usize,
    /// What counts as a clean period.
    pub period: PeriodLimits,
    /// Gait periods after stepping (re)starts in which only the rates are compared.
    pub resume_periods: u32,
    /// Gain per tick of the tilt-offset tracking, [0, 1] (0: off; `dt / T`).
    pub tilt_offset_gain: f64,
}

/// One tick's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DetectorOutput {
    /// Filtered instability τ ∈ [0, 1] (eqn 13).
    pub tau: f64,
    /// Instantaneous instability τ' (eqn 12); NaN if no evidence this tick.
    pub tau_inst: f64,
    /// `[τ'_l, τ'_s]` (eqn 11b).
    pub tau_plane: [f64; 2],
    /// Plane deviations `[δ_l, δ_s]`, in σ.
    pub delta_plane: [f64; 2],
    /// Deviation δ per sensor `[φ_l, φ̇_l, φ_s, φ̇_s]`, in σ (eqn 11a).
    pub delta: [f64; SENSOR_COUNT],
    /// Whether the model is applied in case s2 this period.
    pub mirrored: bool,
    /// Filtered probability of case s2 (eqn 10).
    pub p_s2: f64,
    /// No usable attitude or phase this tick.
    pub input_fault: bool,
    /// Whether the gait was stepping (periodic model) or not (phase average).
    pub walking: bool,
    /// Whether the periodic model was applied (stepping, and the re-initialisation
    /// periods after a start are over).
    pub periodic: bool,
    /// Tracked tilt offsets `[φ_l, φ_s]`, rad (0 unless the tracking is on).
    pub tilt_offset: [f64; 2],
}

/// The detector state. `Clone` copies everything (the model is shared).
#[derive(Clone, Debug)]
pub struct AttitudeDetector {
    model: Arc<AttitudeModel>,
    p: DetectorParams,
    speed_model: SpeedModel,
    standing: [MeanStd; SENSOR_COUNT],
    tracker: PeriodTracker,
    symmetry: SymmetryFilter,
    filter: RecursiveFilter,
    mean_bins: [Vec<f64>; SENSOR_COUNT],
    /// `cos Θ_j`, `sin Θ_j` of every bin centre, computed once: deciding the case
    /// evaluates the model mean of each sensor at every bin (the same numbers as
    /// [`fourier_series::eval`] at `bin_centre(j, bins)`).
    bin_phases: Vec<Phase>,
    was_walking: Option<bool>,
    /// Periods still to go before the periodic model applies again.
    resume_left: u32,
    /// Tracked tilt offsets `[φ_l, φ_s]`, rad.
    tilt_offset: [f64; 2],
}

impl AttitudeDetector {
    /// A detector using `model` at control period `dt` (s).
    pub fn new(model: Arc<AttitudeModel>, params: DetectorParams, dt: f64) -> Self {
        let mut speed_model = model.speed_model();
        model.interpolate_into([0.0; 3], &mut speed_model);
        let standing = std::array::from_fn(|i| speed_model.phase_average(i));
        let bins = params.bins.max(2);
        Self {
            tracker: PeriodTracker::new(params.period.clone(), bins, dt),
            symmetry: SymmetryFilter::new(params.symmetry_gamma),
            filter: RecursiveFilter::new(params.zeta, params.gamma),
            mean_bins: std::array::from_fn(|_| vec![0.0; bins]),
            bin_phases: (0..bins).map(|j| Phase::new(bin_centre(j, bins))).collect(),
            model,
            speed_model,
            standing,
            resume_left: params.resume_periods,
            p: params,
            was_walking: None,
            tilt_offset: [0.0; 2],
        }
    }

    /// The model in use.
    pub fn model(&self) -> &AttitudeModel {
        &self.model
    }

    /// The model interpolated for the current period.
    pub fn speed_model(&self) -> &SpeedModel {
        &self.speed_model
    }

    /// The parameters.
    pub fn params(&self) -> &DetectorParams {
        &self.p
    }

    fn select_model(&mut self, speed: [f64; 3]) {
        let v = speed.map(|x| if x.is_nan() { 0.0 } else { x });
        self.model.interpolate_into(v, &mut self.speed_model);
        for (i, s) in self.standing.iter_mut().enumerate() {
            *s = self.speed_model.phase_average(i);
        }
    }

    /// Decides the symmetric case of the period the tracker just finished, with the
    /// model of that period.
    fn decide_case(&mut self) {
        for (i, mb) in self.mean_bins.iter_mut().enumerate() {
            for (m, &phase) in mb.iter_mut().zip(&self.bin_phases) {
                *m = fourier_series::eval_with(&self.speed_model.mean[i], phase);
            }
        }
        let evidence = case_evidence_with(
            &self.tracker.finished().bins,
            &self.mean_bins,
            self.model.learning.case_compare,
        );
        self.symmetry.update(evidence.p_s2);
    }

    /// One control tick with the gait state and the attitude estimate (`None` if no
    /// attitude sensor ran). No allocation.
    pub fn step(
        &mut self,
        gait: &GaitReading,
        attitude: Option<&AttitudeEstimate>,
    ) -> DetectorOutput {
        let values = attitude
            .map(AttitudeEstimate::as_array)
            .filter(|v| v.iter().all(|x| x.is_finite()));
        let ev = self.tracker.push(gait, values);
        if self.p.symmetry_elimination && ev.finished == Some(Ok(())) {
            self.decide_case();
        }
        let walking = gait.walking;
        let started = self.was_walking != Some(walking);
        if ev.new_period || started {
            self.select_model(gait.speed);
        }
        if !walking {
            self.resume_left = self.p.resume_periods;
        } else if ev.new_period && !started {
            self.resume_left = self.resume_left.saturating_sub(1);
        }
        self.was_walking = Some(walking);
        let periodic = walking && self.resume_left == 0;

        let mirrored = self.p.symmetry_elimination && self.symmetry.mirrored();
        let mut out = DetectorOutput {
            mirrored,
            p_s2: self.symmetry.p_bar(),
            walking,
            periodic,
            tau_inst: f64::NAN,
            ..DetectorOutput::default()
        };
        let phase_ok = gait.phase.is_finite();
        match values {
            Some(x) if phase_ok || !walking => {
                let ms = if periodic {
                    self.speed_model.eval_case(gait.phase, mirrored)
                } else {
                    self.standing
                };
                for i in 0..SENSOR_COUNT {
                    let sigma = if ms[i].std.is_finite() {
                        ms[i].std.max(self.p.sigma_min[i])
                    } else {
                        self.p.sigma_min[i]
                    };
                    // Outside the periodic model only the rates (odd indices) count.
                    out.delta[i] = if i % 2 == 0 && periodic {
                        let o = &mut self.tilt_offset[i / 2];
                        let residual = x[i] - ms[i].mean;
                        // `filter.tau()` is still the previous tick's τ here.
                        if self.p.tilt_offset_gain > 0.0 && self.filter.tau() < 0.5 {
                            *o += self.p.tilt_offset_gain * (residual - *o);
                        }
                        (residual - *o) / sigma
                    } else if i % 2 == 1 {
                        (x[i] - ms[i].mean) / sigma
                    } else {
                        0.0
                    };
                }
                let norm = self.p.plane_norm;
                out.delta_plane = [
                    norm.combine(out.delta[0], out.delta[1]),
                    norm.combine(out.delta[2], out.delta[3]),
                ];
                out.tau_plane = out.delta_plane.map(|d| self.p.sigmoid.eval(d));
                out.tau_inst = out.tau_plane[0].max(out.tau_plane[1]);
            }
            _ => out.input_fault = true,
        }
        out.tau = self.filter.step(out.tau_inst);
        out.tilt_offset = self.tilt_offset;
        out
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{PI, TAU};

    use super::*;
    use crate::attitude_model::{
        LearningMetadata, ModelStatus, PerSensor, SensorSeries, SupportModel, paper_orders,
    };
    use crate::fourier_series::coefficient_count;
    use crate::speed_grid::SpeedGrid;
    use crate::symmetry::CaseCompare;

    /// A single-speed model: roll = 0.04 sin Θ + 0.01 cos 2Θ (asymmetric), its
    /// derivative at 1.75 Hz, pitch 0.01 cos 2Θ; σ = 0.004 rad, 0.04 rad/s.
    pub(crate) fn model() -> Arc<AttitudeModel> {
        let orders = paper_orders();
        let w = TAU * 1.75;
        let series = |i: usize| {
            let o = orders.get(i);
            let mut mean = vec![0.0; coefficient_count(o.mean)];
            let mut std = vec![0.0; coefficient_count(o.std)];
            match i {
                0 => {
                    mean[2] = 0.04;
                    mean[3] = 0.01;
                    std[0] = 0.004;
                }
                1 => {
                    mean[1] = 0.04 * w;
                    mean[4] = -0.02 * w;
                    std[0] = 0.04;
                }
                2 => {
                    mean[3] = 0.01;
                    std[0] = 0.004;
                }
                _ => {
                    mean[4] = -0.02 * w;
                    std[0] = 0.04;
                }
            }
            SensorSeries { mean, std }
        };
        let grid = SpeedGrid {
            v_x: vec![0.0],
            v_y: vec![0.0],
            v_theta: vec![0.0],
        };
        let sensors = PerSensor::from_fn(series);
        Arc::new(AttitudeModel {
            model_key: "test".into(),
            grid,
            orders,
            learning: LearningMetadata::default(),
            models: vec![SupportModel {
                speed: [0.0; 3],
                weight: 10.0,
                periods: 10,
                status: ModelStatus::Learned,
                sensors,
            }],
        })
    }

    pub(crate) fn params() -> DetectorParams {
        DetectorParams {
            sigma_min: [0.002, 0.01, 0.002, 0.01],
            sigmoid: Sigmoid { a: 3.0, b: 1.4 },
            zeta: 0.15,
            gamma: 0.91,
            plane_norm: PlaneNorm::Euclidean,
            symmetry_elimination: true,
            symmetry_gamma: 0.25,
            bins: 64,
            period: PeriodLimits::default(),
            resume_periods: 0,
            tilt_offset_gain: 0.0,
        }
    }

    fn truth(m: &AttitudeModel, th: f64, mirrored: bool) -> AttitudeEstimate {
        let sm = m.at_speed([0.0; 3]);
        let v = sm.eval_case(th, mirrored);
        AttitudeEstimate {
            roll: v[0].mean,
            roll_rate: v[1].mean,
            pitch: v[2].mean,
            pitch_rate: v[3].mean,
        }
    }

    #[test]
    fn exact_model_data_gives_zero_deviation_and_a_push_raises_tau() {
        let m = model();
        let mut d = AttitudeDetector::new(m.clone(), params(), 0.012);
        let n = 48;
        let step = TAU / n as f64;
        let mut phase = -PI;
        let mut period = 0;
        let mut max_tau: f64 = 0.0;
        for _ in 0..n * 10 {
            let g = GaitReading {
                phase,
                speed: [0.1, 0.0, 0.0],
                walking: true,
                period,
            };
            let o = d.step(&g, Some(&truth(&m, phase, false)));
            assert!(o.delta.iter().all(|x| x.abs() < 1e-9), "{o:?}");
            max_tau = max_tau.max(o.tau);
            phase += step;
            if phase >= PI {
                phase -= TAU;
                period += 1;
            }
        }
        // τ' = sig(0) = 0.105 and τ converges to it.
        assert!((max_tau - 0.1046).abs() < 1e-3, "{max_tau}");
        // A push: the roll rate jumps by 0.5 rad/s (12 σ) and the tilt follows.
        let mut first = None;
        for k in 0..20 {
            let g = GaitReading {
                phase,
                speed: [0.1, 0.0, 0.0],
                walking: true,
                period,
            };
            let mut a = truth(&m, phase, false);
            a.roll_rate += 0.5;
            a.roll += 0.5 * 0.012 * k as f64;
            let o = d.step(&g, Some(&a));
            if o.tau > 0.5 && first.is_none() {
                first = Some(k);
            }
            phase += step;
        }
        assert!(first.is_some_and(|k| k <= 5), "{first:?}");
    }

    #[test]
    fn the_case_is_decided_as_the_model_was_learned() {
        // Only the roll tells the cases apart, by its mean (0.004 rad) and a little by
        // its course (0.002 cos 2Θ); the rates and the pitch are symmetric.
        let mut base = (*model()).clone();
        let roll = &mut base.models[0].sensors.roll.mean;
        roll[0] = 0.004;
        roll[3] = 0.002;
        base.models[0].sensors.roll_rate.mean[4] = 0.0;
        let n = 48;
        let step = TAU / n as f64;
        let mirrored_at_end = |compare: CaseCompare| {
            let mut m = base.clone();
            m.learning.case_compare = compare;
            let m = Arc::new(m);
            let mut d = AttitudeDetector::new(m.clone(), params(), 0.012);
            let (mut phase, mut period, mut last) = (-PI, 0, None);
            for _ in 0..n * 6 {
                let g = GaitReading {
                    phase,
                    speed: [0.0; 3],
                    walking: true,
                    period,
                };
                // Case s2 throughout, the roll read 0.006 rad high.
                let mut a = truth(&m, phase, true);
                a.roll += 0.006;
                last = Some(d.step(&g, Some(&a)).mirrored);
                phase += step;
                if phase >= PI {
                    phase -= TAU;
                    period += 1;
                }
            }
            last.expect("ticks")
        };
        assert!(!mirrored_at_end(CaseCompare::Everything));
        assert!(mirrored_at_end(CaseCompare::TiltShapes));
    }

    #[test]
    fn mirrored_gait_switches_case_after_a_period_and_is_then_matched() {
        let m = model();
        let mut d = AttitudeDetector::new(m.clone(), params(), 0.012);
        let n = 48;
        let step = TAU / n as f64;
        let mut phase = -PI;
        let mut period = 0;
        let mut log = Vec::new();
        for _ in 0..n * 8 {
            let g = GaitReading {
                phase,
                speed: [0.0; 3],
                walking: true,
                period,
            };
            // Case s2 from period 3 on.
            let o = d.step(&g, Some(&truth(&m, phase, period >= 3)));
            log.push((period, o));
            phase += step;
            if phase >= PI {
                phase -= TAU;
                period += 1;
            }
        }
        // Period 3 is judged with case s1 (the previous period's), so it deviates;
        // from period 4 on the case is s2 and the data match again.
        let max_delta = |p: u64| {
            log.iter()
                .filter(|(k, _)| *k == p)
                .map(|(_, o)| o.delta_plane[0])
                .fold(0.0, f64::max)
        };
        assert!(max_delta(2) < 1e-9);
        assert!(max_delta(3) > 3.0, "{}", max_delta(3));
        assert!(log.iter().filter(|(k, _)| *k >= 4).all(|(_, o)| o.mirrored));
        assert!(max_delta(5) < 1e-9, "{}", max_delta(5));
        // Without symmetry elimination the mismatch stays.
        let mut p = params();
        p.symmetry_elimination = false;
        let mut d = AttitudeDetector::new(m.clone(), p, 0.012);
        let mut worst: f64 = 0.0;
        let mut phase = -PI;
        for k in 0..n * 6 {
            let g = GaitReading {
                phase,
                speed: [0.0; 3],
                walking: true,
                period: (k / n) as u64,
            };
            let o = d.step(&g, Some(&truth(&m, phase, true)));
            if k > 4 * n {
                worst = worst.max(o.delta_plane[0]);
            }
            phase += step;
            if phase >= PI {
                phase -= TAU;
            }
        }
        assert!(worst > 3.0, "{worst}");
    }

    #[test]
    fn the_periodic_model_applies_again_after_the_resume_periods() {
        let m = model();
        let p = DetectorParams {
            resume_periods: 1,
            ..params()
        };
        let mut d = AttitudeDetector::new(m.clone(), p, 0.012);
        let w = TAU * 1.75;
        let mut periodic_from = None;
        let mut phase = -PI + 0.01;
        let mut period = 0;
        for k in 0..400 {
            let g = GaitReading {
                phase,
                speed: [0.0; 3],
                walking: true,
                period,
            };
            let o = d.step(&g, Some(&truth(&m, phase, false)));
            if o.periodic && periodic_from.is_none() {
                periodic_from = Some(k);
            }
            let next = phase + w * 0.012;
            if next >= PI {
                period += 1;
            }
            phase = upright_core::angle::wrap_angle(next);
        }
        // One whole period (1/1.75 s = 48 ticks) of rates only, then the model.
        let k = periodic_from.expect("periodic model applied");
        assert!((40..=100).contains(&k), "{k}");
    }

    #[test]
    fn standing_uses_the_phase_average_and_missing_input_decays() {
        let m = model();
        let mut d = AttitudeDetector::new(m.clone(), params(), 0.012);
        let g = GaitReading {
            phase: 0.3,
            speed: [0.0; 3],
            walking: false,
            period: 0,
        };
        let still = AttitudeEstimate::default();
        let o = d.step(&g, Some(&still));
        assert!(!o.walking);
        // Standing upright lies well inside the walking spread.
        assert!(o.delta_plane[0] < 1.0 && o.delta_plane[1] < 1.0, "{o:?}");
        // A posture (a crouch leaning 0.3 rad) is not motion: still stable.
        let lean = AttitudeEstimate { roll: 0.3, ..still };
        for _ in 0..20 {
            let o = d.step(&g, Some(&lean));
            assert!(o.tau < 0.5 && !o.periodic, "{o:?}");
        }
        // Being shaken while standing is far outside the walking spread.
        let shaken = AttitudeEstimate {
            roll_rate: 3.0,
            ..lean
        };
        let mut tau = 0.0;
        for _ in 0..20 {
            tau = d.step(&g, Some(&shaken)).tau;
        }
        assert!(tau > 0.9, "{tau}");
        let o = d.step(&g, None);
        assert!(o.input_fault && o.tau < tau && o.tau > 0.8, "{o:?}");
        let nan = AttitudeEstimate {
            pitch: f64::NAN,
            ..still
        };
        let o2 = d.step(&g, Some(&nan));
        assert!(o2.input_fault && (o2.tau - 0.91 * o.tau).abs() < 1e-12);
    }

    #[test]
    fn tilt_offset_tracking_follows_a_bias_but_not_a_push() {
        // The model's own data with a constant tilt offset of 0.01 rad (2.5 σ) in
        // both planes, as an accelerometer bias would give.
        let m = model();
        let run = |gain: f64, seconds: f64| {
            let p = DetectorParams {
                tilt_offset_gain: gain,
                ..params()
            };
            let mut d = AttitudeDetector::new(m.clone(), p, 0.012);
            let n = 48;
            let step = TAU / n as f64;
            let (mut phase, mut period) = (-PI, 0);
            let mut last = DetectorOutput::default();
            let mut gait = GaitReading::default();
            for _ in 0..(seconds / 0.012) as usize {
                gait = GaitReading {
                    phase,
                    speed: [0.0; 3],
                    walking: true,
                    period,
                };
                let mut a = truth(&m, phase, false);
                a.roll += 0.01;
                a.pitch += 0.01;
                last = d.step(&gait, Some(&a));
                phase += step;
                if phase >= PI {
                    phase -= TAU;
                    period += 1;
                }
            }
            (d, last, gait)
        };
        let (_, off, _) = run(0.0, 60.0);
        assert!((off.delta[0] - 2.5).abs() < 1e-6, "{:?}", off.delta);
        assert_eq!(off.tilt_offset, [0.0; 2]);
        // T = 5 s: after 60 s (12 T) the offset is learned and δ is gone.
        let (mut d, on, mut g) = run(0.012 / 5.0, 60.0);
        assert!(
            on.delta[0].abs() < 0.01 && on.delta[2].abs() < 0.01,
            "{:?}",
            on.delta
        );
        assert!(
            (on.tilt_offset[0] - 0.01).abs() < 1e-4,
            "{:?}",
            on.tilt_offset
        );
        assert!(on.tau < 0.5);
        // A push (roll rate +0.5 rad/s, roll following) is still seen within 5 ticks,
        // and τ above 0.5 stops the tracking.
        let mut first = None;
        let mut offset_then = 0.0;
        for k in 0..40 {
            let mut a = truth(&m, g.phase, false);
            a.roll += 0.01 + 0.5 * 0.012 * k as f64;
            a.roll_rate += 0.5;
            a.pitch += 0.01;
            let o = d.step(&g, Some(&a));
            if o.tau > 0.5 && first.is_none() {
                first = Some(k);
                offset_then = o.tilt_offset[0];
            }
            if first.is_some() {
                assert_eq!(o.tilt_offset[0], offset_then, "tracking while τ > 0.5");
            }
            g.phase += TAU / 48.0;
            if g.phase >= PI {
                g.phase -= TAU;
                g.period += 1;
            }
        }
        assert!(first.is_some_and(|k| k <= 5), "{first:?}");
    }
}
