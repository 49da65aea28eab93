//! Tests of the bag robot on bags written by [`super::test_bag`].

use std::f64::consts::PI;
use std::path::Path;

use mcap::Compression;
use upright_core::angle::wrap_angle;
use upright_core::config::Validate;
use upright_core::{BuildContext, MotionCommand, PluginFactory, Robot, RobotError};

use super::msgs::{self, Float64MultiArray, Imu};
use super::test_bag::{SEC, START, TestBag, array, cdr, cdr_be, imu, joints};
use super::*;

const PATH: &str = "walk.mcap";
/// IMU period, 100 Hz.
const IMU_NS: i128 = 10_000_000;
/// Gait state period, 50 Hz.
const GAIT_NS: i128 = 20_000_000;
const OMEGA: f64 = 2.0 * PI * 1.75;

fn cfg() -> Ros2BagConfig {
    Ros2BagConfig {
        path: PATH.into(),
        ..Ros2BagConfig::default()
    }
}

fn secs(ns: i128) -> f64 {
    (ns - START) as f64 * 1e-9
}

/// Trunk signals of the happy-path bag at `t` s: linear in time, so linear
/// interpolation reproduces them.
fn gyro(t: f64) -> [f64; 3] {
    [0.5 * t, -0.25 * t, 0.1]
}
fn accel(t: f64) -> [f64; 3] {
    [1.0 + t, -2.0 * t, 9.81]
}
fn phase(t: f64) -> f64 {
    wrap_angle(-PI / 2.0 + OMEGA * t)
}
fn v_x(t: f64) -> f64 {
    0.1 + 0.2 * t
}

/// A bag of `n_imu` IMU messages at 100 Hz and the gait state at 50 Hz over the same
/// span, plus joint states at 100 Hz stamped 3 ms after the IMU.
fn walk_bag(compression: Option<Compression>, n_imu: i128) -> Vec<u8> {
    let mut bag = TestBag::new(compression);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    let joint_ch = bag.channel("/joint_states", msgs::JOINT_STATE);
    let other = bag.channel("/rosout", "rcl_interfaces/msg/Log");
    let end = START + (n_imu - 1) * IMU_NS;
    let mut ns = START;
    while ns <= end {
        let t = secs(ns);
        bag.write(imu_ch, ns, &cdr(&imu(ns, gyro(t), accel(t))));
        if (ns - START) % GAIT_NS == 0 {
            let data = vec![phase(t), v_x(t), 0.0, -0.1, 1.0];
            bag.write(gait_ch, ns, &cdr(&array(data)));
        }
        let tj = t + 0.003;
        bag.write(
            joint_ch,
            ns + 3_000_000,
            &cdr(&joints(
                ns + 3_000_000,
                &["arm", "right_knee", "left_knee"],
                &[9.0, -tj, tj],
            )),
        );
        bag.write(other, ns, b"not CDR, never decoded");
        ns += IMU_NS;
    }
    bag.finish()
}

fn read(bytes: &[u8], cfg: &Ros2BagConfig) -> Result<Ros2BagRobot, BagError> {
    Ros2BagRobot::from_bytes(bytes, Path::new(PATH), cfg, 0.012)
}

