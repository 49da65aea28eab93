//! The trunk IMU: a dual-axis accelerometer (ADXL203-like) and roll/pitch gyros
//! (ADXRS300-like), with bandwidth, noise, bias, bias drift, range and quantisation.
//!
//! Default figures (data-sheet values rounded, with a 10-bit ADC over each range):
//!
//! | quantity | accelerometer | gyro |
//! | --- | --- | --- |
//! | range | ±1.5 g (±14.7 m/s²) | ±300 °/s (±5.24 rad/s) |
//! | bandwidth (1st-order) | 50 Hz | 40 Hz |
//! | white noise, rms at that bandwidth | 1.1 mg (0.011 m/s²) | 0.8 °/s (0.014 rad/s) |
//! | initial bias, σ per axis | 10 mg (0.098 m/s²) | 0.5 °/s (0.0087 rad/s) |
//! | bias random walk | 0.2 mg/√s (0.002 m/s²/√s) | 0.05 °/s/√s (0.00087 rad/s/√s) |
//! | quantisation | 3 g / 1024 = 2.9 mg (0.0287 m/s²) | 600 °/s / 1024 = 0.59 °/s (0.0102 rad/s) |
//!
//! ADXL203: noise density 110 µg/√Hz; ADXRS300: 0.1 °/s/√Hz, so at the bandwidths above
//! the rms noise is as listed (equivalent noise bandwidth 1.57 × cut-off).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use upright_core::config::check;
use upright_core::{FieldError, ImuReading, Validate};

/// Noise model of one sensor axis type.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisNoise {
    /// Measurement range, ± this value (m/s² or rad/s); readings saturate there.
    /// Finite, > 0.
    pub range: f64,
    /// First-order low-pass cut-off of the sensor, Hz; finite, > 0.
    pub bandwidth_hz: f64,
    /// White noise standard deviation of each sample, same unit as `range`; finite,
    /// ≥ 0.
    pub noise: f64,
    /// Standard deviation of the initial bias per axis, same unit as `range`; finite,
    /// ≥ 0.
    pub bias: f64,
    /// Bias random walk, unit/√s; finite, ≥ 0.
    pub bias_drift: f64,
    /// Quantisation step, same unit as `range` (0: none); finite, ≥ 0.
    pub resolution: f64,
}

impl Validate for AxisNoise {
    /// Checks that range and bandwidth are finite and > 0, the noise, bias, drift and
    /// resolution finite and ≥ 0.
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("range", self.range)?;
        check::positive("bandwidth_hz", self.bandwidth_hz)?;
        check::non_negative("noise", self.noise)?;
        check::non_negative("bias", self.bias)?;
        check::non_negative("bias_drift", self.bias_drift)?;
        check::non_negative("resolution", self.resolution)
    }
}

/// How the reading of a control tick is taken from the band-limited sensor signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ImuSampling {
    /// The filtered value at the end of the tick (default). With the default
    /// bandwidths (50 and 40 Hz) above half the control rate (41.7 Hz at 12 ms), what
    /// the physics does in step with the control tick (the servos get new targets
    /// every tick) is aliased into the readings' mean: walking in a turn, the
    /// accelerometer's mean roll is 1.2–1.9° off the true tilt
    /// (`cargo run --release -p upright-tools --bin imu_probe`).
    #[default]
    Last,
    /// The mean of the filtered values over the tick's physics steps, as a driver
    /// that oversamples and averages: a box filter over the control period, whose
    /// zeros at the control rate and its harmonics remove what is in step with the
    /// tick (the same probe finds the mean within 0.006 m/s²).
    TickMean,
}

/// Parameters of the trunk IMU.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuParams {
    /// Accelerometer axes (x, y; and z if enabled), m/s².
    pub accel: AxisNoise,
    /// Gyro axes (roll, pitch; and yaw if enabled), rad/s.
    pub gyro: AxisNoise,
    /// How a control tick's reading is taken (default [`ImuSampling::Last`]).
    pub sampling: ImuSampling,
    /// The IMU also has the accelerometer's z axis and a yaw gyro (default `false`:
    /// the paper's robot had a dual-axis accelerometer and two gyros).
    pub z_axes: bool,
}

impl Default for ImuParams {
    fn default() -> Self {
        Self {
            accel: AxisNoise {
                range: 1.5 * 9.81,
                bandwidth_hz: 50.0,
                noise: 0.011,
                bias: 0.098,
                bias_drift: 0.002,
                resolution: 3.0 * 9.81 / 1024.0,
            },
            gyro: AxisNoise {
                range: 300f64.to_radians(),
                bandwidth_hz: 40.0,
                noise: 0.8f64.to_radians(),
                bias: 0.5f64.to_radians(),
                bias_drift: 0.05f64.to_radians(),
                resolution: 600f64.to_radians() / 1024.0,
            },
            sampling: ImuSampling::Last,
            z_axes: false,
        }
    }
}

