//! Cutting a stream of per-tick samples into gait periods and resampling each clean
//! period onto fixed phase bins; used by the learner and by the indicator's symmetry
//! detection.
//!
//! A period runs from one wrap of the gait phase Θ (+π → −π, counted by
//! [`upright_core::GaitReading::period`]) to the next. It is *clean* if every sample
//! in it was walking, finite, with Θ advancing by `0 < ΔΘ ≤ max_phase_step` each tick
//! (also across both wraps), the period counter advanced by exactly one at its end, it
//! started at an observed wrap (not mid-way) and it had at least `min_samples`
//! samples. A clean period is resampled by linear interpolation in Θ at the bin
//! centres, using also the last sample of the previous period and the first of the
//! next one (shifted by ∓2π), so the bins near ±π need no extrapolation.
//!
//! Memory is fixed at construction: the sample buffer holds `max_period / dt` samples;
//! a longer period is skipped.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, GaitReading};

use crate::attitude_model::SENSOR_COUNT;
use crate::fourier_series::bin_centre;

/// Limits that decide whether a gait period is clean.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PeriodLimits {
    /// Largest phase advance per tick accepted as continuous, rad (default 1.0; at
    /// 12 ms and 1.75 Hz the phase advances 0.13 rad per tick).
    pub max_phase_step: f64,
    /// Longest gait period accepted, s (default 5.0); sizes the sample buffer.
    pub max_period: f64,
    /// Fewest samples in a period (default 8).
    pub min_samples: usize,
}

impl Default for PeriodLimits {
    fn default() -> Self {
        Self {
            max_phase_step: 1.0,
            max_period: 5.0,
            min_samples: 8,
        }
    }
}

impl PeriodLimits {
    /// Range checks; `prefix` is prepended to field names (e.g. `"period."`).
    ///
    /// # Errors
    /// The first bad field.
    pub fn validate(&self, prefix: &str) -> Result<(), FieldError> {
        check::in_open_range(
            &format!("{prefix}max_phase_step"),
            self.max_phase_step,
            0.0,
            PI,
        )?;
        check::positive(&format!("{prefix}max_period"), self.max_period)?;
        if self.min_samples < 2 {
            return Err(FieldError::new(
                format!("{prefix}min_samples"),
                self.min_samples,
                "must be at least 2",
            ));
        }
        Ok(())
    }
}

/// Why a finished period was not used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SkipReason {
    /// Observation started (or restarted) in the middle of the period.
    Partial,
    /// The gait was not stepping during part of it.
    NotWalking,
    /// A NaN/∞ phase, speed or sensor value, or no attitude.
    NonFinite,
    /// The phase jumped, stalled or ran backwards, or the period counter skipped.
    PhaseJump,
    /// Longer than `max_period`.
    TooLong,
    /// Fewer than `min_samples` samples.
    TooFewSamples,
}

impl SkipReason {
    /// All reasons, in report order.
    pub const ALL: [SkipReason; 6] = [
        Self::Partial,
        Self::NotWalking,
        Self::NonFinite,
        Self::PhaseJump,
        Self::TooLong,
        Self::TooFewSamples,
    ];

    /// Short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Partial => "partial",
            Self::NotWalking => "not_walking",
            Self::NonFinite => "non_finite",
            Self::PhaseJump => "phase_jump",
            Self::TooLong => "too_long",
            Self::TooFewSamples => "too_few_samples",
        }
    }
}

/// What one sample did to the tracker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickEvent {
    /// This sample is the first of a new period (a wrap was seen, or tracking
    /// (re)started).
    pub new_period: bool,
    /// A period ended at this sample: `Ok(())` if it was clean (then
    /// [`PeriodTracker::finished`] holds it), or why it was skipped.
    pub finished: Option<Result<(), SkipReason>>,
}

