//! Why a propagation stopped, as values: the kind of failure (a re-entry, a step-size
//! underflow, ...), when, and which spacecraft.

use crate::dynamics::DynamicsError;
use crate::error::ErrorKind;
use crate::integrate::{OptionsError, Outcome};
use std::fmt;

/// What stopped an integration.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// A spacecraft went below the Earth's surface (a re-entry).
    BelowSurface {
        /// Its altitude [m].
        altitude_m: f64,
    },
    /// The step size fell below the resolution of the time variable.
    StepSizeUnderflow {
        /// The step size that was too small [s].
        h_s: f64,
    },
    /// The state or its error estimate became NaN or infinite.
    NonFiniteState,
    /// The integrator's step limit was reached.
    StepLimit,
    /// Milne's estimate of an Adams step's local error exceeded the tolerance.
    ErrorEstimate {
        /// The estimate over the tolerance (> 1).
        ratio: f64,
        /// The run's `integrator.adams_steps_per_sample`.
        steps_per_sample: usize,
    },
    /// The chief's hybrid state became degenerate.
    DegenerateChief {
        /// Geocentric distance [m].
        r_m: f64,
        /// Angular momentum [m^2/s].
        h_m2_s: f64,
    },
    /// A time outside the chief's ephemeris was needed (an engine inconsistency).
    OutsideEphemeris,
    /// A re-burn's guidance law has no finite burn for a deputy.
    NoFiniteBurn {
        /// The law's name.
        law: &'static str,
        /// The deputy's position [m].
        position_m: [f64; 3],
    },
}

impl FailureKind {
    /// The class of the failure.
    pub fn error_kind(&self) -> ErrorKind {
        match self {
            FailureKind::BelowSurface { .. } => ErrorKind::BelowSurface,
            FailureKind::StepSizeUnderflow { .. } => ErrorKind::StepSizeUnderflow,
            FailureKind::NonFiniteState | FailureKind::DegenerateChief { .. } => {
                ErrorKind::NonFiniteState
            }
            FailureKind::StepLimit => ErrorKind::StepLimit,
            FailureKind::ErrorEstimate { .. } => ErrorKind::ErrorEstimate,
            FailureKind::OutsideEphemeris => ErrorKind::Internal,
            FailureKind::NoFiniteBurn { .. } => ErrorKind::NoFiniteBurn,
        }
    }
}

impl From<DynamicsError> for FailureKind {
    fn from(e: DynamicsError) -> Self {
        match e {
            DynamicsError::BelowSurface { altitude_m } => FailureKind::BelowSurface { altitude_m },
            DynamicsError::Degenerate { r_m, h_m2_s } => {
                FailureKind::DegenerateChief { r_m, h_m2_s }
            }
            DynamicsError::Dimension | DynamicsError::OutsideEphemeris { .. } => {
                FailureKind::OutsideEphemeris
            }
        }
    }
}

/// Which spacecraft failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Body {
    /// The chief.
    Chief,
    /// A block of deputies, `first..end`, and the deputy itself where it is known.
    Deputies {
        /// First deputy of the block.
        first: usize,
        /// One past its last deputy.
        end: usize,
        /// The failing deputy, if known.
        deputy: Option<usize>,
    },
}

impl Body {
    /// The same block with the failing deputy `deputy`, where known (the chief unchanged).
    #[must_use]
    pub(super) fn with_deputy(self, deputy: Option<usize>) -> Body {
        match self {
            Body::Deputies { first, end, .. } => Body::Deputies { first, end, deputy },
            Body::Chief => Body::Chief,
        }
    }
}

/// A failed propagation: what, when and where.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// What happened.
    pub kind: FailureKind,
    /// When [s].
    pub t_s: f64,
    /// Which spacecraft.
    pub body: Body,
}

impl Failure {
    /// The failure of an integrator's `outcome` (not `Finished` or `Event`) for `body`.
    pub fn of_outcome(outcome: &Outcome<DynamicsError>, body: Body) -> Self {
        let (kind, t_s) = match outcome {
            Outcome::SystemError { t_s, error } => (FailureKind::from(*error), *t_s),
            Outcome::StepUnderflow { t_s, h_s } => {
                (FailureKind::StepSizeUnderflow { h_s: *h_s }, *t_s)
            }
            Outcome::NonFinite { t_s } => (FailureKind::NonFiniteState, *t_s),
            Outcome::StepLimit { t_s } => (FailureKind::StepLimit, *t_s),
            Outcome::Finished | Outcome::Event { .. } => (FailureKind::OutsideEphemeris, f64::NAN),
        };
        Failure { kind, t_s, body }
    }

