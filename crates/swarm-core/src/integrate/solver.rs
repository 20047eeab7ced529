//! The generic explicit Runge-Kutta stepper and its driver.
//!
//! All work buffers are allocated once, in [`Integrator::new`]; stepping, dense output and
//! event location do not allocate.

use super::event::{brent_root, Event};
use super::options::{DenseOutput, ErrorNorm, IntegratorOptions, Method, OptionsError, Tolerance};
use super::outcome::{Outcome, Stats};
use super::tableau::{ErrorEstimator, Tableau};
use super::OdeSystem;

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

    /// Hairer's initial step-size estimate (`hinit` of `dopri5.f` / `dop853.f`).
    fn initial_step(&mut self) -> Result<f64, Outcome<S::Error>> {
        let dim = self.dim;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..dim {
            let sk = self.opts.atol.at(i) + self.opts.rtol.at(i) * self.y[i].abs();
            dnf += (self.k[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.opts.h_max_s);
        for i in 0..dim {
            self.y_stage[i] = self.y[i] + h * self.k[i];
        }
        // Use the last stage slot as scratch for f1.
        let scratch = self.tab.total_stages - 1;
        self.eval(self.t + h, Slot::Stage, scratch)?;
        let mut der2 = 0.0;
        for i in 0..dim {
            let sk = self.opts.atol.at(i) + self.opts.rtol.at(i) * self.y[i].abs();
            der2 += ((self.k[scratch * dim + i] - self.k[i]) / sk).powi(2);
        }
        der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h.abs() * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / f64::from(self.tab.hinit_order))
        };
        let h = (100.0 * h.abs()).min(h1).min(self.opts.h_max_s);
        if h.is_finite() && h > 0.0 {
            Ok(h)
        } else {
            Err(Outcome::NonFinite { t_s: self.t })
        }
    }

    /// `y_stage = y + h * sum_j a_sj k_j`.
    #[inline]
    fn stage_state(&mut self, s: usize, h: f64, from_prev: bool) {
        let n = self.tab.total_stages;
        let row = &self.tab.a[s * n..s * n + s];
        let base: &[f64] = if from_prev { &self.y_prev } else { &self.y };
        lincomb(&mut self.y_stage, Some(base), h, row, &self.k, self.dim);
    }

    /// The scaled error norm of the step from `y` to `y_new` with step `h`. The error vectors
    /// are formed in the free work buffers `y_stage` (and `y_out` for DOP853's second estimate).
    fn error_norm(&mut self, h: f64) -> f64 {
        let (group, groups) = match self.opts.norm {
            ErrorNorm::Rms => (self.dim, 1),
            ErrorNorm::MaxGroupRms { group } => (group, self.dim / group),
        };
        let stages = self.tab.step_stages;
        let dim = self.dim;
        match self.tab.error {
            ErrorEstimator::None => return 0.0,
            ErrorEstimator::Embedded { e } => {
                lincomb(&mut self.y_stage, None, h, &e[..stages], &self.k, dim);
            }
            ErrorEstimator::Dop853 { e5, e3 } => {
                lincomb(&mut self.y_stage, None, 1.0, &e5[..stages], &self.k, dim);
                lincomb(&mut self.y_out, None, 1.0, &e3[..stages], &self.k, dim);
            }
        }
        // The squared scaled errors, in place: one division per component, in a vectorised pass.
        let dop853 = matches!(self.tab.error, ErrorEstimator::Dop853 { .. });
        let e3: &mut [f64] = if dop853 { &mut self.y_out } else { &mut [] };
        match (&self.opts.atol, &self.opts.rtol) {
            (Tolerance::Scalar(atol), Tolerance::Scalar(rtol)) => {
                scaled_squares(&mut self.y_stage, e3, &self.y, &self.y_new, *atol, *rtol);
            }
            _ => {
                for i in 0..dim {
                    let inv = 1.0 / self.scale(i);
                    self.y_stage[i] = (self.y_stage[i] * inv).powi(2);
                    if dop853 {
                        self.y_out[i] = (self.y_out[i] * inv).powi(2);
                    }
                }
            }
        }
        let mut worst: f64 = 0.0;
        for g in 0..groups {
            let range = g * group..(g + 1) * group;
            let e = match self.tab.error {
                ErrorEstimator::None => 0.0,
                ErrorEstimator::Embedded { .. } => {
                    let sum: f64 = self.y_stage[range].iter().sum();
                    (sum / group as f64).sqrt()
                }
                ErrorEstimator::Dop853 { .. } => {
                    let (mut s5, mut s3) = (0.0, 0.0);
                    for i in range {
                        s5 += self.y_stage[i];
                        s3 += self.y_out[i];
                    }
                    let mut deno = s5 + 0.01 * s3;
                    if deno <= 0.0 {
                        deno = 1.0;
                    }
                    h.abs() * s5 * (1.0 / (group as f64 * deno)).sqrt()
                }
            };
            // NaN must win the maximum so that it is seen.
            if e.is_nan() || e > worst {
                worst = e;
                if e.is_nan() {
                    break;
                }
            }
        }
        worst
    }

    #[inline]
    fn scale(&self, i: usize) -> f64 {
        self.opts.atol.at(i) + self.opts.rtol.at(i) * self.y[i].abs().max(self.y_new[i].abs())
    }

    /// Takes one accepted step that does not pass `t_bound` (the step is shortened to land on
    /// `t_bound` when it would reach it, with Hairer's 1 % rule).
    ///
    /// # Errors
    /// [`Outcome::StepUnderflow`], [`Outcome::NonFinite`] or the system's error; the state is
    /// left at the last accepted step.
    pub fn step(&mut self, t_bound: f64) -> StepResult<S::Error> {
        if t_bound.is_nan() || t_bound <= self.t {
            // Nothing to do: the integrator only moves forward.
            return Ok(());
        }
        let mut attempts_left = self.opts.max_steps;
        self.step_limited(t_bound, &mut attempts_left)
    }

    fn step_limited(&mut self, t_bound: f64, attempts_left: &mut u64) -> StepResult<S::Error> {
        let dim = self.dim;
        let tab = self.tab;
        if self.fsal_pending {
            let f = tab.fsal_stage * dim;
            self.k.copy_within(f..f + dim, 0);
            self.fsal_pending = false;
        }
        let adaptive = tab.is_adaptive();
        let mut non_finite = 0u32;
        let mut stage_failures = 0u32;
        let mut last_stage_failure: Option<Outcome<S::Error>> = None;
        loop {
            if *attempts_left == 0 {
                return Err(Outcome::StepLimit { t_s: self.t });
            }
            *attempts_left -= 1;
            if 0.1 * self.h.abs() <= self.t.abs() * UROUND || self.h <= 0.0 {
                // A step size driven down by failing stages or non-finite estimates is that
                // failure, not an underflow.
                if let Some(o) = last_stage_failure.take() {
                    return Err(o);
                }
                if non_finite > 0 {
                    return Err(Outcome::NonFinite { t_s: self.t });
                }
                return Err(Outcome::StepUnderflow {
                    t_s: self.t,
                    h_s: self.h,
                });
            }
            let mut h = self.h;
            let mut last = false;
            // Hairer's 1 % rule, for the fixed step too: a tighter margin is below the round-off
            // accumulated in `t` and would leave a sliver step before `t_bound`.
            if self.t + 1.01 * h >= t_bound {
                h = t_bound - self.t;
                last = true;
            }
            self.stats.steps += 1;

            // Stages of the attempt. On the landing step the c = 1 stages are evaluated at
            // t_bound itself, never one rounding past it.
            let t_start = self.t;
            let stage_time = |c: f64| {
                if last && c == 1.0 {
                    t_bound
                } else {
                    t_start + c * h
                }
            };
            let mut fsal_done = false;
            let mut stage_failure = None;
            for s in 1..tab.step_stages {
                let r = if s == tab.fsal_stage {
                    self.form_solution(h);
                    fsal_done = true;
                    self.eval(stage_time(1.0), Slot::New, s)
                } else {
                    self.stage_state(s, h, false);
                    self.eval(stage_time(tab.c[s]), Slot::Stage, s)
                };
                if let Err(o) = r {
                    stage_failure = Some(o);
                    break;
                }
            }
            if let Some(o) = stage_failure {
                // A trial stage can leave the model's domain (below the surface, say) only
                // because the step is too long: shrink it, a bounded number of times.
                stage_failures += 1;
                if !adaptive || stage_failures > MAX_NON_FINITE_RETRIES {
                    return Err(o);
                }
                last_stage_failure = Some(o);
                self.h = h * self.opts.controller.fac_min;
                self.rejected_last = true;
                if self.stats.accepted > 0 {
                    self.stats.rejected += 1;
                }
                continue;
            }
            if !fsal_done {
                self.form_solution(h);
            }

            // Error control.
            let mut fac = 1.0;
            if adaptive {
                let err = self.error_norm(h);
                if !err.is_finite() {
                    non_finite += 1;
                    if non_finite > MAX_NON_FINITE_RETRIES {
                        return Err(Outcome::NonFinite { t_s: self.t });
                    }
                    self.h = h * self.opts.controller.fac_min;
                    self.rejected_last = true;
                    if self.stats.accepted > 0 {
                        self.stats.rejected += 1;
                    }
                    continue;
                }
                non_finite = 0;
                let (f, fac11) = self.opts.controller.factor(err, self.err_old);
                if err > 1.0 {
                    self.h = h / self.opts.controller.reject_factor(fac11);
                    self.rejected_last = true;
                    if self.stats.accepted > 0 {
                        self.stats.rejected += 1;
                    }
                    continue;
                }
                fac = f;
                self.err_old = err.max(1e-4);
            }
            if !all_finite(&self.y_new) {
                return Err(Outcome::NonFinite { t_s: self.t });
            }

            // Accept.
            self.stats.accepted += 1;
            let t_new = if last { t_bound } else { self.t + h };
            if !fsal_done {
                self.eval(t_new, Slot::New, tab.fsal_stage)?;
            }
            self.t_prev = self.t;
            self.t = t_new;
            std::mem::swap(&mut self.y_prev, &mut self.y);
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.fsal_pending = true;
            self.dense_valid = false;
            self.has_step = true;
            if adaptive {
                let mut h_new = (h / fac).min(self.opts.h_max_s);
                if self.rejected_last {
                    h_new = h_new.min(h);
                }
                self.h = h_new;
            }
            self.rejected_last = false;
            return Ok(());
        }
    }

    /// `y_new = y + h * sum_j b_j k_j` (the FSAL stage excluded: it is `f(y_new)` itself).
    #[inline]
    fn form_solution(&mut self, h: f64) {
        let fsal = self.tab.fsal_stage;
        lincomb(
            &mut self.y_new,
            Some(&self.y),
            h,
            &self.tab.b[..fsal],
            &self.k,
            self.dim,
        );
    }

    /// Computes the dense-output coefficients of the last accepted step (once per step),
    /// evaluating the extra stages the method needs.
    ///
    /// # Errors
    /// The system's error in an extra stage.
    pub fn prepare_dense(&mut self) -> StepResult<S::Error> {
        if self.dense_valid || !self.has_step {
            return Ok(());
        }
        let dim = self.dim;
        let tab = self.tab;
        let h = self.t - self.t_prev;
        if self.opts.dense == DenseOutput::SecondOrderHermite {
            let f1 = &self.k[tab.fsal_stage * dim..(tab.fsal_stage + 1) * dim];
            second_order_hermite(
                &self.y_prev,
                &self.y,
                &self.k[..dim],
                f1,
                h,
                &mut self.dense,
            );
            self.dense_valid = true;
            return Ok(());
        }
        for s in tab.fsal_stage + 1..tab.total_stages {
            self.stage_state(s, h, true);
            self.eval(self.t_prev + tab.c[s] * h, Slot::Stage, s)?;
            self.stats.dense_evaluations += 1;
        }
        let f = tab.fsal_stage * dim;
        let (r, rest) = self.dense.split_at_mut(4 * dim);
        for i in 0..dim {
            let r2 = self.y[i] - self.y_prev[i];
            let r3 = h * self.k[i] - r2;
            r[i] = self.y_prev[i];
            r[dim + i] = r2;
            r[2 * dim + i] = r3;
            r[3 * dim + i] = r2 - h * self.k[f + i] - r3;
        }
        let n = tab.total_stages;
        for (m, row) in tab.dense_rows.chunks_exact(n).enumerate() {
            lincomb(
                &mut rest[m * dim..(m + 1) * dim],
                None,
                h,
                row,
                &self.k,
                dim,
            );
        }
        self.dense_valid = true;
        Ok(())
    }

    /// The dense-output coefficients of the last accepted step: `(t_start, t_end, coefficients)`,
    /// with `coefficients` holding `dense_coefficients()` vectors of length `dim`, evaluated by
    /// [`dense_eval`] at `s = (t - t_start) / (t_end - t_start)`.
    ///
    /// # Errors
    /// The system's error in an extra stage.
    pub fn dense_coefficients(&mut self) -> Result<DenseStep<'_>, Outcome<S::Error>> {
        self.prepare_dense()?;
        Ok((self.t_prev, self.t, &self.dense))
    }

    /// Writes the dense-output state at `t` (within the last accepted step) into `out`.
    /// At the step's ends it returns the step's states exactly.
    ///
    /// # Errors
    /// The system's error in an extra stage.
    pub fn dense_into(&mut self, t: f64, out: &mut [f64]) -> StepResult<S::Error> {
        if t == self.t || !self.has_step {
            out.copy_from_slice(&self.y);
            return Ok(());
        }
        if t == self.t_prev {
            out.copy_from_slice(&self.y_prev);
            return Ok(());
        }
        self.prepare_dense()?;
        let s = (t - self.t_prev) / (self.t - self.t_prev);
        dense_eval(&self.dense, self.dim, s, out);
        Ok(())
    }

    /// Integrates until `t >= t_end`, emitting the state at each of `samples[*next..]` that falls
    /// in the interval covered, and stopping at the first located event.
    ///
    /// - Steps never pass `t_bound >= t_end`: with `t_bound == t_end` the last step lands on
    ///   `t_end` exactly; with a later `t_bound` (e.g. the end of the whole run) the last step may
    ///   pass `t_end`, so the step sequence does not depend on `t_end`, and only samples
    ///   `<= t_end` are emitted; the rest are emitted by the next call from the same step.
    /// - `samples` must be sorted and not earlier than the start of the current step.
    /// - On [`Outcome::Event`] the integrator is rolled back to the event: its state is the dense
    ///   output at the located time (on the far side of the crossing, within the event's
    ///   tolerance) and `f` is re-evaluated there; the caller may then change the state with
    ///   [`Integrator::reset_state`] and continue.
    pub fn advance(
        &mut self,
        t_end: f64,
        t_bound: f64,
        samples: &[f64],
        next: &mut usize,
        events: &[Event<'_>],
        on_sample: &mut dyn FnMut(usize, f64, &[f64]),
    ) -> Outcome<S::Error> {
        // An event of the current step located beyond the previous call's end.
        if let Some((index, te)) = self.pending_event {
            if te <= t_end {
                self.pending_event = None;
                if let Err(o) = self.emit_samples(samples, next, te, on_sample) {
                    return o;
                }
                if let Err(o) = self.roll_back_to(te) {
                    return o;
                }
                return Outcome::Event { index, t_s: te };
            }
        }
        // Samples of the current step left over from the previous call.
        if let Err(o) = self.emit_samples(samples, next, t_end.min(self.t), on_sample) {
            return o;
        }
        let mut attempts_left = self.opts.max_steps;
        let bound = t_bound.max(t_end);
        // Event values at the current state; updated after every accepted step.
        let mut g_prev = std::mem::take(&mut self.g_prev);
        g_prev.clear();
        g_prev.extend(events.iter().map(|e| (e.g)(self.t, &self.y)));
        let outcome = self.advance_loop(
            t_end,
            bound,
            samples,
            next,
            events,
            &mut g_prev,
            on_sample,
            &mut attempts_left,
        );
        self.g_prev = g_prev;
        outcome
    }

    fn advance_loop(
        &mut self,
        t_end: f64,
        bound: f64,
        samples: &[f64],
        next: &mut usize,
        events: &[Event<'_>],
        g_prev: &mut [f64],
        on_sample: &mut dyn FnMut(usize, f64, &[f64]),
        attempts_left: &mut u64,
    ) -> Outcome<S::Error> {
        while self.t < t_end {
            if let Err(o) = self.step_limited(bound, attempts_left) {
                return o;
            }
            // Events in (t_prev, t].
            let mut first: Option<(usize, f64)> = None;
            for (idx, e) in events.iter().enumerate() {
                let g1 = (e.g)(self.t, &self.y);
                if e.direction.crosses(g_prev[idx], g1) {
                    match self.locate(e, g_prev[idx], g1) {
                        Ok(te) => {
                            if first.is_none_or(|(_, tf)| te < tf) {
                                first = Some((idx, te));
                            }
                        }
                        Err(o) => return o,
                    }
                }
                g_prev[idx] = g1;
            }
            if let Some((index, te)) = first {
                if te <= t_end {
                    if let Err(o) = self.emit_samples(samples, next, te, on_sample) {
                        return o;
                    }
                    if let Err(o) = self.roll_back_to(te) {
                        return o;
                    }
                    return Outcome::Event { index, t_s: te };
                }
                // The step passed t_end and the crossing lies beyond it: report it from the
                // next call, before any further step.
                self.pending_event = Some((index, te));
            }
            if let Err(o) = self.emit_samples(samples, next, t_end.min(self.t), on_sample) {
                return o;
            }
        }
        Outcome::Finished
    }

    /// Emits samples with time `<= until` from the current step.
    fn emit_samples(
        &mut self,
        samples: &[f64],
        next: &mut usize,
        until: f64,
        on_sample: &mut dyn FnMut(usize, f64, &[f64]),
    ) -> StepResult<S::Error> {
        while *next < samples.len() && samples[*next] <= until {
            let ts = samples[*next];
            let mut out = std::mem::take(&mut self.y_out);
            let r = self.dense_into(ts, &mut out);
            if r.is_ok() {
                on_sample(*next, ts, &out);
            }
            self.y_out = out;
            r?;
            *next += 1;
        }
        Ok(())
    }

    /// Locates the crossing of `e` in the last step, returning a time on the far side of it.
    fn locate(&mut self, e: &Event<'_>, g0: f64, g1: f64) -> Result<f64, Outcome<S::Error>> {
        self.prepare_dense()?;
        let (t0, t1) = (self.t_prev, self.t);
        let h = t1 - t0;
        let dim = self.dim;
        let mut buf = std::mem::take(&mut self.y_out);
        let dense = &self.dense;
        let mut g = |t: f64| {
            dense_eval(dense, dim, (t - t0) / h, &mut buf);
            (e.g)(t, &buf)
        };
        let te = {
            let root = brent_root(&mut g, t0, t1, g0, g1, e.tol_s);
            // Step to the far side of the crossing so that the event does not fire again.
            let mut te = root;
            let far_positive = g1 > 0.0;
            let mut probe = e.tol_s.max(f64::EPSILON * t1.abs());
            for _ in 0..60 {
                let gv = g(te);
                if gv == 0.0 || (gv > 0.0) == far_positive {
                    break;
                }
                te = (root + probe).min(t1);
                probe *= 2.0;
            }
            te
        };
        self.y_out = buf;
        Ok(te)
    }

    /// Moves the integrator back to `te` within the last step (state from dense output).
    fn roll_back_to(&mut self, te: f64) -> StepResult<S::Error> {
        if te == self.t {
            return Ok(());
        }
        let mut out = std::mem::take(&mut self.y_new);
        let r = self.dense_into(te, &mut out);
        self.y_new = out;
        r?;
        self.t = te;
        let y_at = std::mem::take(&mut self.y_new);
        let r = self.reset_state(&y_at);
        self.y_new = y_at;
        r
    }
}

/// Number of dense-output coefficient vectors of `tab` with dense output `dense`.
fn dense_coefficients(tab: &Tableau, dense: DenseOutput) -> usize {
    match dense {
        DenseOutput::Method => tab.dense_coefficients(),
        DenseOutput::SecondOrderHermite => 6,
    }
}

/// The coefficients (Hairer's nested form, six vectors of length `dim`, evaluated by
/// [`dense_eval`]) of [`DenseOutput::SecondOrderHermite`] over a step of length `h` from state
/// `y0` with derivative `f0` to `y1` with derivative `f1`.
///
/// With `p(s) = r1 + s (r2 + (1-s) (r3 + s (r4 + (1-s) (r5 + s r6))))`, `r1..r4` make the cubic
/// Hermite polynomial of the end values and derivatives, and `s^2 (1-s)^2 (r5 + s r6)` changes
/// neither. In position, `r5` and `r6` set `p''` at the ends to `h^2 a`:
/// `p''(0) = 2 (r4 - r3) + 2 r5`, `p''(1) = -2 r3 - 4 r4 + 2 (r5 + r6)`. In velocity, `r6 = 0`
/// (a quartic) and `r5` sets the integral: the cubic integrates to `(v0 + v1)/2 + h (a0 - a1)/12`
/// and `s^2 (1-s)^2` to 1/30, so `r5 = 30 ((x1 - x0)/h - (v0 + v1)/2 - h (a0 - a1)/12)`.
fn second_order_hermite(y0: &[f64], y1: &[f64], f0: &[f64], f1: &[f64], h: f64, out: &mut [f64]) {
    let dim = y0.len();
    let (r1, rest) = out.split_at_mut(dim);
    let (r2, rest) = rest.split_at_mut(dim);
    let (r3, rest) = rest.split_at_mut(dim);
    let (r4, rest) = rest.split_at_mut(dim);
    let (r5, r6) = rest.split_at_mut(dim);
    r1.copy_from_slice(y0);
    let (inv_h, half_h2, h_12) = (1.0 / h, 0.5 * h * h, h / 12.0);
    let group = |v: &[f64], o: usize| -> [f64; 6] {
        let mut g = [0.0; 6];
        g.copy_from_slice(&v[o..o + 6]);
        g
    };
    for o in (0..dim).step_by(6) {
        let (y0, y1, f0, f1) = (group(y0, o), group(y1, o), group(f0, o), group(f1, o));
        // Rows r2..r6 of this spacecraft: position components 0..3, velocity components 3..6.
        let mut r = [[0.0; 6]; 5];
        for c in 0..3 {
            let q = c + 3;
            let d = y1[c] - y0[c];
            let p3 = h * f0[c] - d;
            let p4 = d - h * f1[c] - p3;
            let p5 = half_h2 * f0[q] + p3 - p4;
            (r[0][c], r[1][c], r[2][c], r[3][c]) = (d, p3, p4, p5);
            r[4][c] = half_h2 * f1[q] + p3 + 2.0 * p4 - p5;
            let dv = y1[q] - y0[q];
            let v3 = h * f0[q] - dv;
            (r[0][q], r[1][q], r[2][q]) = (dv, v3, dv - h * f1[q] - v3);
            r[3][q] = 30.0 * (d * inv_h - 0.5 * (y0[q] + y1[q]) - h_12 * (f0[q] - f1[q]));
            r[4][q] = 0.0;
        }
        for (row, out) in r
            .iter()
            .zip([&mut *r2, &mut *r3, &mut *r4, &mut *r5, &mut *r6])
        {
            out[o..o + 6].copy_from_slice(row);
        }
    }
}

#[derive(Clone, Copy)]
enum Slot {
    State,
    Stage,
    New,
}

swarm_model::avx2_dispatch! {
    /// Evaluates Hairer's nested dense-output polynomial
    /// `r1 + s (r2 + (1-s) (r3 + s (r4 + (1-s) (r5 + ...))))` at fraction `s` of the step, for
    /// coefficient vectors `coef` of length `dim` each.
    pub fn dense_eval(coef: &[f64], dim: usize, s: f64, out: &mut [f64]) = dense_eval_portable;
}

#[inline(always)]
fn dense_eval_portable(coef: &[f64], dim: usize, s: f64, out: &mut [f64]) {
    // Horner's rule element by element, CHUNK elements at a time held in registers; the same
    // operations in the same order as one pass over `out` per coefficient vector.
    const CHUNK: usize = 16;
    let s1 = 1.0 - s;
    let m = coef.len() / dim;
    let weight = |r: usize| if r.is_multiple_of(2) { s } else { s1 };
    let full = dim / CHUNK * CHUNK;
    for i0 in (0..full).step_by(CHUNK) {
        let mut acc = [0.0; CHUNK];
        acc.copy_from_slice(&coef[(m - 1) * dim + i0..(m - 1) * dim + i0 + CHUNK]);
        for r in (0..m - 1).rev() {
            // r is 0-based; Hairer's r_{r+1} is followed by s for odd r+1, (1-s) for even.
            let w = weight(r);
            let c = &coef[r * dim + i0..r * dim + i0 + CHUNK];
            for j in 0..CHUNK {
                acc[j] = c[j] + w * acc[j];
            }
        }
        out[i0..i0 + CHUNK].copy_from_slice(&acc);
    }
    let tail = &mut out[full..dim];
    tail.copy_from_slice(&coef[(m - 1) * dim + full..m * dim]);
    for r in (0..m - 1).rev() {
        let w = weight(r);
        for (o, c) in tail.iter_mut().zip(&coef[r * dim + full..(r + 1) * dim]) {
            *o = c + w * *o;
        }
    }
}

/// [`dense_eval`] for a state of fixed dimension `D` (the chief's hybrid elements), unrolled by
/// the compiler: the same numbers as `dense_eval(coef, D, s, out)`.
#[inline]
pub fn dense_eval_fixed<const D: usize>(coef: &[f64], s: f64) -> [f64; D] {
    let s1 = 1.0 - s;
    let m = coef.len() / D;
    let mut out = [0.0; D];
    out.copy_from_slice(&coef[(m - 1) * D..m * D]);
    for r in (0..m - 1).rev() {
        let w = if r.is_multiple_of(2) { s } else { s1 };
        let c = &coef[r * D..(r + 1) * D];
        for j in 0..D {
            out[j] = c[j] + w * out[j];
        }
    }
    out
}

swarm_model::avx2_dispatch! {
    /// The squared scaled errors `(e_i / (atol + rtol max(|y_i|, |y_new_i|)))^2` of the error
    /// vectors `e5` and (if not empty) `e3`, in place (Hairer's error norm, before the sums).
    pub(crate) fn scaled_squares(e5: &mut [f64], e3: &mut [f64], y: &[f64], y_new: &[f64], atol: f64, rtol: f64)
        = scaled_squares_portable;
}

/// [`scaled_squares`]' body: branch-free loops over zipped slices, which the compiler
/// vectorises (divisions included).
#[inline(always)]
fn scaled_squares_portable(
    e5: &mut [f64],
    e3: &mut [f64],
    y: &[f64],
    y_new: &[f64],
    atol: f64,
    rtol: f64,
) {
    let n = e5.len();
    let (y, y_new) = (&y[..n], &y_new[..n]);
    let inv = |a: f64, b: f64| 1.0 / (atol + rtol * a.abs().max(b.abs()));
    if e3.is_empty() {
        for ((e, a), b) in e5.iter_mut().zip(y).zip(y_new) {
            *e = (*e * inv(*a, *b)).powi(2);
        }
    } else {
        let e3 = &mut e3[..n];
        for (((e, f), a), b) in e5.iter_mut().zip(e3.iter_mut()).zip(y).zip(y_new) {
            let s = inv(*a, *b);
            *e = (*e * s).powi(2);
            *f = (*f * s).powi(2);
        }
    }
}

swarm_model::avx2_dispatch! {
    /// True if no component of `v` is infinite or NaN.
    fn all_finite(v: &[f64]) -> bool = all_finite_portable;
}

/// [`all_finite`]'s body: the exponent field of every component compared with all ones, in a
/// branch-free loop the compiler vectorises.
#[inline(always)]
fn all_finite_portable(v: &[f64]) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let mut bad = 0u64;
    for x in v {
        bad |= u64::from(x.to_bits() & EXPONENT == EXPONENT);
    }
    bad == 0
}