#[test]
fn replays_the_right_values_at_the_ticks() {
    let cfg = Ros2BagConfig {
        joint_names: vec!["left_knee".into(), "right_knee".into()],
        ..cfg()
    };
    for compression in [None, Some(Compression::Zstd), Some(Compression::Lz4)] {
        // 0..3 s: the gait state's last message is stamped with the last IMU message.
        let bytes = walk_bag(compression, 301);
        let mut r = read(&bytes, &cfg).expect("valid bag");
        assert_eq!(r.log().samples.len(), 301);
        assert!((r.duration() - 3.0).abs() < 1e-12);
        assert_eq!(r.info().name, "ros2_bag");
        assert_eq!(r.info().joint_names, ["left_knee", "right_knee"]);
        let mut ticks = 0;
        loop {
            let x = r.readings();
            let t = x.t;
            assert!((t - 0.012 * f64::from(ticks)).abs() < 1e-12);
            let g = gyro(t);
            let a = accel(t);
            assert!((x.imu.gyro_roll - g[0]).abs() < 1e-9, "t {t}");
            assert!((x.imu.gyro_pitch - g[1]).abs() < 1e-9, "t {t}");
            assert_eq!(x.imu.gyro_yaw, Some(0.1));
            assert!((x.imu.accel_x - a[0]).abs() < 1e-9, "t {t}");
            assert!((x.imu.accel_y - a[1]).abs() < 1e-9, "t {t}");
            assert!((x.imu.accel_z.expect("z axis") - 9.81).abs() < 1e-12);
            let dp = wrap_angle(x.gait.phase - phase(t));
            assert!(
                dp.abs() < 1e-9,
                "t {t}: phase {} vs {}",
                x.gait.phase,
                phase(t)
            );
            assert!((x.gait.speed[0] - v_x(t)).abs() < 1e-9, "t {t}");
            assert!((x.gait.speed[2] + 0.1).abs() < 1e-12);
            assert!(x.gait.walking);
            // Joint states start 3 ms after the first IMU stamp: the first IMU
            // sample holds their first value.
            let q = &x.joint_positions;
            let tq = t.max(0.003);
            assert!(
                (q[0] - tq).abs() < 1e-9 && (q[1] + tq).abs() < 1e-9,
                "t {t}: {q:?}"
            );
            match r.step(&MotionCommand::default()) {
                Ok(()) => ticks += 1,
                Err(RobotError::EndOfData { .. }) => break,
                Err(e) => panic!("unexpected error {e}"),
            }
        }
        assert_eq!(ticks, 250, "3 s at 12 ms");
        // 1.75 Hz over 3 s from Θ = -π/2: the gait phase wrapped 5 times.
        assert_eq!(r.readings().gait.period, 5);
        let report = r.report();
        assert_eq!(report.streams.len(), 3);
        assert!((report.streams[0].median_period - 0.01).abs() < 1e-9);
        assert!((report.streams[1].median_period - 0.02).abs() < 1e-9);
        assert_eq!(report.streams[1].imu_samples_held, 0);
        assert_eq!(report.streams[2].imu_samples_held, 1);
        assert!(
            report
                .streams
                .iter()
                .all(|s| s.gaps.is_empty() && s.rate_changes.is_empty())
        );
    }
}

#[test]
fn joint_states_are_not_read_without_joint_names() {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    for k in 0..3 {
        let ns = START + k * IMU_NS;
        bag.write(imu_ch, ns, &cdr(&imu(ns, [0.0; 3], [0.0, 0.0, 9.81])));
        bag.write(gait_ch, ns, &cdr(&array(vec![0.0; 5])));
    }
    let cfg = Ros2BagConfig {
        imu_axes: ImuAxes {
            accel_z: false,
            gyro_yaw: false,
        },
        ..cfg()
    };
    let r = read(&bag.finish(), &cfg).expect("no /joint_states needed");
    assert!(r.readings().joint_positions.is_empty());
    assert_eq!(r.readings().imu.accel_z, None);
    assert_eq!(r.readings().imu.gyro_yaw, None);
    assert_eq!(r.report().streams.len(), 2);
}

#[test]
fn a_missing_file_is_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("absent.mcap");
    let e = Ros2BagRobot::open(&path, &cfg(), 0.012).expect_err("no such file");
    assert!(matches!(e, BagError::Io { .. }), "{e}");
    assert!(e.to_string().contains("absent.mcap: cannot read"), "{e}");
}

#[test]
fn the_factory_reads_the_file_beside_the_scenario() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join(PATH), walk_bag(Some(Compression::Zstd), 50)).expect("write");
    let ctx = BuildContext {
        seed: 1,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: dir.path(),
    };
    let robot = Ros2BagFactory::build(cfg(), &ctx).expect("builds");
    assert_eq!(robot.info().name, "ros2_bag");
    let bad = Ros2BagConfig {
        path: "missing.mcap".into(),
        ..cfg()
    };
    let e = Ros2BagFactory::build(bad, &ctx).err().expect("no file");
    assert!(e.to_string().contains("missing.mcap"), "{e}");
}

#[test]
fn truncated_and_corrupt_files_are_mcap_errors_naming_the_file() {
    let bytes = walk_bag(None, 100);
    for len in [0, 7, 100, bytes.len() / 2, bytes.len() - 1] {
        let e = read(&bytes[..len], &cfg()).expect_err("truncated");
        assert!(matches!(e, BagError::Mcap { .. }), "{len}: {e}");
        assert!(
            e.to_string()
                .starts_with("walk.mcap: not a readable MCAP file"),
            "{e}"
        );
    }
    // A flipped byte inside a compressed chunk: the decompressor or the chunk CRC
    // notices.
    let mut bytes = walk_bag(Some(Compression::Zstd), 100);
    let chunk = compression_at(&bytes, b"zstd").expect("a zstd chunk");
    // Past the compression name, the records' length (8 bytes), into the records.
    bytes[chunk + 8 + 8 + 20] ^= 0x5a;
    let e = read(&bytes, &cfg()).expect_err("corrupt");
    assert!(matches!(e, BagError::Mcap { .. }), "{e}");
}

