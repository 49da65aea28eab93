//! `attitude_fusion`: the paper's attitude sensor fusion (docs/method.md §1) as a
//! robot-independent [`Sensor`] plugin.
//!
//! Per tick it reads the trunk IMU of [`RawReadings`](upright_core::RawReadings):
//!
//! 1. **Accelerometer tilt** from the specific force (gravity reads `(0, 0, +g)` when
//!    upright): with a z axis `φ_a = atan2(a_y, a_z)`, `θ_a = atan2(−a_x, √(a_y² + a_z²))`;
//!    for a dual-axis sensor (`accel_z: None`, the paper's ADXL203)
//!    `θ_a = asin(−a_x / g)`, `φ_a = asin(a_y / (g cos θ_a))`. The tilt is not trusted
//!    in a tick where the accelerometer is saturated or the measured magnitude is off
//!    from g by more than `accel_gate · g` (impacts, free fall). With a yaw gyro the
//!    centripetal acceleration of walking in a turn is taken out first
//!    (`centripetal_correction`).
//! 2. **Gyro rates** → tilt rates by the ZYX kinematics
//!    `φ̇ = p + tan θ (q sin φ + r cos φ)`, `θ̇ = q cos φ − r sin φ` (φ, θ the
//!    accelerometer's low-passed tilt, `coupling_anchor`), with the yaw rate
//!    `r` from the yaw gyro when the IMU has one (`yaw_gyro_coupling`, default on);
//!    without one (the paper's robot) only with `euler_coupling`, `r` then being the
//!    commanded turning speed `gait.speed[2] · RobotInfo::max_speed[2]` while walking
//!    (`yaw_rate_from_gait`); otherwise `φ̇ = p`, `θ̇ = q`. Without the coupling, a
//!    trunk leaning forward by θ while turning at `r` reads a roll rate off by
//!    `r tan θ`, which the bias calibration then takes for a bias that changes with
//!    the turning speed.
//! 3. Per axis a [`crate::complementary_filter::AxisFilter`]: gyro bias calibrated over
//!    `bias_window` (2.4 s) windows, complementary filter with crossover
//!    `time_constant`.
//!
//! It writes `obs.attitude = Some(AttitudeEstimate { roll, roll_rate, pitch,
//! pitch_rate })` every tick (always finite) and publishes the signals of
//! [`SIGNALS`]. `fault` is a bit mask: 1 a NaN/∞ reading, 2 accelerometer saturated,
//! 4 gyro saturated, 8 readings frozen (bit-identical for `frozen_time`). A frozen
//! flag on a noise-free simulated robot standing still is expected.
//!
//! All durations are in seconds, so the behaviour does not change with the control
//! rate; the period is taken from [`Observation::dt`].

use serde::{Deserialize, Serialize};
use upright_core::angle::wrap_angle as wrap;
use upright_core::config::{ConfigError, Validate, check};
use upright_core::{
    AttitudeEstimate, BuildContext, FieldError, ImuReading, InitContext, Observation, PluginError,
    PluginFactory, PluginRegistration, Sensor,
};

use crate::complementary_filter::{AxisFilter, AxisInput, AxisParams};

/// Signals published by `attitude_fusion` (prefixed with the plugin id).
pub const SIGNALS: [&str; 11] = [
    "roll",
    "roll_rate",
    "pitch",
    "pitch_rate",
    "roll_bias",
    "pitch_bias",
    "accel_roll",
    "accel_pitch",
    "accel_used",
    "bias_windows",
    "fault",
];

/// Fault bit: a NaN or infinite reading this tick.
pub const FAULT_NON_FINITE: u32 = 1;
/// Fault bit: an accelerometer axis at its range limit.
pub const FAULT_ACCEL_SATURATED: u32 = 2;
/// Fault bit: a gyro axis at its range limit.
pub const FAULT_GYRO_SATURATED: u32 = 4;
/// Fault bit: every reading bit-identical for at least `frozen_time`.
pub const FAULT_FROZEN: u32 = 8;

