//! Where the stop-walk reflex asks the gait to put its steps: the gait's own stop step
//! shifted by how far a disturbance has moved the capture point.
//!
//! The capture point relative to the feet swings with the gait (on Jupp walking at
//! command 0.5 its x relative to the sole midpoint goes through about ±3 cm and its y
//! through about ±5 cm every period), so the capture point itself says little about a
//! push; its *deviation* from the value it has at the same gait phase in undisturbed
//! walking does. [`CaptureDeviation`] learns that value online, per gait-phase bin, as
//! a running mean while the robot walks undisturbed (τ low, no reflex stopping), and
//! returns `deviation = (cp − sole midpoint) − mean(phase)`, m in the ground frame H.
//! A constant bias of the capture-point estimate cancels in the deviation.
//!
//! The shift asked of the step is `gain ∘ deviation`, clamped to `max_shift` per axis.
//! The gait latches it when the step's swing begins (see `StopParams::latch_target`
//! on Jupp).

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};
use upright_core::FieldError;
use upright_core::config::{Validate, check};

/// Config of the step placement (part of `stop_walk`'s config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepPlacementConfig {
    /// Id of the `capture_point` indicator whose signals `cp_x`, `cp_y`, `sole_l_x`,
    /// `sole_l_y`, `sole_r_x`, `sole_r_y` are read (default "cp"). Without such an
    /// indicator in the scenario the reflex sends no step target and the gait places
    /// the stop's step by itself (its signal `placement` stays 0).
    pub indicator: String,
    /// Gain on the capture point's deviation, `[sagittal, lateral]` (default
    /// `[0.0, 2.0]`). A stop has no following step, so its last step is shifted past
    /// the capture point's deviation (twice it) and the capture point ends inside
    /// the support rather than at the new sole's outer edge: with the capture step and the dynamic crouch, on 288 front and sideways
    /// pushes at three speeds, 85 falls at 2, 90 at 1, 95 at 0 (p = 0.021), the
    /// sideways pushes making the difference (results/stop_lateral_gain/). The
    /// probe it was first chosen with is `tools/src/bin/place_probe.rs`.
    pub gain: [f64; 2],
    /// Largest shift asked for per axis, m (default `[0.05, 0.1]`).
    pub max_shift: [f64; 2],
    /// Gait-phase bins of the undisturbed capture point (default 24: 24 ms per bin on
    /// Jupp at 1.75 Hz, two control ticks).
    pub bins: usize,
    /// Weight of a new sample in its bin's running mean (default 0.05: about 20
    /// gait periods of memory).
    pub learn_rate: f64,
    /// Learn only while the reflex's indicator τ is below this (default 0.3, the
    /// slow-down reflex's ε0).
    pub learn_below: f64,
    /// Samples a bin needs before its mean is used; until then the deviation is 0
    /// (default 3).
    pub min_samples: u32,
}

impl Default for StepPlacementConfig {
    fn default() -> Self {
        Self {
            indicator: "cp".into(),
            gain: [0.0, 2.0],
            max_shift: [0.05, 0.1],
            bins: 24,
            learn_rate: 0.05,
            learn_below: 0.3,
            min_samples: 3,
        }
    }
}

impl Validate for StepPlacementConfig {
    fn validate(&self) -> Result<(), FieldError> {
        for (k, g) in self.gain.iter().enumerate() {
            check::in_range(&format!("placement.gain[{k}]"), *g, -10.0, 10.0)?;
        }
        for (k, m) in self.max_shift.iter().enumerate() {
            check::in_range(&format!("placement.max_shift[{k}]"), *m, 0.0, 0.5)?;
        }
        check::in_range("placement.bins", self.bins as f64, 1.0, 1000.0)?;
        check::in_range("placement.learn_rate", self.learn_rate, 1e-6, 1.0)?;
        check::in_range("placement.learn_below", self.learn_below, 0.0, 1.0)
    }
}

/// Running mean of the undisturbed capture point (relative to the sole midpoint) per
/// gait-phase bin, and the deviation from it.
#[derive(Clone, Debug, PartialEq)]
pub struct CaptureDeviation {
    mean: Vec<[f64; 2]>,
    count: Vec<u32>,
    rate: f64,
    min_samples: u32,
}

impl CaptureDeviation {
    /// An empty model with `bins` phase bins (at least 1), learning at `rate`.
    pub fn new(bins: usize, rate: f64, min_samples: u32) -> Self {
        let bins = bins.max(1);
        Self {
            mean: vec![[0.0; 2]; bins],
            count: vec![0; bins],
            rate,
            min_samples,
        }
    }

    fn bin(&self, phase: f64) -> usize {
        let n = self.mean.len();
        let u = (phase + PI).rem_euclid(TAU) / TAU;
        ((u * n as f64) as usize).min(n - 1)
    }