    /// A dynamics error of `body` at `t_s` outside an integration step.
    pub fn of_dynamics(error: DynamicsError, t_s: f64, body: Body) -> Self {
        Failure {
            kind: error.into(),
            t_s,
            body,
        }
    }

    /// The failing deputy, if known.
    pub fn deputy(&self) -> Option<usize> {
        match self.body {
            Body::Chief => None,
            Body::Deputies { deputy, .. } => deputy,
        }
    }
}

/// What a [`Failure`] was and when, without which spacecraft ([`Failure::describe`]).
pub struct Description<'a>(&'a Failure);

impl Failure {
    /// What failed and when, without the spacecraft (for callers that say which themselves).
    pub fn describe(&self) -> Description<'_> {
        Description(self)
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.body {
            Body::Chief => f.write_str("chief integration: ")?,
            Body::Deputies { first, end, .. } => write!(f, "deputies {first}..{end}: ")?,
        }
        self.describe().fmt(f)
    }
}

impl fmt::Display for Description<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let failure = self.0;
        let t = failure.t_s;
        match &failure.kind {
            FailureKind::BelowSurface { altitude_m } => write!(
                f,
                "at t = {t} s: a spacecraft is below the surface (altitude {altitude_m} m)"
            ),
            FailureKind::StepSizeUnderflow { h_s } => {
                write!(f, "step size underflow (h = {h_s:e} s) at t = {t} s")
            }
            FailureKind::NonFiniteState => write!(f, "non-finite state at t = {t} s"),
            FailureKind::StepLimit => write!(f, "step limit reached at t = {t} s"),
            FailureKind::ErrorEstimate {
                ratio,
                steps_per_sample,
            } => write!(
                f,
                "the Adams step to t = {t} s has an estimated local error of {ratio:.3} times \
                 the tolerance: raise integrator.adams_steps_per_sample (now {steps_per_sample}) \
                 or use integrator.deputy_stepper = \"method\""
            ),
            FailureKind::DegenerateChief { r_m, h_m2_s } => write!(
                f,
                "at t = {t} s: degenerate chief state (r = {r_m} m, h = {h_m2_s} m^2/s)"
            ),
            FailureKind::OutsideEphemeris => {
                write!(f, "at t = {t} s: chief ephemeris does not cover t = {t} s")
            }
            FailureKind::NoFiniteBurn { law, position_m } => write!(
                f,
                "maneuvers.law: {law} gives no finite burn for deputy {} at t = {t} s, \
                 position {position_m:?} m",
                failure
                    .deputy()
                    .map_or_else(|| "?".to_string(), |j| j.to_string())
            ),
        }
    }
}

/// Error of a sink (CLI file output, metrics), carried through the propagator.
pub type SinkError = Box<dyn std::error::Error + Send + Sync>;

/// Why a propagation stopped early. Every window before the failure was delivered.
#[derive(Debug, thiserror::Error)]
pub enum PropagationError {
    /// Invalid integrator settings.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// Invalid problem (sizes, sample times).
    #[error("{0}")]
    Problem(String),
    /// The integration failed.
    #[error("{0}")]
    Failed(Failure),
    /// The sink failed.
    #[error("output: {0}")]
    Sink(SinkError),
}

impl PropagationError {
    /// The class of the error.
    pub fn kind(&self) -> ErrorKind {
        match self {
            PropagationError::Options(_) | PropagationError::Problem(_) => ErrorKind::Input,
            PropagationError::Failed(f) => f.kind.error_kind(),
            PropagationError::Sink(_) => ErrorKind::Output,
        }
    }

    /// The failure, for [`PropagationError::Failed`].
    pub fn failure(&self) -> Option<&Failure> {
        match self {
            PropagationError::Failed(f) => Some(f),
            _ => None,
        }
    }
}

impl From<Failure> for PropagationError {
    fn from(f: Failure) -> Self {
        PropagationError::Failed(f)
    }
}