/// Offset of the first length-prefixed string `name` (a chunk's compression) in an
/// MCAP file.
fn compression_at(bytes: &[u8], name: &[u8; 4]) -> Option<usize> {
    let mut pattern = vec![4, 0, 0, 0];
    pattern.extend(name);
    bytes.windows(pattern.len()).position(|w| w == pattern)
}

#[test]
fn an_unknown_chunk_compression_is_named() {
    let mut bytes = walk_bag(Some(Compression::Zstd), 100);
    // Rename the chunks' compression (the name has the same length).
    let mut renamed = 0;
    while let Some(i) = compression_at(&bytes, b"zstd") {
        bytes[i + 4..i + 8].copy_from_slice(b"brot");
        renamed += 1;
    }
    assert!(renamed > 0);
    let e = read(&bytes, &cfg()).expect_err("unsupported");
    assert!(matches!(e, BagError::Mcap { .. }), "{e}");
    assert!(e.to_string().contains("brot"), "{e}");
}

#[test]
fn a_missing_topic_is_named_with_the_topics_found() {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    bag.write(imu_ch, START, &cdr(&imu(START, [0.0; 3], [0.0; 3])));
    let e = read(&bag.finish(), &cfg()).expect_err("no gait");
    assert!(matches!(e, BagError::MissingTopic { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("`/gait/state`") && msg.contains("/imu/data [sensor_msgs/msg/Imu]"),
        "{msg}"
    );
    let e = read(
        &walk_bag(None, 10),
        &Ros2BagConfig {
            imu_topic: "/trunk/imu".into(),
            ..cfg()
        },
    )
    .expect_err("no such IMU topic");
    assert!(e.to_string().contains("`/trunk/imu`"), "{e}");
    let e = read(
        &walk_bag(None, 10),
        &Ros2BagConfig {
            joint_states_topic: "/servo/joints".into(),
            joint_names: vec!["left_knee".into()],
            ..cfg()
        },
    )
    .expect_err("no such joint topic");
    assert!(e.to_string().contains("`/servo/joints`"), "{e}");
}

#[test]
fn a_wrong_schema_or_encoding_names_topic_expected_and_found() {
    let cases = [
        (
            "std_msgs/msg/Float32MultiArray",
            "ros2msg",
            "cdr",
            "Float32MultiArray",
        ),
        (
            "std_msgs/msg/Float64MultiArray",
            "ros1msg",
            "cdr",
            "ros1msg",
        ),
        ("std_msgs/msg/Float64MultiArray", "ros2msg", "json", "json"),
    ];
    for (schema, schema_encoding, encoding, found) in cases {
        let mut bag = TestBag::new(None);
        let imu_ch = bag.channel("/imu/data", msgs::IMU);
        let gait_ch = bag.channel_as("/gait/state", schema, schema_encoding, encoding);
        bag.write(imu_ch, START, &cdr(&imu(START, [0.0; 3], [0.0; 3])));
        bag.write(gait_ch, START, &cdr(&array(vec![0.0; 5])));
        let e = read(&bag.finish(), &cfg()).expect_err("wrong schema");
        let BagError::Schema {
            topic, found: f, ..
        } = &e
        else {
            panic!("not a schema error: {e}");
        };
        assert_eq!(topic, "/gait/state");
        assert!(f.contains(found), "{e}");
        assert!(
            e.to_string()
                .starts_with("walk.mcap: topic `/gait/state`: expected "),
            "{e}"
        );
    }
}

#[test]
fn a_definition_with_another_field_layout_is_refused_naming_the_field() {
    // A fork of Imu with float32 vectors: CDR would decode it into wrong numbers.
    let text = msg_definition::canonical_definition(msgs::IMU).replace(
        "float64 x\nfloat64 y\nfloat64 z\n",
        "float32 x\nfloat32 y\nfloat32 z\n",
    );
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel_with_text("/imu/data", msgs::IMU, "ros2msg", "cdr", &text);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    bag.write(imu_ch, START, &cdr(&imu(START, [0.0; 3], [0.0; 3])));
    bag.write(gait_ch, START, &cdr(&array(vec![0.0; 5])));
    let e = read(&bag.finish(), &cfg()).expect_err("float32 vectors");
    assert!(
        matches!(&e, BagError::Schema { topic, .. } if topic == "/imu/data"),
        "{e}"
    );
    let m = e.to_string();
    assert!(
        m.contains("Vector3 field 0: expected `float64 x`, found `float32 x`"),
        "{m}"
    );
}

#[test]
fn an_empty_definition_is_accepted_and_reported() {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel_with_text("/imu/data", msgs::IMU, "ros2msg", "cdr", "");
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    for k in 0..3 {
        let ns = START + k * IMU_NS;
        bag.write(imu_ch, ns, &cdr(&imu(ns, [0.0; 3], [0.0, 0.0, 9.81])));
        bag.write(gait_ch, ns, &cdr(&array(vec![0.0; 5])));
    }
    let r = read(&bag.finish(), &cfg()).expect("an empty schema text is accepted");
    assert_eq!(r.report().unchecked_definitions, ["/imu/data"]);
    assert!(r.report().has_findings());
    let notes = r.source_notes();
    assert!(
        notes
            .iter()
            .any(|n| n == "walk.mcap /imu/data: the schema text is empty, so its field layout was not checked"),
        "{notes:?}"
    );
}

/// A bag of 10 IMU and gait messages where `edit(k, imu, gait)` may change message k.
fn edited_bag(edit: impl Fn(i128, &mut Imu, &mut Float64MultiArray)) -> Vec<u8> {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    for k in 0..10 {
        let ns = START + k * IMU_NS;
        let mut m = imu(ns, [0.0; 3], [0.0, 0.0, 9.81]);
        let mut g = array(vec![0.0, 0.5, 0.0, 0.0, 1.0]);
        edit(k, &mut m, &mut g);
        bag.write(imu_ch, ns, &cdr(&m));
        bag.write(gait_ch, ns, &cdr(&g));
    }
    bag.finish()
}

#[test]
fn stamps_that_do_not_increase_name_topic_index_and_both_stamps() {
    let bytes = edited_bag(|k, m, _| {
        if k == 5 {
            m.header.stamp = super::test_bag::time(START + 2 * IMU_NS);
        }
    });
    let e = read(&bytes, &cfg()).expect_err("stamp goes back");
    let BagError::Stamp {
        topic,
        index,
        stamp,
        previous,
        ..
    } = &e
    else {
        panic!("not a stamp error: {e}");
    };
    assert_eq!((topic.as_str(), *index), ("/imu/data", 5));
    assert!((stamp - (START + 2 * IMU_NS) as f64 * 1e-9).abs() < 1e-6);
    assert!((previous - (START + 4 * IMU_NS) as f64 * 1e-9).abs() < 1e-6);
    // An equal stamp is refused too.
    let bytes = edited_bag(|k, m, _| {
        if k == 3 {
            m.header.stamp = super::test_bag::time(START + 2 * IMU_NS);
        }
    });
    let e = read(&bytes, &cfg()).expect_err("stamp repeats");
    assert!(e.to_string().contains("message 3: header stamp"), "{e}");
}

#[test]
fn non_finite_fields_name_topic_index_and_field() {
    let bytes = edited_bag(|k, m, _| {
        if k == 7 {
            m.linear_acceleration.y = f64::NAN;
        }
    });
    let e = read(&bytes, &cfg()).expect_err("NaN");
    assert_eq!(
        e.to_string(),
        "walk.mcap: topic `/imu/data`, message 7, field `linear_acceleration.y`: NaN is not finite"
    );
    let bytes = edited_bag(|k, _, g| {
        if k == 2 {
            g.data[1] = f64::INFINITY;
        }
    });
    let e = read(&bytes, &cfg()).expect_err("inf");
    assert!(
        e.to_string()
            .contains("message 2, field `data[1] (gait.v_x)`"),
        "{e}"
    );
    // A NaN on an axis the robot does not have is not read.
    let bytes = edited_bag(|_, m, _| m.angular_velocity.z = f64::NAN);
    let e = read(&bytes, &cfg()).expect_err("NaN yaw rate");
    assert!(e.to_string().contains("angular_velocity.z"), "{e}");
    let no_yaw = Ros2BagConfig {
        imu_axes: ImuAxes {
            accel_z: true,
            gyro_yaw: false,
        },
        ..cfg()
    };
    read(&bytes, &no_yaw).expect("yaw not read");
    // A phase outside [-π, π]: likely the wrong index.
    let bytes = edited_bag(|k, _, g| {
        if k == 4 {
            g.data[0] = 4.0;
        }
    });
    let e = read(&bytes, &cfg()).expect_err("phase out of range");
    assert!(
        e.to_string()
            .contains("`data[0] (gait.phase)`: 4 is outside"),
        "{e}"
    );
}

#[test]
fn a_short_gait_array_names_its_length_and_the_index_needed() {
    let bytes = edited_bag(|k, _, g| {
        if k == 6 {
            g.data.truncate(3);
        }
    });
    let e = read(&bytes, &cfg()).expect_err("short");
    assert_eq!(
        e,
        BagError::ShortArray {
            path: PATH.into(),
            topic: "/gait/state".into(),
            index: 6,
            len: 3,
            needed: 4,
        }
    );
}

#[test]
fn a_joint_missing_from_a_joint_state_is_named() {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    let joint_ch = bag.channel("/joint_states", msgs::JOINT_STATE);
    for k in 0..5 {
        let ns = START + k * IMU_NS;
        bag.write(imu_ch, ns, &cdr(&imu(ns, [0.0; 3], [0.0; 3])));
        bag.write(gait_ch, ns, &cdr(&array(vec![0.0; 5])));
        let names: &[&str] = if k == 3 {
            &["left_knee"]
        } else {
            &["left_knee", "right_knee"]
        };
        let q = vec![0.1; names.len()];
        bag.write(joint_ch, ns, &cdr(&joints(ns, names, &q)));
    }
    let cfg = Ros2BagConfig {
        joint_names: vec!["right_knee".into(), "left_knee".into()],
        ..cfg()
    };
    let e = read(&bag.finish(), &cfg).expect_err("right_knee missing");
    assert_eq!(
        e.to_string(),
        "walk.mcap: topic `/joint_states`, message 3: no position of joint `right_knee` (the message names: left_knee)"
    );
}

#[test]
fn gaps_and_held_stretches_are_reported_and_replayed_through() {
    let mut bag = TestBag::new(None);
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    // IMU 0..1 s, a 0.2 s gap, 1.2..2 s; the gait state only from 0.5 s.
    for k in (0..=200).filter(|k| !(101..120).contains(k)) {
        let ns = START + k * IMU_NS;
        bag.write(imu_ch, ns, &cdr(&imu(ns, [0.0; 3], [0.0; 3])));
        if k >= 50 {
            bag.write(gait_ch, ns, &cdr(&array(vec![0.0, 0.5, 0.0, 0.0, 1.0])));
        }
    }
    let mut r = read(&bag.finish(), &cfg()).expect("gaps are not errors");
    let report = r.report().clone();
    assert!(report.has_findings());
    assert_eq!(report.streams[0].gaps.len(), 1);
    let gap = &report.streams[0].gaps[0];
    assert_eq!(gap.index, 101);
    assert!(
        (gap.from - 1.0).abs() < 1e-9 && (gap.to - 1.2).abs() < 1e-9,
        "{gap:?}"
    );
    assert_eq!(report.streams[1].imu_samples_held, 50);
    assert!(
        report.to_string().contains("gap 1.000..1.200 s"),
        "{report}"
    );
    let mut ticks = 0;
    while r.step(&MotionCommand::default()).is_ok() {
        ticks += 1;
    }
    assert_eq!(ticks, 166, "the whole 2 s at 12 ms, through the gap");
    assert_eq!(r.readings().gait.speed[0], 0.5);
}

#[test]
fn big_endian_cdr_decodes_and_other_encapsulations_are_refused() {
    let m = imu(START + 7, [0.25, 0.5, 1.0], [1.0, 2.0, 3.0]);
    let le: Imu = msgs::decode(&cdr(&m)).expect("little-endian");
    let be: Imu = msgs::decode(&cdr_be(&m)).expect("big-endian");
    assert_eq!(le, m);
    assert_eq!(be, m);
    let mut xcdr2 = cdr(&m);
    xcdr2[1] = 7;
    let e = msgs::decode::<Imu>(&xcdr2).expect_err("XCDR2");
    assert!(e.contains("0007"), "{e}");
    let e = msgs::decode::<Imu>(&[0, 1]).expect_err("short");
    assert!(e.contains("4-byte"), "{e}");
    let e = msgs::decode::<Imu>(&cdr(&array(vec![1.0]))).expect_err("not an Imu");
    assert!(!e.is_empty());
    // Stamps convert to ns across the second boundary.
    assert_eq!(
        super::test_bag::time(START + SEC - 1).nanos(),
        START + SEC - 1
    );
}

/// `tests/fixtures/ros2_bag/jupp_walk.mcap` was written by the independent Python
/// writer (`write_bag.py`, the `mcap` and `mcap-ros2-support` packages) from
/// `jupp_walk.csv`, the raw readings of 3 s of a simulated Jupp run; replaying it
/// gives those readings back at every control tick.
#[test]
fn a_bag_from_the_python_writer_replays_the_recorded_readings() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/ros2_bag");
    let cfg = Ros2BagConfig {
        path: "jupp_walk.mcap".into(),
        imu_axes: ImuAxes {
            accel_z: false,
            gyro_yaw: false,
        },
        ..Ros2BagConfig::default()
    };
    let mut r = Ros2BagRobot::open(&dir.join("jupp_walk.mcap"), &cfg, 0.012).expect("fixture");
    let mut csv = ::csv::Reader::from_path(dir.join("jupp_walk.csv")).expect("fixture CSV");
    let rows: Vec<Vec<f64>> = csv
        .records()
        .map(|rec| {
            rec.expect("row")
                .iter()
                .map(|c| c.parse::<f64>().expect("number"))
                .collect()
        })
        .collect();
    assert_eq!(r.log().samples.len(), rows.len());
    assert!(!r.report().has_findings(), "{}", r.report());
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            r.step(&MotionCommand::default()).expect("tick");
        }
        // t, accel_x, accel_y, gyro_roll, gyro_pitch, phase, v_x, v_y, v_theta, walking
        let x = r.readings();
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 1e-11, "tick {k}, {what}: {a} vs {b}");
        };
        close(x.t, row[0], "t");
        close(x.imu.accel_x, row[1], "accel_x");
        close(x.imu.accel_y, row[2], "accel_y");
        close(x.imu.gyro_roll, row[3], "gyro_roll");
        close(x.imu.gyro_pitch, row[4], "gyro_pitch");
        close(wrap_angle(x.gait.phase - row[5]), 0.0, "phase");
        close(x.gait.speed[0], row[6], "v_x");
        close(x.gait.speed[1], row[7], "v_y");
        close(x.gait.speed[2], row[8], "v_theta");
        assert_eq!(x.gait.walking, row[9] != 0.0, "tick {k}");
        assert_eq!((x.imu.accel_z, x.imu.gyro_yaw), (None, None));
    }
    assert!(
        r.step(&MotionCommand::default()).is_err(),
        "the bag ends with the CSV"
    );
}

