//! CLI errors: the kind of the failure (swarm-core's [`ErrorKind`]) and a one-line message.
//! The exit code of every kind is decided here, in [`exit_code`], and nowhere else.

use std::fmt;
use swarm_core::error::ErrorKind;

/// A CLI failure.
#[derive(Debug)]
pub struct CliError {
    /// What kind of failure.
    pub kind: ErrorKind,
    /// What happened, in one line.
    pub message: String,
}

impl CliError {
    /// A failure of `kind`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        CliError {
            kind,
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

    /// The process exit code of this failure.
    pub fn exit_code(&self) -> i32 {
        exit_code(self.kind)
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
/// | 70 | an internal error (please report it) |
/// | 130 | cancelled |
///
/// After a failure that started writing (1, 3, 4, 130) the finished results are kept: the
/// files written so far under `NAME.partial`, the metrics up to the failure in summary.json.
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
        }
    }
}
