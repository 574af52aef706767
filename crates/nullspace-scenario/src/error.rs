//! Errors of scenarios: every one names the file and the field, link or joint at fault.

use std::path::PathBuf;

use nullspace_kinematics::KinematicsError;
use nullspace_sim::SimError;

/// Why a scenario could not be read, checked, assembled or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The scenario file could not be read: missing, not a regular file, too large, not text.
    #[error(transparent)]
    File(#[from] nullspace_kinematics::FileError),
    /// The scenario is not valid TOML.
    #[error("{}: invalid TOML: {message}", path.display())]
    Toml {
        /// The scenario file.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// A scenario field is missing, of the wrong type, or out of range.
    #[error("{}: field `{field}`: {message}", path.display())]
    Field {
        /// The scenario file.
        path: PathBuf,
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A `--set KEY=VALUE` override is malformed or names no field.
    #[error("--set {assignment}: {message}")]
    Override {
        /// The assignment as given.
        assignment: String,
        /// What is wrong.
        message: String,
    },
    /// The robot could not be loaded.
    #[error(transparent)]
    Robot(Box<KinematicsError>),
    /// The controller or simulation failed.
    #[error("{}: {source}", path.display())]
    Simulation {
        /// The scenario file.
        path: PathBuf,
        /// What failed.
        source: Box<SimError>,
    },
}

impl From<KinematicsError> for ScenarioError {
    fn from(err: KinematicsError) -> Self {
        ScenarioError::Robot(Box::new(err))
    }
}

impl ScenarioError {
    pub(crate) fn simulation(path: &std::path::Path, source: impl Into<SimError>) -> Self {
        ScenarioError::Simulation {
            path: path.to_path_buf(),
            source: Box::new(source.into()),
        }
    }

    pub(crate) fn field(
        path: &std::path::Path,
        field: impl Into<String>,
        message: impl std::fmt::Display,
    ) -> Self {
        ScenarioError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            message: message.to_string(),
        }
    }
}