/// A bag of Jupp's joint states (every joint of its description, by URDF name) beside
/// the IMU and gait state, in a temporary directory; and Jupp's joint names.
fn jupp_bag_dir() -> (tempfile::TempDir, Vec<String>, BuildContext<'static>) {
    let ctx = BuildContext {
        seed: 1,
        control_dt: 0.012,
        physics_dt: 0.001,
        base_dir: Path::new("."),
    };
    let jupp = crate::jupp_plugin::JuppConfig::default()
        .build_robot(&ctx)
        .expect("jupp");
    let names = jupp.info().joint_names.clone();
    let mut bag = TestBag::new(Some(Compression::Zstd));
    let imu_ch = bag.channel("/imu/data", msgs::IMU);
    let gait_ch = bag.channel("/gait/state", msgs::FLOAT64_MULTI_ARRAY);
    let joint_ch = bag.channel("/joint_states", msgs::JOINT_STATE);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    for k in 0..30 {
        let ns = START + k * IMU_NS;
        let t = secs(ns);
        bag.write(imu_ch, ns, &cdr(&imu(ns, gyro(t), accel(t))));
        bag.write(
            gait_ch,
            ns,
            &cdr(&array(vec![phase(t), 0.0, 0.0, 0.0, 1.0])),
        );
        bag.write(
            joint_ch,
            ns,
            &cdr(&joints(ns, &refs, &vec![0.0; names.len()])),
        );
    }
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join(PATH), bag.finish()).expect("write");
    (dir, names, ctx)
}

