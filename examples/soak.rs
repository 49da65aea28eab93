//! Soak test: an hour (by default) of simulated walking on Jupp with the speed
//! changing every few seconds, through the default detection pipeline. Reports per
//! window: attitude-fusion RMS error against the true tilt, the gyro-bias estimates
//! against the simulated IMU's true bias (which random-walks, 0.05 °/s/√s), false
//! alarms per indicator, non-finite values; fails if anything turns NaN, the fusion
//! error or the bias-estimate error grows, or the robot falls.
//!
//!     cargo run --release --example soak -- [minutes] [seed]

use std::path::Path;

use upright_core::scenario::CommandKey;
use upright_core::{Run, Scenario};

const SCENARIO: &str = r#"Scenario(
    name: "soak",
    robot: (type: "jupp"),
    sensors: [(id: "fusion", type: "attitude_fusion")],
    indicators: [
        (id: "attitude", type: "attitude"),
        (id: "tilt", type: "tilt_threshold"),
    ],
    duration: 3600.0,
    seed: 1,
)"#;

/// A deterministic pseudo-random generator (SplitMix64), to pick speeds.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[derive(Default, Clone)]
struct Window {
    ticks: u64,
    sq_roll: f64,
    sq_pitch: f64,
    alarms: [u64; 2],
    non_finite: u64,
    bias: [f64; 2],
    true_bias: [f64; 2],
    sq_bias_err: f64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let minutes: f64 = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(60.0);
    let seed: u64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let mut s = Scenario::from_str_at(SCENARIO, Path::new("soak.ron"))?;
    s.duration = minutes * 60.0;
    s.seed = seed;
    // Speeds inside the support grid, a new one every 8–20 s, ramped over 3 s.
    let mut rng = Rng(seed);
    let mut keys = vec![CommandKey {
        t: 0.0,
        target: [0.0; 3],
    }];
    let mut t = 3.0;
    while t < s.duration {
        let v = [
            -0.3 + 0.8 * rng.next(),
            -0.25 + 0.5 * rng.next(),
            -1.0 + 2.0 * rng.next(),
        ];
        keys.push(CommandKey { t, target: v });
        t += 8.0 + 12.0 * rng.next();
        keys.push(CommandKey {
            t: t - 3.0,
            target: v,
        });
    }
    s.command = keys;
    s.judge.settle_time = 10.0;
    let registry = upright::registry()?;
    let mut run = Run::from_scenario(&s, registry)?;
    let layout = run.pipeline().layout().clone();
    let idx = |n: &str| {
        layout
            .names()
            .iter()
            .position(|x| x == n)
            .ok_or_else(|| format!("no signal {n}"))
    };
    let (roll, pitch) = (idx("fusion.roll")?, idx("fusion.pitch")?);
    let (rb, pb) = (idx("fusion.roll_bias")?, idx("fusion.pitch_bias")?);
    let taus = [idx("attitude.tau")?, idx("tilt.tau")?];
    let window_s = 300.0_f64.min(s.duration / 4.0);
    let per_window = (window_s / s.control_dt).round() as u64;
    let mut windows: Vec<Window> = Vec::new();
    let mut w = Window::default();
    let started = std::time::Instant::now();
    println!(
        "window   t[min]  fusion RMS roll/pitch [deg]  bias est. roll/pitch [deg/s]  true bias roll/pitch [deg/s]  bias err RMS [deg/s]  false alarms attitude / tilt  non-finite"
    );
    while run.step() {
        let sig = run.pipeline().signals();
        let truth = run.robot().ground_truth();
        let t = run.time();
        if t < 10.0 {
            continue;
        }
        w.ticks += 1;
        if sig.iter().any(|v| !v.is_finite()) {
            w.non_finite += 1;
        }
        w.sq_roll += (sig[roll] - truth.roll).powi(2);
        w.sq_pitch += (sig[pitch] - truth.pitch).powi(2);
        for (k, &i) in taus.iter().enumerate() {
            w.alarms[k] += u64::from(sig[i] > 0.5);
        }
        w.bias = [sig[rb], sig[pb]];
        w.true_bias = truth.gyro_bias;
        w.sq_bias_err +=
            0.5 * ((sig[rb] - truth.gyro_bias[0]).powi(2) + (sig[pb] - truth.gyro_bias[1]).powi(2));
        if w.ticks == per_window {
            let n = w.ticks as f64;
            println!(
                "{:>6} {:>8.1}  {:>12.3} / {:<12.3}  {:>12.3} / {:<12.3}  {:>12.3} / {:<12.3}  {:>12.3}  {:>9.3}% / {:<9.3}%  {:>5}",
                windows.len() + 1,
                t / 60.0,
                (w.sq_roll / n).sqrt().to_degrees(),
                (w.sq_pitch / n).sqrt().to_degrees(),
                w.bias[0].to_degrees(),
                w.bias[1].to_degrees(),
                w.true_bias[0].to_degrees(),
                w.true_bias[1].to_degrees(),
                (w.sq_bias_err / n).sqrt().to_degrees(),
                100.0 * w.alarms[0] as f64 / n,
                100.0 * w.alarms[1] as f64 / n,
                w.non_finite
            );
            windows.push(std::mem::take(&mut w));
        }
    }
    let summary = run.summary();
    println!(
        "{:.0} s simulated in {:.0} s wall; fell: {}; end: {:?}",
        run.time(),
        started.elapsed().as_secs_f64(),
        summary.fell,
        run.end()
    );
    for (id, i) in &summary.indicators {
        println!(
            "indicator {id}: false alarm rate over the whole run {:.4}% of {} ticks",
            100.0 * i.false_alarm_rate,
            i.undisturbed_ticks
        );
    }
    let nan: u64 = windows.iter().map(|w| w.non_finite).sum();
    let rms = |w: &Window| ((w.sq_roll + w.sq_pitch) / (2.0 * w.ticks as f64)).sqrt();
    let (first, last) = (windows.first().map(rms), windows.last().map(rms));
    let mut failures = Vec::new();
    if nan > 0 {
        failures.push(format!("{nan} ticks with non-finite signals"));
    }
    if summary.fell || !summary.valid {
        failures.push("the robot fell or the run became invalid".to_string());
    }
    if let (Some(a), Some(b)) = (first, last)
        && b > 2.0 * a + 0.5f64.to_radians()
    {
        failures.push(format!(
            "fusion error grew from {:.2}° to {:.2}° RMS",
            a.to_degrees(),
            b.to_degrees()
        ));
    }
    // The bias estimate must follow the drifting true bias: its error may not grow.
    let bias_rms = |w: &Window| (w.sq_bias_err / w.ticks as f64).sqrt();
    if let (Some(a), Some(b)) = (windows.first().map(bias_rms), windows.last().map(bias_rms))
        && b > 2.0 * a + 0.5f64.to_radians()
    {
        failures.push(format!(
            "gyro-bias estimate error grew from {:.2} to {:.2} °/s RMS",
            a.to_degrees(),
            b.to_degrees()
        ));
    }
    if failures.is_empty() {
        println!("soak passed");
        Ok(())
    } else {
        Err(failures.join("; ").into())
    }
}
