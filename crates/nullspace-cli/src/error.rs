//! Errors of the command line: every one names the file and the field, link or joint at fault.

use std::path::PathBuf;

use nullspace_kinematics::KinematicsError;
use nullspace_sim::SimError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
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
    Control {
        /// The scenario file.
        path: PathBuf,
        /// The control error.
        source: Box<SimError>,
    },
    /// The figures or the report could not be drawn.
    #[error("figures: {0}")]
    Figures(#[from] nullspace_report::ReportError),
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

impl CliError {
    pub(crate) fn control(path: &std::path::Path, source: impl Into<SimError>) -> Self {
        CliError::Control {
            path: path.to_path_buf(),
            source: Box::new(source.into()),
        }
    }

    pub(crate) fn field(
        path: &std::path::Path,
        field: impl Into<String>,
        message: impl std::fmt::Display,
    ) -> Self {
        CliError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            message: message.to_string(),
        }
    }
}