impl Validate for ImuParams {
    /// Checks both axis types ([`AxisNoise`]'s rules); the field path is inside the
    /// params (`accel.noise`).
    fn validate(&self) -> Result<(), FieldError> {
        self.accel.validate().map_err(|e| e.within("accel"))?;
        self.gyro.validate().map_err(|e| e.within("gyro"))
    }
}

/// State of the simulated IMU: filters, biases and its random generator.
#[derive(Clone, Debug)]
pub struct ImuModel {
    params: ImuParams,
    noisy: bool,
    rng: ChaCha8Rng,
    /// Filtered true specific force (x, y, z) in the IMU frame.
    accel_f: [f64; 3],
    /// Filtered true rate (x, y, z) in the IMU frame.
    gyro_f: [f64; 3],
    accel_bias: [f64; 3],
    gyro_bias: [f64; 3],
    initialised: bool,
    /// Sums of the filtered values since the last sample and their count, for
    /// [`ImuSampling::TickMean`].
    accel_sum: [f64; 3],
    gyro_sum: [f64; 3],
    summed: u32,
}

impl ImuModel {
    /// A new IMU; `noisy = false` gives an ideal sensor (no noise, bias, drift or
    /// quantisation; range limits and bandwidth stay).
    pub fn new(params: ImuParams, noisy: bool, seed: u64) -> Self {
        let mut m = Self {
            params,
            noisy,
            rng: ChaCha8Rng::seed_from_u64(seed),
            accel_f: [0.0; 3],
            gyro_f: [0.0; 3],
            accel_bias: [0.0; 3],
            gyro_bias: [0.0; 3],
            initialised: false,
            accel_sum: [0.0; 3],
            gyro_sum: [0.0; 3],
            summed: 0,
        };
        m.draw_biases();
        m
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    fn draw_biases(&mut self) {
        if !self.noisy {
            return;
        }
        for i in 0..3 {
            self.accel_bias[i] = self.params.accel.bias * self.normal();
            self.gyro_bias[i] = self.params.gyro.bias * self.normal();
        }
    }

    /// The current gyro bias per axis `[roll, pitch, yaw]`, rad/s (ground truth for
    /// judging a bias estimate).
    pub fn gyro_bias(&self) -> [f64; 3] {
        self.gyro_bias
    }

    /// Re-seeds the noise generator (biases are kept: they belong to the hardware).
    pub fn reseed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// Feeds one physics step of true specific force (m/s²) and angular rate
    /// (rad/s), both in the IMU frame, through the sensor bandwidth.
    pub fn filter(&mut self, specific_force: [f64; 3], rate: [f64; 3], dt: f64) {
        if !self.initialised {
            self.accel_f = specific_force;
            self.gyro_f = rate;
            self.initialised = true;
        } else {
            let ka = 1.0 - (-std::f64::consts::TAU * self.params.accel.bandwidth_hz * dt).exp();
            let kg = 1.0 - (-std::f64::consts::TAU * self.params.gyro.bandwidth_hz * dt).exp();
            for i in 0..3 {
                self.accel_f[i] += ka * (specific_force[i] - self.accel_f[i]);
                self.gyro_f[i] += kg * (rate[i] - self.gyro_f[i]);
            }
        }
        if self.params.sampling == ImuSampling::TickMean {
            for i in 0..3 {
                self.accel_sum[i] += self.accel_f[i];
                self.gyro_sum[i] += self.gyro_f[i];
            }
            self.summed += 1;
        }
    }

    /// The band-limited true values a sample is taken from (see [`ImuSampling`]);
    /// resets the tick's sums.
    fn sampled_values(&mut self) -> ([f64; 3], [f64; 3]) {
        if self.params.sampling == ImuSampling::Last || self.summed == 0 {
            return (self.accel_f, self.gyro_f);
        }
        let n = f64::from(self.summed);
        let out = (self.accel_sum.map(|v| v / n), self.gyro_sum.map(|v| v / n));
        self.accel_sum = [0.0; 3];
        self.gyro_sum = [0.0; 3];
        self.summed = 0;
        out
    }

    /// Samples the sensor at the end of a control tick of `dt` seconds (the bias
    /// random walk advances by `dt`). With [`ImuParams::z_axes`] the reading has the
    /// accelerometer z and the yaw gyro.
    pub fn sample(&mut self, dt: f64) -> ImuReading {
        let z_axes = self.params.z_axes;
        let (accel_f, gyro_f) = self.sampled_values();
        let mut a = [0.0; 3];
        let mut g = [0.0; 3];
        for i in 0..3 {
            if self.noisy {
                let (da, dg) = (self.normal(), self.normal());
                self.accel_bias[i] += self.params.accel.bias_drift * dt.sqrt() * da;
                self.gyro_bias[i] += self.params.gyro.bias_drift * dt.sqrt() * dg;
                let (na, ng) = (self.normal(), self.normal());
                a[i] = accel_f[i] + self.accel_bias[i] + self.params.accel.noise * na;
                g[i] = gyro_f[i] + self.gyro_bias[i] + self.params.gyro.noise * ng;
            } else {
                a[i] = accel_f[i];
                g[i] = gyro_f[i];
            }
            a[i] = finish(a[i], &self.params.accel, self.noisy);
            g[i] = finish(g[i], &self.params.gyro, self.noisy);
        }
        ImuReading {
            accel_x: a[0],
            accel_y: a[1],
            accel_z: z_axes.then_some(a[2]),
            gyro_roll: g[0],
            gyro_pitch: g[1],
            gyro_yaw: z_axes.then_some(g[2]),
        }
    }
}

fn finish(v: f64, p: &AxisNoise, quantise: bool) -> f64 {
    let v = v.clamp(-p.range, p.range);
    if quantise && p.resolution > 0.0 {
        (v / p.resolution).round() * p.resolution
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_refuses_a_bad_axis_value_naming_its_path_and_rule() {
        assert_eq!(ImuParams::default().validate(), Ok(()));
        let mut p = ImuParams::default();
        p.accel.noise = -0.01;
        let e = p.validate().expect_err("negative noise");
        assert_eq!(e.field, "accel.noise");
        assert_eq!(e.value, "-0.01");
        assert_eq!(e.reason, "must be a finite number ≥ 0");
        let mut p = ImuParams::default();
        p.gyro.bandwidth_hz = 0.0;
        let e = p.validate().expect_err("zero bandwidth");
        assert_eq!(e.field, "gyro.bandwidth_hz");
        assert_eq!(e.reason, "must be a finite number > 0");
        // Zero noise, bias, drift and resolution are an ideal sensor, accepted.
        let mut p = ImuParams::default();
        p.gyro.noise = 0.0;
        p.gyro.resolution = 0.0;
        assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn ideal_sensor_reads_gravity_and_saturates() {
        let three_axis = ImuParams {
            z_axes: true,
            ..ImuParams::default()
        };
        let mut m = ImuModel::new(three_axis, false, 1);
        m.filter([0.0, 0.0, 9.81], [0.0, 10.0, 0.5], 0.001);
        let r = m.sample(0.012);
        assert_eq!(r.accel_z, Some(9.81));
        assert_eq!(r.gyro_yaw, Some(0.5));
        let mut two_axis = ImuModel::new(ImuParams::default(), false, 1);
        two_axis.filter([0.0, 0.0, 9.81], [0.0, 10.0, 0.5], 0.001);
        let r2 = two_axis.sample(0.012);
        assert_eq!((r2.accel_z, r2.gyro_yaw), (None, None));
        assert!((r.gyro_pitch - 300f64.to_radians()).abs() < 1e-12);
    }

    /// A disturbance in step with the control tick (a 1 m/s² sawtooth over each 12 ms
    /// tick, mean zero) biases the last-value sample but not the tick mean; a constant
    /// reads the same either way.
    #[test]
    fn tick_mean_removes_what_is_in_step_with_the_tick() {
        let mean_reading = |sampling: ImuSampling, offset: f64| {
            let params = ImuParams {
                sampling,
                ..ImuParams::default()
            };
            let mut m = ImuModel::new(params, false, 1);
            let (mut sum, mut n) = (0.0, 0.0);
            for tick in 0..500 {
                for k in 0..12 {
                    let saw = (f64::from(k) - 5.5) / 5.5;
                    m.filter([offset + saw, 0.0, 9.81], [0.0; 3], 0.001);
                }
                let r = m.sample(0.012);
                if tick >= 100 {
                    sum += r.accel_x;
                    n += 1.0;
                }
            }
            sum / n
        };
        let last = mean_reading(ImuSampling::Last, 0.0);
        let tick_mean = mean_reading(ImuSampling::TickMean, 0.0);
        assert!(
            last > 0.3,
            "last-value sampling aliases the sawtooth: {last}"
        );
        assert!(
            tick_mean.abs() < 0.05,
            "the tick mean does not: {tick_mean}"
        );
        let steady = mean_reading(ImuSampling::TickMean, 2.0) - tick_mean;
        assert!((steady - 2.0).abs() < 1e-9, "{steady}");
    }

    #[test]
    fn noise_has_the_documented_spread() {
        let mut m = ImuModel::new(ImuParams::default(), true, 7);
        m.filter([0.0; 3], [0.0; 3], 0.001);
        let n = 4000;
        let xs: Vec<f64> = (0..n).map(|_| m.sample(0.012).gyro_roll).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        // White noise 0.014 rad/s plus quantisation (0.0102/√12) plus a slow drift.
        assert!(sd > 0.010 && sd < 0.03, "sd {sd}");
    }
}
