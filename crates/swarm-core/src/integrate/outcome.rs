//! How a run ended, and what it cost.

use std::fmt;

/// The end of an integration run, returned as a value: the integrator never panics.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome<E> {
    /// The requested end time was reached.
    Finished,
    /// An event function crossed zero; the integrator has been rolled back to the located time
    /// `t_s` (on the far side of the crossing, within the event's tolerance), where its state
    /// may be changed with `reset_state` before integrating on.
    Event {
        /// Index of the event in the slice passed to the driver.
        index: usize,
        /// The located crossing time [s].
        t_s: f64,
    },
    /// `max_steps` step attempts were made without reaching the end.
    StepLimit {
        /// Time reached [s].
        t_s: f64,
    },
    /// The step size fell below the resolution of the time variable.
    StepUnderflow {
        /// Time reached [s].
        t_s: f64,
        /// The step size that was too small [s].
        h_s: f64,
    },
    /// The state or its error estimate became NaN or infinite and step reduction did not help.
    NonFinite {
        /// Time reached [s].
        t_s: f64,
    },
    /// The system's right-hand side reported an error.
    SystemError {
        /// Time of the failing evaluation [s].
        t_s: f64,
        /// The system's error.
        error: E,
    },
}

impl<E> Outcome<E> {
    /// True for [`Outcome::Finished`] and [`Outcome::Event`], the outcomes that are not failures.
    pub fn is_ok(&self) -> bool {
        matches!(self, Outcome::Finished | Outcome::Event { .. })
    }
}

impl<E: fmt::Display> fmt::Display for Outcome<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::Finished => write!(f, "finished"),
            Outcome::Event { index, t_s } => write!(f, "event {index} at t = {t_s} s"),
            Outcome::StepLimit { t_s } => write!(f, "step limit reached at t = {t_s} s"),
            Outcome::StepUnderflow { t_s, h_s } => {
                write!(f, "step size underflow (h = {h_s:e} s) at t = {t_s} s")
            }
            Outcome::NonFinite { t_s } => write!(f, "non-finite state at t = {t_s} s"),
            Outcome::SystemError { t_s, error } => write!(f, "at t = {t_s} s: {error}"),
        }
    }
}

/// Work counters of a run, with the conventions of Hairer's codes: `steps` counts every
/// attempt, `rejected` counts rejections after the first accepted step, `rhs_evaluations`
/// counts every call of the right-hand side, including the initial-step estimate and the
/// extra stages of dense output.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Step attempts.
    pub steps: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps (after the first accepted one, as in Hairer's codes).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Right-hand-side evaluations spent on dense output only (DOP853's 3 extra stages);
    /// included in `rhs_evaluations`.
    pub dense_evaluations: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.steps += o.steps;
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.dense_evaluations += o.dense_evaluations;
    }
}
