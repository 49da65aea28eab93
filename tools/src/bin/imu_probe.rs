//! Where the accelerometer's mean tilt error while walking comes from: walks the
//! default Jupp with ideal sensors (`noise: false`) at one or more commands (command 0
//! for 6 s, then linearly to the speed at 9 s), and from t = 20 s on compares the mean
//! lateral and forward specific force the IMU reads with the parts of
//! `f = Rᵀ (a + g ẑ)` rebuilt from the sensor point's true velocity and the IMU's true
//! rotation at each control tick (`a` the point's mean acceleration over the tick,
//! `Δv / Δt`, R the rotation at the end of the tick):
//!
//! - `tilt`: `g · Rᵀẑ`, what a resting accelerometer would read (the true tilt);
//! - `vertical`: `a_z · Rᵀẑ`, the vertical acceleration seen through the tilt;
//! - `horizontal`: `Rᵀ (a_x, a_y, 0)`, the horizontal acceleration.
//!
//! The three add up to the true specific force at the sensor; the reading also passes
//! the sensor's low-pass filter, which keeps the mean.
//!
//! `cargo run --release -p upright-tools --bin imu_probe -- SECONDS "x,y,t;x,y,t" [SAMPLING]`
//!
//! SAMPLING is `last` (default, the embedded description's) or `tick-mean` (see
//! `ImuSampling`).

use nalgebra::Vector3;
use upright_core::command::parse_gait_targets;
use upright_core::{MotionCommand, Robot};
use upright_robots::imu_model::ImuSampling;
use upright_robots::jupp_description::{JUPP_RON, JUPP_URDF};
use upright_robots::{JuppDescription, JuppOptions, JuppRobot};

fn fail(msg: &str) -> ! {
    eprintln!("imu_probe: {msg}");
    std::process::exit(2);
}

/// `s` as a finite number.
fn finite(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parses `"x,y,t;x,y,t"` (normalised speeds) or exits naming the bad entry.
fn speeds(list: &str) -> Vec<[f64; 3]> {
    parse_gait_targets(list).unwrap_or_else(|e| fail(&e))
}

/// Means over the measured ticks, m/s² (trunk frame, x forward, y left).
#[derive(Default)]
struct Means {
    n: f64,
    read: [f64; 2],
    tilt: [f64; 2],
    vertical: [f64; 2],
    horizontal: [f64; 2],
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let secs = args
        .first()
        .and_then(|s| finite(s))
        .unwrap_or_else(|| fail("argument 1 (SECONDS): a finite number of seconds"));
    let list = args
        .get(1)
        .unwrap_or_else(|| fail("argument 2: speeds \"x,y,t;x,y,t\""));
    let targets = speeds(list);
    let sampling = match args.get(2).map(String::as_str) {
        None | Some("last") => ImuSampling::Last,
        Some("tick-mean") => ImuSampling::TickMean,
        Some(other) => fail(&format!(
            "argument 3 (SAMPLING): {other:?} is neither `last` nor `tick-mean`"
        )),
    };
    println!("IMU sampling: {sampling:?}");
    println!(
        "command              | mean specific force y (left) [m/s²]: read = tilt + vertical + horizontal (rebuilt) | same for x (forward)"
    );
    for v in targets {
        let opts = JuppOptions {
            noise: false,
            ..JuppOptions::default()
        };
        let mut desc = JuppDescription::parse(JUPP_RON, "<embedded jupp.ron>")
            .unwrap_or_else(|e| fail(&format!("the embedded description: {e}")));
        desc.imu.sampling = sampling;
        let mut r = JuppRobot::new(desc, JUPP_URDF, "<embedded jupp.urdf>", opts)
            .unwrap_or_else(|e| fail(&format!("building the robot: {e}")));
        let g = -f64::from(r.world().gravity.z);
        let dt = 0.012;
        let ticks = (secs / dt).round() as usize;
        let mut prev = r.imu_point_velocity();
        let mut m = Means::default();
        let mut fell = None;
        for _ in 0..ticks {
            let t = r.readings().t;
            let k = ((t - 6.0) / 3.0).clamp(0.0, 1.0);
            if r.step(&MotionCommand::walk(v.map(|c| c * k))).is_err() || r.ground_truth().fallen {
                fell = Some(t);
                break;
            }
            let c = r.imu_point_velocity();
            let p = std::mem::replace(&mut prev, c);
            if r.readings().t < 20.0 {
                continue;
            }
            let a = (c - p) / dt;
            let rt = r.imu_world_rotation().inverse();
            let up = rt * Vector3::z();
            let tilt = g * up;
            let vertical = a.z * up;
            let horizontal = rt * Vector3::new(a.x, a.y, 0.0);
            let imu = &r.readings().imu;
            for (i, (axis, read)) in [(1, imu.accel_y), (0, imu.accel_x)].into_iter().enumerate() {
                m.read[i] += read;
                m.tilt[i] += tilt[axis];
                m.vertical[i] += vertical[axis];
                m.horizontal[i] += horizontal[axis];
            }
            m.n += 1.0;
        }
        let n = m.n.max(1.0);
        let row = |i: usize| {
            let (read, tl, ve, ho) = (
                m.read[i] / n,
                m.tilt[i] / n,
                m.vertical[i] / n,
                m.horizontal[i] / n,
            );
            format!(
                "{read:+.3} = {tl:+.3} + {ve:+.3} + {ho:+.3} ({:+.3}; read − rebuilt {:+.3})",
                tl + ve + ho,
                read - (tl + ve + ho)
            )
        };
        println!(
            "({:+.2}, {:+.2}, {:+.2}) | {} | {}{}",
            v[0],
            v[1],
            v[2],
            row(0),
            row(1),
            fell.map_or(String::new(), |t| format!(" (fell at {t:.1} s)"))
        );
    }
}
