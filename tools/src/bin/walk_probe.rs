//! Walks the default Jupp at one command and prints its state once per second.
//!
//! `cargo run --release -p upright-tools --bin walk_probe -- VX VY VTH SECONDS [stop]`

use upright_core::{MotionCommand, Robot};
use upright_robots::{JuppOptions, JuppRobot};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let target = [
        a.first().copied().unwrap_or(0.0),
        a.get(1).copied().unwrap_or(0.0),
        a.get(2).copied().unwrap_or(0.0),
    ];
    let secs = a.get(3).copied().unwrap_or(10.0);
    let stop = std::env::args().any(|s| s == "stop");
    let mut r = match JuppRobot::default_robot(JuppOptions::default()) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let i = r.info();
    println!(
        "{} {}: max_speed {:?}, gait {} Hz, CoM height {:.3} m, {} joints, push points {:?}",
        i.name,
        i.model_key,
        i.max_speed,
        i.gait_frequency,
        i.com_height,
        i.joint_names.len(),
        i.push_points
    );
    let cmd = MotionCommand {
        stop,
        ..MotionCommand::walk(target)
    };
    let ticks = (secs / 0.012) as usize;
    let t0 = std::time::Instant::now();
    for k in 0..ticks {
        if let Err(e) = r.step(&cmd) {
            println!("{e}");
            break;
        }
        if k % std::env::var("EVERY")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(83usize)
            == 0
            || k + 1 == ticks
        {
            let g = r.ground_truth();
            let p = r.trunk_pose();
            let (_, _, yaw) = p.rotation.euler_angles();
            let f = r.readings().feet.unwrap_or_default();
            println!(
                "t {:6.2} pos {:+.3} {:+.3} z {:.3} yaw {:+.2} roll {:+5.1} pitch {:+5.1} fallen {} feet {:5.1} {:5.1} acc {:+.2} {:+.2} ph {:+.2}",
                g.t,
                p.translation.x,
                p.translation.y,
                g.trunk_height,
                yaw,
                g.roll.to_degrees(),
                g.pitch.to_degrees(),
                g.fallen,
                f[0].normal_force,
                f[1].normal_force,
                r.readings().imu.accel_x,
                r.readings().imu.accel_y,
                r.readings().gait.phase
            );
        }
    }
    let el = t0.elapsed().as_secs_f64();
    println!(
        "{:.1} s simulated in {:.2} s wall: {:.1}x, {:.1} us per physics step",
        secs,
        el,
        secs / el,
        el / (secs * 1000.0) * 1e6
    );
}
