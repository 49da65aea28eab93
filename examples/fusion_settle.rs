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
//! e.g. cargo run --release --example fusion_settle -- "0.25, -0.25, -1.0" "(euler_coupling: false)"
//! ```
use std::path::Path;
use upright_core::{Run, Scenario};
fn main() {
    // Walk from standstill (6 s standing for the bias calibration, 3 s ramp), 120 s.
    let a: Vec<String> = std::env::args().skip(1).collect();
    let speed = a.first().cloned().unwrap_or("0.25, -0.25, -1.0".into());
    let fusion = a.get(1).cloned().unwrap_or_default();
    let robot = a.get(2).cloned().unwrap_or_default();
    let cfg = |c: &str| {
        if c.is_empty() {
            String::new()
        } else {
            format!(", config: {c}")
        }
    };
    let text = format!(
        "Scenario(name: \"s\", robot: (type: \"jupp\"{}), sensors: [(id: \"fusion\", type: \"attitude_fusion\"{})], command: [(t: 0.0, target: (0.0,0.0,0.0)), (t: 6.0, target: (0.0,0.0,0.0)), (t: 9.0, target: ({speed}))], duration: 120.0, seed: 1)",
        cfg(&robot),
        cfg(&fusion)
    );
    let s = Scenario::from_str_at(&text, Path::new("x")).expect("diagnostic");
    let mut run =
        Run::from_scenario(&s, upright::registry().expect("diagnostic")).expect("diagnostic");
    let lay = run.pipeline().layout().clone();
    let id = |n: &str| lay.names().iter().position(|x| x == n).expect("diagnostic");
    let (ia, ib, ir) = (
        id("fusion.accel_roll"),
        id("fusion.roll_bias"),
        id("fusion.roll"),
    );
    let (iap, ibp, ip) = (
        id("fusion.accel_pitch"),
        id("fusion.pitch_bias"),
        id("fusion.pitch"),
    );
    let mut acc = [0.0f64; 9];
    let mut n = 0.0;
    let mut t0 = 0.0;
    println!(
        "  t   | fused err r/p | accel err r/p | bias est r/p | true bias r/p | truth r/p (deg, deg/s)"
    );
    loop {
        let truth = run.robot().ground_truth();
        if !run.step() {
            break;
        }
        let sg = run.pipeline().signals();
        let v = [
            sg[ir] - truth.roll,
            sg[ip] - truth.pitch,
            sg[ia] - truth.roll,
            sg[iap] - truth.pitch,
            sg[ib],
            sg[ibp],
            truth.gyro_bias[0],
            truth.gyro_bias[1],
            truth.roll,
        ];
        for k in 0..9 {
            acc[k] += v[k];
        }
        n += 1.0;
        if truth.t - t0 >= 5.0 - 1e-9 {
            let m: Vec<f64> = acc.iter().map(|x| (x / n).to_degrees()).collect();
            println!(
                "{:5.0} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2} {:+.2} | {:+.2}",
                truth.t, m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]
            );
            acc = [0.0; 9];
            n = 0.0;
            t0 = truth.t;
        }
    }
}