/// Config of `attitude_fusion`. Defaults are the paper's sensor (ADXL203 ±1.5 g,
/// ADXRS300 ±300 °/s) and calibration window.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeFusionConfig {
    /// Crossover time constant of the complementary filter, s (default 2.0). Larger
    /// rejects more of the gait's linear accelerations, but lets a bias error `e`
    /// cause a tilt error of about `e · time_constant`.
    pub time_constant: f64,
    /// Gyro bias calibration window, s (default 2.4, the paper's).
    pub bias_window: f64,
    /// Smallest gain of the bias update per window, (0, 1] (default 1.0: each window
    /// pair's estimate replaces the bias). The effective bias during walking depends
    /// on the gait speed (while turning, the roll gyro reads tan θ · r besides the
    /// roll rate, and coning of the periodic roll, pitch and yaw), so it must settle
    /// within a few seconds after a speed change, or the attitude model learned during
    /// the gait test sequence's holds does not match steady walking. Measured on Jupp
    /// (`examples/attitude_quality.rs`, 60 support speeds, support speeds with false
    /// alarms above 0.5%): gain 0.5 with `euler_coupling` 27, gain 0.5 without 20,
    /// gain 1.0 without 8.
    pub bias_gain: f64,
    /// Largest plausible gyro bias, rad/s (default 0.35 ≈ 20 °/s); window estimates
    /// beyond it are discarded.
    pub max_bias: f64,
    /// Bias estimate at start `[roll, pitch]`, rad/s (default 0).
    pub initial_bias: [f64; 2],
    /// Gravity, m/s² (default 9.81); used for the dual-axis form and the gate.
    pub gravity: f64,
    /// The accelerometer tilt is trusted only while the measured magnitude is within
    /// `gravity · (1 ± accel_gate)` (dual-axis: horizontal part ≤ `gravity · (1 +
    /// accel_gate)`); default 0.5.
    pub accel_gate: f64,
    /// Accelerometer range, m/s², per axis; a reading at ≥ 99.9 % of it is saturated.
    /// `None`: unknown. Default 14.71 (1.5 g); the robot's when it tells it
    /// (`ranges_from_robot`).
    pub accel_limit: Option<f64>,
    /// Gyro range, rad/s; `None`: unknown. Default 5.236 (300 °/s); the robot's when
    /// it tells it (`ranges_from_robot`).
    pub gyro_limit: Option<f64>,
    /// When the robot tells its IMU's ranges (`RobotInfo::imu`), they replace
    /// `accel_limit` and `gyro_limit` (default true): a reading is saturated where the
    /// robot's sensor ends, not where the paper's did (the OP3's board reads ±2 g and
    /// ±2000 °/s, the paper's ±1.5 g and ±300 °/s).
    pub ranges_from_robot: bool,
    /// Readings unchanged bit for bit for this long are flagged frozen, s (default 0.5).
    pub frozen_time: f64,
    /// With a yaw gyro, use its rate in the Euler-rate kinematics (default true: they
    /// are then exact). Turning at `r` with the trunk pitched by θ, the roll gyro
    /// reads `−r tan θ` that is no roll; measured on the OP3 (trunk lean 0.2 rad) at
    /// three turning support speeds: false alarms 19.9 / 9.5 / 1.9% of ticks with a
    /// two-axis IMU, 0.00% with its yaw gyro and the coupling
    /// (`results/op3/yaw_gyro/`).
    pub yaw_gyro_coupling: bool,
    /// With a yaw gyro, take the centripetal acceleration of walking in a turn out of
    /// the accelerometer's reading before its tilt is used (default true): `ω × v`,
    /// `ω` the yaw gyro's rate and `v` the commanded walking velocity
    /// (`gait.speed · RobotInfo::max_speed`, heading frame, small tilt). Walking at
    /// 0.084 m/s while turning at 1.31 rad/s (the OP3 at the grid's backward turning
    /// corners) is 0.11 m/s² towards the turn's centre, which the accelerometer reads
    /// as 0.64° of tilt that is not there; measured at the OP3's nine worst support
    /// speeds, the correction takes the fused roll's RMS error from 1.07° to 0.69°
    /// (`results/op3/learning_time/`).
    pub centripetal_correction: bool,
    /// Without a yaw gyro, use the commanded yaw rate in the Euler-rate kinematics
    /// (default false). On Jupp (no yaw gyro, the paper's robot) the commanded
    /// turning speed is not the trunk's yaw rate, and the coupling then mixes the
    /// accelerometer's steady tilt error in a turn between roll and pitch: with it
    /// the bias calibration settled
    /// only after 40–50 s of turning, with an overshoot, against ~10 s without
    /// (`examples/fusion_settle.rs`), and the turning false alarms were more (see
    /// `bias_gain`). Without it the bias calibration absorbs the tan θ · r term of a
    /// steady turn.
    pub euler_coupling: bool,
    /// Evaluate the Euler-rate kinematics (either coupling) at the accelerometer's
    /// tilt low-passed with `time_constant`, not at the estimate (default true).
    /// Turning at `r`, an error `e` of the tilt the kinematics are evaluated at enters
    /// the tilt rates as about `r·e`. At the estimate, the bias calibration absorbs
    /// that a window later and the two form a loop whose error decays at about
    /// `1/(T·(1 + (r·d)²))`, `d` the calibration's delay (a few seconds): in the unit
    /// test at 1.3 rad/s the fused roll takes 38 s to follow a step of the
    /// accelerometer's, 7 s anchored. The anchor does not depend on the estimate, so
    /// there is no loop; what the low-pass leaves out (the gait's own sway, ±0.9–1.6°
    /// of roll on the OP3 at four turning and sideways speeds,
    /// `results/op3/coupling_anchor/span_wander.py`) only adds a periodic `r·x` that
    /// the model learns. Measured on the OP3 at
    /// its 60 support speeds, 90 s each, each variant with its own model
    /// (`results/op3/coupling_anchor/`): speeds with false alarms above 0.5% 11 → 8,
    /// summed 63.9 → 22.2 points.
    pub coupling_anchor: bool,
    /// Without a yaw gyro, take the yaw rate for `euler_coupling` from the commanded
    /// turning speed (default true).
    pub yaw_rate_from_gait: bool,
}

impl Default for AttitudeFusionConfig {
    fn default() -> Self {
        Self {
            time_constant: 2.0,
            bias_window: 2.4,
            bias_gain: 1.0,
            max_bias: 0.35,
            initial_bias: [0.0, 0.0],
            gravity: 9.81,
            accel_gate: 0.5,
            accel_limit: Some(1.5 * 9.80665),
            gyro_limit: Some(300f64.to_radians()),
            frozen_time: 0.5,
            ranges_from_robot: true,
            yaw_gyro_coupling: true,
            centripetal_correction: true,
            euler_coupling: false,
            coupling_anchor: true,
            yaw_rate_from_gait: true,
        }
    }
}

