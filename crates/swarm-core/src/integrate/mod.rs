//! Explicit Runge-Kutta integration: one tableau-driven stepper for DOPRI5 (RK45), DOP853 and
//! fixed-step RK4, with PI step control, dense output, output at requested times and event
//! location.
//!
//! The integrator knows nothing about orbits: it integrates any [`OdeSystem`]. The pieces:
//! - [`tableau`]: the Butcher tableaus with their error estimators and dense-output rows;
//! - [`options`]: tolerances, controller parameters and limits ([`IntegratorOptions`]);
//! - [`controller`]: the PI step-size controller of Hairer's codes;
//! - [`solver`]: the stepper ([`Integrator`]): one step, dense output, the driver loop and the
//!   vectorised kernels, each in its own file;
//! - [`event`]: zero-crossing location on the dense output;
//! - [`outcome`]: run outcomes and statistics, returned as values, never panics.
//!
//! References: E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, Sections II.4-II.6, and Hairer's Fortran codes `dopri5.f` and
//! `dop853.f` (the coefficients, the error norms and the controller follow those codes).

pub mod adams;
mod coefficients;
pub mod controller;
pub mod event;
pub mod options;
pub mod outcome;
pub mod solver;
pub mod tableau;

pub use adams::{AdamsPece, AdamsStepper};
pub use controller::Controller;
pub use event::{brent_root, Direction, Event};
pub use options::{DenseOutput, ErrorNorm, IntegratorOptions, Method, OptionsError, Tolerance};
pub use outcome::{Outcome, Stats};
pub use solver::Integrator;
pub use tableau::Tableau;

/// A system of first-order ODEs `dy/dt = f(t, y)` of fixed dimension.
///
/// `rhs` writes the derivative in place and may fail (for example, drag below the surface);
/// the failure becomes [`Outcome::SystemError`] of the run, never a panic.
pub trait OdeSystem {
    /// The error type `rhs` can return.
    type Error: std::fmt::Debug + std::fmt::Display + Clone;

    /// The dimension of the state vector.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (both of length [`OdeSystem::dim`]).
    ///
    /// # Errors
    /// A failure of the model at this state (e.g. a spacecraft below the surface).
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), Self::Error>;
}

impl<T: OdeSystem + ?Sized> OdeSystem for &T {
    type Error = T::Error;
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), Self::Error> {
        (**self).rhs(t, y, dydt)
    }
}
