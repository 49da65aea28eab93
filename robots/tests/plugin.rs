//! The `jupp` plugin: registration, config checks, files relative to the base dir.

use std::path::Path;

use upright_core::config::ConfigSource;
use upright_core::{BuildContext, Built, ConfigError, PluginKind, Registry};
use upright_robots as _;

fn ctx(base: &Path) -> BuildContext<'_> {
    BuildContext {
        seed: 3,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: base,
    }
}

#[test]
fn jupp_is_registered_and_builds_with_defaults() {
    let reg = Registry::global().expect("registry");
    let e = reg
        .find(PluginKind::Robot, "jupp")
        .expect("jupp registered");
    let base = Path::new(".");
    let Built::Robot(r) = (e.build)(&ConfigSource::inline(""), &ctx(base)).expect("build") else {
        panic!("not a robot");
    };
    let info = r.info();
    assert_eq!(info.name, "jupp");
    assert_eq!(info.model_key, "jupp-v2");
    assert!(info.has_foot_forces && info.kinematics.is_some());
    assert_eq!(info.push_points.len(), 6);
    assert!(r.readings().feet.is_some());
    assert!(
        r.readings().imu.accel_z.is_none(),
        "dual-axis accelerometer"
    );
}

#[test]
fn config_errors_name_the_field() {
    let reg = Registry::global().expect("registry");
    let e = reg.find(PluginKind::Robot, "jupp").expect("jupp");
    let base = Path::new(".");
    let err = (e.build)(&ConfigSource::inline("(nosie: false)"), &ctx(base))
        .err()
        .expect("unknown field");
    assert!(
        matches!(err, ConfigError::Parse { .. }) && err.to_string().contains("nosie"),
        "{err}"
    );
    let err = (e.build)(&ConfigSource::inline("(fall_tilt: 9.0)"), &ctx(base))
        .err()
        .expect("range");
    assert!(err.to_string().contains("fall_tilt"), "{err}");
    let err = (e.build)(
        &ConfigSource::inline("(gait: (frequency_hz: -1.0))"),
        &ctx(base),
    )
    .err()
    .expect("gait");
    assert!(err.to_string().contains("gait.frequency_hz"), "{err}");
    // The gait's own range check, under `gait.`, with the value and the range.
    let err = (e.build)(
        &ConfigSource::inline("(gait: (stop: (max_step_y: 0.05)))"),
        &ctx(base),
    )
    .err()
    .expect("max_step_y below min_foot_gap");
    match err {
        ConfigError::Field(f) => assert_eq!(
            f.to_string(),
            "field `gait.stop.max_step_y` = 0.05: must be ≥ stop.min_foot_gap (0.07)"
        ),
        other => panic!("expected a field error, got {other:?}"),
    }
    let err = (e.build)(
        &ConfigSource::inline("(urdf: \"missing.urdf\")"),
        &ctx(base),
    )
    .err()
    .expect("file");
    assert!(
        err.to_string().contains("missing.urdf") && err.to_string().contains("urdf"),
        "{err}"
    );
}

#[test]
fn files_load_relative_to_the_base_dir_and_gait_override_changes_the_key() {
    let dir = std::env::temp_dir().join(format!("upright-robots-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(
        dir.join("j.urdf"),
        upright_robots::jupp_description::JUPP_URDF,
    )
    .expect("write");
    std::fs::write(
        dir.join("j.ron"),
        upright_robots::jupp_description::JUPP_RON,
    )
    .expect("write");
    let reg = Registry::global().expect("registry");
    let e = reg.find(PluginKind::Robot, "jupp").expect("jupp");
    let text = "(urdf: \"j.urdf\", description: \"j.ron\", noise: false, foot_sensors: false, gait: (frequency_hz: 1.8))";
    let Built::Robot(r) = (e.build)(&ConfigSource::inline(text), &ctx(&dir)).expect("build") else {
        panic!("not a robot");
    };
    assert!(r.readings().feet.is_none());
    assert!(
        r.info().model_key.starts_with("jupp-v2-gait"),
        "{}",
        r.info().model_key
    );
    assert_eq!(r.info().gait_frequency, 1.8);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn stop_parameters_keep_the_model_key_walking_parameters_change_it() {
    let dir = std::env::temp_dir().join(format!("upright_jupp_key_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let reg = Registry::global().expect("registry");
    let e = reg.find(PluginKind::Robot, "jupp").expect("jupp");
    let key = |text: &str| {
        let Built::Robot(r) = (e.build)(&ConfigSource::inline(text), &ctx(&dir)).expect("build")
        else {
            panic!("not a robot");
        };
        r.info().model_key.clone()
    };
    assert_eq!(
        key("(gait: (stop: (crouch_trunk_pitch: 0.0, max_steps: 1)))"),
        "jupp-v2"
    );
    assert_ne!(key("(gait: (step_x: 0.2))"), "jupp-v2");
    // An override of the stop alone is applied (it once was dropped silently when
    // the walking parameters equalled the description's).
    let Built::Robot(r) = (e.build)(
        &ConfigSource::inline("(gait: (stop: (max_step_x: 0.05)))"),
        &ctx(&dir),
    )
    .expect("build") else {
        panic!("not a robot");
    };
    let limits = r.info().stepping.expect("Jupp honours step requests");
    assert_eq!(limits.max_length, 0.05);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The IMU's axes come from the description (Jupp two gyros, the OP3 three); an
/// override that differs from it reads the other axes and changes the model key.
#[test]
fn imu_axes_follow_the_description_and_an_override_changes_the_key() {
    let dir = std::env::temp_dir().join(format!("upright_imu_axes_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let reg = Registry::global().expect("registry");
    let robot = |kind: &str, text: &str| {
        let e = reg.find(PluginKind::Robot, kind).expect("robot type");
        let Built::Robot(r) = (e.build)(&ConfigSource::inline(text), &ctx(&dir)).expect("build")
        else {
            panic!("not a robot");
        };
        let yaw = r.readings().imu.gyro_yaw.is_some();
        let z = r.readings().imu.accel_z.is_some();
        (r.info().model_key.clone(), yaw, z)
    };
    assert_eq!(robot("jupp", "()"), ("jupp-v2".to_string(), false, false));
    assert_eq!(robot("op3", "()"), ("op3-v2".to_string(), true, true));
    // Saying what the description says changes nothing.
    assert_eq!(
        robot("op3", "(imu_z_axes: true)"),
        ("op3-v2".to_string(), true, true)
    );
    assert_eq!(
        robot("jupp", "(imu_z_axes: true)"),
        ("jupp-v2-imu3".to_string(), true, true)
    );
    assert_eq!(
        robot("op3", "(imu_z_axes: false)"),
        ("op3-v2-imu2".to_string(), false, false)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
