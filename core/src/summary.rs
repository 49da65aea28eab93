//! Judging a run against ground truth, and the summary it produces
//! (`summary.json`; the schema is documented in docs/running_experiments.md).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::fall_direction::FallDirection;
use crate::ground_truth::GroundTruth;
use crate::impact::{Damage, ImpactJudge, ImpactSample};
use crate::reflex_output::ReflexOutput;
use crate::scenario::Judge;

/// One push that happened during a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushRecord {
    /// Onset time, s.
    pub t_s: f64,
    /// Push point.
    pub point: String,
    /// Impulse, N·s.
    pub impulse_ns: f64,
    /// Gait phase Θ at onset, rad.
    pub phase_rad: f64,
}

/// Per-indicator figures of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct IndicatorSummary {
    /// Share of undisturbed control ticks with τ above the alarm threshold
    /// (ticks after `judge.settle_time`, outside every push's disturbed window and
    /// before the tilt passes `judge.forewarn_tilt_deg`).
    pub false_alarm_rate: f64,
    /// Number of undisturbed ticks counted.
    pub undisturbed_ticks: u64,
    /// Of those, ticks with τ above the threshold.
    pub false_alarm_ticks: u64,
    /// Per push, in order: delay from the push onset to the first tick with τ above
    /// the threshold within the push's disturbed window, s; `null` if none.
    pub detection_delay_s: Vec<Option<f64>>,
    /// Time from the first alarm (after the last push before the tilt limit, or after
    /// `settle_time` without pushes) to the tilt passing `forewarn_tilt_deg`, s;
    /// negative if the alarm came later; `null` if the tilt limit was never passed
    /// or no alarm was raised.
    pub forewarn_s: Option<f64>,
    /// Largest τ of the run.
    pub max_tau: f64,
}

/// Per-reflex figures of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReflexSummary {
    /// Largest activation.
    pub max_activation: f64,
    /// Share of ticks with activation > 0.
    pub active_share: f64,
    /// Number of times the activation rose from 0.
    pub activations: u64,
}

/// The headline figures of one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Scenario name.
    pub scenario: String,
    /// Seed used.
    pub seed: u64,
    /// Simulated time actually run, s.
    pub duration_s: f64,
    /// Control period, s.
    pub control_dt_s: f64,
    /// False if the simulation became invalid: then no figure may be counted.
    pub valid: bool,
    /// Why the run is invalid.
    pub invalid_reason: Option<String>,
    /// Whether the robot fell (tilt beyond `judge.fall_tilt_deg`).
    pub fell: bool,
    /// When it fell, s.
    pub fall_time_s: Option<f64>,
    /// When the tilt first passed `judge.forewarn_tilt_deg`, s.
    pub tilt_limit_time_s: Option<f64>,
    /// Largest trunk tilt, degrees.
    pub max_tilt_deg: f64,
    /// RMS of the true trunk roll and pitch rates over the run (before any fall),
    /// deg/s: a measure of how smoothly the robot walked.
    pub rms_trunk_rate_deg_s: f64,
    /// Horizontal displacement of the true centre of mass from the first to the last
    /// judged tick (before any fall), world frame, m.
    pub com_displacement_m: [f64; 2],
    /// The pushes applied.
    pub pushes: Vec<PushRecord>,
    /// Per indicator id.
    pub indicators: BTreeMap<String, IndicatorSummary>,
    /// Per reflex id.
    pub reflexes: BTreeMap<String, ReflexSummary>,
    /// Notes on the robot's data source ([`crate::Robot::source_notes`]: a replayed
    /// recording's gaps and rate changes); absent from `summary.json` when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub source_notes: Vec<String>,
    /// The run replayed a recording ([`crate::Robot::data_end_s`]): its only ground
    /// truth is a reference attitude it may carry (falls are judged on that alone),
    /// and an indicator's `false_alarm_ticks` are its alarms on every tick after the
    /// settle time (a recording's pushes are not known). Absent from `summary.json`
    /// when false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub recording: bool,
    /// What the run's impacts did to the robot ([`crate::impact`]; ground truth);
    /// absent for a robot that does not measure them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage: Option<Damage>,
    /// Which way the trunk leaned when the run fell ([`FallDirection::of`] at the
    /// fall's tick); absent if it did not fall or the attitude was not known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fall_direction: Option<FallDirection>,
}

