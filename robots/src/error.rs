//! Errors of the robot crate: every variant names the file (and field) at fault.

use std::path::PathBuf;

use thiserror::Error;

/// Errors raised while loading a robot description or building a simulated robot.
#[derive(Debug, Error)]
pub enum RobotBuildError {
    /// A description file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A RON description file is malformed.
    #[error("{file}:{line}:{col}: {message}")]
    Parse {
        /// File name (or `<embedded jupp.ron>`).
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong.
        message: String,
    },
    /// A field of a description has an unusable value.
    #[error("{file}: field `{field}`: {message}")]
    Field {
        /// File name.
        file: String,
        /// Field path, e.g. `joints[3].name`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The URDF could not be parsed or does not have the expected structure.
    #[error("{file}: {message}")]
    Urdf {
        /// File name.
        file: String,
        /// What is wrong.
        message: String,
    },
}

impl RobotBuildError {
    /// A field error.
    pub fn field(file: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Field {
            file: file.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }
}
