//! `run.mcap` read back with the `mcap` crate's reader: channels, schemas, message
//! counts and order, values bit for bit, and the same bytes from the same run. The
//! independent reader (Python) is `tests/mcap_output.rs`.

use std::collections::BTreeMap;
use std::io::Cursor;

use serde_json::Value;
use upright_core::{Run, Scenario, SceneSeries, TimeSeries};

use super::*;

/// Jupp walking and pushed once, 1.2 s (100 ticks), signals and scene recorded.
fn pushed_run() -> (TimeSeries, SceneSeries) {
    let text = r#"Scenario(
        name: "mcap_unit",
        robot: (type: "jupp"),
        sensors: [(id: "fusion", type: "attitude_fusion")],
        indicators: [(id: "attitude", type: "attitude"), (id: "cp", type: "capture_point")],
        command: [(t: 0.0, target: (0.5, 0.0, 0.0))],
        disturbances: [Push(at: 0.6, point: "trunk_left", impulse: 0.2)],
        duration: 1.2,
        seed: 5,
    )"#;
    let s = Scenario::from_str_at(text, Path::new("mcap_unit.ron")).expect("scenario");
    let mut run = Run::from_scenario(&s, crate::registry().expect("registry")).expect("run");
    run.record(128);
    run.record_scene(128);
    while run.step() {}
    (
        run.take_series().expect("series"),
        run.take_scene().expect("scene"),
    )
}

fn write(series: &TimeSeries, scene: Option<&SceneSeries>) -> Vec<u8> {
    let run = McapRun {
        scenario: "mcap_unit",
        seed: 5,
        series,
        scene,
    };
    write_mcap(Cursor::new(Vec::new()), &run)
        .expect("write")
        .into_inner()
}

/// Every message as (topic, log time, JSON), in file order.
fn read(bytes: &[u8]) -> Vec<(String, u64, Value)> {
    mcap::MessageStream::new(bytes)
        .expect("stream")
        .map(|m| {
            let m = m.expect("message");
            assert_eq!(m.channel.message_encoding, "json");
            let schema = m.channel.schema.as_ref().expect("schema");
            assert_eq!(schema.encoding, "jsonschema");
            let _: Value = serde_json::from_slice(&schema.data).expect("schema is JSON");
            let v: Value = serde_json::from_slice(&m.data).expect("message is JSON");
            (m.channel.topic.clone(), m.log_time, v)
        })
        .collect()
}

#[test]
fn every_tick_has_its_signals_transforms_and_scene_in_time_order() {
    let (series, scene) = pushed_run();
    let msgs = read(&write(&series, Some(&scene)));
    let rows = series.rows();
    assert_eq!(scene.ticks(), rows);
    let mut count: BTreeMap<&str, usize> = BTreeMap::new();
    for (topic, _, _) in &msgs {
        *count.entry(topic.as_str()).or_default() += 1;
    }
    assert_eq!(
        count,
        BTreeMap::from([
            ("/scene", rows),
            ("/scene/robot", 1),
            ("/signals", rows),
            ("/tf", rows)
        ])
    );
    assert!(
        msgs.windows(2).all(|w| w[0].1 <= w[1].1),
        "log times in order"
    );

    // /signals: every column, bit for bit (NaN as null).
    let paths = signals::SignalPaths::new(&series.columns).paths();
    let width = series.columns.len();
    let sig: Vec<&Value> = msgs
        .iter()
        .filter(|m| m.0 == "/signals")
        .map(|m| &m.2)
        .collect();
    for (i, (m, row)) in sig.iter().zip(series.values.chunks(width)).enumerate() {
        for (c, path) in &paths {
            let mut v = *m;
            for part in path.splitn(2, '.') {
                v = &v[part];
            }
            let want = row[*c];
            if want.is_finite() {
                assert_eq!(v.as_f64(), Some(want), "tick {i}, {path}");
            } else {
                assert!(v.is_null(), "tick {i}, {path}: {v}");
            }
        }
    }

    // /tf: one transform per link, at the recorded pose.
    let tf: Vec<&Value> = msgs.iter().filter(|m| m.0 == "/tf").map(|m| &m.2).collect();
    let last = tf.last().expect("tf")["transforms"]
        .as_array()
        .expect("array");
    assert_eq!(last.len(), scene.links.len());
    let trunk = scene.poses(rows - 1)[0];
    assert_eq!(last[0]["child_frame_id"], scene.links[0].name.as_str());
    assert_eq!(
        last[0]["translation"]["z"].as_f64(),
        Some(trunk.translation.z)
    );

    // /scene/robot: one entity per link, each with a shape.
    let robot = &msgs
        .iter()
        .find(|m| m.0 == "/scene/robot")
        .expect("robot")
        .2;
    let entities = robot["entities"].as_array().expect("entities");
    assert_eq!(entities.len(), scene.links.len());
    let shapes = |e: &Value| {
        ["cubes", "spheres", "cylinders", "triangles"]
            .iter()
            .map(|k| e[*k].as_array().map_or(0, Vec::len))
            .sum::<usize>()
    };
    assert!(shapes(&entities[0]) > 0, "the trunk has a shape");

    // /scene: the push's arrow from its tick for PUSH_SHOWN_S, the polygon and the
    // capture point while standing on the ground.
    let push_t = scene.pushes.first().expect("a push").t;
    let with = |id: &str| {
        msgs.iter()
            .filter(|m| m.0 == "/scene")
            .filter(|m| {
                m.2["entities"]
                    .as_array()
                    .is_some_and(|es| es.iter().any(|e| e["id"] == id))
            })
            .count()
    };
    let shown = (overlays::PUSH_SHOWN_S / 0.012).round() as usize;
    assert!(
        with("push/0").abs_diff(shown) <= 1,
        "{} ticks",
        with("push/0")
    );
    assert!(with("support_polygon") > rows / 2);
    // Every tick but perhaps the first (whose CoM velocity is not known yet).
    assert!(
        with("capture_point") >= rows - 1,
        "{}",
        with("capture_point")
    );
    let first_push = msgs
        .iter()
        .find(|m| m.0 == "/scene" && m.2["entities"].to_string().contains("push/0"))
        .expect("arrow");
    assert_eq!(first_push.1, json::nanos(push_t));
}

#[test]
fn the_same_run_gives_the_same_bytes_and_signals_alone_without_a_scene() {
    let (series, scene) = pushed_run();
    let a = write(&series, Some(&scene));
    assert_eq!(a, write(&series, Some(&scene)));
    let (series2, scene2) = pushed_run();
    assert_eq!(
        a,
        write(&series2, Some(&scene2)),
        "a rerun gives the same file"
    );

    let alone = read(&write(&series, None));
    assert_eq!(alone.len(), series.rows());
    assert!(alone.iter().all(|m| m.0 == "/signals"));
}

#[test]
fn the_metadata_names_the_run() {
    let (series, _) = pushed_run();
    let bytes = write(&series, None);
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("has one");
    let idx = summary.metadata_indexes.first().expect("metadata");
    let meta = mcap::read::metadata(&bytes, idx).expect("metadata");
    assert_eq!(meta.name, "upright");
    assert_eq!(meta.metadata["scenario"], "mcap_unit");
    assert_eq!(meta.metadata["seed"], "5");
}
