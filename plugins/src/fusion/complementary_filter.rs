//! One axis of the paper's attitude fusion (docs/method.md §1): a complementary filter of
//! the accelerometer tilt and the integrated bias-corrected gyro rate, with the gyro
//! bias calibrated over fixed windows.
//!
//! **Filter.** With `θ_a` the accelerometer tilt, `ω` the gyro rate, `b` the bias
//! estimate, `T` the crossover time constant and `k = dt / (T + dt)`:
//!
//! ```text
//! θ⁻ = θ_{t−1} + (ω − b)·dt            (integrated bias-corrected gyro)
//! θ_t = θ⁻ + k·wrap(θ_a − θ⁻)          (low-frequency part of θ_a)
//! ```
//!
//! i.e. `θ` is the low-pass (time constant `T`) of `θ_a` plus the high-pass of the
//! integrated gyro: short linear accelerations, which corrupt `θ_a`, are attenuated by
//! about `1/(ωT)` at angular frequency ω.
//!
//! **Bias calibration** *(reading of "over intervals of 2.4 s the integrated
//! bias-corrected gyro rates equal the difference between the tilts estimated from the
//! accelerometers")*: the samples are cut into consecutive windows of length `W`
//! (2.4 s). For each window `k` we keep the means of `θ_a`, of the raw gyro integral
//! `G(t) = ∫ω dt` and of the time. Between consecutive windows the assumption reads
//! `(Ḡ_k − Ḡ_{k−1}) − b·(t̄_k − t̄_{k−1}) = θ̄_a,k − θ̄_a,k−1`, so
//!
//! ```text
//! b_k = ((Ḡ_k − Ḡ_{k−1}) − (θ̄_a,k − θ̄_a,k−1)) / (t̄_k − t̄_{k−1})
//! ```
//!
//! Window means (the "tilts" at both ends are 2.4 s averages) make the estimate far less
//! sensitive to the gait-periodic accelerations than single samples would be. The bias
//! follows `b ← b + g (b_k − b)` with `g = max(1/n, bias_gain)` (a running mean over the
//! first windows, then exponential forgetting to track drift). Ticks whose
//! accelerometer tilt is not trusted are left out of all three means; a tick with a
//! missing or saturated gyro rate breaks the chain (the integral is wrong from there
//! on); an estimate with `|b_k| > max_bias` is discarded.

use upright_core::angle::wrap_angle as wrap;

/// Parameters of one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisParams {
    /// Crossover time constant T of the complementary filter, s.
    pub time_constant: f64,
    /// Bias calibration window W, s.
    pub bias_window: f64,
    /// Smallest gain of the bias update per window, in (0, 1].
    pub bias_gain: f64,
    /// Largest plausible bias, rad/s; window estimates beyond are discarded.
    pub max_bias: f64,
}

/// What one tick provides to one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisInput {
    /// Gyro rate about the axis, rad/s, `None` if unusable (NaN).
    pub rate: Option<f64>,
    /// Accelerometer tilt, rad, `None` if not trusted this tick (the tick is then
    /// left out of the calibration window's means).
    pub accel_tilt: Option<f64>,
    /// Whether the gyro rate is trustworthy (not saturated); an untrusted or missing
    /// rate corrupts the gyro integral and breaks the calibration chain.
    pub gyro_trusted: bool,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct WindowSums {
    n: u64,
    elapsed: f64,
    sum_accel: f64,
    sum_gyro: f64,
    sum_t: f64,
    valid: bool,
}

/// State of one axis.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisFilter {
    p: AxisParams,
    angle: f64,
    rate: f64,
    bias: f64,
    initialised: bool,
    clock: f64,
    gyro_integral: f64,
    window: WindowSums,
    previous: Option<(f64, f64, f64)>,
    windows_used: u64,
    last_window_bias: f64,
}

impl AxisFilter {
    /// A new axis filter with bias estimate `initial_bias` (rad/s).
    pub fn new(p: AxisParams, initial_bias: f64) -> Self {
        Self {
            p,
            angle: 0.0,
            rate: 0.0,
            bias: initial_bias,
            initialised: false,
            clock: 0.0,
            gyro_integral: 0.0,
            window: WindowSums {
                valid: true,
                ..WindowSums::default()
            },
            previous: None,
            windows_used: 0,
            last_window_bias: f64::NAN,
        }
    }

    /// Estimated angle, rad, in (−π, π].
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// Bias-corrected rate, rad/s.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Current bias estimate, rad/s.
    pub fn bias(&self) -> f64 {
        self.bias
    }

    /// Number of windows that updated the bias.
    pub fn windows_used(&self) -> u64 {
        self.windows_used
    }

    /// The last window's raw bias estimate `b_k`, rad/s (NaN before the first).
    pub fn last_window_bias(&self) -> f64 {
        self.last_window_bias
    }

