//! Attitude quality per walking speed on the simulated Jupp: false-alarm rate and
//! mean τ of the `attitude` indicator, RMS error of the `attitude_fusion` roll and
//! pitch against the ground truth, and the mean signed deviations δ from the model.
//! See `upright::attitude_quality` for what exactly is measured.
//!
//! ```text
//! cargo run --release --example attitude_quality -- [OPTIONS]
//!   --model FILE         model file for the indicator (default: the robot's shipped
//!                        model); --model none measures the fusion only
//!   --speeds SET         support | between | all (default) | "x,y,t;x,y,t;..."
//!   --seconds S          measured time per speed after the settle time (default 60)
//!   --minutes M          the same in minutes (10 for the issue's closing measurement)
//!   --settle S           discarded time from standstill, s (default 20)
//!   --threads N          rayon threads (default 1; results do not depend on it)
//!   --hardware-seed N    scenario seed, i.e. the IMU biases (default 1, the seed of
//!                        the shipped model)
//!   --noise-seed N       noise seed of the first speed; speed k gets N + k (default
//!                        1000)
//!   --robot RON          robot config, e.g. "(noise: false)"
//!   --robot-type TYPE    robot type (default jupp; op3 for the OP3; humanoid with --robot naming the files)
//!   --fusion RON         attitude_fusion config, e.g. "(yaw_rate_from_gait: false)"
//!   --indicator FIELDS   more attitude config fields, e.g. "a: 3.5"
//!   --csv FILE           also write the table as CSV (each row as its speed
//!                        finishes, rewritten in speed order at the end)
//! ```
//!
//! The closing measurement of issue 4 is
//! `cargo run --release --example attitude_quality -- --minutes 10 --threads 2`.

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use rayon::prelude::*;
use upright::attitude_quality::{
    ModelChoice, QualityOptions, SpeedQuality, between_speeds, measure_speed, support_speeds,
};

#[derive(Parser, Debug)]
#[command(about = "False alarms of the attitude indicator and attitude-fusion error per speed")]
struct Args {
    /// Model file for the indicator (default: the shipped model; `none`: no indicator).
    #[arg(long)]
    model: Option<String>,
    /// support | between | all | "x,y,t;x,y,t;..." (may start with a minus sign).
    #[arg(long, default_value = "all", allow_hyphen_values = true)]
    speeds: String,
    /// Measured seconds per speed after the settle time.
    #[arg(long, default_value_t = 60.0)]
    seconds: f64,
    /// Measured minutes per speed (overrides --seconds).
    #[arg(long)]
    minutes: Option<f64>,
    /// Discarded time from standstill, s.
    #[arg(long, default_value_t = 20.0)]
    settle: f64,
    /// rayon threads.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Scenario seed (IMU biases).
    #[arg(long, default_value_t = 1)]
    hardware_seed: u64,
    /// Noise seed of the first speed (speed k: + k).
    #[arg(long, default_value_t = 1000)]
    noise_seed: u64,
    /// Robot config (RON).
    #[arg(long, default_value = "")]
    robot: String,
    /// Robot type (jupp, op3, or humanoid with --robot naming its description and URDF).
    #[arg(long, default_value = "jupp")]
    robot_type: String,
    /// attitude_fusion config (RON).
    #[arg(long, default_value = "")]
    fusion: String,
    /// Extra attitude indicator config fields.
    #[arg(long, default_value = "")]
    indicator: String,
    /// CSV output file.
    #[arg(long)]
    csv: Option<PathBuf>,
}

