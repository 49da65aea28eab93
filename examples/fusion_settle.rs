//! How the attitude fusion settles after the robot starts walking at a speed: per
//! 5 s window, the fused and the accelerometer-only roll/pitch errors against the
//! ground truth, the gyro-bias estimates against the IMU's true bias, and the true
//! roll. Made to study the false alarms while turning (issue 4): at
//! (0.25, −0.25, −1) with `(euler_coupling: true, bias_gain: 0.5)` the roll bias
//! estimate wandered from −0.7 to +0.75 °/s and settled near 0 (true bias −1.0 °/s)
//! only after 40–50 s, the pitch estimate at −2.5 °/s (true −0.7): the calibration
//! absorbed the rate error that the accelerometer's steady tilt error causes through
//! the Euler coupling. With the defaults (no coupling, gain 1.0) the roll bias
//! estimate settles at +1.8 °/s (absorbing tan θ · r) 10–15 s after the speed is
//! reached, without overshoot.
//!
//! ```text
//! cargo run --release --example fusion_settle -- ["vx, vy, vθ"] [FUSION_RON] [ROBOT_RON]
//! e.g. cargo run --release --example fusion_settle -- "0.25, -0.25, -1.0" "(euler_coupling: true, bias_gain: 0.5)"
//! ```
use std::io::Write;
use std::path::Path;

use upright::attitude_quality::{ModelChoice, QualityOptions, scenario_text};
use upright_core::{Run, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let speed_text = a.first().map_or("0.25, -0.25, -1.0", String::as_str);
    let v: Vec<f64> = speed_text
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("speed {speed_text:?}: {e} (want \"vx, vy, vθ\")"))?;
    let speed: [f64; 3] = v
        .try_into()
        .map_err(|_| format!("speed {speed_text:?}: want three numbers \"vx, vy, vθ\""))?;
    // The walk of `attitude_quality`: 6 s standing (bias calibration), a ramp to the
    // speed until 9 s, then 120 s in all; no indicator.
    let opts = QualityOptions {
        model: ModelChoice::None,
        fusion_config: a.get(1).cloned().unwrap_or_default(),
        robot_config: a.get(2).cloned().unwrap_or_default(),
        settle_s: 0.0,
        measure_s: 120.0,
        ..QualityOptions::default()
    };
    let s = Scenario::from_str_at(&scenario_text(speed, &opts), Path::new("<fusion_settle>"))?;
    let mut run = Run::from_scenario(&s, upright::registry()?)?;
    let lay = run.pipeline().layout().clone();
    let id = |n: &str| {
        lay.names()
            .iter()
            .position(|x| x == n)
            .ok_or_else(|| format!("no signal {n}"))
    };
    let ids = [
        id("fusion.roll")?,
        id("fusion.pitch")?,
        id("fusion.accel_roll")?,
        id("fusion.accel_pitch")?,
        id("fusion.roll_bias")?,
        id("fusion.pitch_bias")?,
    ];
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "  t   | fused err r/p | accel err r/p | bias est r/p | true bias r/p | truth r/p (deg, deg/s)"
    )?;
    let mut acc = [0.0f64; 9];
    let (mut n, mut t0) = (0.0, 0.0);
    loop {
        let truth = run.robot().ground_truth();
        if !run.step() {
            break;
        }
        let sg = run.pipeline().signals();
        let v = [
            sg[ids[0]] - truth.roll,
            sg[ids[1]] - truth.pitch,
            sg[ids[2]] - truth.roll,
            sg[ids[3]] - truth.pitch,
            sg[ids[4]],
            sg[ids[5]],
            truth.gyro_bias[0],
            truth.gyro_bias[1],
            truth.roll,
        ];
        for (a, x) in acc.iter_mut().zip(v) {
            *a += x;
        }
        n += 1.0;
        if truth.t - t0 >= 5.0 - 1e-9 {
            let m = acc.map(|x| (x / n).to_degrees());
            writeln!(
                out,
                "{:5.0} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2}",
                truth.t, m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]
            )?;
            acc = [0.0; 9];
            n = 0.0;
            t0 = truth.t;
        }
    }
    Ok(())
}