#[derive(Clone, Debug)]
struct IndicatorState {
    undisturbed: u64,
    alarms: u64,
    delays: Vec<Option<f64>>,
    /// First alarm time since the current "watch" start (last push or settle).
    first_alarm_in_watch: Option<f64>,
    forewarn: Option<f64>,
    max_tau: f64,
}

#[derive(Clone, Debug, Default)]
struct ReflexState {
    max: f64,
    active_ticks: u64,
    activations: u64,
    was_active: bool,
}

/// Judges a run tick by tick, without storing the time series.
#[derive(Clone, Debug)]
pub struct RunJudge {
    cfg: Judge,
    indicator_ids: Vec<String>,
    reflex_ids: Vec<String>,
    indicators: Vec<IndicatorState>,
    reflexes: Vec<ReflexState>,
    pushes: Vec<PushRecord>,
    disturbed_until: f64,
    ticks: u64,
    fall_time: Option<f64>,
    tilt_limit_time: Option<f64>,
    max_tilt: f64,
    last_t: f64,
    rate_sq_sum: f64,
    rate_ticks: u64,
    com_first: Option<[f64; 2]>,
    com_last: [f64; 2],
    impact: ImpactJudge,
    fall_direction: Option<FallDirection>,
}

impl RunJudge {
    /// A judge for a pipeline with these indicator and reflex ids.
    pub fn new(cfg: Judge, indicator_ids: Vec<String>, reflex_ids: Vec<String>) -> Self {
        Self {
            indicators: vec![
                IndicatorState {
                    undisturbed: 0,
                    alarms: 0,
                    delays: Vec::new(),
                    first_alarm_in_watch: None,
                    forewarn: None,
                    max_tau: 0.0,
                };
                indicator_ids.len()
            ],
            reflexes: vec![ReflexState::default(); reflex_ids.len()],
            cfg,
            indicator_ids,
            reflex_ids,
            pushes: Vec::new(),
            disturbed_until: f64::NEG_INFINITY,
            ticks: 0,
            fall_time: None,
            tilt_limit_time: None,
            max_tilt: 0.0,
            last_t: 0.0,
            rate_sq_sum: 0.0,
            rate_ticks: 0,
            com_first: None,
            com_last: [0.0; 2],
            impact: ImpactJudge::default(),
            fall_direction: None,
        }
    }

    /// The judge's settings.
    pub fn config(&self) -> &Judge {
        &self.cfg
    }

    /// Records the onset of a push at time `t`.
    pub fn push_started(&mut self, push: PushRecord) {
        self.disturbed_until = push.t_s + self.cfg.disturbed_window;
        for s in &mut self.indicators {
            s.delays.push(None);
            if self.tilt_limit_time.is_none() {
                s.first_alarm_in_watch = None;
            }
        }
        self.pushes.push(push);
    }

    /// Takes a tick's impact peaks ([`crate::Robot::impact`]) at time `t`, s: kept
    /// from the settle time on ([`crate::impact`]).
    pub fn observe_impact(&mut self, t: f64, sample: &ImpactSample) {
        if t >= self.cfg.settle_time {
            self.impact.observe(sample);
        }
    }

    /// The impact measures observed so far, joints named by `joint_names`; `None`
    /// for a robot without them.
    pub fn damage(&self, joint_names: &[String]) -> Option<Damage> {
        self.impact.damage(joint_names)
    }

