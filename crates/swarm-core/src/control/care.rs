//! The continuous algebraic Riccati equation `A'P + PA - P B R^-1 B' P + Q = 0`: its
//! stabilising solution by the matrix sign function of the Hamiltonian, refined by
//! Newton-Kleinman iterations.
//!
//! Method:
//! 1. **Balancing.** The state is scaled by `D = diag(Q_ii^-1/2)` (1 where `Q_ii = 0`) and the
//!    Hamiltonian by the symplectic scalar `s = sqrt(|G| / |Q|)`, `G = B R^-1 B'`, so that a
//!    dimensional problem such as HCW (entries from n^4 ~ 1e-12 to n^-2 ~ 1e6) becomes O(1).
//! 2. **Sign function** (Roberts; Byers 1987): Newton's iteration
//!    `Z <- (c Z + (c Z)^-1) / 2` on `H = [A, -G; -Q, -A']` with determinant scaling
//!    `c = |det Z|^(-1/2n)`, until the relative change is below 1e-13. With `W = sign(H)`, the
//!    stabilising `P` solves the overdetermined `[W12; W22 + I] P = -[W11 + I; W21]` (least
//!    squares by SVD).
//! 3. **Newton-Kleinman refinement:** `(A - GP)' X + X (A - GP) = -(Q + P G P)`, each Lyapunov
//!    equation solved through its Kronecker form, until the correction stops shrinking.
//! 4. **Checks:** `P` symmetric, `A - GP` Hurwitz, relative residual reported.
//!
//! A problem without a stabilising solution (an uncontrollable unstable mode, Hamiltonian
//! eigenvalues on the imaginary axis) is an error, never a panic.

pub use nalgebra::DMatrix;
use nalgebra::DVector;

/// Why the Riccati equation could not be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CareError {
    /// The matrices have inconsistent shapes.
    #[error("matrix shapes are inconsistent: {0}")]
    Shape(String),
    /// A matrix has a NaN or infinite entry.
    #[error("matrix {0} has a non-finite entry")]
    NonFinite(&'static str),
    /// R is not symmetric positive definite.
    #[error("R is not symmetric positive definite")]
    RNotPositiveDefinite,
    /// A matrix that had to be inverted was singular (eigenvalues of the Hamiltonian on the
    /// imaginary axis: no stabilising solution).
    #[error("singular matrix in {0}: the Hamiltonian has eigenvalues on the imaginary axis")]
    Singular(&'static str),
    /// The sign iteration did not converge.
    #[error("matrix sign iteration did not converge in {0} iterations")]
    NotConverged(usize),
    /// The solution does not stabilise `A - B K`.
    #[error("the solution is not stabilising (closed-loop eigenvalue with real part {0:e})")]
    NotStabilising(f64),
}

/// The solution of a CARE with its quality.
#[derive(Clone, Debug, PartialEq)]
pub struct CareSolution {
    /// The stabilising solution P (symmetric).
    pub p: DMatrix<f64>,
    /// The optimal gain `K = R^-1 B' P` (the control is `u = -K x`).
    pub k: DMatrix<f64>,
    /// `|A'P + PA - PGP + Q|_F / (|A'P|_F + |PA|_F + |PGP|_F + |Q|_F)`.
    pub residual_relative: f64,
    /// Sign-function iterations.
    pub sign_iterations: usize,
    /// Newton-Kleinman refinement steps.
    pub newton_steps: usize,
    /// The largest real part of the closed-loop eigenvalues (negative) [1/s].
    pub max_closed_loop_real: f64,
}

/// Sign-iteration limit.
const SIGN_MAX_ITERATIONS: usize = 100;
/// Relative change that ends the sign iteration.
const SIGN_TOLERANCE: f64 = 1e-13;
/// Below this relative change determinant scaling is switched off (quadratic convergence).
const SIGN_SCALING_OFF: f64 = 1e-2;
/// Newton-Kleinman refinement limit.
const NEWTON_MAX_STEPS: usize = 8;

fn check_finite(name: &'static str, m: &DMatrix<f64>) -> Result<(), CareError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(CareError::NonFinite(name))
    }
}

