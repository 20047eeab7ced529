//! Dense output of the last accepted step: the method's own interpolant or the second-order
//! Hermite one, and the evaluation of Hairer's nested polynomial.

use super::kernels::lincomb;
use super::{DenseStep, Integrator, Slot, StepResult};
use crate::integrate::options::DenseOutput;
use crate::integrate::outcome::Outcome;
use crate::integrate::tableau::Tableau;
use crate::integrate::OdeSystem;

impl<S: OdeSystem> Integrator<S> {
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
}

/// Number of dense-output coefficient vectors of `tab` with dense output `dense`.
pub(super) fn dense_coefficients(tab: &Tableau, dense: DenseOutput) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::solver::test_support::uniform;

    /// The dispatched evaluation (AVX2 on a CPU that has it) gives the baseline copy's numbers
    /// bit for bit (DOP853: 8 dense vectors), and the fixed-dimension copy the same numbers.
    #[test]
    fn dense_eval_copies_agree_bit_for_bit() {
        for dim in [6, 12, 190, 192, 384] {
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
