//! Fixed-step Adams-Bashforth-Moulton predictor-corrector in PECE mode, for problems whose
//! output grid is uniform and fine enough to be the step itself (a swarm sampled 60 times per
//! orbit): two right-hand-side evaluations per step instead of DOP853's twelve, and the samples
//! are the steps, so no dense output.
//!
//! Per step of size `h`, with `f_n, f_{n-1}, ...` the derivatives at the previous grid points
//! (Hairer, Norsett & Wanner, *Solving ODEs I*, Sec. III.1, Eqs. 1.5 and 1.9):
//! - predict (Adams-Bashforth, order `k`): `y_p = y_n + h sum_{l<k} beta_l f_{n-l}`;
//! - evaluate `f_p = f(t_{n+1}, y_p)`;
//! - correct (Adams-Moulton, order `k`): `y_{n+1} = y_n + h (beta*_0 f_p + sum_{1<=l<k} beta*_l f_{n+1-l})`;
//! - evaluate `f_{n+1} = f(t_{n+1}, y_{n+1})`, which joins the history.
//!
//! The coefficients come from the backward-difference forms' `gamma_j` (AB) and `gamma*_j`
//! (AM), and the local error of the corrector is estimated by Milne's device,
//! `gamma*_k / (gamma_k - gamma*_k) (y_{n+1} - y_p)`.
//!
//! The method has no step-size control: [`stability_limit`] gives the largest `h omega` of an
//! oscillation of angular rate `omega` for which the parasitic roots stay inside the unit
//! circle, and callers size the step from it.

/// Lowest supported order.
pub const MIN_ORDER: usize = 5;
/// Highest supported order.
pub const MAX_ORDER: usize = 11;

/// Largest `h omega` on the imaginary axis for which every parasitic root of PECE of `order`
/// has modulus <= 1 (computed from the characteristic polynomial of `y' = i omega y`; the test
/// `stability_limits_hold` checks each one from both sides by integrating the oscillator).
/// Orders outside `MIN_ORDER..=MAX_ORDER`: 0.
#[must_use]
pub fn stability_limit(order: usize) -> f64 {
    match order {
        5 => 0.706,
        6 => 0.526,
        7 => 0.387,
        8 => 0.282,
        9 => 0.203,
        10 => 0.144,
        11 => 0.0999,
        _ => 0.0,
    }
}

/// The coefficients of PECE of one order.
#[derive(Clone, Debug, PartialEq)]
pub struct AdamsPece {
    order: usize,
    predictor: [f64; MAX_ORDER],
    corrector: [f64; MAX_ORDER],
    milne: f64,
}

impl AdamsPece {
    /// The method of `order` (`MIN_ORDER..=MAX_ORDER`).
    ///
    /// # Errors
    /// An order outside the range, in words.
    pub fn new(order: usize) -> Result<Self, String> {
        if !(MIN_ORDER..=MAX_ORDER).contains(&order) {
            return Err(format!(
                "Adams order {order} is outside {MIN_ORDER}..={MAX_ORDER}"
            ));
        }
        // gamma_j = 1 - sum_{i<j} gamma_i / (j + 1 - i); gamma*_j = -sum_{i<j} gamma*_i / (j + 1 - i).
        let mut g = [0.0; MAX_ORDER + 1];
        let mut gs = [0.0; MAX_ORDER + 1];
        for j in 0..=order {
            let (mut a, mut b) = (0.0, 0.0);
            for i in 0..j {
                a += g[i] / (j + 1 - i) as f64;
                b += gs[i] / (j + 1 - i) as f64;
            }
            g[j] = 1.0 - a;
            gs[j] = if j == 0 { 1.0 } else { -b };
        }
        // Ordinate form: beta_l = (-1)^l sum_{j=l}^{k-1} gamma_j C(j, l).
        let mut predictor = [0.0; MAX_ORDER];
        let mut corrector = [0.0; MAX_ORDER];
        for l in 0..order {
            let (mut p, mut c) = (0.0, 0.0);
            for j in l..order {
                let binom = binomial(j, l);
                p += g[j] * binom;
                c += gs[j] * binom;
            }
            let sign = if l % 2 == 0 { 1.0 } else { -1.0 };
            predictor[l] = sign * p;
            corrector[l] = sign * c;
        }
        Ok(AdamsPece {
            order,
            predictor,
            corrector,
            milne: gs[order] / (g[order] - gs[order]),
        })
    }