    /// Observes one tick.
    pub fn observe(&mut self, truth: &GroundTruth, tau: &[f64], reflexes: &[ReflexOutput]) {
        let t = truth.t;
        self.last_t = t;
        self.ticks += 1;
        let tilt_deg = truth.tilt.to_degrees();
        if tilt_deg.is_finite() {
            self.max_tilt = self.max_tilt.max(tilt_deg);
        }
        let newly_tilted = self.tilt_limit_time.is_none() && tilt_deg > self.cfg.forewarn_tilt_deg;
        if newly_tilted {
            self.tilt_limit_time = Some(t);
        }
        if self.fall_time.is_none() && (tilt_deg > self.cfg.fall_tilt_deg || truth.fallen) {
            self.fall_time = Some(t);
            self.fall_direction = FallDirection::of(truth.roll, truth.pitch);
        }
        if self.fall_time.is_none() {
            let r2 = truth.roll_rate.powi(2) + truth.pitch_rate.powi(2);
            if r2.is_finite() {
                self.rate_sq_sum += r2;
                self.rate_ticks += 1;
            }
            let c = [truth.com[0], truth.com[1]];
            if c.iter().all(|v| v.is_finite()) {
                self.com_first.get_or_insert(c);
                self.com_last = c;
            }
        }
        let disturbed = t <= self.disturbed_until;
        let counting = t >= self.cfg.settle_time && !disturbed && self.tilt_limit_time.is_none();
        let watching = self.tilt_limit_time.is_none() || newly_tilted;
        let th = self.cfg.alarm_threshold;
        let last_push = self.pushes.last().map(|p| p.t_s);
        for (s, &tau) in self.indicators.iter_mut().zip(tau) {
            s.max_tau = s.max_tau.max(tau);
            let alarm = tau > th;
            if counting {
                s.undisturbed += 1;
                s.alarms += u64::from(alarm);
            }
            if alarm {
                if disturbed
                    && let (Some(d), Some(p)) = (s.delays.last_mut(), last_push)
                    && d.is_none()
                {
                    *d = Some(t - p);
                }
                let in_watch = last_push.is_some() || t >= self.cfg.settle_time;
                if watching && in_watch && s.first_alarm_in_watch.is_none() {
                    s.first_alarm_in_watch = Some(t);
                }
            }
            if newly_tilted {
                s.forewarn = s.first_alarm_in_watch.map(|a| t - a);
            } else if self.tilt_limit_time.is_some() && s.forewarn.is_none() && alarm && disturbed {
                // Alarm after the tilt limit: a negative forewarn time.
                if let Some(limit) = self.tilt_limit_time {
                    s.forewarn = Some(limit - t);
                }
            }
        }
        for (s, o) in self.reflexes.iter_mut().zip(reflexes) {
            s.max = s.max.max(o.activation);
            let active = o.activation > 0.0;
            s.active_ticks += u64::from(active);
            s.activations += u64::from(active && !s.was_active);
            s.was_active = active;
        }
    }

    /// Whether the robot has fallen, and when.
    pub fn fall_time(&self) -> Option<f64> {
        self.fall_time
    }

