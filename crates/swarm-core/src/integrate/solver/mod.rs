//! The generic explicit Runge-Kutta stepper: its state and work space ([`Integrator`]),
//! with one file per job:
//! - `step`: the initial step size, one accepted step and its error norm (Hairer);
//! - `dense`: dense output (the method's own or the second-order Hermite) and its evaluation;
//! - `driver`: [`Integrator::advance`], the loop that emits samples and locates events;
//! - `kernels`: the vectorised inner loops (stage sums, error norm, finiteness).
//!
//! All work buffers are allocated once, in [`Integrator::new`]; stepping, dense output and
//! event location do not allocate.

mod dense;
mod driver;
mod kernels;
mod step;

pub use dense::{dense_eval, dense_eval_fixed};

use super::options::{IntegratorOptions, Method, OptionsError};
use super::outcome::{Outcome, Stats};
use super::tableau::Tableau;
use super::OdeSystem;
use dense::dense_coefficients;

/// Unit round-off used by Hairer's codes to detect step-size underflow.
const UROUND: f64 = 2.3e-16;
/// Consecutive non-finite error estimates tolerated (each shrinks the step) before giving up.
const MAX_NON_FINITE_RETRIES: u32 = 30;

/// An explicit Runge-Kutta integrator for one [`OdeSystem`]: configuration, the current state
/// and preallocated work space (stages, dense-output coefficients).
pub struct Integrator<S: OdeSystem> {
    system: S,
    tab: &'static Tableau,
    opts: IntegratorOptions,
    dim: usize,
    t: f64,
    t_prev: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    y_new: Vec<f64>,
    y_stage: Vec<f64>,
    /// Output buffer of dense values handed to callbacks.
    y_out: Vec<f64>,
    /// Stage derivatives, `total_stages * dim`.
    k: Vec<f64>,
    /// Dense-output coefficients of the last accepted step, `dense_coefficients * dim`.
    dense: Vec<f64>,
    /// Event function values at the current time (scratch of [`Integrator::advance`]).
    g_prev: Vec<f64>,
    /// An event located in the current step beyond the last `advance` call's end.
    pending_event: Option<(usize, f64)>,
    h: f64,
    err_old: f64,
    rejected_last: bool,
    /// `k[fsal_stage]` holds f(t, y) and must move to `k[0]` before the next step.
    fsal_pending: bool,
    dense_valid: bool,
    has_step: bool,
    stats: Stats,
}

/// Result of one step attempt loop.
type StepResult<E> = Result<(), Outcome<E>>;

/// The dense output of one step: start time, end time and coefficient vectors.
pub type DenseStep<'a> = (f64, f64, &'a [f64]);

impl<S: OdeSystem> Integrator<S> {
    /// A new integrator for `system`; call [`Integrator::reset`] to give it an initial state.
    ///
    /// # Errors
    /// An option out of range for this method and system.
    pub fn new(system: S, method: Method, opts: IntegratorOptions) -> Result<Self, OptionsError> {
        Self::with_tableau(system, method.tableau(), opts)
    }

    /// A new integrator with an explicit tableau.
    ///
    /// # Errors
    /// An option out of range for this tableau and system.
    pub fn with_tableau(
        system: S,
        tab: &'static Tableau,
        opts: IntegratorOptions,
    ) -> Result<Self, OptionsError> {
        let dim = system.dim();
        opts.validate(tab, dim)?;
        let n_dense = dense_coefficients(tab, opts.dense);
        Ok(Integrator {
            system,
            tab,
            opts,
            dim,
            t: 0.0,
            t_prev: 0.0,
            y: vec![0.0; dim],
            y_prev: vec![0.0; dim],
            y_new: vec![0.0; dim],
            y_stage: vec![0.0; dim],
            y_out: vec![0.0; dim],
            k: vec![0.0; tab.total_stages * dim],
            dense: vec![0.0; n_dense * dim],
            g_prev: Vec::new(),
            pending_event: None,
            h: 0.0,
            err_old: 1e-4,
            rejected_last: false,
            fsal_pending: false,
            dense_valid: false,
            has_step: false,
            stats: Stats::default(),
        })
    }

