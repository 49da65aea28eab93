//! `upright replay FILE.mcap`: a ROS 2 bag recorded on a real robot, run through a
//! scenario's sensors and indicators (docs/ros2_bags.md).
//!
//! The scenario run is the given one (default: the built-in
//! [`DEFAULT_REPLAY_SCENARIO`], `scenarios/replay.ron`) with its robot made the
//! `ros2_bag` robot of the bag: a scenario whose robot already is a `ros2_bag`
//! keeps its topic and field mapping, with the path replaced; any other robot is
//! replaced by a `ros2_bag` robot with the ROS defaults (`/imu/data`,
//! `/joint_states`, REP 103). A replay cannot push or command a robot, so the
//! scenario's disturbances are dropped; it runs the whole bag unless a duration is
//! given.

use std::path::{Path, PathBuf};

use upright_core::config::{parse_config, to_ron};
use upright_core::{ConfigSource, Scenario};
use upright_robots::ros2_bag::Ros2BagConfig;

use crate::error::AppError;

/// The built-in replay scenario's text (`scenarios/replay.ron`).
pub const DEFAULT_REPLAY_SCENARIO: &str = include_str!("../scenarios/replay.ron");

/// Path the built-in replay scenario is reported under.
pub const DEFAULT_REPLAY_SCENARIO_PATH: &str = "scenarios/replay.ron";

/// The longest replay, s (about 116 days): "the whole bag". A single run records no
/// more ticks than the bag has ([`upright_core::Robot::data_end_s`]).
const WHOLE_BAG_S: f64 = 1e7;

/// What to replay.
#[derive(Clone, Debug, Default)]
pub struct ReplayOptions {
    /// The scenario whose pipeline runs on the bag (default: the built-in one).
    pub scenario: Option<PathBuf>,
    /// Replay only this long, s (default: the whole bag).
    pub duration: Option<f64>,
}

/// The scenario that replays `bag` (module doc).
///
/// # Errors
/// The scenario cannot be read, or its `ros2_bag` robot config is invalid (named by
/// file, line and field), or the duration is not positive.
pub fn replay_scenario(bag: &Path, opts: &ReplayOptions) -> Result<Scenario, AppError> {
    let mut s = match &opts.scenario {
        Some(p) => Scenario::from_file(p)?,
        None => Scenario::from_str_at(
            DEFAULT_REPLAY_SCENARIO,
            Path::new(DEFAULT_REPLAY_SCENARIO_PATH),
        )?,
    };
    if s.experiment.is_some() {
        return Err(AppError::Message(format!(
            "{}: an experiment scenario cannot replay a bag (it pushes a simulated robot); \
             give a scenario without an `experiment` section",
            s.file.display()
        )));
    }
    let mut cfg: Ros2BagConfig = if s.robot.type_name == "ros2_bag" {
        parse_config(&s.robot.config)
            .map_err(|e| AppError::Message(format!("{}: robot.config: {e}", s.file.display())))?
    } else {
        Ros2BagConfig::default()
    };
    cfg.path = std::path::absolute(bag).map_err(|e| AppError::Io {
        path: bag.to_path_buf(),
        source: e,
    })?;
    s.robot.type_name = "ros2_bag".into();
    s.robot.id = "ros2_bag".into();
    s.robot.config = ConfigSource::inline(to_ron(&cfg));
    s.disturbances.clear();
    s.forced_reflex = None;
    s.duration = match opts.duration {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => {
            return Err(AppError::Message(format!(
                "--duration {d}: give a positive number of seconds"
            )));
        }
        None => WHOLE_BAG_S,
    };
    let stem = bag
        .file_stem()
        .map_or_else(|| "bag".into(), |s| s.to_string_lossy().into_owned());
    s.name = format!("replay_{stem}");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_scenario_replays_the_bag_with_the_ros_defaults() {
        let s = replay_scenario(Path::new("rec/walk.mcap"), &ReplayOptions::default())
            .expect("built-in");
        assert_eq!(s.robot.type_name, "ros2_bag");
        assert_eq!(s.name, "replay_walk");
        let cfg: Ros2BagConfig = parse_config(&s.robot.config).expect("config");
        assert!(cfg.path.is_absolute() && cfg.path.ends_with("rec/walk.mcap"));
        assert_eq!(cfg.imu_topic, Ros2BagConfig::default().imu_topic);
        assert!(s.disturbances.is_empty());
        assert_eq!(s.duration, WHOLE_BAG_S);
    }

    #[test]
    fn a_bag_scenario_keeps_its_mapping_and_others_lose_their_pushes() {
        let dir = tempfile::tempdir().expect("tempdir");
        let with_bag = dir.path().join("bag.ron");
        std::fs::write(
            &with_bag,
            r#"Scenario(name: "x", robot: (type: "ros2_bag", config: (path: "old.mcap",
                imu_topic: "/trunk/imu")), duration: 3.0)"#,
        )
        .expect("write");
        let opts = ReplayOptions {
            scenario: Some(with_bag),
            duration: Some(2.0),
        };
        let s = replay_scenario(Path::new("/data/new.mcap"), &opts).expect("scenario");
        let cfg: Ros2BagConfig = parse_config(&s.robot.config).expect("config");
        assert_eq!(cfg.imu_topic, "/trunk/imu");
        assert_eq!(cfg.path, Path::new("/data/new.mcap"));
        assert_eq!(s.duration, 2.0);

        let pushed = dir.path().join("pushed.ron");
        std::fs::write(
            &pushed,
            r#"Scenario(name: "y", robot: (type: "jupp"), duration: 3.0,
                disturbances: [Push(at: 1.0, point: "trunk_left", impulse: 0.3)])"#,
        )
        .expect("write");
        let opts = ReplayOptions {
            scenario: Some(pushed),
            duration: None,
        };
        let s = replay_scenario(Path::new("/data/new.mcap"), &opts).expect("scenario");
        assert_eq!(s.robot.type_name, "ros2_bag");
        assert!(s.disturbances.is_empty());
    }

    #[test]
    fn a_bad_duration_is_refused() {
        let opts = ReplayOptions {
            scenario: None,
            duration: Some(-1.0),
        };
        let e = replay_scenario(Path::new("a.mcap"), &opts).expect_err("negative");
        assert!(e.to_string().contains("--duration -1"), "{e}");
    }
}