swarm_model::avx2_dispatch! {
    /// `out = base + h * sum_j c_j k_j` over the nonzero `c_j` (`base` absent: zero), with `k`
    /// the stage matrix of vectors of length `dim`.
    pub(crate) fn lincomb(out: &mut [f64], base: Option<&[f64]>, h: f64, c: &[f64], k: &[f64], dim: usize)
        = lincomb_portable;
}

/// [`lincomb`]'s body. Terms are applied four at a time in one pass over `out`, which the
/// compiler vectorises; no allocation.
#[inline(always)]
fn lincomb_portable(
    out: &mut [f64],
    base: Option<&[f64]>,
    h: f64,
    c: &[f64],
    k: &[f64],
    dim: usize,
) {
    let mut terms: [(f64, usize); 16] = [(0.0, 0); 16];
    let mut nt = 0;
    for (j, cj) in c.iter().enumerate() {
        if *cj != 0.0 {
            terms[nt] = (h * cj, j);
            nt += 1;
        }
    }
    let out = &mut out[..dim];
    let mut groups = terms[..nt].chunks(4);
    // The first group adds to `base` (or to zero) directly: the same sums as copying `base` into
    // `out` first, without the copy.
    match (groups.next(), base) {
        (None, Some(b)) => out.copy_from_slice(&b[..dim]),
        (None, None) => out.fill(0.0),
        (Some(g), Some(b)) => add_terms(out, g, k, dim, |i, _| b[i]),
        (Some(g), None) => add_terms(out, g, k, dim, |_, _| 0.0),
    }
    for g in groups {
        add_terms(out, g, k, dim, |_, o| o);
    }
}