/// The residual `A'P + PA - P G P + Q` and its relative size.
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let ap = a.transpose() * p;
    let pa = p * a;
    let pgp = p * g * p;
    let r = &ap + &pa - &pgp + q;
    let scale = ap.norm() + pa.norm() + pgp.norm() + q.norm();
    let rel = if scale > 0.0 {
        r.norm() / scale
    } else {
        r.norm()
    };
    (r, rel)
}

/// Solves `A'X + XA = -C` through the Kronecker form (small systems).
fn lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, CareError> {
    let n = a.nrows();
    let at = a.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    let m = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = DVector::from_column_slice((-c).as_slice());
    let x = m
        .lu()
        .solve(&rhs)
        .ok_or(CareError::Singular("the Lyapunov equation"))?;
    Ok(DMatrix::from_column_slice(n, n, x.as_slice()))
}

/// The matrix sign function of `h` by scaled Newton iteration; returns it with the iteration
/// count.
fn sign_function(h: &DMatrix<f64>) -> Result<(DMatrix<f64>, usize), CareError> {
    let nn = h.nrows() as f64;
    let mut z = h.clone();
    let mut scaling = true;
    for it in 1..=SIGN_MAX_ITERATIONS {
        let lu = z.clone().lu();
        // |det Z|^(-1/N) from the LU diagonal, in logarithms (no overflow).
        let c = if scaling {
            let log_det: f64 = lu.u().diagonal().iter().map(|d| d.abs().ln()).sum();
            (-log_det / nn).exp()
        } else {
            1.0
        };
        let zi = lu
            .try_inverse()
            .ok_or(CareError::Singular("the sign iteration"))?;
        let next = (&z * c + zi / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return Err(CareError::Singular("the sign iteration"));
        }
        if change < SIGN_SCALING_OFF {
            scaling = false;
        }
        if change < SIGN_TOLERANCE {
            return Ok((z, it));
        }
    }
    Err(CareError::NotConverged(SIGN_MAX_ITERATIONS))
}

