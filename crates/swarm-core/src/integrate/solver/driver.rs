//! The driver loop: steps up to a bound, emits dense samples and locates events.

use super::{dense_eval, Integrator, StepResult};
use crate::integrate::event::{brent_root, Event};
use crate::integrate::outcome::Outcome;
use crate::integrate::OdeSystem;

impl<S: OdeSystem> Integrator<S> {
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
