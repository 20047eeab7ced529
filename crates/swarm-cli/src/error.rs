//! CLI errors: the kind of the failure (swarm-core's [`ErrorKind`]) and a one-line message.
//! The exit code of every kind is decided here, in [`exit_code`], and nowhere else.

use std::fmt;
use swarm_core::error::ErrorKind;

/// What failed: an error of the engine's kind, or a sweep whose grid finished with failed
/// points (their rows in sweep.csv say why).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CliKind {
    /// A failure of this kind.
    Core(ErrorKind),
    /// A sweep ran every point, and some of them failed.
    FailedPoints,
}

impl CliKind {
    /// True for the failures of a command that started writing.
    pub fn is_runtime(self) -> bool {
        match self {
            CliKind::Core(k) => k.is_runtime(),
            CliKind::FailedPoints => true,
        }
    }

    /// The name recorded in manifest.json (`failed: <name>`).
    pub fn name(self) -> &'static str {
        match self {
            CliKind::Core(k) => k.name(),
            CliKind::FailedPoints => "failed_points",
        }
    }
}

/// A CLI failure.
#[derive(Debug)]
pub struct CliError {
    /// What kind of failure.
    pub kind: CliKind,
    /// What happened, in one line.
    pub message: String,
}

impl CliError {
    /// A failure of `kind`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        CliError {
            kind: CliKind::Core(kind),
            message: message.into(),
        }
    }

    /// Bad input: an unreadable file, an invalid scenario, an unusable output directory.
    pub fn input(message: impl Into<String>) -> Self {
        CliError::new(ErrorKind::Input, message)
    }

    /// Writing an output failed.
    pub fn output(message: impl Into<String>) -> Self {
        CliError::new(ErrorKind::Output, message)
    }

    /// A sweep finished with failed points.
    pub fn failed_points(message: impl Into<String>) -> Self {
        CliError {
            kind: CliKind::FailedPoints,
            message: message.into(),
        }
    }

    /// The process exit code of this failure.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            CliKind::Core(k) => exit_code(k),
            CliKind::FailedPoints => EXIT_FAILED_POINTS,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// The exit code of each kind of failure (0 is success):
///
/// | code | kind |
/// |---|---|
/// | 1 | the integration failed: step-size underflow, non-finite state, Adams error guard, step limit, a state outside a model's domain, a re-burn without a finite solution |
/// | 2 | bad input (nothing is written) |
/// | 3 | a spacecraft went below the surface (a re-entry) |
/// | 4 | writing an output failed |
/// | 5 | a sweep ran every point and some failed (their rows in sweep.csv say why) |
/// | 70 | an internal error (please report it) |
/// | 130 | cancelled |
///
/// After a failure that started writing (1, 3, 4, 130) the finished results are kept: the
/// files written so far under `NAME.partial`, the metrics up to the failure in summary.json.
/// Input errors also cover an output folder that is refused (it holds files: `--force`,
/// `--resume`).
/// The exit code of a sweep whose grid finished with failed points.
pub const EXIT_FAILED_POINTS: i32 = 5;

/// The exit code of an engine failure of `kind` (the table above).
pub fn exit_code(kind: ErrorKind) -> i32 {
    match kind {
        ErrorKind::StepSizeUnderflow
        | ErrorKind::NonFiniteState
        | ErrorKind::ErrorEstimate
        | ErrorKind::StepLimit
        | ErrorKind::ModelDomain
        | ErrorKind::NoFiniteBurn => 1,
        ErrorKind::Input => 2,
        ErrorKind::BelowSurface => 3,
        ErrorKind::Output => 4,
        ErrorKind::Internal => 70,
        ErrorKind::Cancelled => 130,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind has a code, input and re-entry the documented ones, and the run failures are
    /// told from the input errors.
    #[test]
    fn every_kind_has_its_code() {
        assert_eq!(exit_code(ErrorKind::Input), 2);
        assert_eq!(exit_code(ErrorKind::BelowSurface), 3);
        for k in ErrorKind::ALL {
            let c = exit_code(k);
            assert!(c > 0, "{k}");
            assert_eq!(c == 2, k == ErrorKind::Input, "{k}");
            assert_ne!(c, EXIT_FAILED_POINTS, "{k}");
        }
        assert_eq!(CliError::failed_points("x").exit_code(), 5);
    }
}