/// The stabilising solution of `A'P + PA - P B R^-1 B' P + Q = 0`.
///
/// # Errors
/// [`CareError`] for inconsistent or non-finite input, an R that is not positive definite, or a
/// problem without a stabilising solution.
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, CareError> {
    let n = a.nrows();
    let m = b.ncols();
    if n == 0 || a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(CareError::Shape(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?}",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    for (name, mat) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        check_finite(name, mat)?;
    }
    let q = (q + q.transpose()) * 0.5;
    let r_sym = (r + r.transpose()) * 0.5;
    let r_chol = r_sym.cholesky().ok_or(CareError::RNotPositiveDefinite)?;
    let r_inv_bt = r_chol.solve(&b.transpose());
    let g = b * &r_inv_bt;

    // 1. Balancing: x = D xh, then the symplectic scalar s.
    let d: DVector<f64> = DVector::from_iterator(
        n,
        (0..n).map(|i| {
            let qi = q[(i, i)];
            if qi > 0.0 {
                1.0 / qi.sqrt()
            } else {
                1.0
            }
        }),
    );
    let dm = DMatrix::from_diagonal(&d);
    let dinv = DMatrix::from_diagonal(&d.map(|v| 1.0 / v));
    let ah = &dinv * a * &dm;
    let gh = &dinv * &g * &dinv;
    let qh = &dm * &q * &dm;
    let s = if qh.norm() > 0.0 && gh.norm() > 0.0 {
        (gh.norm() / qh.norm()).sqrt()
    } else {
        1.0
    };
    let gs = &gh / s;
    let qs = &qh * s;

    // 2. Sign function of the balanced Hamiltonian.
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&ah);
    h.view_mut((0, n), (n, n)).copy_from(&(-&gs));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&qs));
    h.view_mut((n, n), (n, n)).copy_from(&(-ah.transpose()));
    let (w, sign_iterations) = sign_function(&h)?;
    let eye = DMatrix::<f64>::identity(n, n);
    let w11 = w.view((0, 0), (n, n)).into_owned();
    let w12 = w.view((0, n), (n, n)).into_owned();
    let w21 = w.view((n, 0), (n, n)).into_owned();
    let w22 = w.view((n, n), (n, n)).into_owned();
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(&w22 + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(&w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-&w21));
    let svd = lhs.svd(true, true);
    let mut pb = svd
        .solve(&rhs, 1e-14 * svd.singular_values.max())
        .map_err(|_| CareError::Singular("the invariant-subspace solve"))?;
    pb = (&pb + pb.transpose()) * 0.5;

    // 3. Newton-Kleinman refinement on the balanced problem (P_s = s-scaled P_hat).
    let mut newton_steps = 0;
    let mut last_change = f64::INFINITY;
    for _ in 0..NEWTON_MAX_STEPS {
        let acl = &ah - &gs * &pb;
        let c = &qs + &pb * &gs * &pb;
        let x = lyapunov(&acl, &c)?;
        let x = (&x + x.transpose()) * 0.5;
        let change = (&x - &pb).norm() / x.norm().max(f64::MIN_POSITIVE);
        newton_steps += 1;
        // Keep the step only while it helps (quadratic convergence, then round-off).
        if change >= last_change && change < 1e-10 {
            break;
        }
        pb = x;
        last_change = change;
        if change < 1e-15 {
            break;
        }
    }

    // Undo the scalings: P_hat = P_s / s, P = D^-1 P_hat D^-1.
    let p = &dinv * (&pb / s) * &dinv;
    let p = (&p + p.transpose()) * 0.5;
    check_finite("P", &p)?;
    let k = r_chol.solve(&(b.transpose() * &p));
    let (_, residual_relative) = care_residual(a, &g, &q, &p);
    let acl = a - b * &k;
    let max_real = acl
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if max_real.is_nan() || max_real >= 0.0 {
        return Err(CareError::NotStabilising(max_real));
    }
    Ok(CareSolution {
        p,
        k,
        residual_relative,
        sign_iterations,
        newton_steps,
        max_closed_loop_real: max_real,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar CARE `2 a p - b^2 p^2 / r + q = 0` has `p = r (a + sqrt(a^2 + b^2 q / r)) / b^2`.
    #[test]
    fn scalar_riccati_is_exact() {
        // Round-off of O(1) numbers.
        const REL: f64 = 1e-13;
        for (a, b, q, r) in [
            (1.0, 1.0, 1.0, 1.0),
            (-2.0, 0.5, 3.0, 0.1),
            (1e-3, 1e-6, 1.0, 1e-12),
        ] {
            let s = solve_care(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, b),
                &DMatrix::from_element(1, 1, q),
                &DMatrix::from_element(1, 1, r),
            )
            .unwrap();
            let exact = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
            assert!(
                (s.p[(0, 0)] - exact).abs() < REL * exact,
                "{a} {b}: {} vs {exact}",
                s.p[(0, 0)]
            );
        }
    }

    /// The double integrator with unit weights: `P = [[sqrt 3, 1], [1, sqrt 3]]`.
    #[test]
    fn double_integrator_is_exact() {
        const REL: f64 = 1e-13;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let r3 = 3f64.sqrt();
        let want = DMatrix::from_row_slice(2, 2, &[r3, 1.0, 1.0, r3]);
        assert!((&s.p - &want).norm() < REL * want.norm());
    }

    #[test]
    fn bad_problems_are_errors() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        // An unstable mode the input cannot reach: no stabilising solution.
        let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
        let q = DMatrix::identity(2, 2);
        let r = DMatrix::identity(1, 1);
        assert!(solve_care(&a, &b, &q, &r).is_err());
        assert!(matches!(
            solve_care(&a, &b, &q, &DMatrix::from_element(1, 1, -1.0)),
            Err(CareError::RNotPositiveDefinite)
        ));
        assert!(matches!(
            solve_care(&a, &b, &DMatrix::identity(3, 3), &r),
            Err(CareError::Shape(_))
        ));
        let mut bad = q.clone();
        bad[(0, 1)] = f64::NAN;
        assert!(matches!(
            solve_care(&a, &b, &bad, &r),
            Err(CareError::NonFinite("Q"))
        ));
    }
}
