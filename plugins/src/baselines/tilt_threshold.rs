//! `tilt_threshold`: the fall detector most RoboCup humanoid teams use today —
//! low-pass filtered trunk tilt and gyro magnitude against fixed limits, with a dwell
//! time. This is the baseline the attitude model must beat.
//!
//! Defaults follow the published NUbots configuration
//! (`NUbots/NUbots`, `module/planning/FallingRelaxPlanner/data/config/FallingRelaxPlanner.yaml`):
//! exponential smoothing with factor 0.9 per sample (about 100 Hz there, i.e. a time
//! constant of 0.095 s, converted here so it holds at any control rate), a
//! gyroscope-magnitude limit of 1.0 rad/s and an accelerometer tilt limit of 45°,
//! falling when any limit is exceeded. The dwell time is the smoothing window of
//! Bit-Bots' HCM falling detector (`bitbots_hcm`, `Falling`: a fall is reported only
//! when no "stable" result occurred within `smooth_threshold` seconds); 0.036 s
//! (three 12 ms ticks) by default.
//!
//! τ is binary: 1 while the condition has held for the dwell time, else 0.

use serde::{Deserialize, Serialize};
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    BuildContext, FieldError, InitContext, InstabilityIndicator, Observation, PluginError,
    PluginFactory, PluginRegistration,
};

/// Config of `tilt_threshold`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TiltThresholdConfig {
    /// Tilt limit, degrees from upright (default 45).
    pub tilt_limit_deg: f64,
    /// Gyro magnitude limit, `|(ω_roll, ω_pitch)|`, rad/s (default 1.0).
    pub gyro_limit: f64,
    /// Time constant of the exponential low-pass on both signals, s (default 0.095).
    pub time_constant: f64,
    /// How long a limit must be exceeded before τ = 1, s (default 0.036).
    pub dwell: f64,
}

impl Default for TiltThresholdConfig {
    fn default() -> Self {
        Self {
            tilt_limit_deg: 45.0,
            gyro_limit: 1.0,
            time_constant: 0.095,
            dwell: 0.036,
        }
    }
}

impl Validate for TiltThresholdConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::in_open_range("tilt_limit_deg", self.tilt_limit_deg, 0.0, 180.0)?;
        check::positive("gyro_limit", self.gyro_limit)?;
        check::non_negative("time_constant", self.time_constant)?;
        check::non_negative("dwell", self.dwell)
    }
}

/// Exponential low-pass: `y += α (x − y)`, α from a time constant and the tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowPass {
    alpha: f64,
    y: f64,
    primed: bool,
}

impl LowPass {
    /// A filter with time constant `tau` (s) sampled every `dt` (s); `tau = 0` passes
    /// the input through.
    pub fn new(tau: f64, dt: f64) -> Self {
        let alpha = if tau > 0.0 {
            1.0 - (-dt / tau).exp()
        } else {
            1.0
        };
        Self {
            alpha,
            y: 0.0,
            primed: false,
        }
    }

    /// Feeds one sample; non-finite samples are skipped. Returns the output.
    pub fn update(&mut self, x: f64) -> f64 {
        if x.is_finite() {
            if self.primed {
                self.y += self.alpha * (x - self.y);
            } else {
                self.y = x;
                self.primed = true;
            }
        }
        self.y
    }
}

/// The indicator.
#[derive(Clone, Debug)]
pub struct TiltThreshold {
    cfg: TiltThresholdConfig,
    tilt: LowPass,
    gyro: LowPass,
    over_for: f64,
    dt: f64,
}

impl TiltThreshold {
    /// A detector with this config (call `init` before use).
    pub fn new(cfg: TiltThresholdConfig) -> Self {
        Self {
            tilt: LowPass::new(cfg.time_constant, 0.012),
            gyro: LowPass::new(cfg.time_constant, 0.012),
            cfg,
            over_for: 0.0,
            dt: 0.012,
        }
    }

    /// Tilt from the accelerometer alone (specific force), rad.
    fn accel_tilt(obs: &Observation) -> f64 {
        let a = &obs.raw.imu;
        let horizontal = a.accel_x.hypot(a.accel_y);
        match a.accel_z {
            Some(z) => horizontal.atan2(z),
            None => (horizontal / 9.81).clamp(-1.0, 1.0).asin(),
        }
    }
}

