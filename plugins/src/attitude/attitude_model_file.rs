//! The attitude model file: a versioned, documented RON format.
//!
//! ```text
//! // comments are allowed anywhere
//! (
//!     format: "upright-attitude-model",   // identifies the kind of file
//!     format_version: 1,                  // refused if not this build's version
//!     model_key: "jupp-v2",               // RobotInfo::model_key it was learned on
//!     sensors: ["roll", "roll_rate", "pitch", "pitch_rate"],  // informative
//!     grid: (v_x: [-0.3, 0.0, 0.25, 0.5], v_y: [...], v_theta: [...]),
//!     orders: (roll: (mean: 4, std: 6), roll_rate: (...), pitch: (...), pitch_rate: (...)),
//!     learning: (seed: Some(1), ticks: 50000, duration_s: 600.0, periods_seen: ...,
//!                periods_used: ..., bins: 64, symmetry_elimination: true,
//!                symmetry_gamma: 0.25, mirrored_periods: ...,
//!                // only if used: steady_periods: 12, steady_tolerance: 0.01,
//!                // unsteady_periods: ..., cases_aligned: true, realigned_models: ...,
//!                // case_compare: TiltShapes,
//!                min_weight: 10.0, note: ""),
//!     models: [   // one per support speed, v_θ fastest: index (i_x·n_y + i_y)·n_θ + i_θ
//!         (
//!             speed: (-0.3, -0.25, -1.0),     // [v_x, v_y, v_θ], normalised
//!             weight: 41.7, periods: 63,      // Σp and count of the periods learned from
//!             status: Learned,                // or Sparse, or Filled(from: 12)
//!             sensors: (
//!                 roll: (mean: [a0, a1, b1, …], std: [a0, a1, b1, …]),
//!                 roll_rate: (...), pitch: (...), pitch_rate: (...),
//!             ),
//!         ),
//!     ],
//! )
//! ```
//!
//! Coefficients are those of [`crate::fourier_series`]: `f(Θ) = a0 + Σ a_k cos kΘ +
//! b_k sin kΘ`, Θ the gait phase in rad; tilts in rad, rates in rad/s. Floats are
//! written in Rust's shortest round-trip form, so a saved model loads bit for bit.
//!
//! Version history: 1 — first version; `learning` may also carry `steady_periods`,
//! `steady_tolerance`, `unsteady_periods`, `cases_aligned`, `realigned_models` and
//! `case_compare` (written only when not 0, false or `Everything`; absent, as in older
//! files, they mean every clean period learned, no case alignment, and the paper's
//! case decision, which the detector then also uses).

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use upright_core::config::ron_options;

use crate::attitude_error::AttitudeError;
use crate::attitude_model::{
    AttitudeModel, LearningMetadata, PerSensor, SENSOR_NAMES, SeriesOrders, SupportModel,
};
use crate::speed_grid::SpeedGrid;

/// The `format` tag of an attitude model file.
pub const FORMAT: &str = "upright-attitude-model";

/// The format version this build writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// The attitude model shipped with the project for a robot, as RON text, if any.
///
/// Jupp's (`"jupp-v2"`) is `robots/data/jupp_attitude_model.ron`, exactly what
/// `upright learn` writes with the built-in learning scenario
/// (`scenarios/learn_jupp.ron`, seed 1), the OP3's (`"op3-v2"`)
/// `robots/data/op3_attitude_model.ron` from `scenarios/learn_op3.ron`;
/// `tests/shipped_model.rs` checks both. To
/// ship a model for another robot, add a line for its `model_key`.
/// The `attitude` indicator uses it when its config names no model file.
pub fn default_model_text(model_key: &str) -> Option<&'static str> {
    match model_key {
        "jupp-v2" => Some(include_str!("../../../robots/data/jupp_attitude_model.ron")),
        "op3-v2" => Some(include_str!("../../../robots/data/op3_attitude_model.ron")),
        _ => None,
    }
}

