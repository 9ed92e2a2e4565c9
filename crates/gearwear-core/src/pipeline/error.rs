//! The error of any gearwear run, with the exit code the command line gives it.

use crate::dynamics::DynamicsError;
use crate::error::ScenarioError;
use crate::rig::RigError;
use crate::signal::tsa::TsaError;
use crate::stiffness::TvmsError;
use crate::wear::WearError;

/// Whether a file was being read or written when an I/O error happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IoAction {
    /// Reading an input (scenario, grid, recording, pulse list).
    Read,
    /// Writing an output (CSV, JSON, recording).
    Write,
}

/// Any error of a gearwear run.
///
/// [`GearwearError::exit_code`] sorts them as the command line reports them: 2 for input that
/// cannot be used (the user must change it), 1 for a run that failed on valid input or an
/// output that could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearwearError {
    /// The scenario could not be read or is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The stiffness calculation failed (e.g. a tooth worn through).
    #[error(transparent)]
    Tvms(#[from] TvmsError),
    /// The wear simulation failed or its checkpoints are invalid.
    #[error(transparent)]
    Wear(#[from] WearError),
    /// The dynamic simulation failed (e.g. diverged) or its settings are invalid.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The virtual rig's settings are invalid or its input too short.
    #[error(transparent)]
    Rig(#[from] RigError),
    /// The TSA chain could not process a recording (too short, no tach pulses, settings).
    #[error(transparent)]
    Tsa(#[from] TsaError),
    /// A file could not be read or written.
    #[error("cannot {} {path}: {message}", match action { IoAction::Read => "read", IoAction::Write => "write" })]
    Io {
        /// Read or write.
        action: IoAction,
        /// The file's path as given.
        path: String,
        /// What the operating system said.
        message: String,
    },
    /// A recording, a setting or an argument is unusable.
    #[error("{0}")]
    Input(String),
    /// The run could not complete for a reason outside the model (e.g. a worker thread
    /// could not start or stopped).
    #[error("{0}")]
    Failed(String),
}

impl GearwearError {
    /// An I/O error on `path`.
    pub fn io(action: IoAction, path: impl std::fmt::Display, e: &std::io::Error) -> Self {
        GearwearError::Io {
            action,
            path: path.to_string(),
            message: e.to_string(),
        }
    }

    /// True for errors caused by the input (as opposed to a failed run).
    pub fn is_input_error(&self) -> bool {
        match self {
            GearwearError::Scenario(_)
            | GearwearError::Input(_)
            | GearwearError::Rig(_)
            | GearwearError::Tsa(_) => true,
            GearwearError::Wear(WearError::BadCheckpoints(_)) => true,
            GearwearError::Dynamics(e) => e.is_input_error(),
            GearwearError::Io { action, .. } => *action == IoAction::Read,
            GearwearError::Tvms(_) | GearwearError::Wear(_) | GearwearError::Failed(_) => false,
        }
    }

    /// The command line's exit code: 2 for unusable input, 1 for a failed run or write.
    pub fn exit_code(&self) -> i32 {
        if self.is_input_error() { 2 } else { 1 }
    }
}
