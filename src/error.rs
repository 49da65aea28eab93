//! Errors of the command-line program and experiment runner.

use std::path::PathBuf;

use thiserror::Error;
use upright_core::{CoreError, RegistryError, ScenarioError};

/// Anything that can stop a command.
#[derive(Debug, Error)]
pub enum AppError {
    /// A scenario, plugin or robot error from the core.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A file cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path involved.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A recorded run directory or data file is malformed.
    #[error("{}: {message}", path.display())]
    BadData {
        /// The file.
        path: PathBuf,
        /// What is wrong (row, column, value).
        message: String,
    },
    /// Standard output is closed (a pipe whose reader ended) or full.
    #[error("writing to standard output: {0}")]
    Stdout(std::io::Error),
    /// Anything else, with its context.
    #[error("{0}")]
    Message(String),
}

impl From<ScenarioError> for AppError {
    fn from(e: ScenarioError) -> Self {
        Self::Core(CoreError::Scenario(e))
    }
}

impl From<RegistryError> for AppError {
    fn from(e: RegistryError) -> Self {
        Self::Core(CoreError::Registry(e))
    }
}