#[test]
fn a_body_gives_the_replay_its_joints_and_kinematics() {
    let (dir, names, ctx) = jupp_bag_dir();
    let ctx = BuildContext {
        base_dir: dir.path(),
        ..ctx
    };
    let with_body = Ros2BagConfig {
        body: Some(BagBody::default()),
        ..cfg()
    };
    let robot = Ros2BagFactory::build(with_body.clone(), &ctx).expect("builds");
    let info = robot.info();
    assert_eq!(info.joint_names, names, "the body's joints, read by name");
    let kin = info.kinematics.as_ref().expect("the body's kinematics");
    let q = &robot.readings().joint_positions;
    assert_eq!(q.len(), names.len());
    let com = kin.com_in_trunk(q);
    assert!(com.iter().all(|c| c.is_finite()), "{com:?}");
    assert!(info.sole.is_some() && info.com_height > 0.0);

    // Without a body: no kinematics.
    let robot = Ros2BagFactory::build(cfg(), &ctx).expect("builds");
    assert!(robot.info().kinematics.is_none());

    // Joint names other than the body's are refused, naming the first difference.
    let mut reversed = names.clone();
    reversed.reverse();
    let bad = Ros2BagConfig {
        joint_names: reversed.clone(),
        ..with_body
    };
    let e = Ros2BagFactory::build(bad, &ctx).err().expect("other order");
    let text = e.to_string();
    assert!(
        text.contains("joint_names[0]") && text.contains(&reversed[0]),
        "{text}"
    );
}

