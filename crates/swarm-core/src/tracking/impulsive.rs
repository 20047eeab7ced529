//! A discrete LQR with impulsive delta-V inputs on the HCW model, and the discrete algebraic
//! Riccati equation (DARE) it needs.
//!
//! **Model.** Every `dt` the deputy gets an impulse `dv_k` (a jump of its LVLH velocity), then
//! coasts on the HCW equations: `e_{k+1} = Phi (e_k + G dv_k)`, `G = [0; I]`, so
//! `A = Phi(dt)` and `B = Phi(dt) G`, with `Phi` the HCW transition matrix of Eq. 4 (exact; no
//! discretisation error). `e` is the tracking error (deputy minus reference, [m, m/s]).
//!
//! **Cost.** `sum_k e_k' Q e_k + dv_k' R dv_k` with `Q = diag(1/p^2 I, 1/v^2 I)` and
//! `R = I / dv^2`: `p` [m], `v` [m/s] and `dv` [m/s] are the error and impulse sizes that cost
//! the same ([`ImpulsiveLqrWeights`]). The gain is `K = (R + B'PB)^-1 B'PA`, `dv_k = -K e_k`.
//!
//! **DARE.** `P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q`, solved by the structure-preserving
//! doubling algorithm (E. K.-W. Chu, H.-Y. Fan, W.-W. Lin, "A structure-preserving doubling
//! algorithm for continuous-time algebraic Riccati equations", Linear Algebra Appl. 396, 2005;
//! the discrete form of their Section 2): with `G_0 = B R^-1 B'`, `H_0 = Q`, `A_0 = A`,
//! `W = I + G_k H_k`,
//! `A_{k+1} = A_k W^-1 A_k`, `G_{k+1} = G_k + A_k W^-1 G_k A_k'`,
//! `H_{k+1} = H_k + A_k' H_k W^-1 A_k`, and `H_k -> P` quadratically. The HCW problem is first
//! made dimensionless (velocities and impulses in units of `n` metres), then the residual and
//! the closed-loop spectral radius are checked.

use crate::dynamics::hcw_closed_form;
use nalgebra::{Matrix3, Matrix6, Matrix6x3, SMatrix};

/// The gain matrix type (3 inputs x 6 states).
pub type Gain = SMatrix<f64, 3, 6>;

/// Why the DARE could not be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DareError {
    /// A matrix has a NaN or infinite entry.
    #[error("matrix {0} has a non-finite entry")]
    NonFinite(&'static str),
    /// A matrix that had to be inverted was singular.
    #[error("singular matrix in {0}")]
    Singular(&'static str),
    /// The doubling iteration did not converge.
    #[error("the doubling iteration did not converge in {0} steps")]
    NotConverged(usize),
    /// The closed loop is not stable.
    #[error("the solution is not stabilising (closed-loop spectral radius {0})")]
    NotStabilising(f64),
    /// Invalid design parameters.
    #[error("{0}")]
    Invalid(String),
}

/// The solution of a DARE with its quality.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DareSolution {
    /// The stabilising solution P (symmetric).
    pub p: Matrix6<f64>,
    /// `K = (R + B'PB)^-1 B'PA`.
    pub k: Gain,
    /// `|A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q|_F / (|A'PA|_F + |P|_F + |Q|_F)`.
    pub residual_relative: f64,
    /// Doubling steps.
    pub iterations: usize,
    /// Largest modulus of the eigenvalues of `A - B K` (< 1).
    pub spectral_radius: f64,
}

/// Doubling-step limit (convergence is quadratic; 30 steps cover a contraction of 2^-2^30).
const MAX_DOUBLING_STEPS: usize = 60;
/// Relative change of `H_k` that ends the iteration.
const DOUBLING_TOLERANCE: f64 = 1e-15;

fn finite<const R: usize, const C: usize>(
    name: &'static str,
    m: &SMatrix<f64, R, C>,
) -> Result<(), DareError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DareError::NonFinite(name))
    }
}

/// The DARE residual `A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q`, relative (see
/// [`DareSolution::residual_relative`]), and the gain.
pub fn dare_residual(
    a: &Matrix6<f64>,
    b: &Matrix6x3<f64>,
    q: &Matrix6<f64>,
    r: &Matrix3<f64>,
    p: &Matrix6<f64>,
) -> (f64, Option<Gain>) {
    let apa = a.transpose() * p * a;
    let s = r + b.transpose() * p * b;
    let Some(s_inv) = s.try_inverse() else {
        return (f64::INFINITY, None);
    };
    let k: Gain = s_inv * b.transpose() * p * a;
    let res = apa - p - a.transpose() * p * b * k + q;
    let scale = apa.norm() + p.norm() + q.norm();
    let rel = if scale > 0.0 {
        res.norm() / scale
    } else {
        res.norm()
    };
    (rel, Some(k))
}

