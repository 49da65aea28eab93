//! `run.mcap`: a run as an MCAP file that opens in Foxglove and Lichtblick
//! (docs/mcap_output.md): every recorded signal, and for a simulated robot the 3D
//! scene — its links' poses and shapes, the pushes, the support polygon, the
//! capture point and the ZMP.
//!
//! Channels, every one JSON-encoded (`json`) with a `jsonschema` schema:
//!
//! | topic | schema | what |
//! | --- | --- | --- |
//! | `/signals` | `upright.Signals` | every column of signals.csv, one message per tick ([`signals`]) |
//! | `/tf` | `foxglove.FrameTransforms` | every link's world pose, one message per tick ([`transforms`]) |
//! | `/scene/robot` | `foxglove.SceneUpdate` | the links' collision shapes, once ([`robot_shapes`]) |
//! | `/scene` | `foxglove.SceneUpdate` | support polygon, capture point, ZMP, pushes, per tick ([`overlays`]) |
//!
//! `/tf` and `/scene/robot` only for a robot with links to draw, `/scene` only when
//! the run recorded its scene ([`upright_core::Run::record_scene`]); a replayed log
//! has `/signals` alone. Time: every message's log and publish time, and every
//! Foxglove timestamp in it, is its tick's time since the run's start
//! (`round(t · 10⁹)` ns, [`json::nanos`]; tools that show dates show 1970-01-01).
//! Within a tick the messages follow each other in the table's order, ticks in
//! time order; a metadata record `upright` holds the scenario's name and seed and
//! upright's version. No wall-clock time is written: the same run gives the same
//! bytes.

pub mod file;
pub mod json;
pub mod overlays;
pub mod robot_shapes;
pub mod schemas;
pub mod signals;
pub mod transforms;

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

use upright_core::{SceneSeries, TimeSeries};

use crate::error::AppError;
use schemas::{ENCODING, MESSAGE_ENCODING};

/// What `run.mcap` is written from.
#[derive(Clone, Copy, Debug)]
pub struct McapRun<'a> {
    /// The scenario's name (metadata).
    pub scenario: &'a str,
    /// The run's seed (metadata).
    pub seed: u64,
    /// Every signal per tick (signals.csv).
    pub series: &'a TimeSeries,
    /// The recorded scene, if the run recorded one: its ticks are the series' rows.
    pub scene: Option<&'a SceneSeries>,
}

/// The channels of one file (`None`: not in this file).
struct Channels {
    signals: u16,
    tf: Option<u16>,
    robot: Option<u16>,
    scene: Option<u16>,
}

/// The writer and each channel's last sequence number.
struct Out<W: Write + Seek> {
    mcap: mcap::Writer<W>,
    sequence: BTreeMap<u16, u32>,
}

/// Writes `run` as MCAP to `path`, atomically.
///
/// # Errors
/// [`AppError::Io`] naming the path.
pub fn write_run_mcap(path: &Path, run: &McapRun<'_>) -> Result<(), AppError> {
    crate::output_files::write_atomic_seekable(path, |w| {
        write_mcap(w, run)
            .map(|_| ())
            .map_err(std::io::Error::other)
    })
}

/// Writes `run` as MCAP into `w` and returns it.
///
/// # Errors
/// The MCAP writer's (I/O errors of `w` among them).
pub fn write_mcap<W: Write + Seek>(w: W, run: &McapRun<'_>) -> mcap::McapResult<W> {
    let mut mcap = file::writer(w)?;
    mcap.write_metadata(&mcap::records::Metadata {
        name: "upright".into(),
        metadata: BTreeMap::from([
            ("scenario".to_string(), run.scenario.to_string()),
            ("seed".to_string(), run.seed.to_string()),
            ("upright".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            (
                "time".to_string(),
                "log time = tick time since the run's start, ns".to_string(),
            ),
        ]),
    })?;
    let series = run.series;
    let paths = signals::SignalPaths::new(&series.columns);
    let ch = add_channels(&mut mcap, run, &paths)?;
    let mut out = Out {
        mcap,
        sequence: BTreeMap::new(),
    };
    let truth = overlays::TruthColumns::new(series);
    let w = series.columns.len().max(1);
    for (i, row) in series.values.chunks(w).enumerate() {
        let t = row.first().copied().unwrap_or(0.0);
        let ns = json::nanos(t);
        out.put(Some(ch.signals), ns, &paths.message(row))?;
        let Some(scene) = run.scene.filter(|s| i < s.ticks()) else {
            continue;
        };
        if i == 0
            && let Some(m) = robot_shapes::message(scene, ns)
        {
            out.put(ch.robot, ns, &m)?;
        }
        out.put(ch.tf, ns, &transforms::message(scene, i, ns))?;
        let m = overlays::message(scene, &truth, i, t, ns, row);
        out.put(ch.scene, ns, &m)?;
    }
    out.mcap.finish()?;
    Ok(out.mcap.into_inner())
}

fn add_channels<W: Write + Seek>(
    out: &mut mcap::Writer<W>,
    run: &McapRun<'_>,
    paths: &signals::SignalPaths,
) -> mcap::McapResult<Channels> {
    let none = BTreeMap::new();
    let schema = paths.schema(&run.series.columns).to_string();
    let id = out.add_schema(signals::SCHEMA_NAME, ENCODING, schema.as_bytes())?;
    let signals = out.add_channel(id, "/signals", MESSAGE_ENCODING, &none)?;
    let (mut tf, mut robot, mut scene) = (None, None, None);
    if let Some(s) = run.scene {
        if !s.links.is_empty() {
            let id = out.add_schema(
                schemas::FRAME_TRANSFORMS_NAME,
                ENCODING,
                schemas::FRAME_TRANSFORMS.as_bytes(),
            )?;
            tf = Some(out.add_channel(id, "/tf", MESSAGE_ENCODING, &none)?);
        }
        let id = out.add_schema(
            schemas::SCENE_UPDATE_NAME,
            ENCODING,
            schemas::SCENE_UPDATE.as_bytes(),
        )?;
        if !s.links.is_empty() {
            robot = Some(out.add_channel(id, "/scene/robot", MESSAGE_ENCODING, &none)?);
        }
        scene = Some(out.add_channel(id, "/scene", MESSAGE_ENCODING, &none)?);
    }
    Ok(Channels {
        signals,
        tf,
        robot,
        scene,
    })
}

impl<W: Write + Seek> Out<W> {
    /// Writes `message` on `channel` (if the file has it) at `ns`.
    fn put(
        &mut self,
        channel: Option<u16>,
        ns: u64,
        message: &serde_json::Value,
    ) -> mcap::McapResult<()> {
        let Some(channel_id) = channel else {
            return Ok(());
        };
        let seq = self.sequence.entry(channel_id).or_insert(0);
        *seq += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: *seq,
            log_time: ns,
            publish_time: ns,
        };
        self.mcap
            .write_to_known_channel(&header, message.to_string().as_bytes())
    }
}

#[cfg(test)]
mod tests;