    /// Moves the integrator, with its state, step size and work space, onto another system of
    /// the same dimension and error type (used to re-attach a system that borrows data which
    /// changes between driver calls, such as the chief ephemeris of a deputy block).
    pub fn map_system<S2: OdeSystem<Error = S::Error>>(
        self,
        f: impl FnOnce(S) -> S2,
    ) -> Integrator<S2> {
        let system = f(self.system);
        debug_assert_eq!(system.dim(), self.dim);
        Integrator {
            system,
            tab: self.tab,
            opts: self.opts,
            dim: self.dim,
            t: self.t,
            t_prev: self.t_prev,
            y: self.y,
            y_prev: self.y_prev,
            y_new: self.y_new,
            y_stage: self.y_stage,
            y_out: self.y_out,
            k: self.k,
            dense: self.dense,
            g_prev: self.g_prev,
            pending_event: self.pending_event,
            h: self.h,
            err_old: self.err_old,
            rejected_last: self.rejected_last,
            fsal_pending: self.fsal_pending,
            dense_valid: self.dense_valid,
            has_step: self.has_step,
            stats: self.stats,
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Mutable access to the system (e.g. to change a parameter between driver calls).
    /// Call [`Integrator::reset_state`] afterwards if the right-hand side changed.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// The options.
    pub fn options(&self) -> &IntegratorOptions {
        &self.opts
    }

    /// The tableau.
    pub fn tableau(&self) -> &'static Tableau {
        self.tab
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Start of the last accepted step (equal to [`Integrator::t`] before the first step).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// The step size the next attempt will use.
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// Work counters since construction.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Sets the initial time and state, evaluates `f(t0, y0)` and chooses the initial step
    /// (Hairer's `hinit` unless `h_init_s > 0`).
    ///
    /// # Errors
    /// [`Outcome::NonFinite`] for a non-finite `y0` or wrong length, or the system's error.
    pub fn reset(&mut self, t0: f64, y0: &[f64]) -> StepResult<S::Error> {
        if y0.len() != self.dim || !t0.is_finite() || y0.iter().any(|v| !v.is_finite()) {
            return Err(Outcome::NonFinite { t_s: t0 });
        }
        self.t = t0;
        self.t_prev = t0;
        self.y.copy_from_slice(y0);
        self.y_prev.copy_from_slice(y0);
        self.err_old = 1e-4;
        self.rejected_last = false;
        self.pending_event = None;
        self.has_step = false;
        self.dense_valid = false;
        self.fsal_pending = false;
        self.eval(t0, Slot::State, 0)?;
        self.h = if self.opts.h_init_s > 0.0 {
            self.opts.h_init_s
        } else {
            self.initial_step()?
        };
        Ok(())
    }

    /// Replaces the state at the current time (an impulsive manoeuvre), keeping the step size.
    /// The dense output of the previous step is no longer available afterwards.
    ///
    /// # Errors
    /// As [`Integrator::reset`].
    pub fn reset_state(&mut self, y: &[f64]) -> StepResult<S::Error> {
        if y.len() != self.dim || y.iter().any(|v| !v.is_finite()) {
            return Err(Outcome::NonFinite { t_s: self.t });
        }
        self.y.copy_from_slice(y);
        self.y_prev.copy_from_slice(y);
        self.t_prev = self.t;
        self.has_step = false;
        self.dense_valid = false;
        self.fsal_pending = false;
        self.pending_event = None;
        self.eval(self.t, Slot::State, 0)
    }

    /// Evaluates the system into stage `slot` of `k`, from the state named by `src`.
    #[inline]
    fn eval(&mut self, t: f64, src: Slot, slot: usize) -> StepResult<S::Error> {
        let dim = self.dim;
        let y: &[f64] = match src {
            Slot::State => &self.y,
            Slot::Stage => &self.y_stage,
            Slot::New => &self.y_new,
        };
        self.stats.rhs_evaluations += 1;
        self.system
            .rhs(t, y, &mut self.k[slot * dim..(slot + 1) * dim])
            .map_err(|error| Outcome::SystemError { t_s: t, error })
    }
}

#[derive(Clone, Copy)]
enum Slot {
    State,
    Stage,
    New,
}

#[cfg(test)]
mod test_support;