#[test]
fn a_tilted_mount_needs_every_axis_and_an_unknown_body_is_named() {
    let tilted = Ros2BagConfig {
        imu_mount_rpy: [0.1, 0.0, 0.0],
        imu_axes: ImuAxes {
            accel_z: false,
            gyro_yaw: true,
        },
        ..cfg()
    };
    let e = tilted.validate().expect_err("tilted without accel z");
    assert_eq!(e.field, "imu_mount_rpy");
    let turned = Ros2BagConfig {
        imu_mount_rpy: [0.0, 0.0, 1.0],
        ..tilted
    };
    turned.validate().expect("a turn about z needs no z axis");
    let unknown = Ros2BagConfig {
        body: Some(BagBody {
            robot: "nao".into(),
            ..BagBody::default()
        }),
        ..cfg()
    };
    let e = unknown.validate().expect_err("no such robot");
    assert_eq!(e.field, "body.robot");
}

#[test]
fn the_imus_own_orientation_is_the_reference_attitude() {
    // The IMU (mounted as the trunk) turned by 0.1 rad about its x axis; its roll
    // and pitch are those of ground_truth::attitude, as for a simulated trunk.
    let lean = nalgebra::UnitQuaternion::from_euler_angles(0.1, 0.0, 0.0);
    let bytes = edited_bag(|_, m, _| {
        m.orientation = msgs::Quaternion {
            x: lean.i,
            y: lean.j,
            z: lean.k,
            w: lean.w,
        };
        m.orientation_covariance[0] = 0.01;
    });
    let r = read(&bytes, &cfg()).expect("reads");
    let (roll, pitch, _) = crate::ground_truth::attitude(&lean);
    let truth = r.ground_truth();
    assert!(
        (truth.roll - roll).abs() < 1e-12 && roll.abs() > 0.09,
        "{}",
        truth.roll
    );
    assert!((truth.pitch - pitch).abs() < 1e-12);

    // Not read when switched off, nor where the message says it has none.
    let off = Ros2BagConfig {
        imu_orientation: false,
        ..cfg()
    };
    assert!(
        read(&bytes, &off)
            .expect("reads")
            .ground_truth()
            .roll
            .is_nan()
    );
    let none = edited_bag(|_, _, _| {});
    assert!(
        read(&none, &cfg())
            .expect("reads")
            .ground_truth()
            .roll
            .is_nan()
    );

    // A NaN in an orientation the message claims to have is named.
    let bad = edited_bag(|k, m, _| {
        m.orientation_covariance[0] = 0.01;
        if k == 4 {
            m.orientation.z = f64::NAN;
        }
    });
    let e = read(&bad, &cfg()).expect_err("NaN orientation");
    assert!(
        e.to_string().contains("message 4") && e.to_string().contains("orientation.z"),
        "{e}"
    );
}