/// The shipped default model for `model_key`, parsed and checked.
///
/// # Errors
/// [`AttitudeError::NoDefaultModel`] if none ships; a parse or consistency error if
/// the shipped text is broken.
pub fn default_model(model_key: &str) -> Result<AttitudeModel, AttitudeError> {
    let text = default_model_text(model_key).ok_or_else(|| AttitudeError::NoDefaultModel {
        model_key: model_key.to_string(),
    })?;
    AttitudeModel::from_ron_str(
        text,
        Path::new(&format!("<default model for {model_key}>")),
        Some(model_key),
    )
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    format: String,
    format_version: u32,
    model_key: String,
    sensors: Vec<String>,
    grid: SpeedGrid,
    orders: PerSensor<SeriesOrders>,
    learning: LearningMetadata,
    models: Vec<SupportModel>,
}

/// The fields checked before the rest is parsed (other fields ignored).
#[derive(Deserialize)]
struct Header {
    format: String,
    format_version: u32,
    model_key: String,
}

fn parse_error(path: &Path, e: ron::error::SpannedError) -> AttitudeError {
    AttitudeError::Parse {
        path: path.to_path_buf(),
        line: e.span.start.line,
        col: e.span.start.col,
        message: e.code.to_string(),
    }
}

impl AttitudeModel {
    /// The model as the text of a model file (with a header comment).
    ///
    /// # Errors
    /// [`AttitudeError::Serialize`] (not expected for a checked model).
    pub fn to_ron_string(&self) -> Result<String, AttitudeError> {
        let file = ModelFile {
            format: FORMAT.to_string(),
            format_version: FORMAT_VERSION,
            model_key: self.model_key.clone(),
            sensors: SENSOR_NAMES.iter().map(|s| s.to_string()).collect(),
            grid: self.grid.clone(),
            orders: self.orders.clone(),
            learning: self.learning.clone(),
            models: self.models.clone(),
        };
        let pretty = ron::ser::PrettyConfig::new()
            .struct_names(false)
            .depth_limit(5);
        let body = ron::ser::to_string_pretty(&file, pretty)
            .map_err(|e| AttitudeError::Serialize(e.to_string()))?;
        Ok(format!(
            "// upright attitude model (format {FORMAT} version {FORMAT_VERSION}).\n\
             // Per support speed and sensor: Fourier coefficients [a0, a1, b1, a2, b2, ...]\n\
             // over the gait phase (rad) of the mean and std; tilts in rad, rates in rad/s.\n\
             // Speeds [v_x forward, v_y left, v_theta turning left], normalised.\n\
             // See plugins/src/attitude/attitude_model_file.rs for the format.\n{body}\n"
        ))
    }

    /// Parses and checks model-file text. `path` is only used in messages. If
    /// `expected_model_key` is given, a model for another robot is refused.
    ///
    /// # Errors
    /// [`AttitudeError::Parse`] with line and column for malformed text,
    /// [`AttitudeError::Format`], [`AttitudeError::FormatVersion`],
    /// [`AttitudeError::ModelKey`] naming both sides, [`AttitudeError::Invalid`] for
    /// inconsistent content.
    pub fn from_ron_str(
        text: &str,
        path: &Path,
        expected_model_key: Option<&str>,
    ) -> Result<Self, AttitudeError> {
        let opts = ron_options();
        let header: Header = opts.from_str(text).map_err(|e| parse_error(path, e))?;
        if header.format != FORMAT {
            return Err(AttitudeError::Format {
                path: path.to_path_buf(),
                found: header.format,
                expected: FORMAT,
            });
        }
        if header.format_version != FORMAT_VERSION {
            return Err(AttitudeError::FormatVersion {
                path: path.to_path_buf(),
                found: header.format_version,
                expected: FORMAT_VERSION,
            });
        }
        if let Some(want) = expected_model_key
            && header.model_key != want
        {
            return Err(AttitudeError::ModelKey {
                path: path.to_path_buf(),
                found: header.model_key,
                expected: want.to_string(),
            });
        }
        let file: ModelFile = opts.from_str(text).map_err(|e| parse_error(path, e))?;
        let model = AttitudeModel {
            model_key: file.model_key,
            grid: file.grid,
            orders: file.orders,
            learning: file.learning,
            models: file.models,
        };
        model.check().map_err(|reason| AttitudeError::Invalid {
            path: path.to_path_buf(),
            reason,
        })?;
        Ok(model)
    }

