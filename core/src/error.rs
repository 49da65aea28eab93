//! Error types of upright-core. Every variant says what went wrong and where.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

/// A place in a source file: 1-based line and column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Location {
    /// Line, starting at 1.
    pub line: usize,
    /// Column, starting at 1.
    pub col: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// A field of a configuration whose value is not acceptable.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("field `{field}` = {value}: {reason}")]
pub struct FieldError {
    /// Field path inside the config, e.g. `sigmoid.b`.
    pub field: String,
    /// The offending value as written.
    pub value: String,
    /// What is expected instead.
    pub reason: String,
}

impl FieldError {
    /// Builds a field error; `value` is formatted with `Debug`.
    pub fn new(
        field: impl Into<String>,
        value: impl fmt::Debug,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            value: format!("{value:?}"),
            reason: reason.into(),
        }
    }

    /// The same error with its field path put inside `parent`, for a config nested in
    /// another: `parent.field`, or `parent[i]…` when the path starts with an index.
    /// A struct validates its own fields and its caller names where the struct is,
    /// e.g. `stop.max_step_y` of the gait becomes `gait.stop.max_step_y`.
    #[must_use]
    pub fn within(self, parent: &str) -> Self {
        let field = if self.field.is_empty() {
            parent.to_string()
        } else if parent.is_empty() || self.field.starts_with('[') {
            format!("{parent}{}", self.field)
        } else {
            format!("{parent}.{}", self.field)
        };
        Self { field, ..self }
    }
}

/// An error in a scenario or config file, with its place.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{}:{location}: {context}{message}", file.display())]
pub struct ScenarioError {
    /// The file (or `<string>` for text not read from a file).
    pub file: PathBuf,
    /// Where in the file.
    pub location: Location,
    /// What the error is in, e.g. `indicators[0] (id "attitude", type "attitude"): `;
    /// empty or ending in `": "`.
    pub context: String,
    /// What is wrong, naming the field and the bad value where there is one.
    pub message: String,
}

/// Errors raised by plugin registry lookups.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RegistryError {
    /// Two registrations use the same name.
    #[error("plugin name `{name}` is registered twice: by {first} and by {second}")]
    Duplicate {
        /// The duplicated name.
        name: String,
        /// Where the first registration comes from (crate module path).
        first: String,
        /// Where the second registration comes from.
        second: String,
    },
    /// No plugin of this kind has this name.
    #[error("unknown {kind} plugin `{name}`; known {kind} plugins: {}", known.join(", "))]
    Unknown {
        /// The kind that was looked up.
        kind: String,
        /// The name asked for.
        name: String,
        /// Sorted names of the known plugins of that kind.
        known: Vec<String>,
    },
}

/// Errors raised by a robot.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RobotError {
    /// The simulation state became invalid; the trial cannot be counted.
    #[error("simulation diverged at t = {t:.3} s: {reason}")]
    Diverged {
        /// Simulation time, s.
        t: f64,
        /// What was found.
        reason: String,
    },
    /// A replayed log has no more samples.
    #[error("end of recorded data at t = {t:.3} s")]
    EndOfData {
        /// Time of the last sample, s.
        t: f64,
    },
    /// The robot cannot do what was asked.
    #[error("robot `{robot}` does not support {what}")]
    Unsupported {
        /// Robot name.
        robot: String,
        /// What was asked.
        what: String,
    },
    /// A push names a point the robot does not have.
    #[error("unknown push point `{point}`; this robot has: {}", known.join(", "))]
    UnknownPushPoint {
        /// Name asked for.
        point: String,
        /// Known push points.
        known: Vec<String>,
    },
    /// Building the robot failed (bad description file, bad config).
    #[error("{0}")]
    Build(String),
}

/// An error raised while wiring or running plugins.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{plugin}: {message}")]
pub struct PluginError {
    /// Plugin id (from the scenario) or name.
    pub plugin: String,
    /// What went wrong.
    pub message: String,
}

impl PluginError {
    /// Builds a plugin error.
    pub fn new(plugin: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            plugin: plugin.into(),
            message: message.into(),
        }
    }
}

/// Any error of upright-core.
#[derive(Debug, Error)]
pub enum CoreError {
    /// Scenario or config file error.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Registry lookup error.
    #[error(transparent)]
    Registry(#[from] RegistryError),
    /// Robot error.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// Plugin wiring error.
    #[error(transparent)]
    Plugin(#[from] PluginError),
    /// File system error with the path involved.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Names for an error message: the first `shown` of `names` in backticks, separated by
/// commas, and how many more there are (`` `a`, `b` and 3 more ``), so that a message
/// about thousands of names stays one line.
pub fn name_list<S: fmt::Display>(names: &[S], shown: usize) -> String {
    let mut list = names
        .iter()
        .take(shown)
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > shown {
        list.push_str(&format!(" and {} more", names.len() - shown));
    }
    list
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_puts_the_field_path_inside_its_parent() {
        let e = FieldError::new("stop.max_step_y", 0.05, "must be ≥ 0.07");
        let e = e.within("gait");
        assert_eq!(e.field, "gait.stop.max_step_y");
        assert_eq!(
            (e.value.as_str(), e.reason.as_str()),
            ("0.05", "must be ≥ 0.07")
        );
        assert_eq!(e.within("robot").field, "robot.gait.stop.max_step_y");
        assert_eq!(
            FieldError::new("[3].role", 1, "r").within("joints").field,
            "joints[3].role"
        );
        assert_eq!(FieldError::new("", 1, "r").within("imu").field, "imu");
        assert_eq!(FieldError::new("b", 1, "r").within("").field, "b");
        assert_eq!(
            FieldError::new("accel.noise", -1.0, "must be a finite number ≥ 0")
                .within("imu")
                .to_string(),
            "field `imu.accel.noise` = -1.0: must be a finite number ≥ 0"
        );
    }

    #[test]
    fn name_list_shows_the_first_names_and_counts_the_rest() {
        assert_eq!(name_list(&["a", "b"], 5), "`a`, `b`");
        assert_eq!(name_list(&["a", "b", "c", "d"], 2), "`a`, `b` and 2 more");
        assert_eq!(name_list::<&str>(&[], 3), "");
    }
}