/// A clean finished period, resampled.
#[derive(Clone, Debug, PartialEq)]
pub struct FinishedPeriod {
    /// Value of each sensor at each bin centre, `[sensor][bin]`.
    pub bins: [Vec<f64>; SENSOR_COUNT],
    /// Average gait speed over the period's samples, normalised `[v_x, v_y, v_θ]`.
    pub speed: [f64; 3],
    /// The gait speed at the period's first sample.
    pub start_speed: [f64; 3],
    /// Period counter of this period.
    pub period: u64,
    /// Number of samples in the period.
    pub samples: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    phase: f64,
    values: [f64; SENSOR_COUNT],
    speed: [f64; 3],
}

/// The tracker. See the module documentation.
#[derive(Clone, Debug)]
pub struct PeriodTracker {
    limits: PeriodLimits,
    capacity: usize,
    buf: Vec<Sample>,
    /// Last sample of the previous period, if continuous with `buf[0]`.
    head: Option<Sample>,
    /// The previous tick's sample, if it was valid.
    last: Option<Sample>,
    counter: Option<u64>,
    dirty: Option<SkipReason>,
    finished: FinishedPeriod,
}

impl PeriodTracker {
    /// A tracker resampling to `bins` bins for control period `dt` (s).
    pub fn new(limits: PeriodLimits, bins: usize, dt: f64) -> Self {
        let dt = if dt.is_finite() && dt > 0.0 {
            dt
        } else {
            0.012
        };
        let capacity =
            ((limits.max_period / dt).ceil() as usize).clamp(limits.min_samples, 1 << 20);
        Self {
            limits,
            capacity,
            buf: Vec::with_capacity(capacity),
            head: None,
            last: None,
            counter: None,
            dirty: Some(SkipReason::Partial),
            finished: FinishedPeriod {
                bins: std::array::from_fn(|_| vec![0.0; bins]),
                speed: [0.0; 3],
                start_speed: [0.0; 3],
                period: 0,
                samples: 0,
            },
        }
    }

    /// The last clean finished period (valid after an event with `finished:
    /// Some(Ok(()))`).
    pub fn finished(&self) -> &FinishedPeriod {
        &self.finished
    }

    /// Heap memory held, bytes (fixed at construction).
    pub fn heap_bytes(&self) -> usize {
        self.buf.capacity() * std::mem::size_of::<Sample>()
            + self
                .finished
                .bins
                .iter()
                .map(|b| b.capacity() * 8)
                .sum::<usize>()
    }

    /// Number of phase bins.
    pub fn bins(&self) -> usize {
        self.finished.bins[0].len()
    }

    /// Feeds one tick: the gait state and the attitude values `[φ_l, φ̇_l, φ_s, φ̇_s]`
    /// (`None` if no estimate). No allocation.
    pub fn push(&mut self, gait: &GaitReading, values: Option<[f64; SENSOR_COUNT]>) -> TickEvent {
        let phase_ok = gait.phase.is_finite() && gait.phase.abs() <= PI + 1e-9;
        let speed_ok = gait.speed.iter().all(|v| v.is_finite());
        let sample = match values {
            Some(v) if phase_ok && speed_ok && v.iter().all(|x| x.is_finite()) => Some(Sample {
                phase: gait.phase,
                values: v,
                speed: gait.speed,
            }),
            _ => None,
        };
        let step_ok = |from: &Sample, to_phase: f64, wrap: bool| {
            let d = to_phase + if wrap { TAU } else { 0.0 } - from.phase;
            d > 0.0 && d <= self.limits.max_phase_step
        };

        let boundary = match self.counter {
            None => true,
            Some(c) => gait.period != c,
        };
        let mut event = TickEvent {
            new_period: boundary,
            finished: None,
        };
        if boundary {
            let continuous = self
                .counter
                .is_some_and(|c| gait.period == c.wrapping_add(1));
            let wrap_ok = match (&self.last, &sample) {
                (Some(l), Some(s)) => gait.walking && step_ok(l, s.phase, true),
                _ => false,
            };
            if self.counter.is_some() {
                let result = match self.dirty {
                    Some(r) => Err(r),
                    None if !continuous || !wrap_ok => Err(if sample.is_none() {
                        SkipReason::NonFinite
                    } else if !gait.walking {
                        SkipReason::NotWalking
                    } else {
                        SkipReason::PhaseJump
                    }),
                    None if self.buf.len() < self.limits.min_samples => {
                        Err(SkipReason::TooFewSamples)
                    }
                    None => {
                        if let Some(next) = sample {
                            self.resample(next, gait.period.wrapping_sub(1));
                        }
                        Ok(())
                    }
                };
                event.finished = Some(result);
            }
            // Start the new period.
            self.counter = Some(gait.period);
            self.head = if continuous && wrap_ok {
                self.last
            } else {
                None
            };
            self.buf.clear();
            self.dirty = if self.head.is_none() {
                Some(SkipReason::Partial)
            } else {
                None
            };
        }
        self.take(sample, gait.walking);
        self.last = if gait.walking { sample } else { None };
        event
    }

