//! Errors of the robot crate: every variant names the file (and field) at fault.

use std::path::PathBuf;

use thiserror::Error;
use upright_core::FieldError;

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
    /// A field of a description file has a value outside its range or rule, as its
    /// struct's `Validate::validate` found it: names the file, the field path, the
    /// value and the valid range, e.g.
    /// ``jupp.ron: field `gait.stop.max_step_y` = 0.05: must be ≥ stop.min_foot_gap (0.07)``.
    #[error("{file}: {error}")]
    FieldValue {
        /// File name.
        file: String,
        /// The field, its value and what is expected.
        error: FieldError,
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

    /// A field error of the description file `file`
    /// ([`RobotBuildError::FieldValue`]).
    pub fn from_field(file: &str, error: FieldError) -> Self {
        Self::FieldValue {
            file: file.to_string(),
            error,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_error_names_the_file_field_value_and_reason() {
        let e = RobotBuildError::from_field(
            "my.ron",
            FieldError::new(
                "stop.max_step_y",
                0.05,
                "must be ≥ stop.min_foot_gap (0.07)",
            )
            .within("gait"),
        );
        assert_eq!(
            e.to_string(),
            "my.ron: field `gait.stop.max_step_y` = 0.05: must be ≥ stop.min_foot_gap (0.07)"
        );
    }
}
