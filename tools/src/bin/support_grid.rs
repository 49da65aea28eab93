//! Walks the default Jupp for 30 s (noise on, seed = grid index) at each of the 60
//! support speeds of docs/method.md §3, from standstill with the start ramp, and prints
//! falls and the speeds reached.
//!
//! `cargo run --release -p upright-tools --bin support_grid [-- SECONDS [INDICES]]`
//!
//! `PHYSICS_DT=0.002` simulates at another physics step (the physics-step study,
//! `examples/physics_step/README.md`); `ROBOT=op3` walks the shipped OP3 instead of
//! Jupp; `JUPP_RON`, `URDF` and `GAIT` replace the description, the URDF and the gait
//! parameters (a robot of your own: `JUPP_RON=my.ron URDF=my.urdf`).

use upright_core::MotionCommand;
use upright_robots::walk_stats::walk;
use upright_robots::{JuppOptions, JuppRobot};

fn main() {
    let secs: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(30.0);
    let mut grid = Vec::new();
    for vx in [-0.3, 0.0, 0.25, 0.5] {
        for vy in [-0.25, 0.0, 0.25] {
            for vt in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                grid.push([vx, vy, vt]);
            }
        }
    }
    let subset: Option<Vec<usize>> = std::env::args()
        .nth(2)
        .map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect());
    if let Some(sub) = &subset {
        grid = grid
            .iter()
            .enumerate()
            .filter(|(i, _)| sub.contains(i))
            .map(|(_, v)| *v)
            .collect();
    }
    let physics_dt: f64 = match std::env::var("PHYSICS_DT") {
        Ok(v) => v
            .parse()
            .expect("PHYSICS_DT: a step in seconds, e.g. 0.002"),
        Err(_) => JuppOptions::default().physics_dt,
    };
    let threads = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .min(2);
    let t0 = std::time::Instant::now();
    let results: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..threads)
            .map(|k| {
                let grid = &grid;
                s.spawn(move || {
                    let mut out = Vec::new();
                    for (i, v) in grid.iter().enumerate().skip(k).step_by(threads) {
                        let opts = JuppOptions {
                            seed: i as u64,
                            physics_dt,
                            ..JuppOptions::default()
                        };
                        let preset = match std::env::var("ROBOT").as_deref() {
                            Ok("op3") => upright_robots::jupp_plugin::OP3,
                            Ok("jupp") | Err(_) => upright_robots::jupp_plugin::JUPP,
                            Ok(other) => panic!("ROBOT={other}: jupp or op3"),
                        };
                        let d = match std::env::var("JUPP_RON") {
                            Ok(path) => {
                                upright_robots::JuppDescription::load(std::path::Path::new(&path))
                                    .expect("JUPP_RON")
                            }
                            Err(_) => {
                                upright_robots::JuppDescription::parse(preset.ron.0, preset.ron.1)
                                    .expect("shipped description")
                            }
                        };
                        let urdf = std::env::var("URDF").ok().map(|p| {
                            let text = std::fs::read_to_string(&p).expect("URDF: a readable file");
                            (text, p)
                        });
                        let (urdf_text, urdf_file) = match &urdf {
                            Some((t, p)) => (t.as_str(), p.as_str()),
                            None => preset.urdf,
                        };
                        let mut r = JuppRobot::new(d, urdf_text, urdf_file, opts)
                            .unwrap_or_else(|e| panic!("{e}"));
                        if let Ok(text) = std::env::var("GAIT") {
                            let p: upright_robots::GaitParams = ron::from_str(&text).expect("GAIT");
                            r.set_gait_params(p);
                        }
                        let st = walk(&mut r, secs, 10.0, |_| MotionCommand::walk(*v));
                        out.push((i, *v, st));
                    }
                    out
                })
            })
            .collect();
        let mut all: Vec<_> = hs
            .into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect();
        all.sort_by_key(|x| x.0);
        all
    });
    let mut falls = 0;
    println!(
        "  v_x    v_y    v_th | fell_at |  fwd m/s  left m/s  turn rad/s | roll amp deg  pitch amp deg | cycle spread roll pitch deg"
    );
    for (_, v, st) in &results {
        match st {
            Ok(st) => {
                if st.fell_at.is_some() {
                    falls += 1;
                }
                println!(
                    "{:+.2} {:+.2} {:+.2} | {:>7} | {:+.3}  {:+.3}  {:+.3} | {:.2}±{:.2}  {:.2}±{:.2} | {:.2} {:.2}",
                    v[0],
                    v[1],
                    v[2],
                    st.fell_at.map_or("-".to_string(), |t| format!("{t:.1}")),
                    st.speed[0],
                    st.speed[1],
                    st.speed[2],
                    st.roll_amplitude.0.to_degrees(),
                    st.roll_amplitude.1.to_degrees(),
                    st.pitch_amplitude.0.to_degrees(),
                    st.pitch_amplitude.1.to_degrees(),
                    st.roll_spread.to_degrees(),
                    st.pitch_spread.to_degrees(),
                );
            }
            Err(e) => {
                falls += 1;
                println!("{v:?}: {e}");
            }
        }
    }
    println!(
        "{} of {} support speeds walked {secs} s without falling ({:.0} s wall)",
        results.len() - falls,
        results.len(),
        t0.elapsed().as_secs_f64()
    );
}