    /// Adds a sample within the current period, marking it dirty if needed.
    fn take(&mut self, sample: Option<Sample>, walking: bool) {
        let Some(s) = sample else {
            self.mark(SkipReason::NonFinite);
            return;
        };
        if !walking {
            self.mark(SkipReason::NotWalking);
            return;
        }
        if let Some(p) = self.buf.last() {
            let d = s.phase - p.phase;
            if !(d > 0.0 && d <= self.limits.max_phase_step) {
                self.mark(SkipReason::PhaseJump);
                return;
            }
        }
        if self.dirty.is_some() {
            return;
        }
        if self.buf.len() >= self.capacity {
            self.mark(SkipReason::TooLong);
            return;
        }
        self.buf.push(s);
    }

    fn mark(&mut self, reason: SkipReason) {
        if self.dirty.is_none() {
            self.dirty = Some(reason);
        }
    }

    /// Resamples `head`, `buf`, `next` (phases −2π, 0, +2π) onto the bin centres.
    fn resample(&mut self, next: Sample, period: u64) {
        let n = self.bins();
        let count = self.buf.len();
        let head = self.head.map(|mut h| {
            h.phase -= TAU;
            h
        });
        let mut tail = next;
        tail.phase += TAU;
        let point = |k: usize| -> &Sample {
            // k = 0: head, 1..=count: buf, count + 1: tail.
            if k == 0 {
                head.as_ref().unwrap_or(&self.buf[0])
            } else if k <= count {
                &self.buf[k - 1]
            } else {
                &tail
            }
        };
        let mut k = 0;
        for j in 0..n {
            let c = bin_centre(j, n);
            while k + 1 < count + 1 && point(k + 1).phase < c {
                k += 1;
            }
            let (a, b) = (point(k), point(k + 1));
            let span = b.phase - a.phase;
            let w = if span > 0.0 {
                ((c - a.phase) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            for i in 0..SENSOR_COUNT {
                self.finished.bins[i][j] = a.values[i] + w * (b.values[i] - a.values[i]);
            }
        }
        let mut speed = [0.0; 3];
        for s in &self.buf {
            for (acc, v) in speed.iter_mut().zip(s.speed) {
                *acc += v;
            }
        }
        self.finished.speed = speed.map(|v| v / count as f64);
        self.finished.start_speed = self.buf[0].speed;
        self.finished.period = period;
        self.finished.samples = count;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gait(phase: f64, period: u64, walking: bool) -> GaitReading {
        GaitReading {
            phase,
            speed: [0.2, 0.0, 0.0],
            walking,
            period,
        }
    }

    /// Feeds `periods` gait periods of a signal `f(Θ)` with `n` ticks per period,
    /// starting at phase `start`; returns the events.
    fn feed(
        tr: &mut PeriodTracker,
        n: usize,
        periods: usize,
        start: f64,
        f: impl Fn(f64) -> [f64; 4],
    ) -> Vec<TickEvent> {
        let step = TAU / n as f64;
        let mut phase = start;
        let mut period = 0;
        let mut out = Vec::new();
        for _ in 0..n * periods {
            out.push(tr.push(&gait(phase, period, true), Some(f(phase))));
            phase += step;
            if phase >= PI {
                phase -= TAU;
                period += 1;
            }
        }
        out
    }

    #[test]
    fn clean_periods_are_resampled_exactly_for_linear_pieces() {
        let mut tr = PeriodTracker::new(PeriodLimits::default(), 32, 0.012);
        let f = |th: f64| [th.sin(), th.cos(), (2.0 * th).sin(), 1.0];
        let ev = feed(&mut tr, 48, 4, -2.0, f);
        let finished: Vec<_> = ev.iter().filter_map(|e| e.finished).collect();
        assert_eq!(finished[0], Err(SkipReason::Partial));
        assert!(finished[1..].iter().all(|r| r.is_ok()), "{finished:?}");
        let p = tr.finished();
        for j in 0..32 {
            let th = bin_centre(j, 32);
            // Linear interpolation error of sin with 48 samples per period ≤ h²/8.
            assert!((p.bins[0][j] - th.sin()).abs() < 0.003, "bin {j}");
            assert!((p.bins[3][j] - 1.0).abs() < 1e-12);
        }
        assert!((p.speed[0] - 0.2).abs() < 1e-12);
        assert_eq!(p.samples, 48);
    }

    #[test]
    fn unclean_periods_are_skipped_with_a_reason() {
        let mut tr = PeriodTracker::new(PeriodLimits::default(), 16, 0.012);
        let f = |th: f64| [th, 0.0, 0.0, 0.0];
        feed(&mut tr, 40, 2, -PI, f);
        // A NaN in the middle of period 2, then walking stops in period 3.
        let step = TAU / 40.0;
        let mut reasons = Vec::new();
        for (period, bad) in [(2u64, "nan"), (3, "stop"), (4, "ok"), (5, "ok")] {
            for i in 0..40 {
                let phase = -PI + i as f64 * step;
                let v = if bad == "nan" && i == 20 {
                    [f64::NAN; 4]
                } else {
                    f(phase)
                };
                let walking = !(bad == "stop" && i > 30);
                if let Some(r) = tr.push(&gait(phase, period, walking), Some(v)).finished {
                    reasons.push(r);
                }
            }
        }
        // Ends of periods 1 (clean), 2 (NaN), 3 (stopped), 4 (partial start: the
        // last sample of period 3 was not walking).
        assert_eq!(
            reasons,
            vec![
                Ok(()),
                Err(SkipReason::NonFinite),
                Err(SkipReason::NotWalking),
                Err(SkipReason::Partial)
            ]
        );
    }

    #[test]
    fn phase_jumps_and_counter_skips_are_detected() {
        let mut tr = PeriodTracker::new(PeriodLimits::default(), 16, 0.012);
        let f = |_: f64| [0.0; 4];
        feed(&mut tr, 40, 3, -PI, f);
        let step = TAU / 40.0;
        let mut reasons = Vec::new();
        for i in 0..60 {
            // Period 3 jumps by 1.5 rad at i = 10.
            let phase = -PI + i as f64 * step + if i >= 10 { 1.5 } else { 0.0 };
            let (phase, period) = if phase >= PI {
                (phase - TAU, 4)
            } else {
                (phase, 3)
            };
            if let Some(r) = tr.push(&gait(phase, period, true), Some(f(phase))).finished {
                reasons.push(r);
            }
        }
        // Period 2 (fed above) ends cleanly at the first tick here; period 3 jumped.
        assert_eq!(reasons, vec![Ok(()), Err(SkipReason::PhaseJump)]);
        // Counter skipping from 4 to 6.
        let r = tr.push(&gait(-PI + 0.01, 6, true), Some(f(0.0))).finished;
        assert_eq!(r, Some(Err(SkipReason::PhaseJump)));
    }
}