    /// Loads a model file and checks that it was learned for `expected_model_key`.
    ///
    /// # Errors
    /// [`AttitudeError::Io`] if the file cannot be read, else those of
    /// [`AttitudeModel::from_ron_str`].
    pub fn load(path: &Path, expected_model_key: &str) -> Result<Self, AttitudeError> {
        let text = read(path)?;
        Self::from_ron_str(&text, path, Some(expected_model_key))
    }

    /// Loads a model file of any robot (for inspection and plotting).
    ///
    /// # Errors
    /// As [`AttitudeModel::load`], without the model-key check.
    pub fn load_any(path: &Path) -> Result<Self, AttitudeError> {
        let text = read(path)?;
        Self::from_ron_str(&text, path, None)
    }

    /// Writes the model atomically: to a temporary file in the same directory, synced,
    /// then renamed over `path`. A reader never sees a half-written file.
    ///
    /// # Errors
    /// [`AttitudeError::Invalid`] if the model is inconsistent, [`AttitudeError::Io`]
    /// naming the path.
    pub fn save_atomic(&self, path: &Path) -> Result<(), AttitudeError> {
        self.check().map_err(|reason| AttitudeError::Invalid {
            path: path.to_path_buf(),
            reason,
        })?;
        let text = self.to_ron_string()?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let io = |source| AttitudeError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".attitude-model-").suffix(".tmp");
        // The mode of an ordinary new file (0666 less the umask), not tempfile's 0600.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut tmp = builder.tempfile_in(&dir).map_err(io)?;
        tmp.write_all(text.as_bytes()).map_err(io)?;
        tmp.as_file().sync_all().map_err(io)?;
        tmp.persist(path).map_err(|e| io(e.error))?;
        Ok(())
    }
}

