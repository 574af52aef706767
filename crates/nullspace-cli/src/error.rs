//! Errors of the command line: every one names the file and the field, link or joint at fault.

use std::path::PathBuf;

use nullspace_kinematics::KinematicsError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// An output folder cannot be written or replaced.
    #[error("output folder {}: {message}", path.display())]
    Output {
        /// The folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The scenario could not be read, checked, assembled or run.
    #[error(transparent)]
    Scenario(#[from] nullspace_scenario::ScenarioError),
    /// The robot could not be loaded.
    #[error(transparent)]
    Robot(Box<KinematicsError>),
    /// The robot's collision geometry could not be built.
    #[error("collision geometry: {0}")]
    Collision(#[from] nullspace_objectives::ObjectiveError),
    /// The figures or the report could not be drawn.
    #[error("figures: {0}")]
    Figures(#[from] nullspace_report::ReportError),
    /// A step could not be timed (`bench`).
    #[error("bench: {0}")]
    Bench(String),
    /// A point of a sweep failed; the message names the point and its values.
    #[error("sweep point {point} ({values}): {source}")]
    Sweep {
        /// The point's index (0-based, as its folder `point-NNN`).
        point: usize,
        /// Its grid values, `KEY=VALUE` joined by spaces.
        values: String,
        /// What failed.
        source: Box<CliError>,
    },
    /// A command-line option is invalid.
    #[error("{option}: {message}")]
    Option {
        /// The option.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
}

impl From<KinematicsError> for CliError {
    fn from(err: KinematicsError) -> Self {
        CliError::Robot(Box::new(err))
    }
}