    /// The summary of everything observed.
    pub fn summary(
        &self,
        scenario: &str,
        seed: u64,
        control_dt: f64,
        invalid: Option<String>,
    ) -> RunSummary {
        let indicators = self
            .indicator_ids
            .iter()
            .zip(&self.indicators)
            .map(|(id, s)| {
                (
                    id.clone(),
                    IndicatorSummary {
                        false_alarm_rate: if s.undisturbed > 0 {
                            s.alarms as f64 / s.undisturbed as f64
                        } else {
                            0.0
                        },
                        undisturbed_ticks: s.undisturbed,
                        false_alarm_ticks: s.alarms,
                        detection_delay_s: s.delays.clone(),
                        forewarn_s: s.forewarn,
                        max_tau: s.max_tau,
                    },
                )
            })
            .collect();
        let reflexes = self
            .reflex_ids
            .iter()
            .zip(&self.reflexes)
            .map(|(id, s)| {
                (
                    id.clone(),
                    ReflexSummary {
                        max_activation: s.max,
                        active_share: if self.ticks > 0 {
                            s.active_ticks as f64 / self.ticks as f64
                        } else {
                            0.0
                        },
                        activations: s.activations,
                    },
                )
            })
            .collect();
        RunSummary {
            scenario: scenario.to_string(),
            seed,
            duration_s: self.ticks as f64 * control_dt,
            control_dt_s: control_dt,
            valid: invalid.is_none(),
            invalid_reason: invalid,
            fell: self.fall_time.is_some(),
            fall_time_s: self.fall_time,
            tilt_limit_time_s: self.tilt_limit_time,
            max_tilt_deg: self.max_tilt,
            rms_trunk_rate_deg_s: if self.rate_ticks > 0 {
                (self.rate_sq_sum / self.rate_ticks as f64)
                    .sqrt()
                    .to_degrees()
            } else {
                0.0
            },
            com_displacement_m: match self.com_first {
                Some(f) => [self.com_last[0] - f[0], self.com_last[1] - f[1]],
                None => [0.0; 2],
            },
            pushes: self.pushes.clone(),
            indicators,
            reflexes,
            source_notes: Vec::new(),
            recording: false,
            damage: None,
            fall_direction: self.fall_direction,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fall_has_the_direction_of_the_larger_lean() {
        assert_eq!(FallDirection::of(0.1, 0.5), Some(FallDirection::Forward));
        assert_eq!(FallDirection::of(0.1, -0.5), Some(FallDirection::Backward));
        assert_eq!(FallDirection::of(0.6, -0.5), Some(FallDirection::Right));
        assert_eq!(FallDirection::of(-0.6, 0.5), Some(FallDirection::Left));
        assert_eq!(FallDirection::of(f64::NAN, 0.5), None);
        let mut j = judge();
        let mut t = truth(2.0, 60.0);
        t.roll = -1.0;
        j.observe(&t, &[], &[]);
        let s = j.summary("x", 1, 0.012, None);
        assert_eq!(s.fall_direction, Some(FallDirection::Left));
        assert_eq!(FallDirection::Left.name(), "left");
    }

    fn truth(t: f64, tilt_deg: f64) -> GroundTruth {
        GroundTruth {
            t,
            tilt: tilt_deg.to_radians(),
            ..GroundTruth::default()
        }
    }

    fn judge() -> RunJudge {
        let cfg = Judge {
            settle_time: 1.0,
            disturbed_window: 1.0,
            ..Judge::default()
        };
        RunJudge::new(cfg, vec!["i".into()], vec!["r".into()])
    }

    #[test]
    fn false_alarms_count_only_undisturbed_settled_ticks() {
        let mut j = judge();
        let idle = [ReflexOutput::IDLE];
        // 0.0..1.0 s settling: alarms ignored.
        for k in 0..100 {
            j.observe(&truth(k as f64 * 0.01, 0.0), &[0.9], &idle);
        }
        // 1.0..2.0 s: 10 alarms out of 100 ticks.
        for k in 100..200 {
            let tau = if k % 10 == 0 { 0.9 } else { 0.1 };
            j.observe(&truth(k as f64 * 0.01, 0.0), &[tau], &idle);
        }
        let s = j.summary("x", 0, 0.01, None);
        let i = &s.indicators["i"];
        assert_eq!(i.undisturbed_ticks, 100);
        assert_eq!(i.false_alarm_ticks, 10);
        assert!((i.false_alarm_rate - 0.1).abs() < 1e-12);
    }

    #[test]
    fn detection_delay_and_forewarn_after_a_push() {
        let mut j = judge();
        let idle = [ReflexOutput::IDLE];
        for k in 0..200 {
            j.observe(&truth(k as f64 * 0.01, 0.0), &[0.0], &idle);
        }
        j.push_started(PushRecord {
            t_s: 2.0,
            point: "p".into(),
            impulse_ns: 1.0,
            phase_rad: 0.0,
        });
        for k in 200..400 {
            let t = k as f64 * 0.01;
            let tau = if t >= 2.05 { 0.9 } else { 0.0 };
            let tilt = if t >= 2.5 { 60.0 } else { 0.0 };
            j.observe(&truth(t, tilt), &[tau], &idle);
        }
        let s = j.summary("x", 0, 0.01, None);
        let i = &s.indicators["i"];
        let d = i.detection_delay_s[0].expect("detected");
        assert!((d - 0.05).abs() < 1e-9, "{d}");
        let f = i.forewarn_s.expect("forewarn");
        assert!((f - 0.45).abs() < 1e-9, "{f}");
        assert!(s.fell);
        assert_eq!(i.false_alarm_ticks, 0);
    }

    #[test]
    fn reflex_activations_are_counted_on_rising_edges() {
        let mut j = judge();
        let on = [ReflexOutput {
            activation: 0.5,
            ..ReflexOutput::IDLE
        }];
        let off = [ReflexOutput::IDLE];
        for k in 0..10 {
            let o = if (2..4).contains(&k) || k == 7 {
                &on
            } else {
                &off
            };
            j.observe(&truth(k as f64, 0.0), &[0.0], o);
        }
        let s = j.summary("x", 0, 1.0, None);
        assert_eq!(s.reflexes["r"].activations, 2);
        assert!((s.reflexes["r"].active_share - 0.3).abs() < 1e-12);
    }
}