impl Validate for AttitudeFusionConfig {
    fn validate(&self) -> Result<(), FieldError> {
        check::positive("time_constant", self.time_constant)?;
        check::positive("bias_window", self.bias_window)?;
        if !(self.bias_gain.is_finite() && self.bias_gain > 0.0 && self.bias_gain <= 1.0) {
            return Err(FieldError::new(
                "bias_gain",
                self.bias_gain,
                "must lie in (0, 1]",
            ));
        }
        check::positive("max_bias", self.max_bias)?;
        for (i, b) in self.initial_bias.iter().enumerate() {
            if !b.is_finite() {
                return Err(FieldError::new(
                    format!("initial_bias[{i}]"),
                    b,
                    "must be finite",
                ));
            }
        }
        check::positive("gravity", self.gravity)?;
        check::positive("accel_gate", self.accel_gate)?;
        if let Some(l) = self.accel_limit {
            check::positive("accel_limit", l)?;
        }
        if let Some(l) = self.gyro_limit {
            check::positive("gyro_limit", l)?;
        }
        check::positive("frozen_time", self.frozen_time)
    }
}

/// Tilt `(roll, pitch)` from specific force, rad; see the module documentation. `None`
/// if a needed axis is not finite or the sensor reads (nearly) nothing.
pub fn accel_tilt(ax: f64, ay: f64, az: Option<f64>, gravity: f64) -> Option<(f64, f64)> {
    if !(ax.is_finite() && ay.is_finite()) {
        return None;
    }
    match az {
        Some(az) if az.is_finite() => {
            if ax == 0.0 && ay == 0.0 && az == 0.0 {
                return None;
            }
            Some((ay.atan2(az), (-ax).atan2(ay.hypot(az))))
        }
        Some(_) => None,
        None => {
            let pitch = (-ax / gravity).clamp(-1.0, 1.0).asin();
            let c = pitch.cos().max(1e-6);
            let roll = (ay / (gravity * c)).clamp(-1.0, 1.0).asin();
            Some((roll, pitch))
        }
    }
}

/// What the robot knows of its own motion, from its gait engine's command and state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionHints {
    /// Yaw rate, rad/s (turning left positive), for the Euler kinematics when the IMU
    /// has no yaw gyro ([`AttitudeFusionConfig::euler_coupling`]).
    pub yaw_rate: Option<f64>,
    /// Walking velocity `[forward, left]`, m/s, heading frame, for the centripetal
    /// correction when the IMU has a yaw gyro
    /// ([`AttitudeFusionConfig::centripetal_correction`]).
    pub velocity: Option<[f64; 2]>,
}

/// The fusion state: both axes and the fault monitor.
#[derive(Clone, Debug)]
pub struct AttitudeFusion {
    cfg: AttitudeFusionConfig,
    axes: [AxisFilter; 2],
    dt: f64,
    last_raw: Option<[u64; 6]>,
    frozen_for: f64,
    last_accel: (f64, f64),
    /// The accelerometer's tilt low-passed with `time_constant`, `[roll, pitch]`, rad
    /// ([`AttitudeFusionConfig::coupling_anchor`]); `None` before the first trusted
    /// tilt.
    anchor: Option<[f64; 2]>,
    estimate: AttitudeEstimate,
}

/// One tick's result besides the estimate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FusionStatus {
    /// Fault bits (see the `FAULT_*` constants).
    pub fault: u32,
    /// Whether the accelerometer tilt was used this tick.
    pub accel_used: bool,
}

impl AttitudeFusion {
    /// A fusion with `cfg` (validated) for control period `dt` (s, used when a tick
    /// gives none).
    pub fn new(cfg: AttitudeFusionConfig, dt: f64) -> Self {
        let p = AxisParams {
            time_constant: cfg.time_constant,
            bias_window: cfg.bias_window,
            bias_gain: cfg.bias_gain,
            max_bias: cfg.max_bias,
        };
        Self {
            axes: [
                AxisFilter::new(p, cfg.initial_bias[0]),
                AxisFilter::new(p, cfg.initial_bias[1]),
            ],
            cfg,
            dt,
            last_raw: None,
            frozen_for: 0.0,
            last_accel: (0.0, 0.0),
            anchor: None,
            estimate: AttitudeEstimate::default(),
        }
    }

    /// The config.
    pub fn config(&self) -> &AttitudeFusionConfig {
        &self.cfg
    }

    /// The last estimate.
    pub fn estimate(&self) -> AttitudeEstimate {
        self.estimate
    }

    /// Bias estimates `[roll, pitch]`, rad/s.
    pub fn bias(&self) -> [f64; 2] {
        [self.axes[0].bias(), self.axes[1].bias()]
    }

    /// Windows that updated the bias, per axis.
    pub fn bias_windows(&self) -> [u64; 2] {
        [self.axes[0].windows_used(), self.axes[1].windows_used()]
    }

    /// The last trusted accelerometer tilt `(roll, pitch)`, rad.
    pub fn accel_tilt(&self) -> (f64, f64) {
        self.last_accel
    }

    /// The tilt `[roll, pitch]` (rad) the Euler-rate kinematics are evaluated at this
    /// tick: the anchor, updated with this tick's trusted accelerometer tilt, or the
    /// estimate ([`AttitudeFusionConfig::coupling_anchor`]). Before the first trusted
    /// tilt the anchor is 0.
    fn coupling_tilt(&mut self, tilt: Option<(f64, f64)>, dt: f64) -> [f64; 2] {
        if !self.cfg.coupling_anchor {
            return [self.estimate.roll, self.estimate.pitch];
        }
        if let Some((roll, pitch)) = tilt {
            let k = dt / (self.cfg.time_constant + dt);
            self.anchor = Some(match self.anchor {
                Some([r, p]) => [r + k * wrap(roll - r), p + k * wrap(pitch - p)],
                None => [roll, pitch],
            });
        }
        self.anchor.unwrap_or_default()
    }

