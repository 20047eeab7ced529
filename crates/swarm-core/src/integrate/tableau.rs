//! Butcher tableaus of the explicit Runge-Kutta methods, with their error estimators and
//! dense-output coefficients, as data for the one generic stepper in [`super::solver`].

use super::coefficients::{dop853, dopri5};

/// How a method estimates its local error.
#[derive(Clone, Copy, Debug)]
pub enum ErrorEstimator {
    /// No estimate: the method runs with a fixed step.
    None,
    /// One embedded solution: `err_i = h * sum_j e_j k_j,i` (Hairer's `dopri5.f`).
    Embedded {
        /// Error weights `b - b_hat` over all stages.
        e: &'static [f64],
    },
    /// DOP853's blend of a 5th-order and a 3rd-order estimate (Hairer's `dop853.f`):
    /// `err = |h| * E5 / sqrt(n * (E5 + 0.01 * E3))`, with `E5`, `E3` the sums of squares of the
    /// scaled estimates.
    Dop853 {
        /// Weights of the 5th-order estimate.
        e5: &'static [f64],
        /// Weights of the 3rd-order estimate.
        e3: &'static [f64],
    },
}

/// An explicit Runge-Kutta method as data.
///
/// Stage `s` (0-based) is `k_s = f(t + c_s h, y + h sum_{j<s} a_sj k_j)`. The first
/// `step_stages` stages make a step attempt; stage `fsal_stage` is `f(t + h, y_new)`, computed
/// within the attempt when the error estimate needs it (DOPRI5) and after acceptance otherwise
/// (DOP853, RK4); the stages after it exist only for dense output and are computed only when a
/// dense value is asked for in that step.
#[derive(Clone, Copy, Debug)]
pub struct Tableau {
    /// Short name.
    pub name: &'static str,
    /// Order of the propagated solution.
    pub order: u32,
    /// The order used by Hairer's initial step-size estimate (`iord` in `hinit`).
    pub hinit_order: u32,
    /// Stages of one step attempt.
    pub step_stages: usize,
    /// Index of the stage equal to `f(t + h, y_new)`.
    pub fsal_stage: usize,
    /// All stages: step stages, the FSAL stage and the dense-output stages.
    pub total_stages: usize,
    /// Nodes `c`, one per stage.
    pub c: &'static [f64],
    /// Coefficients `a`, row-major, `total_stages` x `total_stages`.
    pub a: &'static [f64],
    /// Weights `b` of the propagated solution, one per stage.
    pub b: &'static [f64],
    /// Local error estimator.
    pub error: ErrorEstimator,
    /// Rows of the dense-output polynomial beyond the cubic Hermite part, row-major,
    /// `dense_rows.len() / total_stages` rows (Hairer's `rcont5..`).
    pub dense_rows: &'static [f64],
    /// Order of the dense output.
    pub dense_order: u32,
}

impl Tableau {
    /// Number of dense-output coefficient vectors (4 Hermite ones plus the extra rows).
    pub fn dense_coefficients(&self) -> usize {
        4 + self.dense_rows.len() / self.total_stages
    }

    /// `a_sj`.
    #[inline]
    pub fn a(&self, s: usize, j: usize) -> f64 {
        self.a[s * self.total_stages + j]
    }

    /// True if the method controls its step size.
    pub fn is_adaptive(&self) -> bool {
        !matches!(self.error, ErrorEstimator::None)
    }
}

/// Dormand-Prince 5(4), "RK45", with Hairer's 4th-order continuous extension (7 stages, FSAL).
///
/// J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comp. Appl.
/// Math. 6 (1980); Hairer, Norsett, Wanner (1993), Table II.5.2; coefficients of `dopri5.f`.
pub static DOPRI5: Tableau = Tableau {
    name: "rk45",
    order: 5,
    hinit_order: 5,
    step_stages: 7,
    fsal_stage: 6,
    total_stages: dopri5::S,
    c: &dopri5::C,
    a: dopri5::A.as_flattened(),
    b: &dopri5::B,
    error: ErrorEstimator::Embedded { e: &dopri5::E },
    dense_rows: dopri5::D.as_flattened(),
    dense_order: 4,
};