/// The stabilising solution of `P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q` (see the module doc).
///
/// # Errors
/// [`DareError`] for non-finite input, a singular `R` or iteration matrix, no convergence, or a
/// solution that does not stabilise `A - B K`.
pub fn solve_dare(
    a: &Matrix6<f64>,
    b: &Matrix6x3<f64>,
    q: &Matrix6<f64>,
    r: &Matrix3<f64>,
) -> Result<DareSolution, DareError> {
    finite("A", a)?;
    finite("B", b)?;
    finite("Q", q)?;
    finite("R", r)?;
    let q = (q + q.transpose()) * 0.5;
    let r_inv = r.try_inverse().ok_or(DareError::Singular("R"))?;
    let mut ak = *a;
    let mut gk = b * r_inv * b.transpose();
    gk = (gk + gk.transpose()) * 0.5;
    let mut hk = q;
    let id = Matrix6::<f64>::identity();
    let mut iterations = 0;
    loop {
        if iterations == MAX_DOUBLING_STEPS {
            return Err(DareError::NotConverged(iterations));
        }
        iterations += 1;
        let w_inv = (id + gk * hk)
            .try_inverse()
            .ok_or(DareError::Singular("I + G H"))?;
        let a_next = ak * w_inv * ak;
        let mut g_next = gk + ak * w_inv * gk * ak.transpose();
        let mut h_next = hk + ak.transpose() * hk * w_inv * ak;
        g_next = (g_next + g_next.transpose()) * 0.5;
        h_next = (h_next + h_next.transpose()) * 0.5;
        let change = (h_next - hk).norm() / h_next.norm().max(f64::MIN_POSITIVE);
        ak = a_next;
        gk = g_next;
        hk = h_next;
        if !change.is_finite() {
            return Err(DareError::NonFinite("H_k"));
        }
        if change <= DOUBLING_TOLERANCE {
            break;
        }
    }
    let p = hk;
    let (residual_relative, k) = dare_residual(a, b, &q, r, &p);
    let k = k.ok_or(DareError::Singular("R + B'PB"))?;
    let closed = a - b * k;
    let spectral_radius = closed
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if spectral_radius.is_nan() || spectral_radius >= 1.0 {
        return Err(DareError::NotStabilising(spectral_radius));
    }
    Ok(DareSolution {
        p,
        k,
        residual_relative,
        iterations,
        spectral_radius,
    })
}

/// The error and impulse sizes that cost the same in the LQR (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpulsiveLqrWeights {
    /// Position error `p` [m] (`Q = I/p^2` on positions).
    pub position_m: f64,
    /// Velocity error `v` [m/s] (`Q = I/v^2` on velocities).
    pub velocity_m_s: f64,
    /// Impulse `dv` [m/s] (`R = I/dv^2`).
    pub delta_v_m_s: f64,
}

impl Default for ImpulsiveLqrWeights {
    /// 1 m, 1 mm/s and 1 mm/s (the velocity weight is about `n` times 1 m).
    fn default() -> Self {
        ImpulsiveLqrWeights {
            position_m: 1.0,
            velocity_m_s: 1e-3,
            delta_v_m_s: 1e-3,
        }
    }
}

/// The HCW transition matrix `Phi(t)` (Eq. 4), state `[x, y, z, x', y', z']`.
pub fn hcw_transition(n_rad_s: f64, t_s: f64) -> Matrix6<f64> {
    let mut phi = Matrix6::<f64>::zeros();
    for j in 0..6 {
        let mut e = [0.0; 6];
        e[j] = 1.0;
        let col = hcw_closed_form(n_rad_s, &e, t_s);
        for i in 0..6 {
            phi[(i, j)] = col[i];
        }
    }
    phi
}

/// The impulsive discrete LQR on the HCW model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpulsiveLqr {
    /// Mean motion of the model [rad/s].
    pub n_rad_s: f64,
    /// Time between impulses [s].
    pub dt_s: f64,
    /// Weights.
    pub weights: ImpulsiveLqrWeights,
    /// `A = Phi(dt)`.
    pub a: Matrix6<f64>,
    /// `B = Phi(dt) G`.
    pub b: Matrix6x3<f64>,
    /// The solution in SI units (`P` [1/m^2, ...], `K` [1/s, 1]).
    pub dare: DareSolution,
}