    /// One tick with IMU reading `imu` over `dt` seconds (a non-positive or NaN `dt`
    /// falls back to the construction period).
    pub fn update(&mut self, imu: &ImuReading, dt: f64) -> (AttitudeEstimate, FusionStatus) {
        self.update_with_hints(imu, dt, MotionHints::default())
    }

    /// Like [`AttitudeFusion::update`], with what the robot knows of its own motion
    /// ([`MotionHints`]).
    pub fn update_with_hints(
        &mut self,
        imu: &ImuReading,
        dt: f64,
        hints: MotionHints,
    ) -> (AttitudeEstimate, FusionStatus) {
        let dt = if dt.is_finite() && dt > 0.0 {
            dt
        } else {
            self.dt
        };
        let mut fault = 0;
        let finite = |x: f64| x.is_finite();
        let accel_finite =
            finite(imu.accel_x) && finite(imu.accel_y) && imu.accel_z.is_none_or(finite);
        let yaw_gyro = imu.gyro_yaw.filter(|r| r.is_finite());
        if !accel_finite
            || !finite(imu.gyro_roll)
            || !finite(imu.gyro_pitch)
            || imu.gyro_yaw.is_some_and(|r| !r.is_finite())
        {
            fault |= FAULT_NON_FINITE;
        }

        // Frozen readings.
        let bits = [
            imu.accel_x.to_bits(),
            imu.accel_y.to_bits(),
            imu.accel_z.map_or(0, f64::to_bits),
            imu.gyro_roll.to_bits(),
            imu.gyro_pitch.to_bits(),
            imu.gyro_yaw.map_or(0, f64::to_bits),
        ];
        if self.last_raw == Some(bits) {
            self.frozen_for += dt;
        } else {
            self.frozen_for = 0.0;
        }
        self.last_raw = Some(bits);
        if self.frozen_for >= self.cfg.frozen_time - 1e-9 {
            fault |= FAULT_FROZEN;
        }

        // Saturation.
        let at_limit = |x: f64, limit: Option<f64>| limit.is_some_and(|l| x.abs() >= 0.999 * l);
        let accel_sat = at_limit(imu.accel_x, self.cfg.accel_limit)
            || at_limit(imu.accel_y, self.cfg.accel_limit)
            || imu
                .accel_z
                .is_some_and(|z| at_limit(z, self.cfg.accel_limit));
        if accel_sat {
            fault |= FAULT_ACCEL_SATURATED;
        }
        let gyro_sat = at_limit(imu.gyro_roll, self.cfg.gyro_limit)
            || at_limit(imu.gyro_pitch, self.cfg.gyro_limit)
            || yaw_gyro.is_some_and(|r| at_limit(r, self.cfg.gyro_limit));
        if gyro_sat {
            fault |= FAULT_GYRO_SATURATED;
        }

        // Centripetal acceleration of a turn, ω × v = (−ω v_y, ω v_x), out of the
        // specific force (only with a yaw gyro: a commanded turning rate is not the
        // trunk's).
        let (ax, ay) = match (yaw_gyro, hints.velocity) {
            (Some(r), Some([vx, vy]))
                if self.cfg.centripetal_correction && vx.is_finite() && vy.is_finite() =>
            {
                (imu.accel_x + r * vy, imu.accel_y - r * vx)
            }
            _ => (imu.accel_x, imu.accel_y),
        };
        // Accelerometer tilt, gated.
        let g = self.cfg.gravity;
        let gate = self.cfg.accel_gate;
        let magnitude_ok = match imu.accel_z {
            Some(z) => {
                let m = (ax * ax + ay * ay + z * z).sqrt();
                (m - g).abs() <= gate * g
            }
            None => ax.hypot(ay) <= (1.0 + gate) * g,
        };
        let tilt = if accel_finite && !accel_sat && magnitude_ok {
            accel_tilt(ax, ay, imu.accel_z, g)
        } else {
            None
        };
        if let Some(t) = tilt {
            self.last_accel = t;
        }

        // Gyro → tilt rates.
        let (p, q) = (imu.gyro_roll, imu.gyro_pitch);
        let yaw = match imu.gyro_yaw {
            Some(_) => yaw_gyro.filter(|_| self.cfg.yaw_gyro_coupling),
            None => hints
                .yaw_rate
                .filter(|r| r.is_finite())
                .filter(|_| self.cfg.euler_coupling),
        };
        let (roll_rate, pitch_rate) = match yaw {
            Some(r) if finite(p) && finite(q) => {
                let [at_roll, at_pitch] = self.coupling_tilt(tilt, dt);
                let (sf, cf) = at_roll.sin_cos();
                let theta = at_pitch.clamp(-1.4, 1.4);
                (
                    Some(p + theta.tan() * (q * sf + r * cf)),
                    Some(q * cf - r * sf),
                )
            }
            _ => (
                Some(p).filter(|x| x.is_finite()),
                Some(q).filter(|x| x.is_finite()),
            ),
        };

        let (roll, roll_rate) = self.axes[0].step(
            AxisInput {
                rate: roll_rate,
                accel_tilt: tilt.map(|t| t.0),
                gyro_trusted: !gyro_sat,
            },
            dt,
        );
        let (pitch, pitch_rate) = self.axes[1].step(
            AxisInput {
                rate: pitch_rate,
                accel_tilt: tilt.map(|t| t.1),
                gyro_trusted: !gyro_sat,
            },
            dt,
        );
        self.estimate = AttitudeEstimate {
            roll,
            roll_rate,
            pitch,
            pitch_rate,
        };
        (
            self.estimate,
            FusionStatus {
                fault,
                accel_used: tilt.is_some(),
            },
        )
    }
}