/// Dormand-Prince 8(5,3), "DOP853", with its 7th-order dense output (12 stages per step, the
/// FSAL stage, and 3 extra stages for dense output).
///
/// Hairer, Norsett, Wanner (1993), Section II.10; coefficients of Hairer's `dop853.f`.
pub static DOP853: Tableau = Tableau {
    name: "dop853",
    order: 8,
    hinit_order: 8,
    step_stages: 12,
    fsal_stage: 12,
    total_stages: dop853::S,
    c: &dop853::C,
    a: dop853::A.as_flattened(),
    b: &dop853::B,
    error: ErrorEstimator::Dop853 {
        e5: &dop853::E5,
        e3: &dop853::E3,
    },
    dense_rows: dop853::D.as_flattened(),
    dense_order: 7,
};

const RK4_C: [f64; 5] = [0.0, 0.5, 0.5, 1.0, 1.0];
#[rustfmt::skip]
const RK4_A: [[f64; 5]; 5] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.5, 0.0, 0.0, 0.0, 0.0],
    [0.0, 0.5, 0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0],
    [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0, 0.0],
];
const RK4_B: [f64; 5] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0, 0.0];

/// The classical 4th-order Runge-Kutta method, fixed step, with cubic Hermite dense output
/// (Hairer, Norsett, Wanner (1993), Table II.1.2).
pub static RK4: Tableau = Tableau {
    name: "rk4",
    order: 4,
    hinit_order: 4,
    step_stages: 4,
    fsal_stage: 4,
    total_stages: 5,
    c: &RK4_C,
    a: RK4_A.as_flattened(),
    b: &RK4_B,
    error: ErrorEstimator::None,
    dense_rows: &[],
    dense_order: 3,
};

#[cfg(test)]
mod tests {
    use super::*;

    fn check_consistency(t: &Tableau) {
        let n = t.total_stages;
        assert_eq!(t.c.len(), n);
        assert_eq!(t.a.len(), n * n);
        assert_eq!(t.b.len(), n);
        assert_eq!(t.dense_rows.len() % n, 0);
        let sum_b: f64 = t.b.iter().sum();
        assert!((sum_b - 1.0).abs() < 1e-14, "{}: sum b = {sum_b}", t.name);
        for s in 0..n {
            let row: f64 = (0..n).map(|j| t.a(s, j)).sum();
            assert!((row - t.c[s]).abs() < 1e-13, "{}: row {s}", t.name);
            for j in s..n {
                assert_eq!(t.a(s, j), 0.0, "{}: a[{s}][{j}] not explicit", t.name);
            }
        }
        // The FSAL stage evaluates f at the new solution.
        assert_eq!(t.c[t.fsal_stage], 1.0);
        for j in 0..t.fsal_stage {
            assert!((t.a(t.fsal_stage, j) - t.b[j]).abs() < 1e-15, "{}", t.name);
        }
    }

    #[test]
    fn tableaus_are_consistent() {
        check_consistency(&DOPRI5);
        check_consistency(&DOP853);
        check_consistency(&RK4);
    }

    /// sum_i b_i c_i^k = 1/(k+1) for k < order: the quadrature conditions of the order.
    #[test]
    fn quadrature_conditions_hold_to_the_order() {
        for t in [&DOPRI5, &DOP853, &RK4] {
            for k in 0..t.order as i32 {
                let s: f64 = (0..t.total_stages).map(|i| t.b[i] * t.c[i].powi(k)).sum();
                assert!(
                    (s - 1.0 / f64::from(k + 1)).abs() < 1e-14,
                    "{} k={k}",
                    t.name
                );
            }
        }
    }
}