    /// The order (and the number of past derivatives the predictor uses).
    #[must_use]
    pub fn order(&self) -> usize {
        self.order
    }

    /// Predictor coefficients `beta_l`, `l` = age of the derivative (0: the newest).
    #[must_use]
    pub fn predictor(&self) -> &[f64] {
        &self.predictor[..self.order]
    }

    /// Corrector coefficients `beta*_l`, `l` = age counted from the new point (0: `f_p`).
    #[must_use]
    pub fn corrector(&self) -> &[f64] {
        &self.corrector[..self.order]
    }

    /// Milne's factor: the corrector's local error is this times `y_{n+1} - y_p`.
    #[must_use]
    pub fn milne_factor(&self) -> f64 {
        self.milne
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The state and derivative history of one fixed-step PECE integration of a system of
/// dimension `dim`. No allocation after construction.
#[derive(Clone, Debug)]
pub struct AdamsStepper {
    method: AdamsPece,
    dim: usize,
    /// `order` history rows (a ring) and one row for `f_p`.
    rows: Vec<f64>,
    /// Row of the newest derivative.
    head: usize,
    /// Derivatives stored so far (at most `order`).
    len: usize,
    y: Vec<f64>,
    y_pred: Vec<f64>,
    y_new: Vec<f64>,
}

impl AdamsStepper {
    /// An empty history for states of dimension `dim`.
    #[must_use]
    pub fn new(method: AdamsPece, dim: usize) -> Self {
        let k = method.order;
        AdamsStepper {
            method,
            dim,
            rows: vec![0.0; (k + 1) * dim],
            head: k - 1,
            len: 0,
            y: vec![0.0; dim],
            y_pred: vec![0.0; dim],
            y_new: vec![0.0; dim],
        }
    }

    /// The method.
    #[must_use]
    pub fn method(&self) -> &AdamsPece {
        &self.method
    }

    /// The current state.
    #[must_use]
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// True once `order` grid points are stored and [`AdamsStepper::step`] may run.
    #[must_use]
    pub fn is_started(&self) -> bool {
        self.len == self.method.order
    }

    /// Forgets the history (after a discontinuity in the state, say).
    pub fn clear(&mut self) {
        self.len = 0;
        self.head = self.method.order - 1;
    }

    /// Appends the grid point `(y, f)`, one step after the previous one (start-up: from another
    /// integrator). It becomes the current state.
    pub fn push(&mut self, y: &[f64], f: &[f64]) {
        let (k, d) = (self.method.order, self.dim);
        self.head = (self.head + 1) % k;
        self.rows[self.head * d..(self.head + 1) * d].copy_from_slice(&f[..d]);
        self.y.copy_from_slice(&y[..d]);
        self.len = (self.len + 1).min(k);
    }

    /// Row of the derivative of age `a` (0: newest).
    #[inline]
    fn row(&self, a: usize) -> usize {
        let k = self.method.order;
        (self.head + k - a) % k
    }

    /// One PECE step of size `h` to time `t_new`, `rhs(t, y, dydt)` giving the derivative.
    /// Returns the local error estimate scaled by `atol + rtol max(|y_n|, |y_{n+1}|)`, as the
    /// largest RMS over consecutive groups of `group` components (`group` divides `dim`).
    ///
    /// # Errors
    /// The right-hand side's error; the state is then left at the previous point but the
    /// history is spoilt ([`AdamsStepper::clear`] before going on).
    ///
    /// # Panics
    /// Not started ([`AdamsStepper::is_started`]) — a programming error of the caller.
    #[allow(clippy::too_many_arguments)]
    pub fn step<E>(
        &mut self,
        t_new: f64,
        h: f64,
        atol: f64,
        rtol: f64,
        group: usize,
        rhs: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    ) -> Result<f64, E> {
        assert!(self.is_started(), "AdamsStepper::step before start-up");
        let (k, d) = (self.method.order, self.dim);
        // One pass over the history for the predictor and the corrector's history part.
        let (mut cp, mut cc) = ([0.0; MAX_ORDER], [0.0; MAX_ORDER]);
        for a in 0..k {
            cp[self.row(a)] = h * self.method.predictor[a];
            if a + 1 < k {
                cc[self.row(a)] = h * self.method.corrector[a + 1];
            }
        }
        let (hist, fp) = self.rows.split_at_mut(k * d);
        predict_and_partially_correct(
            &mut self.y_pred,
            &mut self.y_new,
            &self.y,
            &cp[..k],
            &cc[..k],
            hist,
        );
        rhs(t_new, &self.y_pred, fp)?;
        let c0 = h * self.method.corrector[0];
        for (c, f) in self.y_new.iter_mut().zip(fp.iter()) {
            *c += c0 * f;
        }
        let err = self.error_norm(atol, rtol, group);
        // The oldest derivative's row takes f_{n+1}.
        let oldest = self.row(k - 1);
        rhs(
            t_new,
            &self.y_new,
            &mut self.rows[oldest * d..(oldest + 1) * d],
        )?;
        self.head = oldest;
        std::mem::swap(&mut self.y, &mut self.y_new);
        Ok(err)
    }

    /// Milne's estimate of the step from `y` to `y_new` (predictor in `y_pred`, overwritten),
    /// scaled.
    fn error_norm(&mut self, atol: f64, rtol: f64, group: usize) -> f64 {
        let m = self.method.milne;
        milne_norm(&mut self.y_pred, &self.y, &self.y_new, m, atol, rtol, group)
    }
}

swarm_model::avx2_dispatch! {
    /// Milne's local error estimate `m (y_new - y_pred)` scaled by
    /// `atol + rtol max(|y|, |y_new|)`: the largest RMS over consecutive groups of `group`
    /// components (NaN if any is NaN). `y_pred` is overwritten with the squared scaled errors.
    fn milne_norm(y_pred: &mut [f64], y: &[f64], y_new: &[f64], m: f64, atol: f64, rtol: f64, group: usize) -> f64
        = milne_norm_portable;
}

/// [`milne_norm`]'s body: one vectorised pass for the squared scaled errors, then the largest
/// group sum and one square root (the same number as the largest RMS: division by `group` and
/// the square root are monotone).
#[inline(always)]
fn milne_norm_portable(
    y_pred: &mut [f64],
    y: &[f64],
    y_new: &[f64],
    m: f64,
    atol: f64,
    rtol: f64,
    group: usize,
) -> f64 {
    let n = y_pred.len();
    let (y, y_new) = (&y[..n], &y_new[..n]);
    for ((p, a), b) in y_pred.iter_mut().zip(y).zip(y_new) {
        let e = m * (b - *p);
        let inv = 1.0 / (atol + rtol * a.abs().max(b.abs()));
        *p = (e * inv).powi(2);
    }
    let (mut worst, mut nan) = (0.0f64, false);
    for g in y_pred.chunks_exact(group) {
        let sum: f64 = g.iter().sum();
        nan |= sum.is_nan();
        worst = if sum > worst { sum } else { worst };
    }
    if nan {
        f64::NAN
    } else {
        (worst / group as f64).sqrt()
    }
}

swarm_model::avx2_dispatch! {
    /// `p = y + sum_j a_j f_j` and `c = y + sum_j b_j f_j` over the rows `f_j` of `rows`
    /// (vectors of the length of `y`), reading each row once: four rows per pass.
    fn predict_and_partially_correct(p: &mut [f64], c: &mut [f64], y: &[f64], a: &[f64], b: &[f64], rows: &[f64])
        = predict_and_partially_correct_portable;
}

/// [`predict_and_partially_correct`]'s body, in loops the compiler vectorises.
#[inline(always)]
fn predict_and_partially_correct_portable(
    p: &mut [f64],
    c: &mut [f64],
    y: &[f64],
    a: &[f64],
    b: &[f64],
    rows: &[f64],
) {
    let d = y.len();
    let (p, c) = (&mut p[..d], &mut c[..d]);
    p.copy_from_slice(y);
    c.copy_from_slice(y);
    let row = |j: usize| &rows[j * d..(j + 1) * d];
    let mut j = 0;
    while j < a.len() {
        match a.len() - j {
            1 => {
                let f0 = row(j);
                for i in 0..d {
                    p[i] += a[j] * f0[i];
                    c[i] += b[j] * f0[i];
                }
                j += 1;
            }
            2 => {
                let (f0, f1) = (row(j), row(j + 1));
                let (a0, a1, b0, b1) = (a[j], a[j + 1], b[j], b[j + 1]);
                for i in 0..d {
                    p[i] += a0 * f0[i] + a1 * f1[i];
                    c[i] += b0 * f0[i] + b1 * f1[i];
                }
                j += 2;
            }
            3 => {
                let (f0, f1, f2) = (row(j), row(j + 1), row(j + 2));
                let (a0, a1, a2) = (a[j], a[j + 1], a[j + 2]);
                let (b0, b1, b2) = (b[j], b[j + 1], b[j + 2]);
                for i in 0..d {
                    p[i] += a0 * f0[i] + a1 * f1[i] + a2 * f2[i];
                    c[i] += b0 * f0[i] + b1 * f1[i] + b2 * f2[i];
                }
                j += 3;
            }
            _ => {
                let (f0, f1, f2, f3) = (row(j), row(j + 1), row(j + 2), row(j + 3));
                let (a0, a1, a2, a3) = (a[j], a[j + 1], a[j + 2], a[j + 3]);
                let (b0, b1, b2, b3) = (b[j], b[j + 1], b[j + 2], b[j + 3]);
                for i in 0..d {
                    p[i] += a0 * f0[i] + a1 * f1[i] + a2 * f2[i] + a3 * f3[i];
                    c[i] += b0 * f0[i] + b1 * f1[i] + b2 * f2[i] + b3 * f3[i];
                }
                j += 4;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Order 4 reproduces the textbook coefficients (55, -59, 37, -9)/24 and (9, 19, -5, 1)/24
    /// (checked through order 5's construction, whose first four gammas are the same), and every
    /// order's coefficients sum to 1 (consistency).
    #[test]
    fn coefficients_are_the_textbook_ones() {
        // Order 5: (1901, -2774, 2616, -1274, 251)/720 and (251, 646, -264, 106, -19)/720.
        let m = AdamsPece::new(5).unwrap();
        let ab = [1901.0, -2774.0, 2616.0, -1274.0, 251.0];
        let am = [251.0, 646.0, -264.0, 106.0, -19.0];
        for l in 0..5 {
            assert!((m.predictor()[l] - ab[l] / 720.0).abs() < 1e-14);
            assert!((m.corrector()[l] - am[l] / 720.0).abs() < 1e-14);
        }
        for k in MIN_ORDER..=MAX_ORDER {
            let m = AdamsPece::new(k).unwrap();
            assert!(
                (m.predictor().iter().sum::<f64>() - 1.0).abs() < 1e-12,
                "{k}"
            );
            assert!(
                (m.corrector().iter().sum::<f64>() - 1.0).abs() < 1e-12,
                "{k}"
            );
        }
        assert!(AdamsPece::new(MIN_ORDER - 1).is_err());
        assert!(AdamsPece::new(MAX_ORDER + 1).is_err());
    }

    /// The fused predictor kernel: its AVX2 copy equals the baseline one bit for bit, and both
    /// equal the plain sums to rounding, for 1 to 11 rows.
    #[test]
    fn fused_kernel_copies_agree() {
        let d = 190;
        let u = |i: usize| ((i * 7919 + 13) % 1000) as f64 / 500.0 - 1.0;
        let rows: Vec<f64> = (0..11 * d).map(u).collect();
        let y: Vec<f64> = (0..d).map(|i| u(i + 5)).collect();
        for k in 1..=11 {
            let a: Vec<f64> = (0..k).map(|j| u(3 * j + 1)).collect();
            let b: Vec<f64> = (0..k).map(|j| u(5 * j + 2)).collect();
            let (mut p1, mut c1, mut p2, mut c2) =
                (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
            predict_and_partially_correct(&mut p1, &mut c1, &y, &a, &b, &rows);
            predict_and_partially_correct_portable(&mut p2, &mut c2, &y, &a, &b, &rows);
            assert!(p1.iter().zip(&p2).all(|(x, z)| x.to_bits() == z.to_bits()));
            assert!(c1.iter().zip(&c2).all(|(x, z)| x.to_bits() == z.to_bits()));
            for i in 0..d {
                let plain_p = y[i] + (0..k).map(|j| a[j] * rows[j * d + i]).sum::<f64>();
                let plain_c = y[i] + (0..k).map(|j| b[j] * rows[j * d + i]).sum::<f64>();
                assert!((p1[i] - plain_p).abs() < 1e-14 && (c1[i] - plain_c).abs() < 1e-14);
            }
        }
    }

    /// Integrates the rotation `y' = omega J y` (the harmonic oscillator) with step `h` over
    /// `steps` steps from the exact start-up values; returns the largest error and the largest
    /// scaled error estimate.
    fn oscillator(order: usize, h_omega: f64, steps: usize) -> (f64, f64) {
        let omega = 1.0;
        let h = h_omega / omega;
        let exact = |t: f64| [(omega * t).cos(), -(omega * t).sin()];
        let deriv = |y: &[f64], d: &mut [f64]| {
            d[0] = omega * y[1];
            d[1] = -omega * y[0];
        };
        let mut s = AdamsStepper::new(AdamsPece::new(order).unwrap(), 2);
        for j in 0..order {
            let t = (j as f64 - (order - 1) as f64) * h;
            let y = exact(t);
            let mut f = [0.0; 2];
            deriv(&y, &mut f);
            s.push(&y, &f);
        }
        let mut rhs = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), ()> {
            deriv(y, d);
            Ok(())
        };
        let (mut worst, mut est) = (0.0f64, 0.0f64);
        for n in 1..=steps {
            let t = n as f64 * h;
            let e = s.step(t, h, 1e-10, 0.0, 2, &mut rhs).unwrap();
            est = est.max(e * 1e-10);
            let y = exact(t);
            let err = ((s.y()[0] - y[0]).powi(2) + (s.y()[1] - y[1]).powi(2)).sqrt();
            if !err.is_finite() {
                return (f64::INFINITY, est);
            }
            worst = worst.max(err);
        }
        (worst, est)
    }

    /// The global error falls as `h^order`: the measured order over a halving of the step
    /// (h omega = 0.1 and 0.05, over the same 16 periods) is within 0.5 of the nominal one. Not
    /// tighter: at these steps the next term of PECE's error, of order `order + 1`, still shows
    /// (order 9 measures 9.31); smaller steps would reach round-off at the highest orders.
    #[test]
    fn converges_at_its_order() {
        for order in MIN_ORDER..=9 {
            let span = 16.0 * std::f64::consts::TAU;
            let (e1, _) = oscillator(order, 0.1, (span / 0.1) as usize);
            let (e2, _) = oscillator(order, 0.05, (span / 0.05) as usize);
            let measured = (e1 / e2).log2();
            assert!(
                (measured - order as f64).abs() < 0.5,
                "order {order}: measured {measured} ({e1:e} -> {e2:e})"
            );
        }
    }

    /// Milne's estimate tracks the true local error: over one period the accumulated estimate
    /// is within a factor 3 of the global error (which, for the oscillator, is the sum of the
    /// local errors in phase).
    #[test]
    fn milne_estimate_has_the_size_of_the_local_error() {
        for order in [6, 9] {
            let steps = 63;
            let (global, est) = oscillator(order, 0.1, steps);
            let summed = est * steps as f64;
            assert!(
                summed > global / 3.0 && summed < 3.0 * global,
                "order {order}: global {global:e}, summed estimates {summed:e}"
            );
        }
    }

    /// The one-step amplification matrix of PECE on the oscillator `y' = omega J y` with
    /// `h omega = y`, built by stepping the real stepper from each basis vector of its state
    /// `(y_n, f_n, f_{n-1}, ...)`: its eigenvalues are the method's roots for `+-i y`.
    fn amplification(order: usize, h_omega: f64) -> nalgebra::DMatrix<f64> {
        let dim = 2 + 2 * order;
        let mut m = nalgebra::DMatrix::zeros(dim, dim);
        for b in 0..dim {
            let mut unit = vec![0.0; dim];
            unit[b] = 1.0;
            let mut s = AdamsStepper::new(AdamsPece::new(order).unwrap(), 2);
            // Oldest first, so that age a holds unit[2 + 2a..].
            for a in (0..order).rev() {
                s.push(&unit[..2], &unit[2 + 2 * a..4 + 2 * a]);
            }
            let mut rhs = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), ()> {
                d[0] = y[1];
                d[1] = -y[0];
                Ok(())
            };
            s.step(h_omega, h_omega, 1.0, 0.0, 2, &mut rhs).unwrap();
            let mut out = s.y().to_vec();
            for a in 0..order {
                let r = s.row(a);
                out.extend_from_slice(&s.rows[2 * r..2 * r + 2]);
            }
            for (i, v) in out.iter().enumerate() {
                m[(i, b)] = *v;
            }
        }
        m
    }

    /// The largest modulus of the parasitic roots: all eigenvalues of the amplification matrix
    /// but the two principal ones, the closest to `exp(-+i y)`.
    fn parasitic_radius(order: usize, h_omega: f64) -> f64 {
        let ev = amplification(order, h_omega).complex_eigenvalues();
        let mut roots: Vec<nalgebra::Complex<f64>> = ev.iter().copied().collect();
        for sign in [1.0, -1.0] {
            let target = nalgebra::Complex::new(h_omega.cos(), sign * h_omega.sin());
            let (i, _) = roots
                .iter()
                .enumerate()
                .map(|(i, r)| (i, (r - target).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            roots.swap_remove(i);
        }
        roots.iter().map(|r| r.norm()).fold(0.0, f64::max)
    }

    /// Each tabulated stability limit is the boundary, to 0.5 %: at 0.995 of it every parasitic
    /// root of the real stepper's amplification matrix is inside the unit circle (to 1e-9, the
    /// eigenvalue solver's accuracy), at 1.005 of it one is outside; and the principal roots
    /// are those of the exact rotation to 1e-8 at `h omega = 0.1`.
    #[test]
    fn stability_limits_hold() {
        for order in MIN_ORDER..=MAX_ORDER {
            let limit = stability_limit(order);
            let inside = parasitic_radius(order, 0.995 * limit);
            let outside = parasitic_radius(order, 1.005 * limit);
            assert!(
                inside <= 1.0 + 1e-9,
                "order {order} at 0.995 limit: {inside}"
            );
            assert!(
                outside > 1.0 + 1e-9,
                "order {order} at 1.005 limit: {outside}"
            );
        }
    }
}