/// The `attitude_fusion` sensor plugin.
#[derive(Clone, Debug)]
pub struct AttitudeFusionSensor {
    fusion: AttitudeFusion,
    /// Speeds at normalised command 1, `[forward m/s, left m/s, turning rad/s]` (the
    /// robot's `RobotInfo::max_speed` at init; 0 where not finite).
    max_speed: [f64; 3],
}

impl AttitudeFusionSensor {
    /// A sensor with a validated config, for control period `dt` (re-set at init).
    pub fn new(cfg: AttitudeFusionConfig, dt: f64) -> Self {
        Self {
            fusion: AttitudeFusion::new(cfg, dt),
            max_speed: [0.0; 3],
        }
    }

    /// The fusion state.
    pub fn fusion(&self) -> &AttitudeFusion {
        &self.fusion
    }
}

impl Sensor for AttitudeFusionSensor {
    fn signal_names(&self) -> Vec<String> {
        SIGNALS.iter().map(|s| s.to_string()).collect()
    }

    fn init(&mut self, ctx: &InitContext<'_>) -> Result<(), PluginError> {
        if !(ctx.control_dt.is_finite() && ctx.control_dt > 0.0) {
            return Err(ctx.error(format!("control period {} s is not usable", ctx.control_dt)));
        }
        let mut cfg = self.fusion.cfg.clone();
        if let Some(imu) = ctx.robot.imu.filter(|_| cfg.ranges_from_robot) {
            cfg.accel_limit = Some(imu.accel_range);
            cfg.gyro_limit = Some(imu.gyro_range);
        }
        self.fusion = AttitudeFusion::new(cfg, ctx.control_dt);
        self.max_speed = ctx
            .robot
            .max_speed
            .map(|v| if v.is_finite() { v } else { 0.0 });
        Ok(())
    }

    fn update(&mut self, obs: &mut Observation, out: &mut [f64]) {
        let gait = &obs.raw.gait;
        // The commanded motion in physical units, while walking.
        let commanded = gait
            .walking
            .then(|| [0, 1, 2].map(|i| gait.speed[i].clamp(-1.0, 1.0) * self.max_speed[i]));
        // Non-finite values are left out by the fusion itself.
        let hints = MotionHints {
            yaw_rate: commanded
                .map(|c| c[2])
                .filter(|_| self.fusion.cfg.yaw_rate_from_gait),
            velocity: commanded.map(|c| [c[0], c[1]]),
        };
        let (est, status) = self.fusion.update_with_hints(&obs.raw.imu, obs.dt, hints);
        obs.attitude = Some(est);
        let bias = self.fusion.bias();
        let accel = self.fusion.accel_tilt();
        let windows = self.fusion.bias_windows();
        let values = [
            est.roll,
            est.roll_rate,
            est.pitch,
            est.pitch_rate,
            bias[0],
            bias[1],
            accel.0,
            accel.1,
            f64::from(u8::from(status.accel_used)),
            windows[0].min(windows[1]) as f64,
            f64::from(status.fault),
        ];
        for (o, v) in out.iter_mut().zip(values) {
            *o = v;
        }
    }
}

/// Factory of `attitude_fusion`.
pub struct AttitudeFusionFactory;

impl PluginFactory for AttitudeFusionFactory {
    const NAME: &'static str = "attitude_fusion";
    const DESCRIPTION: &'static str = "trunk attitude from accelerometer + gyros: complementary filter with 2.4 s gyro-bias calibration (the paper's fusion)";
    type Config = AttitudeFusionConfig;
    type Output = Box<dyn Sensor>;

    fn build(
        config: AttitudeFusionConfig,
        ctx: &BuildContext<'_>,
    ) -> Result<Self::Output, ConfigError> {
        Ok(Box::new(AttitudeFusionSensor::new(config, ctx.control_dt)))
    }
}