fn parse_speeds(s: &str) -> Result<Vec<[f64; 3]>, String> {
    match s {
        "support" => Ok(support_speeds()),
        "between" => Ok(between_speeds()),
        "all" => {
            let mut v = support_speeds();
            v.extend(between_speeds());
            Ok(v)
        }
        list => upright_core::command::parse_gait_targets(list),
    }
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

const TABLE_HEADER: &str = "  v_x    v_y    v_th | fell | FA %   mean τ  max τ | RMS roll pitch ° | mean err roll pitch ° | mean δ: φl   φ̇l    φs    φ̇s  | rms δ: φl  φ̇l   φs   φ̇s | yaw rad/s | acc err r p ° | bias r p °/s | mirr %";

const CSV_HEADER: &str = "v_x,v_y,v_theta,fell_at_s,ticks,false_alarm_pct,mean_tau,max_tau,rms_roll_deg,rms_pitch_deg,mean_roll_err_deg,mean_pitch_err_deg,mean_delta_roll,mean_delta_roll_rate,mean_delta_pitch,mean_delta_pitch_rate,rms_delta_roll,rms_delta_roll_rate,rms_delta_pitch,rms_delta_pitch_rate,true_yaw_rate,mean_roll_deg,mean_pitch_deg,mean_accel_roll_err_deg,mean_accel_pitch_err_deg,mean_roll_bias,mean_pitch_bias,mirrored_pct";

/// One line of the printed table.
fn table_row(v: [f64; 3], r: &Result<SpeedQuality, String>) -> String {
    let q = match r {
        Err(e) => return format!("{:+.3} {:+.3} {:+.3} | error: {e}", v[0], v[1], v[2]),
        Ok(q) => q,
    };
    format!(
        "{:+.3} {:+.3} {:+.3} | {:>4} | {:5.2} {:6.3} {:6.3} | {:5.2} {:5.2}      | {:+5.2} {:+5.2}           | {:+5.2} {:+5.2} {:+5.2} {:+5.2} | {:4.2} {:4.2} {:4.2} {:4.2} | {:+.3}    | {:+5.2} {:+5.2}   | {:+5.2} {:+5.2}  | {:5.1}",
        v[0],
        v[1],
        v[2],
        q.fell_at.map_or("-".to_string(), |t| format!("{t:.0}")),
        100.0 * q.false_alarm_rate(),
        q.mean_tau,
        q.max_tau,
        deg(q.rms_error[0]),
        deg(q.rms_error[1]),
        deg(q.mean_error[0]),
        deg(q.mean_error[1]),
        q.mean_delta[0],
        q.mean_delta[1],
        q.mean_delta[2],
        q.mean_delta[3],
        q.rms_delta[0],
        q.rms_delta[1],
        q.rms_delta[2],
        q.rms_delta[3],
        q.true_yaw_rate,
        deg(q.mean_accel_error[0]),
        deg(q.mean_accel_error[1]),
        deg(q.mean_bias[0]),
        deg(q.mean_bias[1]),
        100.0 * q.mirrored_share,
    )
}

/// One CSV row (columns of [`CSV_HEADER`]).
fn csv_row(v: [f64; 3], q: &SpeedQuality) -> String {
    let f = |x: f64| format!("{x}");
    [
        f(v[0]),
        f(v[1]),
        f(v[2]),
        q.fell_at.map_or(String::new(), f),
        q.ticks.to_string(),
        f(100.0 * q.false_alarm_rate()),
        f(q.mean_tau),
        f(q.max_tau),
        f(deg(q.rms_error[0])),
        f(deg(q.rms_error[1])),
        f(deg(q.mean_error[0])),
        f(deg(q.mean_error[1])),
        f(q.mean_delta[0]),
        f(q.mean_delta[1]),
        f(q.mean_delta[2]),
        f(q.mean_delta[3]),
        f(q.rms_delta[0]),
        f(q.rms_delta[1]),
        f(q.rms_delta[2]),
        f(q.rms_delta[3]),
        f(q.true_yaw_rate),
        f(deg(q.mean_truth[0])),
        f(deg(q.mean_truth[1])),
        f(deg(q.mean_accel_error[0])),
        f(deg(q.mean_accel_error[1])),
        f(q.mean_bias[0]),
        f(q.mean_bias[1]),
        f(100.0 * q.mirrored_share),
    ]
    .join(",")
}

fn main() {
    let args = Args::parse();
    let speeds = match parse_speeds(&args.speeds) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let measure_s = args.minutes.map_or(args.seconds, |m| m * 60.0);
    let model = match args.model.as_deref() {
        None => ModelChoice::Default,
        Some("none") => ModelChoice::None,
        Some(p) => ModelChoice::File(std::fs::canonicalize(p).unwrap_or_else(|e| {
            eprintln!("error: model {p}: {e}");
            std::process::exit(2)
        })),
    };
    let opts = QualityOptions {
        model,
        robot_type: args.robot_type.clone(),
        robot_config: args.robot.clone(),
        fusion_config: args.fusion.clone(),
        indicator_fields: args.indicator.clone(),
        hardware_seed: args.hardware_seed,
        settle_s: args.settle,
        measure_s,
        ..QualityOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.max(1))
        .build()
        .unwrap_or_else(|e| {
            eprintln!("error: thread pool: {e}");
            std::process::exit(2)
        });
    let started = std::time::Instant::now();
    eprintln!(
        "{} speeds, {:.0} s settle + {:.0} s measured each, {} thread(s)",
        speeds.len(),
        opts.settle_s,
        measure_s,
        args.threads
    );
    println!("{TABLE_HEADER}");
    // Each finished speed is printed and appended to the CSV at once (in the order
    // they finish), so that an interrupted run keeps what it measured; at the end the
    // CSV is rewritten in speed order.
    let partial = match &args.csv {
        Some(path) => match std::fs::File::create(path)
            .and_then(|mut f| writeln!(f, "{CSV_HEADER}").map(|()| f))
        {
            Ok(f) => Some(f),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                std::process::exit(1);
            }
        },
        None => None,
    };
    let sink = std::sync::Mutex::new((0usize, partial));
    let results: Vec<Result<SpeedQuality, String>> = pool.install(|| {
        speeds
            .par_iter()
            .enumerate()
            .map(|(k, &v)| {
                let r =
                    measure_speed(v, args.noise_seed + k as u64, &opts).map_err(|e| e.to_string());
                let mut guard = sink
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                let (done, file) = &mut *guard;
                *done += 1;
                println!("{}", table_row(v, &r));
                if let (Some(f), Ok(q)) = (file.as_mut(), &r) {
                    let written = writeln!(f, "{}", csv_row(v, q)).and_then(|()| f.flush());
                    if let Err(e) = written {
                        eprintln!("warning: CSV row of {v:?} not written: {e}");
                    }
                }
                eprintln!(
                    "  [{done}/{}] {v:?} done ({:.0} s wall)",
                    speeds.len(),
                    started.elapsed().as_secs_f64()
                );
                r
            })
            .collect()
    });
    let mut csv = format!("{CSV_HEADER}\n");
    let mut worst: Option<(f64, [f64; 3])> = None;
    let (mut over, mut failed, mut fell) = (0, 0, 0);
    let (mut sum_rms, mut n_rms) = ([0.0f64; 2], 0.0f64);
    for (v, r) in speeds.iter().zip(&results) {
        match r {
            Err(_) => failed += 1,
            Ok(q) => {
                let fa = 100.0 * q.false_alarm_rate();
                if q.fell_at.is_some() {
                    fell += 1;
                }
                if fa > 0.5 {
                    over += 1;
                }
                if worst.is_none_or(|(w, _)| fa > w) {
                    worst = Some((fa, *v));
                }
                sum_rms[0] += deg(q.rms_error[0]);
                sum_rms[1] += deg(q.rms_error[1]);
                n_rms += 1.0;
                csv.push_str(&csv_row(*v, q));
                csv.push('\n');
            }
        }
    }
    let n = speeds.len();
    println!(
        "{n} speeds, {measure_s:.0} s each: {over} with false alarms > 0.5 %, {fell} fell, {failed} failed; worst {}; mean RMS roll {:.2}°, pitch {:.2}°; {:.0} s wall",
        worst.map_or("-".to_string(), |(w, v)| format!("{w:.2} % at {v:?}")),
        sum_rms[0] / n_rms.max(1.0),
        sum_rms[1] / n_rms.max(1.0),
        started.elapsed().as_secs_f64()
    );
    if let Some(path) = &args.csv {
        let tmp = path.with_extension("csv.tmp");
        let written =
            std::fs::write(&tmp, csv.as_bytes()).and_then(|()| std::fs::rename(&tmp, path));
        if let Err(e) = written {
            eprintln!("error: {}: {e}", path.display());
            std::process::exit(1);
        }
    }
    if failed > 0 {
        std::process::exit(1);
    }
}
