//! Errors of the attitude model: its grid, its learner and its file.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong building, learning, saving or loading an attitude
/// model. Messages name the file, the place and both sides of a mismatch.
#[derive(Debug, Error)]
pub enum AttitudeError {
    /// A support-speed axis is not usable.
    #[error("support grid axis `{axis}` {reason}")]
    Grid {
        /// `v_x`, `v_y` or `v_theta`.
        axis: String,
        /// What is wrong.
        reason: String,
    },
    /// The model file cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The model file is not valid RON for the format (truncated, corrupted, a field
    /// missing or unknown).
    #[error("{}:{line}:{col}: {message}", path.display())]
    Parse {
        /// The file (`<string>` for text not read from a file).
        path: PathBuf,
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based.
        col: usize,
        /// RON's message.
        message: String,
    },
    /// The file is of another kind.
    #[error("{}: not an attitude model file: format is `{found}`, expected `{expected}`", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// The `format` tag found.
        found: String,
        /// The tag this build reads.
        expected: &'static str,
    },
    /// The file uses another version of the format.
    #[error(
        "{}: attitude model format version {found} is not supported; this build reads version {expected} (re-learn the model with this build)",
        path.display()
    )]
    FormatVersion {
        /// The file.
        path: PathBuf,
        /// Version found in the file.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// The model was learned on another robot (body or gait).
    #[error(
        "{}: attitude model was learned for robot model_key `{found}`, but this robot's model_key is `{expected}`",
        path.display()
    )]
    ModelKey {
        /// The file.
        path: PathBuf,
        /// `model_key` stored in the file.
        found: String,
        /// The robot's `model_key`.
        expected: String,
    },
    /// The file parses but its content is inconsistent (wrong coefficient count,
    /// non-finite value, model count not matching the grid).
    #[error("{}: invalid attitude model: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is inconsistent, naming the model and sensor.
        reason: String,
    },
    /// Learning finished without a single usable gait period.
    #[error(
        "no usable gait period was observed ({periods_seen} periods seen, {ticks} ticks): cannot build an attitude model"
    )]
    NoData {
        /// Gait periods that ended during learning.
        periods_seen: u64,
        /// Samples observed.
        ticks: u64,
    },
    /// No model file was configured and none ships for this robot.
    #[error(
        "no attitude model file configured and no default model ships for robot model_key `{model_key}`; learn one with `upright learn` and set the indicator's `model` to its path"
    )]
    NoDefaultModel {
        /// The robot's model key.
        model_key: String,
    },
    /// The model could not be turned into text.
    #[error("cannot write attitude model: {0}")]
    Serialize(String),
}