    /// One tick of `dt` seconds. Returns `(angle, bias-corrected rate)`; both stay
    /// finite whatever the input.
    pub fn step(&mut self, input: AxisInput, dt: f64) -> (f64, f64) {
        let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
        let rate = input.rate.filter(|r| r.is_finite());
        let accel = input.accel_tilt.filter(|a| a.is_finite());
        self.clock += dt;
        if let Some(r) = rate {
            self.gyro_integral += r * dt;
        }
        if !self.gyro_integral.is_finite() {
            // Absurd rates overflowed the integral: restart the calibration chain.
            self.gyro_integral = 0.0;
            self.window.valid = false;
            self.previous = None;
        }

        // Complementary filter.
        if !self.initialised
            && let Some(a) = accel
        {
            self.angle = a;
            self.initialised = true;
        }
        self.rate = rate.map_or(0.0, |r| r - self.bias);
        let predicted = wrap(self.angle + self.rate * dt);
        self.angle = match accel {
            Some(a) if self.initialised => {
                let k = dt / (self.p.time_constant + dt);
                wrap(predicted + k * wrap(a - predicted))
            }
            _ => predicted,
        };
        if !self.angle.is_finite() {
            self.angle = accel.unwrap_or(0.0);
        }

        // Bias calibration window.
        let w = &mut self.window;
        if !(input.gyro_trusted && rate.is_some()) {
            w.valid = false;
        } else if let Some(a) = accel {
            w.n += 1;
            w.sum_accel += a;
            w.sum_gyro += self.gyro_integral;
            w.sum_t += self.clock;
        }
        w.elapsed += dt;
        if w.elapsed >= self.p.bias_window - 0.5 * dt {
            self.close_window();
        }
        (self.angle, self.rate)
    }

    fn close_window(&mut self) {
        let w = self.window;
        self.window = WindowSums {
            valid: true,
            ..WindowSums::default()
        };
        if !w.valid || w.n == 0 {
            self.previous = None;
            return;
        }
        let n = w.n as f64;
        let (a, g, t) = (w.sum_accel / n, w.sum_gyro / n, w.sum_t / n);
        if let Some((a0, g0, t0)) = self.previous {
            let span = t - t0;
            if span > 0.0 {
                let b = ((g - g0) - wrap(a - a0)) / span;
                self.last_window_bias = b;
                if b.is_finite() && b.abs() <= self.p.max_bias {
                    self.windows_used += 1;
                    let gain = (1.0 / self.windows_used as f64).max(self.p.bias_gain);
                    self.bias += gain * (b - self.bias);
                }
            }
        }
        // Re-base the gyro integral on this window's mean to keep it small.
        self.gyro_integral -= g;
        self.previous = Some((a, 0.0, t));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> AxisParams {
        AxisParams {
            time_constant: 2.0,
            bias_window: 2.4,
            bias_gain: 0.2,
            max_bias: 0.35,
        }
    }

    #[test]
    fn static_tilt_with_gyro_bias_converges() {
        let mut f = AxisFilter::new(params(), 0.0);
        let dt = 0.012;
        for _ in 0..(30.0 / dt) as usize {
            f.step(
                AxisInput {
                    rate: Some(0.02),
                    accel_tilt: Some(0.1),
                    gyro_trusted: true,
                },
                dt,
            );
        }
        assert!((f.bias() - 0.02).abs() < 1e-6, "{}", f.bias());
        assert!((f.angle() - 0.1).abs() < 1e-4, "{}", f.angle());
        assert!(f.rate().abs() < 1e-6);
    }

    #[test]
    fn high_frequency_accel_error_is_attenuated() {
        // True tilt 0; the accelerometer tilt has a 0.2 rad error at 1.75 Hz.
        let mut f = AxisFilter::new(params(), 0.0);
        let dt = 0.012;
        let w = std::f64::consts::TAU * 1.75;
        let mut worst: f64 = 0.0;
        for i in 0..(40.0 / dt) as usize {
            let t = i as f64 * dt;
            let (a, _) = f.step(
                AxisInput {
                    rate: Some(0.0),
                    accel_tilt: Some(0.2 * (w * t).sin()),
                    gyro_trusted: true,
                },
                dt,
            );
            if t > 20.0 {
                worst = worst.max(a.abs());
            }
        }
        // 0.2 / (ωT) = 0.0091 rad, plus what the bias estimate picks up.
        assert!(worst < 0.015, "{worst}");
    }

    #[test]
    fn garbage_input_keeps_the_state_finite() {
        let mut f = AxisFilter::new(params(), 0.0);
        for (i, x) in [f64::NAN, f64::INFINITY, -1e308, 1e308, 0.0]
            .iter()
            .cycle()
            .take(2000)
            .enumerate()
        {
            let (a, r) = f.step(
                AxisInput {
                    rate: Some(*x),
                    accel_tilt: if i % 3 == 0 { Some(*x) } else { None },
                    gyro_trusted: true,
                },
                if i % 7 == 0 { f64::NAN } else { 0.012 },
            );
            assert!(a.is_finite() && r.is_finite(), "tick {i}: {a} {r}");
        }
        assert!(f.bias().is_finite());
    }
}