impl InstabilityIndicator for TiltThreshold {
    fn signal_names(&self) -> Vec<String> {
        vec!["tilt_deg".into(), "gyro_magnitude".into()]
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        self.dt = ctx.control_dt;
        self.tilt = LowPass::new(self.cfg.time_constant, ctx.control_dt);
        self.gyro = LowPass::new(self.cfg.time_constant, ctx.control_dt);
        Ok(())
    }

    fn update(&mut self, obs: &Observation, out: &mut [f64]) -> f64 {
        let tilt_now = match obs.attitude {
            Some(a) => (a.roll.cos() * a.pitch.cos()).clamp(-1.0, 1.0).acos(),
            None => Self::accel_tilt(obs),
        };
        let tilt = self.tilt.update(tilt_now).to_degrees();
        let g = &obs.raw.imu;
        let gyro = self.gyro.update(g.gyro_roll.hypot(g.gyro_pitch));
        out[0] = tilt;
        out[1] = gyro;
        if tilt > self.cfg.tilt_limit_deg || gyro > self.cfg.gyro_limit {
            self.over_for += self.dt;
        } else {
            self.over_for = 0.0;
        }
        if self.over_for >= self.cfg.dwell - 1e-9 {
            1.0
        } else {
            0.0
        }
    }
}

/// Factory of `tilt_threshold`.
pub struct TiltThresholdFactory;

impl PluginFactory for TiltThresholdFactory {
    const NAME: &'static str = "tilt_threshold";
    const DESCRIPTION: &'static str = "baseline: low-passed tilt and gyro magnitude against fixed limits with a dwell (NUbots/Bit-Bots style)";
    type Config = TiltThresholdConfig;
    type Output = Box<dyn InstabilityIndicator>;

    fn build(
        cfg: TiltThresholdConfig,
        _ctx: &BuildContext<'_>,
    ) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(TiltThreshold::new(cfg)))
    }
}

inventory::submit!(PluginRegistration::of::<TiltThresholdFactory>());

#[cfg(test)]
mod tests {
    use super::*;
    use upright_core::AttitudeEstimate;

    fn obs(tilt_deg: f64, gyro: f64) -> Observation {
        let mut o = Observation {
            dt: 0.012,
            attitude: Some(AttitudeEstimate {
                roll: tilt_deg.to_radians(),
                ..AttitudeEstimate::default()
            }),
            ..Observation::default()
        };
        o.raw.imu.gyro_roll = gyro;
        o
    }

    #[test]
    fn fires_only_after_the_dwell() {
        let mut d = TiltThreshold::new(TiltThresholdConfig {
            time_constant: 0.0,
            dwell: 0.036,
            ..TiltThresholdConfig::default()
        });
        let mut out = [0.0; 2];
        assert_eq!(d.update(&obs(10.0, 0.2), &mut out), 0.0);
        assert_eq!(d.update(&obs(10.0, 1.5), &mut out), 0.0, "1 tick over");
        assert_eq!(d.update(&obs(10.0, 1.5), &mut out), 0.0, "2 ticks over");
        assert_eq!(d.update(&obs(10.0, 1.5), &mut out), 1.0, "3 ticks = 36 ms");
        assert_eq!(d.update(&obs(10.0, 0.1), &mut out), 0.0, "released");
        assert_eq!(d.update(&obs(50.0, 0.0), &mut out), 0.0);
        assert!((out[0] - 50.0).abs() < 1e-9);
    }

    #[test]
    fn low_pass_time_constant_is_rate_independent() {
        // After one time constant the step response reaches 1 − 1/e at any rate.
        for dt in [0.001, 0.012, 0.02] {
            let mut f = LowPass::new(0.1, dt);
            f.update(0.0);
            let n = (0.1 / dt).round() as usize;
            let mut y = 0.0;
            for _ in 0..n {
                y = f.update(1.0);
            }
            assert!((y - (1.0 - (-1.0f64).exp())).abs() < 0.02, "dt {dt}: {y}");
        }
    }

    #[test]
    fn nan_input_keeps_the_output_finite() {
        let mut d = TiltThreshold::new(TiltThresholdConfig::default());
        let mut out = [0.0; 2];
        d.update(&obs(5.0, 0.1), &mut out);
        let tau = d.update(&obs(f64::NAN, f64::NAN), &mut out);
        assert!(tau.is_finite() && out.iter().all(|v| v.is_finite()));
    }
}