impl ImpulsiveLqr {
    /// Designs the controller for mean motion `n_rad_s` [rad/s], impulses every `dt_s` [s].
    ///
    /// # Errors
    /// Non-positive or non-finite parameters, or the DARE's error.
    pub fn design(
        n_rad_s: f64,
        dt_s: f64,
        weights: &ImpulsiveLqrWeights,
    ) -> Result<Self, DareError> {
        let w = weights;
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(n_rad_s) && ok(dt_s) && ok(w.position_m) && ok(w.velocity_m_s) && ok(w.delta_v_m_s))
        {
            return Err(DareError::Invalid(format!(
                "the impulsive LQR needs n, dt and the weights finite and > 0 (n = {n_rad_s}, \
                 dt = {dt_s}, weights {w:?})"
            )));
        }
        let n = n_rad_s;
        let a = hcw_transition(n, dt_s);
        let mut g = Matrix6x3::<f64>::zeros();
        for i in 0..3 {
            g[(3 + i, i)] = 1.0;
        }
        let b = a * g;
        // Dimensionless: x~ = S x with velocities / n, dv = n dv~.
        let s = Matrix6::from_diagonal(&nalgebra::Vector6::new(
            1.0,
            1.0,
            1.0,
            1.0 / n,
            1.0 / n,
            1.0 / n,
        ));
        let s_inv = Matrix6::from_diagonal(&nalgebra::Vector6::new(1.0, 1.0, 1.0, n, n, n));
        let (p2, v2, d2) = (
            w.position_m * w.position_m,
            w.velocity_m_s * w.velocity_m_s,
            w.delta_v_m_s * w.delta_v_m_s,
        );
        let q = Matrix6::from_diagonal(&nalgebra::Vector6::new(
            1.0 / p2,
            1.0 / p2,
            1.0 / p2,
            1.0 / v2,
            1.0 / v2,
            1.0 / v2,
        ));
        let r = Matrix3::identity() / d2;
        let a_s = s * a * s_inv;
        let b_s = s * b * n;
        let q_s = s_inv.transpose() * q * s_inv;
        let r_s = r * (n * n);
        let sol = solve_dare(&a_s, &b_s, &q_s, &r_s)?;
        // Back to SI: P = S' P~ S, K = n K~ S.
        let p = s.transpose() * sol.p * s;
        let k = sol.k * s * n;
        let (residual_relative, _) = dare_residual(&a, &b, &q, &r, &p);
        Ok(ImpulsiveLqr {
            n_rad_s,
            dt_s,
            weights: *weights,
            a,
            b,
            dare: DareSolution {
                p,
                k,
                residual_relative,
                ..sol
            },
        })
    }

    /// The commanded impulse `-K e` [m/s] for the tracking error `e` [m, m/s].
    #[inline]
    pub fn delta_v(&self, e: &[f64; 6]) -> [f64; 3] {
        let k = &self.dare.k;
        std::array::from_fn(|i| -(0..6).map(|j| k[(i, j)] * e[j]).sum::<f64>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::care::solve_care;
    use nalgebra::DMatrix;

    fn n_nominal() -> f64 {
        (crate::constants::MU_EARTH_M3_S2 / 6_878_137.0f64.powi(3)).sqrt()
    }

    /// The design at 10 impulses per orbit: residual at round-off (required < 1e-12), P
    /// symmetric positive definite, closed loop stable.
    #[test]
    fn dare_residual_is_round_off_and_the_loop_is_stable() {
        let n = n_nominal();
        let dt = std::f64::consts::TAU / n / 10.0;
        let c = ImpulsiveLqr::design(n, dt, &ImpulsiveLqrWeights::default()).unwrap();
        let d = c.dare;
        eprintln!(
            "residual {:e}, {} steps, spectral radius {}",
            d.residual_relative, d.iterations, d.spectral_radius
        );
        assert!(d.residual_relative < 1e-12, "{}", d.residual_relative);
        assert!(d.spectral_radius < 1.0);
        assert!((d.p - d.p.transpose()).norm() <= 1e-12 * d.p.norm());
        let eig = d.p.symmetric_eigen().eigenvalues;
        assert!(eig.iter().all(|&l| l > 0.0), "{eig:?}");
    }

    /// The doubling solution equals the fixed point of the Riccati recursion
    /// `P <- A'PA - A'PB (R + B'PB)^-1 B'PA + Q` iterated from Q (to 1e-9 relative).
    #[test]
    fn doubling_agrees_with_the_riccati_recursion() {
        let n = n_nominal();
        let c = ImpulsiveLqr::design(n, 600.0, &ImpulsiveLqrWeights::default()).unwrap();
        let w = c.weights;
        let q = Matrix6::from_diagonal(&nalgebra::Vector6::new(
            1.0,
            1.0,
            1.0,
            1.0 / (w.velocity_m_s * w.velocity_m_s),
            1.0 / (w.velocity_m_s * w.velocity_m_s),
            1.0 / (w.velocity_m_s * w.velocity_m_s),
        ));
        let r = Matrix3::identity() / (w.delta_v_m_s * w.delta_v_m_s);
        let mut p = q;
        for _ in 0..20_000 {
            let s = (r + c.b.transpose() * p * c.b).try_inverse().unwrap();
            p = c.a.transpose() * p * c.a
                - c.a.transpose() * p * c.b * s * c.b.transpose() * p * c.a
                + q;
        }
        let rel = (p - c.dare.p).norm() / p.norm();
        assert!(rel < 1e-9, "{rel}");
    }

    /// The solver against the CARE of control::care: sampling the continuous HCW problem with a
    /// zero-order hold (`A = Phi(dt)`, `B = int_0^dt Phi(s) ds G`, costs `Q dt` and `R dt`),
    /// the discrete solution tends to the continuous one at first order in `dt` (the distance
    /// halves when `dt` does; required below 1 % at 20 s). The impulsive problem itself has no
    /// such limit: an impulse removes a velocity error at once, so its `P_vv ~ R / dt`.
    #[test]
    fn sampled_continuous_problem_tends_to_the_care() {
        let n = n_nominal();
        let (a_c, _) = crate::control::lqr::hcw_matrices(n, true);
        let mut g = Matrix6x3::<f64>::zeros();
        for i in 0..3 {
            g[(3 + i, i)] = 1.0;
        }
        let g_c = DMatrix::from_iterator(6, 3, g.iter().copied());
        // Vadali et al.'s weights (control::lqr): a loop about as fast as the orbit, so that
        // 10-20 s samples resolve it.
        let (q_c, r_c) =
            crate::control::lqr::paper_weights(n, true, &crate::control::LqrWeights::PAPER);
        let p_c = solve_care(&a_c, &g_c, &q_c, &r_c).unwrap().p;
        let p_c = Matrix6::from_iterator(p_c.iter().copied());
        let mut errs = Vec::new();
        for dt in [20.0, 10.0] {
            let a = hcw_transition(n, dt);
            // Simpson's rule on 200 intervals (error ~ (n dt)^4 / 200^4, far below dt).
            let m = 200;
            let mut int = Matrix6::<f64>::zeros();
            for j in 0..=m {
                let w = if j == 0 || j == m {
                    1.0
                } else if j % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                int += hcw_transition(n, dt * j as f64 / m as f64) * w;
            }
            let b = int * (dt / (3.0 * m as f64)) * g;
            let q = Matrix6::from_iterator(q_c.iter().copied()) * dt;
            let r = Matrix3::from_iterator(r_c.iter().copied()) * dt;
            let sol = solve_dare(&a, &b, &q, &r).unwrap();
            assert!(sol.residual_relative < 1e-12, "{}", sol.residual_relative);
            errs.push((sol.p - p_c).norm() / p_c.norm());
        }
        eprintln!("relative distance to the CARE solution at dt = 20, 10 s: {errs:?}");
        assert!(errs[0] < 0.01, "{errs:?}");
        let ratio = errs[1] / errs[0];
        assert!((ratio - 0.5).abs() < 0.05, "{errs:?}");
    }

    /// On the HCW model itself the closed loop removes an initial error.
    #[test]
    fn the_loop_removes_an_error_on_the_hcw_model() {
        let n = n_nominal();
        let dt = std::f64::consts::TAU / n / 10.0;
        let c = ImpulsiveLqr::design(n, dt, &ImpulsiveLqrWeights::default()).unwrap();
        let mut e = [10.0, -20.0, 5.0, 0.01, 0.0, -0.005];
        for _ in 0..100 {
            let dv = c.delta_v(&e);
            let mut x = nalgebra::Vector6::from_row_slice(&e);
            for i in 0..3 {
                x[3 + i] += dv[i];
            }
            let y = c.a * x;
            e = std::array::from_fn(|i| y[i]);
        }
        assert!(e.iter().all(|v| v.abs() < 1e-6), "{e:?}");
    }

    #[test]
    fn bad_designs_are_errors() {
        let w = ImpulsiveLqrWeights {
            delta_v_m_s: 0.0,
            ..ImpulsiveLqrWeights::default()
        };
        assert!(matches!(
            ImpulsiveLqr::design(1e-3, 600.0, &w),
            Err(DareError::Invalid(_))
        ));
        assert!(ImpulsiveLqr::design(f64::NAN, 600.0, &ImpulsiveLqrWeights::default()).is_err());
        let a = Matrix6::<f64>::identity() * f64::NAN;
        assert_eq!(
            solve_dare(
                &a,
                &Matrix6x3::zeros(),
                &Matrix6::identity(),
                &Matrix3::identity()
            ),
            Err(DareError::NonFinite("A"))
        );
    }
}