fn read(path: &Path) -> Result<String, AttitudeError> {
    std::fs::read_to_string(path).map_err(|source| AttitudeError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude_model::tests::affine_model;

    #[test]
    fn save_and_load_round_trip_bit_for_bit() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("m.ron");
        let mut model = affine_model(SpeedGrid::default());
        model.learning.seed = Some(42);
        model.learning.note = "test \"quoted\"".into();
        model.models[5].status = crate::attitude_model::ModelStatus::Filled { from: 4 };
        model.models[0].sensors.roll.mean[1] = 0.1 + 0.2; // not exactly representable
        model.save_atomic(&path).expect("save");
        let back = AttitudeModel::load(&path, "test").expect("load");
        assert_eq!(back, model);
        // Overwriting works and leaves no temporary files behind.
        model.save_atomic(&path).expect("save again");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("m.ron")]);
        // The optional learning fields are left out at their defaults…
        let text = std::fs::read_to_string(&path).expect("text");
        assert!(!text.contains("steady_periods") && !text.contains("cases_aligned"));
        // …and written and read back when used.
        model.learning.steady_periods = 12;
        model.learning.steady_tolerance = 0.01;
        model.learning.unsteady_periods = 2271;
        model.learning.cases_aligned = true;
        model.learning.realigned_models = 17;
        model
            .save_atomic(&path)
            .expect("save with the optional fields");
        let text = std::fs::read_to_string(&path).expect("text");
        assert!(text.contains("steady_periods: 12") && text.contains("cases_aligned: true"));
        let back = AttitudeModel::load(&path, "test").expect("load");
        assert_eq!(back, model);
    }

    #[test]
    fn another_robot_or_version_is_refused_naming_both() {
        let model = affine_model(SpeedGrid::default());
        let text = model.to_ron_string().expect("text");
        let p = Path::new("x.ron");
        let e = AttitudeModel::from_ron_str(&text, p, Some("jupp-v2"))
            .expect_err("must fail")
            .to_string();
        assert!(
            e.contains("`test`") && e.contains("`jupp-v2`") && e.contains("x.ron"),
            "{e}"
        );
        let v2 = text.replace("format_version: 1,", "format_version: 2,");
        let e = AttitudeModel::from_ron_str(&v2, p, Some("test"))
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("version 2") && e.contains("version 1"), "{e}");
        let other = text.replace(FORMAT, "something-else");
        assert!(matches!(
            AttitudeModel::from_ron_str(&other, p, None),
            Err(AttitudeError::Format { .. })
        ));
    }

    #[test]
    fn truncated_or_corrupted_files_give_positions_not_panics() {
        let model = affine_model(SpeedGrid::default());
        let text = model.to_ron_string().expect("text");
        let p = Path::new("m.ron");
        for cut in [10, 200, text.len() / 2, text.len() - 3] {
            let e = match AttitudeModel::from_ron_str(&text[..cut], p, Some("test")) {
                Err(e) => e,
                Ok(_) => panic!(
                    "cut {cut} of {} parsed; tail {:?}",
                    text.len(),
                    &text[cut.saturating_sub(60)..cut]
                ),
            };
            match e {
                AttitudeError::Parse { line, col, .. } => assert!(line >= 1 && col >= 1),
                other => panic!(
                    "cut {cut} of {}: expected a parse error, got {other}; tail {:?}",
                    text.len(),
                    &text[cut.saturating_sub(40)..cut]
                ),
            }
            assert!(
                e_string(&text[..cut]).starts_with("m.ron:"),
                "{}",
                e_string(&text[..cut])
            );
        }
        // A coefficient replaced by garbage: the error points at its line.
        let line_no = text
            .lines()
            .position(|l| l.contains("mean: ["))
            .expect("a mean")
            + 1;
        let bad: String = text
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i + 1 == line_no {
                    l.replacen("mean: [", "mean: [x", 1)
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        match AttitudeModel::from_ron_str(&bad, p, Some("test")) {
            Err(AttitudeError::Parse { line, .. }) => assert_eq!(line, line_no),
            Err(other) => panic!("expected a parse error, got {other}"),
            Ok(_) => panic!("garbage parsed"),
        }
        // Wrong coefficient count: a consistency error naming the model.
        let mut m2 = model.clone();
        m2.models[2].sensors.pitch_rate.mean.push(0.0);
        let t2 = m2.to_ron_string().expect("text");
        let e = AttitudeModel::from_ron_str(&t2, p, Some("test"))
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("models[2].sensors.pitch_rate.mean"), "{e}");
        // Missing file.
        let e =
            AttitudeModel::load(Path::new("/nonexistent/m.ron"), "test").expect_err("must fail");
        assert!(e.to_string().contains("/nonexistent/m.ron"), "{e}");
    }

    fn e_string(text: &str) -> String {
        AttitudeModel::from_ron_str(text, Path::new("m.ron"), Some("test"))
            .expect_err("must fail")
            .to_string()
    }

    #[test]
    fn the_jupp_model_ships_and_other_robots_have_none() {
        let m = default_model("jupp-v2").expect("the shipped Jupp model loads");
        assert_eq!(m.grid.len(), 60);
        assert!(default_model_text("synthetic-v1").is_none());
        let e = default_model("synthetic-v1")
            .expect_err("must fail")
            .to_string();
        assert!(
            e.contains("synthetic-v1") && e.contains("upright learn"),
            "{e}"
        );
    }
}
