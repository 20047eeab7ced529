//! One accepted step: the initial step size, the stage loop, the error norm and the step-size
//! controller (Hairer's `dopri5.f` / `dop853.f`).

use super::kernels::{all_finite, lincomb, scaled_squares};
use super::{Integrator, Slot, StepResult, MAX_NON_FINITE_RETRIES, UROUND};
use crate::integrate::options::{ErrorNorm, Tolerance};
use crate::integrate::outcome::Outcome;
use crate::integrate::tableau::ErrorEstimator;
use crate::integrate::OdeSystem;

impl<S: OdeSystem> Integrator<S> {
    /// Hairer's initial step-size estimate (`hinit` of `dopri5.f` / `dop853.f`).
    pub(super) fn initial_step(&mut self) -> Result<f64, Outcome<S::Error>> {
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
    pub(super) fn stage_state(&mut self, s: usize, h: f64, from_prev: bool) {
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

    pub(super) fn step_limited(
        &mut self,
        t_bound: f64,
        attempts_left: &mut u64,
    ) -> StepResult<S::Error> {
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
}