    /// Adds an undisturbed sample `rel` (capture point minus sole midpoint, m) at gait
    /// phase `phase` (rad). Non-finite samples are ignored.
    pub fn learn(&mut self, phase: f64, rel: [f64; 2]) {
        if !(phase.is_finite() && rel.iter().all(|v| v.is_finite())) {
            return;
        }
        let b = self.bin(phase);
        running_mean(&mut self.mean[b], &mut self.count[b], self.rate, rel);
    }

    /// The learned mean at `phase`, if its bin has enough samples.
    pub fn mean(&self, phase: f64) -> Option<[f64; 2]> {
        if !phase.is_finite() {
            return None;
        }
        let b = self.bin(phase);
        (self.count[b] >= self.min_samples).then_some(self.mean[b])
    }

    /// Deviation of `rel` from the mean at `phase`, m; zero where nothing was learned
    /// yet or the inputs are not finite.
    pub fn deviation(&self, phase: f64, rel: [f64; 2]) -> [f64; 2] {
        match self.mean(phase) {
            Some(m) if rel.iter().all(|v| v.is_finite()) => [rel[0] - m[0], rel[1] - m[1]],
            _ => [0.0; 2],
        }
    }
}

/// Adds `sample` to a running mean of `count` samples: the plain mean for the first
/// `1 / rate` samples, then an exponential running mean of weight `rate`.
pub fn running_mean(mean: &mut [f64; 2], count: &mut u32, rate: f64, sample: [f64; 2]) {
    let w = (1.0 / f64::from(*count + 1)).max(rate);
    for (m, r) in mean.iter_mut().zip(sample) {
        *m += w * (r - *m);
    }
    *count = count.saturating_add(1);
}

/// The shift asked of the stop's step for a capture-point deviation: `gain ∘ dev`,
/// each axis clamped to `±max_shift`.
pub fn step_shift(dev: [f64; 2], gain: [f64; 2], max_shift: [f64; 2]) -> [f64; 2] {
    [0, 1].map(|k| (gain[k] * dev[k]).clamp(-max_shift[k], max_shift[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A periodic "undisturbed" capture point over the phase.
    fn walk(phase: f64) -> [f64; 2] {
        [0.02 + 0.03 * phase.sin(), 0.05 * phase.cos()]
    }

    #[test]
    fn deviation_of_undisturbed_walking_is_near_zero_after_learning() {
        let mut m = CaptureDeviation::new(24, 0.05, 3);
        // Nothing learned: no deviation, whatever the capture point.
        assert_eq!(m.deviation(0.3, [0.5, -0.5]), [0.0; 2]);
        for k in 0..2000 {
            let ph = -PI + (k as f64 * 0.131).rem_euclid(TAU);
            m.learn(ph, walk(ph));
        }
        let mut worst: f64 = 0.0;
        for k in 0..100 {
            let ph = -PI + TAU * k as f64 / 100.0;
            let d = m.deviation(ph, walk(ph));
            worst = worst.max(d[0].abs()).max(d[1].abs());
        }
        // Bins of 2π/24: the periodic part varies by at most 0.05 · π/24 ≈ 6.5 mm
        // within half a bin.
        assert!(worst < 0.007, "{worst}");
        // A push that moves the capture point 4 cm to the right shows as −4 cm in y.
        let ph = 1.0;
        let w = walk(ph);
        let d = m.deviation(ph, [w[0], w[1] - 0.04]);
        assert!((d[1] + 0.04).abs() < 0.007 && d[0].abs() < 0.007, "{d:?}");
    }

    #[test]
    fn a_constant_estimate_bias_cancels() {
        let mut a = CaptureDeviation::new(24, 0.05, 3);
        let mut b = CaptureDeviation::new(24, 0.05, 3);
        let bias = [0.015, -0.01];
        for k in 0..2000 {
            let ph = -PI + (k as f64 * 0.131).rem_euclid(TAU);
            let w = walk(ph);
            a.learn(ph, w);
            b.learn(ph, [w[0] + bias[0], w[1] + bias[1]]);
        }
        let ph = -2.0;
        let w = walk(ph);
        let push = [w[0] + 0.03, w[1]];
        let da = a.deviation(ph, push);
        let db = b.deviation(ph, [push[0] + bias[0], push[1] + bias[1]]);
        assert!((da[0] - db[0]).abs() < 1e-3 && (da[1] - db[1]).abs() < 1e-3);
        assert!((da[0] - 0.03).abs() < 0.007);
    }

    #[test]
    fn non_finite_samples_are_ignored_and_shift_is_clamped() {
        let mut m = CaptureDeviation::new(4, 0.5, 1);
        m.learn(0.0, [f64::NAN, 0.0]);
        m.learn(f64::NAN, [0.0, 0.0]);
        assert_eq!(m.mean(0.0), None);
        m.learn(0.0, [0.01, 0.02]);
        assert_eq!(m.mean(0.0), Some([0.01, 0.02]));
        assert_eq!(
            step_shift([0.1, -0.1], [1.0, 2.0], [0.05, 0.1]),
            [0.05, -0.1]
        );
        assert_eq!(
            step_shift([0.01, 0.02], [0.0, 2.0], [0.05, 0.1]),
            [0.0, 0.04]
        );
    }
}
