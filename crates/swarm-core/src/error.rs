//! The kinds of every error the engine reports, so that a caller can tell a re-entry from a
//! step-size underflow without reading text. Each error type of the crate has a `kind()`;
//! the CLI maps kinds to exit codes in one place (`swarm-cli`'s `error.rs`) and the Python
//! bindings map them to exception classes in one place (`swarm-py`'s `errors.rs`).

use std::fmt;

/// What went wrong, in classes a caller acts on differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// Bad input: a scenario key out of range, an unknown key, an impossible deployment or
    /// initial burn. Nothing ran.
    Input,
    /// A spacecraft went below the Earth's surface (a re-entry).
    BelowSurface,
    /// The integrator's step size fell below the resolution of the time variable.
    StepSizeUnderflow,
    /// A state or its error estimate became NaN or infinite.
    NonFiniteState,
    /// A fixed-step method's error estimate exceeded the tolerance (the Adams error guard).
    ErrorEstimate,
    /// A re-burn's guidance law had no finite solution for a deputy.
    NoFiniteBurn,
    /// The integrator reached its step limit.
    StepLimit,
    /// A state left the domain of a model during the run (e.g. osculating elements outside the
    /// Brouwer-Lyddane theory's).
    ModelDomain,
    /// The run was cancelled (the progress callback, Ctrl-C).
    Cancelled,
    /// Writing an output failed.
    Output,
    /// An inconsistency inside the engine (a bug: please report it).
    Internal,
}

impl ErrorKind {
    /// Every kind.
    pub const ALL: [ErrorKind; 11] = [
        ErrorKind::Input,
        ErrorKind::BelowSurface,
        ErrorKind::StepSizeUnderflow,
        ErrorKind::NonFiniteState,
        ErrorKind::ErrorEstimate,
        ErrorKind::NoFiniteBurn,
        ErrorKind::StepLimit,
        ErrorKind::ModelDomain,
        ErrorKind::Cancelled,
        ErrorKind::Output,
        ErrorKind::Internal,
    ];

    /// The kind's name, as the CLI prints it and the Python exceptions carry it (`kind`).
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Input => "input",
            ErrorKind::BelowSurface => "below_surface",
            ErrorKind::StepSizeUnderflow => "step_size_underflow",
            ErrorKind::NonFiniteState => "non_finite_state",
            ErrorKind::ErrorEstimate => "error_estimate",
            ErrorKind::NoFiniteBurn => "no_finite_burn",
            ErrorKind::StepLimit => "step_limit",
            ErrorKind::ModelDomain => "model_domain",
            ErrorKind::Cancelled => "cancelled",
            ErrorKind::Output => "output",
            ErrorKind::Internal => "internal",
        }
    }

    /// True for the failures of a run that started (everything but input errors).
    pub fn is_runtime(self) -> bool {
        self != ErrorKind::Input
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