inventory::submit!(PluginRegistration::of::<AttitudeFusionFactory>());

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;

    const G: f64 = 9.81;

    /// Specific force in the trunk frame for roll φ, pitch θ (ZYX) plus a linear
    /// acceleration `lin` given in the trunk frame.
    fn specific_force(roll: f64, pitch: f64, lin: [f64; 3]) -> [f64; 3] {
        [
            -G * pitch.sin() + lin[0],
            G * roll.sin() * pitch.cos() + lin[1],
            G * roll.cos() * pitch.cos() + lin[2],
        ]
    }

    /// Deterministic noise in [-1, 1).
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

    struct Walk {
        rms: [f64; 2],
        bias: [f64; 2],
        worst: f64,
    }

    /// A walking-like tilt trajectory (sway at the gait frequency, pitch at the step
    /// frequency, slow lean changes) with the linear accelerations of a swaying trunk
    /// (about 2 m/s² laterally, 1 m/s² sagittally and vertically), a gyro bias and
    /// noise; returns the RMS error after `settle` seconds.
    fn walk(
        cfg: AttitudeFusionConfig,
        dual_axis: bool,
        bias: [f64; 2],
        seconds: f64,
        settle: f64,
    ) -> Walk {
        let dt = 0.012;
        let mut f = AttitudeFusion::new(cfg, dt);
        let mut rng = Lcg(99);
        let w = TAU * 1.75;
        let (mut se, mut n) = ([0.0; 2], 0.0);
        let mut worst: f64 = 0.0;
        let steps = (seconds / dt) as usize;
        for i in 0..steps {
            let t = i as f64 * dt;
            let lean = 0.05 * (TAU * t / 17.0).sin();
            let roll = 0.045 * (w * t).sin() + 0.3 * lean;
            let roll_rate =
                0.045 * w * (w * t).cos() + 0.3 * 0.05 * TAU / 17.0 * (TAU * t / 17.0).cos();
            let pitch = 0.012 * (2.0 * w * t).cos() + lean;
            let pitch_rate =
                -0.024 * w * (2.0 * w * t).sin() + 0.05 * TAU / 17.0 * (TAU * t / 17.0).cos();
            let lin = [
                1.0 * (2.0 * w * t + 0.4).sin(),
                2.0 * (w * t + 0.3).sin(),
                1.0 * (2.0 * w * t).cos(),
            ];
            let a = specific_force(roll, pitch, lin);
            let imu = ImuReading {
                accel_x: a[0] + 0.05 * rng.next(),
                accel_y: a[1] + 0.05 * rng.next(),
                accel_z: if dual_axis {
                    None
                } else {
                    Some(a[2] + 0.05 * rng.next())
                },
                gyro_roll: roll_rate + bias[0] + 0.01 * rng.next(),
                gyro_pitch: pitch_rate + bias[1] + 0.01 * rng.next(),
                gyro_yaw: None,
            };
            let (e, _) = f.update(&imu, dt);
            assert!(e.roll.is_finite() && e.pitch.is_finite());
            if t >= settle {
                let er = [e.roll - roll, e.pitch - pitch];
                se[0] += er[0] * er[0];
                se[1] += er[1] * er[1];
                n += 1.0;
                worst = worst.max(er[0].abs()).max(er[1].abs());
            }
        }
        Walk {
            rms: se.map(|s| (s / n).sqrt().to_degrees()),
            bias: f.bias(),
            worst: worst.to_degrees(),
        }
    }

    #[test]
    fn accel_tilt_matches_the_zyx_convention() {
        for (r, p) in [(0.1, -0.2), (-0.4, 0.3), (0.0, 0.0), (1.0, -1.2)] {
            let a = specific_force(r, p, [0.0; 3]);
            let (gr, gp) = accel_tilt(a[0], a[1], Some(a[2]), G).expect("tilt");
            assert!((gr - r).abs() < 1e-12 && (gp - p).abs() < 1e-12);
            let (gr, gp) = accel_tilt(a[0], a[1], None, G).expect("tilt");
            assert!((gr - r).abs() < 1e-9 && (gp - p).abs() < 1e-9, "{gr} {gp}");
        }
        assert!(accel_tilt(f64::NAN, 0.0, Some(9.81), G).is_none());
    }

    #[test]
    fn walking_with_gyro_bias_error_is_small_and_bias_converges() {
        let bias = [0.03, -0.02];
        // The default gain (1.0) follows a changing bias within a window pair, at the
        // price of one window's estimation noise; a smaller gain averages it out. Both
        // must converge: the default within 0.006 rad/s (0.34 °/s), gain 0.2 within
        // 0.003 rad/s.
        let averaging = AttitudeFusionConfig {
            bias_gain: 0.2,
            ..AttitudeFusionConfig::default()
        };
        for (cfg, tol) in [(AttitudeFusionConfig::default(), 0.006), (averaging, 0.003)] {
            for dual in [false, true] {
                let r = walk(cfg.clone(), dual, bias, 90.0, 30.0);
                eprintln!(
                    "gain {} dual_axis={dual}: RMS roll {:.3}°, pitch {:.3}°, worst {:.3}°, bias {:?}",
                    cfg.bias_gain, r.rms[0], r.rms[1], r.worst, r.bias
                );
                assert!(r.rms[0] < 0.5 && r.rms[1] < 0.5, "{:?}", r.rms);
                assert!(r.worst < 1.5, "{}", r.worst);
                for (k, (got, want)) in r.bias.iter().zip(bias).enumerate() {
                    assert!((got - want).abs() < tol, "axis {k}: {got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn without_calibration_the_bias_would_matter() {
        // The same walk, with the calibration disabled by an absurd max_bias: the
        // bias shows up as a tilt error ≈ bias × time constant. Guards that the
        // calibration test above can fail.
        let dt = 0.012;
        let cfg = AttitudeFusionConfig {
            max_bias: 1e-9,
            ..AttitudeFusionConfig::default()
        };
        let mut f = AttitudeFusion::new(cfg, dt);
        let mut last = AttitudeEstimate::default();
        for _ in 0..(30.0 / dt) as usize {
            let imu = ImuReading {
                accel_z: Some(G),
                gyro_roll: 0.03,
                ..ImuReading::default()
            };
            last = f.update(&imu, dt).0;
        }
        assert!((last.roll - 0.03 * 2.0).abs() < 0.005, "{}", last.roll);
    }

    #[test]
    fn nan_saturated_and_frozen_readings_stay_finite_and_are_flagged() {
        let dt = 0.012;
        let mut f = AttitudeFusion::new(AttitudeFusionConfig::default(), dt);
        let ok = ImuReading {
            accel_x: 0.5,
            accel_y: -0.3,
            accel_z: Some(9.7),
            gyro_roll: 0.01,
            gyro_pitch: 0.0,
            gyro_yaw: None,
        };
        f.update(&ok, dt);
        let nan = ImuReading {
            accel_x: f64::NAN,
            gyro_roll: f64::INFINITY,
            ..ok
        };
        let (e, s) = f.update(&nan, dt);
        assert!(s.fault & FAULT_NON_FINITE != 0 && !s.accel_used);
        assert!(e.roll.is_finite() && e.roll_rate.is_finite());
        let sat = ImuReading {
            accel_y: 14.71,
            gyro_pitch: -5.236,
            ..ok
        };
        let (e, s) = f.update(&sat, dt);
        assert_eq!(s.fault & (FAULT_ACCEL_SATURATED | FAULT_GYRO_SATURATED), 6);
        assert!(!s.accel_used && e.pitch.is_finite());
        let mut fault = 0;
        for _ in 0..50 {
            fault = f.update(&ok, dt).1.fault;
        }
        assert!(fault & FAULT_FROZEN != 0, "{fault}");
        let moved = ImuReading {
            gyro_roll: 0.011,
            ..ok
        };
        assert_eq!(f.update(&moved, dt).1.fault, 0);
        // Garbage stream.
        let vals = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            0.0,
            3.0,
        ];
        for i in 0..3000 {
            let v = |k: usize| vals[(i * 7 + k * 3) % vals.len()];
            let imu = ImuReading {
                accel_x: v(0),
                accel_y: v(1),
                accel_z: if i % 2 == 0 { Some(v(2)) } else { None },
                gyro_roll: v(3),
                gyro_pitch: v(4),
                gyro_yaw: if i % 3 == 0 { Some(v(5)) } else { None },
            };
            let (e, _) = f.update(&imu, if i % 11 == 0 { f64::NAN } else { dt });
            for x in e.as_array() {
                assert!(x.is_finite(), "tick {i}: {e:?}");
            }
        }
    }

    #[test]
    fn yaw_coupling_removes_the_turning_error() {
        // Constant roll 0.1 rad while turning at 1 rad/s: body pitch rate q and yaw
        // rate r mix; the Euler kinematics give θ̇ = q cos φ − r sin φ = 0.
        let dt = 0.012;
        let (roll, r) = (0.1f64, 1.0);
        let q = r * roll.sin() / roll.cos(); // so that θ̇ = 0
        let imu = |yaw: Option<f64>| {
            let a = specific_force(roll, 0.0, [0.0; 3]);
            ImuReading {
                accel_x: a[0],
                accel_y: a[1],
                accel_z: Some(a[2]),
                gyro_roll: 0.0,
                gyro_pitch: q,
                gyro_yaw: yaw,
            }
        };
        let coupled = AttitudeFusionConfig {
            euler_coupling: true,
            ..AttitudeFusionConfig::default()
        };
        // With a yaw gyro the coupling is on by default, and off when asked.
        let mut with = AttitudeFusion::new(AttitudeFusionConfig::default(), dt);
        let mut gyro_ignored = AttitudeFusion::new(
            AttitudeFusionConfig {
                yaw_gyro_coupling: false,
                ..coupled.clone()
            },
            dt,
        );
        let mut g = AttitudeEstimate::default();
        let mut without = AttitudeFusion::new(coupled.clone(), dt);
        let (mut a, mut b) = (AttitudeEstimate::default(), AttitudeEstimate::default());
        let mut hinted = AttitudeFusion::new(coupled, dt);
        let mut h = AttitudeEstimate::default();
        for _ in 0..200 {
            a = with.update(&imu(Some(r)), dt).0;
            b = without.update(&imu(None), dt).0;
            g = gyro_ignored.update(&imu(Some(r)), dt).0;
            // No yaw gyro, but the commanded turning rate as a hint: same as the gyro.
            h = hinted
                .update_with_hints(
                    &imu(None),
                    dt,
                    MotionHints {
                        yaw_rate: Some(r),
                        ..MotionHints::default()
                    },
                )
                .0;
        }
        assert_eq!(h, a);
        assert!(a.pitch.abs() < 1e-3 && a.pitch_rate.abs() < 1e-3, "{a:?}");
        for e in [b, g] {
            assert!(
                e.pitch.abs() > 0.05 && (e.pitch_rate - q).abs() < 1e-2,
                "{e:?}"
            );
        }
    }

    /// Turning at 1.3 rad/s with the trunk pitched 0.15 rad, the accelerometer's roll
    /// steps from 0 to 0.01 rad at 20 s (a steady lateral acceleration begins). The
    /// fused roll follows it within about three time constants when the kinematics
    /// are evaluated at the anchored tilt, and far more slowly at the estimate (the
    /// coupling and the bias calibration form a slow loop).
    #[test]
    fn the_coupling_anchor_removes_the_slow_settling_in_a_turn() {
        let dt = 0.012;
        let (r, pitch) = (1.3f64, 0.15f64);
        let settling = |anchor: bool| {
            let mut f = AttitudeFusion::new(
                AttitudeFusionConfig {
                    coupling_anchor: anchor,
                    ..AttitudeFusionConfig::default()
                },
                dt,
            );
            let mut settled_at = f64::NAN;
            for i in 0..(120.0 / dt) as usize {
                let t = i as f64 * dt;
                let accel_roll = if t < 20.0 { 0.0 } else { 0.01 };
                let a = specific_force(accel_roll, pitch, [0.0; 3]);
                let imu = ImuReading {
                    accel_x: a[0],
                    accel_y: a[1],
                    accel_z: Some(a[2]),
                    gyro_roll: -r * pitch.sin(),
                    gyro_pitch: 0.0,
                    gyro_yaw: Some(r * pitch.cos()),
                };
                let e = f.update(&imu, dt).0;
                let close = (e.roll - 0.01).abs() < 0.002;
                if t >= 20.0 && close && settled_at.is_nan() {
                    settled_at = t - 20.0;
                } else if !close {
                    settled_at = f64::NAN;
                }
            }
            settled_at
        };
        let (anchored, at_estimate) = (settling(true), settling(false));
        assert!(anchored < 12.0, "anchored: {anchored} s");
        assert!(
            at_estimate.is_nan() || at_estimate >= 3.0 * anchored,
            "at the estimate: {at_estimate} s"
        );
    }

    /// Walking forward at 0.1 m/s while turning left at 1.3 rad/s, upright: the
    /// accelerometer reads the centripetal 0.13 m/s² to the left as 0.76° of roll,
    /// which the correction removes (with a yaw gyro and the walking velocity given).
    #[test]
    fn centripetal_correction_removes_a_turns_tilt() {
        let dt = 0.012;
        let (v, r) = (0.1, 1.3);
        let imu = ImuReading {
            accel_x: 0.0,
            accel_y: r * v,
            accel_z: Some(G),
            gyro_roll: 0.0,
            gyro_pitch: 0.0,
            gyro_yaw: Some(r),
        };
        let run = |cfg: AttitudeFusionConfig, velocity: Option<[f64; 2]>| {
            let mut f = AttitudeFusion::new(cfg, dt);
            let mut e = AttitudeEstimate::default();
            for _ in 0..2000 {
                e = f
                    .update_with_hints(
                        &imu,
                        dt,
                        MotionHints {
                            velocity,
                            ..MotionHints::default()
                        },
                    )
                    .0;
            }
            e.roll
        };
        let corrected = run(AttitudeFusionConfig::default(), Some([v, 0.0]));
        assert!(corrected.abs() < 1e-9, "{corrected}");
        let off = (r * v / G).atan();
        for uncorrected in [
            run(AttitudeFusionConfig::default(), None),
            run(
                AttitudeFusionConfig {
                    centripetal_correction: false,
                    ..AttitudeFusionConfig::default()
                },
                Some([v, 0.0]),
            ),
        ] {
            // At least the accelerometer's error (the coupling of the false roll with
            // the yaw rate adds to it).
            assert!(uncorrected > 0.9 * off, "{uncorrected} vs {off}");
        }
    }

    /// A robot whose accelerometer reads ±2 g: 1.7 g on x is saturated for the
    /// paper's 1.5 g sensor, not for this one, once the fusion takes the robot's
    /// ranges (`ranges_from_robot`).
    #[test]
    fn the_saturation_limits_are_the_robots_ranges() {
        use upright_core::synthetic_robot::{SyntheticConfig, SyntheticRobot};
        use upright_core::{ImuInfo, Robot, SignalLayout};
        let dt = 0.012;
        let mut info = SyntheticRobot::new(SyntheticConfig::default(), dt)
            .info()
            .clone();
        info.imu = Some(ImuInfo {
            accel_range: 2.0 * G,
            gyro_range: 2000f64.to_radians(),
        });
        let fault = |from_robot: bool| {
            let mut s = AttitudeFusionSensor::new(
                AttitudeFusionConfig {
                    ranges_from_robot: from_robot,
                    ..AttitudeFusionConfig::default()
                },
                dt,
            );
            let (layout, ids, base) = (
                SignalLayout::default(),
                Vec::new(),
                std::path::PathBuf::new(),
            );
            s.init(&InitContext {
                plugin_id: "fusion",
                robot: &info,
                control_dt: dt,
                layout: &layout,
                indicator_ids: &ids,
                base_dir: &base,
            })
            .expect("the sensor initialises on the robot");
            let mut obs = Observation {
                dt,
                ..Observation::default()
            };
            obs.raw.imu = ImuReading {
                accel_x: 1.7 * G,
                accel_y: 0.0,
                accel_z: Some(0.0),
                gyro_roll: 0.0,
                gyro_pitch: 0.0,
                gyro_yaw: Some(0.0),
            };
            let mut out = vec![0.0; SIGNALS.len()];
            s.update(&mut obs, &mut out);
            out[SIGNALS
                .iter()
                .position(|n| *n == "fault")
                .expect("a fault signal")] as u32
        };
        assert_eq!(fault(true) & FAULT_ACCEL_SATURATED, 0);
        assert_ne!(fault(false) & FAULT_ACCEL_SATURATED, 0);
    }

    #[test]
    fn config_checks_name_the_field() {
        let cfg = AttitudeFusionConfig {
            bias_gain: 0.0,
            ..AttitudeFusionConfig::default()
        };
        assert_eq!(cfg.validate().expect_err("must fail").field, "bias_gain");
        let cfg = AttitudeFusionConfig {
            time_constant: -1.0,
            ..AttitudeFusionConfig::default()
        };
        assert_eq!(
            cfg.validate().expect_err("must fail").field,
            "time_constant"
        );
        AttitudeFusionConfig::default()
            .validate()
            .expect("defaults are valid");
    }
}