/// `out[i] = start(i, out[i]) + sum_g a_g k_{j_g}[i]` for a group of up to four terms `(a, j)`.
#[inline(always)]
fn add_terms(
    out: &mut [f64],
    g: &[(f64, usize)],
    k: &[f64],
    dim: usize,
    start: impl Fn(usize, f64) -> f64,
) {
    let kv = |j: usize| &k[j * dim..(j + 1) * dim];
    match *g {
        [(a0, j0), (a1, j1), (a2, j2), (a3, j3)] => {
            let (k0, k1, k2, k3) = (kv(j0), kv(j1), kv(j2), kv(j3));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i] + a2 * k2[i] + a3 * k3[i]);
            }
        }
        [(a0, j0), (a1, j1), (a2, j2)] => {
            let (k0, k1, k2) = (kv(j0), kv(j1), kv(j2));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i] + a2 * k2[i]);
            }
        }
        [(a0, j0), (a1, j1)] => {
            let (k0, k1) = (kv(j0), kv(j1));
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + (a0 * k0[i] + a1 * k1[i]);
            }
        }
        [(a0, j0)] => {
            let k0 = kv(j0);
            for (i, o) in out.iter_mut().enumerate() {
                *o = start(i, *o) + a0 * k0[i];
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [-1, 1) from a fixed-seed LCG (no dependency on an RNG crate).
    fn uniform(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// The dispatched kernels (AVX2 on a CPU that has it) give the baseline copies' numbers bit
    /// for bit, over the shapes the integrators use (DOP853: 16 stages, 8 dense vectors).
    #[test]
    fn kernel_copies_agree_bit_for_bit() {
        for dim in [6, 12, 190, 192, 384] {
            let k = uniform(16 * dim, dim as u64);
            let base = uniform(dim, 7);
            let mut c = uniform(16, 3);
            c[2] = 0.0;
            c[5] = 0.0;
            for nc in [1, 3, 9, 12, 16] {
                for b in [Some(&base[..]), None] {
                    let (mut x, mut y) = (vec![0.0; dim], vec![0.0; dim]);
                    lincomb(&mut x, b, 0.37, &c[..nc], &k, dim);
                    lincomb_portable(&mut y, b, 0.37, &c[..nc], &k, dim);
                    assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
                }
            }
            let coef = uniform(8 * dim, 11);
            let (mut x, mut y) = (vec![0.0; dim], vec![0.0; dim]);
            dense_eval(&coef, dim, 0.3, &mut x);
            dense_eval_portable(&coef, dim, 0.3, &mut y);
            assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
        let coef = uniform(42, 5);
        let mut x = [0.0; 6];
        dense_eval(&coef, 6, 0.61, &mut x);
        assert_eq!(x, dense_eval_fixed::<6>(&coef, 0.61));
    }

    /// The error-norm kernel equals the scalar formula bit for bit (AVX2 copy or not), with
    /// and without the second estimate; the finiteness check sees every infinity and NaN.
    #[test]
    fn error_kernels_match_the_scalar_formulas() {
        let (atol, rtol) = (1e-7, 1e-10);
        for dim in [6, 190, 384] {
            let (y, y_new, e) = (uniform(dim, 1), uniform(dim, 2), uniform(dim, 3));
            let want: Vec<f64> = (0..dim)
                .map(|i| (e[i] * (1.0 / (atol + rtol * y[i].abs().max(y_new[i].abs())))).powi(2))
                .collect();
            let (mut e5, mut e3) = (e.clone(), e.clone());
            scaled_squares(&mut e5, &mut e3, &y, &y_new, atol, rtol);
            let mut alone = e.clone();
            scaled_squares(&mut alone, &mut [], &y, &y_new, atol, rtol);
            for got in [&e5, &e3, &alone] {
                assert!(got
                    .iter()
                    .zip(&want)
                    .all(|(p, q)| p.to_bits() == q.to_bits()));
            }
            let mut v = uniform(dim, 4);
            assert!(all_finite(&v) && all_finite_portable(&v));
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                for at in [0, dim / 2, dim - 1] {
                    let keep = v[at];
                    v[at] = bad;
                    assert!(!all_finite(&v) && !all_finite_portable(&v), "{bad} at {at}");
                    v[at] = keep;
                }
            }
        }
    }

    /// The largest position and velocity error of the second-order Hermite output over one step
    /// `[t0, t0 + h]` of a trajectory given by `state(t) -> ([r, v], [v, a])`.
    fn hermite_error(h: f64, t0: f64, state: &dyn Fn(f64) -> ([f64; 6], [f64; 6])) -> (f64, f64) {
        let (y0, f0) = state(t0);
        let (y1, f1) = state(t0 + h);
        let mut coef = vec![0.0; 36];
        second_order_hermite(&y0, &y1, &f0, &f1, h, &mut coef);
        let (mut ep, mut ev) = (0.0f64, 0.0f64);
        for i in 1..40 {
            let s = f64::from(i) / 40.0;
            let mut y = [0.0; 6];
            dense_eval(&coef, 6, s, &mut y);
            let (exact, _) = state(t0 + s * h);
            for c in 0..3 {
                ep = ep.max((y[c] - exact[c]).abs());
                ev = ev.max((y[c + 3] - exact[c + 3]).abs());
            }
        }
        (ep, ev)
    }

    /// The interpolant reproduces a quintic trajectory exactly, in position and in velocity (a
    /// quartic), to rounding.
    #[test]
    fn second_order_hermite_is_exact_for_quintics() {
        let p = uniform(18, 21);
        let poly = |t: f64| {
            let mut y = [0.0; 6];
            let mut f = [0.0; 6];
            for c in 0..3 {
                let q = &p[6 * c..6 * c + 6];
                // x = sum q_k t^k, k = 0..5; v = x'; a = x''.
                let x: f64 = (0..6).map(|k| q[k] * t.powi(k as i32)).sum();
                let v: f64 = (1..6).map(|k| k as f64 * q[k] * t.powi(k as i32 - 1)).sum();
                let a: f64 = (2..6)
                    .map(|k| (k * (k - 1)) as f64 * q[k] * t.powi(k as i32 - 2))
                    .sum();
                (y[c], y[c + 3], f[c], f[c + 3]) = (x, v, v, a);
            }
            (y, f)
        };
        let (ep, ev) = hermite_error(0.8, 0.3, &poly);
        assert!(ep < 1e-14 && ev < 1e-14, "position {ep:e}, velocity {ev:e}");
    }

    /// On a harmonic oscillator the position error falls as h^6 and the velocity error as h^5
    /// (fitted over h = 0.4, 0.2, 0.1 rad; measured 6.0 and 5.0).
    #[test]
    fn second_order_hermite_converges_at_orders_6_and_5() {
        let osc = |t: f64| {
            let (s, c) = t.sin_cos();
            let r = [c, 0.5 * s, -0.25 * c];
            let v = [-s, 0.5 * c, 0.25 * s];
            let a = [-r[0], -r[1], -r[2]];
            (
                [r[0], r[1], r[2], v[0], v[1], v[2]],
                [v[0], v[1], v[2], a[0], a[1], a[2]],
            )
        };
        let hs = [0.4, 0.2, 0.1];
        let errs: Vec<(f64, f64)> = hs.iter().map(|&h| hermite_error(h, 1.1, &osc)).collect();
        let order = |e0: f64, e1: f64| (e0 / e1).log2();
        for w in errs.windows(2) {
            let (op, ov) = (order(w[0].0, w[1].0), order(w[0].1, w[1].1));
            assert!((5.8..6.2).contains(&op), "position order {op}");
            assert!((4.8..5.2).contains(&ov), "velocity order {ov}");
        }
    }
}
