//! Why a run stopped: [`PipelineError`] names the stage, says what it was working on
//! and keeps the source error with its facts (and, for a deck, its spans).

use super::Stage;

/// What kind of failure an error is, for the exit code of a command: the one place where
/// the pipeline's errors are sorted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorClass {
    /// Bad input or usage: a deck, a configuration, a mesh, an option (exit 2).
    BadInput,
    /// A check did not pass: no equilibrium, too heavy to float, a diverging simulation
    /// (exit 1).
    CheckFailed,
}

/// The source of a [`PipelineError`].
#[derive(Debug, thiserror::Error)]
pub enum ErrorKind {
    /// The deck could not be read (file, line, column in the diagnostics).
    #[error(transparent)]
    Read(#[from] crate::source::ReadError),
    /// The configuration asks for what cannot be done, found once the model is known
    /// (file, line and column of the key).
    #[error(transparent)]
    Config(#[from] super::config::ConfigError),
    /// The built-in ship could not be built.
    #[error(transparent)]
    Fixture(#[from] crate::fixture::FixtureError),
    /// The outer shell could not be selected.
    #[error(transparent)]
    Hull(#[from] crate::hull::HullError),
    /// The mass model could not be built.
    #[error(transparent)]
    Mass(#[from] crate::model::mass::MassError),
    /// The outer shell is not a usable surface.
    #[error(transparent)]
    Surface(#[from] crate::hydrostatics::SurfaceError),
    /// No still-water equilibrium.
    #[error(transparent)]
    Balance(#[from] crate::hydrostatics::BalanceError),
    /// No hydro mesh.
    #[error(transparent)]
    Mesh(#[from] crate::hydromesh::MeshError),
    /// The user's hydro mesh file could not be read (file, line, column).
    #[error(transparent)]
    MeshFile(#[from] crate::hydromesh::MeshFileError),
    /// A panel of the hydro mesh is not a valid BEM panel.
    #[error(transparent)]
    Panel(#[from] crate::bem::mesh::MeshPanelError),
    /// The BEM solve failed.
    #[error(transparent)]
    Solve(#[from] crate::bem::solve::SolveError),
    /// The pressure transfer failed.
    #[error(transparent)]
    Transfer(#[from] crate::transfer::TransferError),
    /// The sea state cannot be built.
    #[error(transparent)]
    Waves(#[from] crate::waves::WaveError),
    /// The time-domain simulation failed.
    #[error(transparent)]
    TimeDomain(#[from] crate::timedomain::TimeDomainError),
    /// Events, load cases or their check failed.
    #[error(transparent)]
    Loads(#[from] crate::loads::LoadsError),
    /// A load deck could not be written.
    #[error(transparent)]
    Deck(#[from] crate::loads::DeckWriteError),
    /// A file of the output could not be written.
    #[error(transparent)]
    Write(#[from] super::sink::WriteError),
    /// A plot could not be drawn.
    #[cfg(feature = "plots")]
    #[error(transparent)]
    Plot(#[from] crate::report::plot::PlotError),
    /// Anything else the stage found wrong with its input, said in words.
    #[error("{0}")]
    Input(String),
    /// The caller asked the run to stop ([`super::Reporter::cancelled`]).
    #[error("cancelled")]
    Cancelled,
}

/// A run that stopped: the stage, what it was working on (the ship's name, a file), and
/// the source error.
#[derive(Debug, thiserror::Error)]
#[error("stage {}: {}{kind}", stage.name(), if context.is_empty() { String::new() } else { format!("{context}: ") })]
pub struct PipelineError {
    /// The stage that failed.
    pub stage: Stage,
    /// What it was working on: `built-in frigate`, `ship.bdf: outer shell`, …
    pub context: String,
    /// The source error.
    #[source]
    pub kind: ErrorKind,
}

impl PipelineError {
    /// An error of `stage` while working on `context`.
    pub fn new(stage: Stage, context: impl Into<String>, kind: impl Into<ErrorKind>) -> Self {
        let kind = kind.into();
        // a kernel stopped by the caller's flag: the run was cancelled, whatever stage
        let kind = match kind {
            ErrorKind::Solve(crate::bem::solve::SolveError::Cancelled)
            | ErrorKind::Transfer(crate::transfer::TransferError::Cancelled)
            | ErrorKind::TimeDomain(crate::timedomain::TimeDomainError::Cancelled) => {
                ErrorKind::Cancelled
            }
            k => k,
        };
        PipelineError {
            stage,
            context: context.into(),
            kind,
        }
    }

    /// The message without the stage: `context: source` (the summary's `status.message`).
    pub fn message(&self) -> String {
        if self.context.is_empty() {
            self.kind.to_string()
        } else {
            format!("{}: {}", self.context, self.kind)
        }
    }

    /// What kind of failure this is (for the exit code).
    pub fn class(&self) -> ErrorClass {
        use crate::hydrostatics::BalanceError as B;
        match &self.kind {
            ErrorKind::Balance(
                B::BadInput { .. } | B::NoVolume { .. } | B::Surface(_) | B::Mass(_),
            ) => ErrorClass::BadInput,
            ErrorKind::Balance(_) => ErrorClass::CheckFailed,
            ErrorKind::TimeDomain(e) if e.is_divergence() => ErrorClass::CheckFailed,
            _ => ErrorClass::BadInput,
        }
    }
}
