//! The steady-state LQR of Vadali et al.'s simulations: designed on the standard HCW model
//! (Eqs. 41-43 without J2) with the chief's two-body mean motion n0, control on y and z only
//! (no radial thrust) or on all three axes.
//!
//! Weights (simulation section): control weight `[1, 1] / n0^4`, unit weights on the position
//! errors and `n0^-2` on the rate errors. [`LqrWeights`] scales those three groups.

use super::care::{solve_care, CareError, CareSolution};
use nalgebra::DMatrix;

/// Weights of the LQR, as multiples of the paper's (all 1 reproduces the paper).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LqrWeights {
    /// Weight on each position error [1/m^2] (the paper's 1).
    pub position: f64,
    /// Weight on each rate error, times `n0^-2` [s^2/m^2] (the paper's 1).
    pub rate: f64,
    /// Weight on each control, times `n0^-4` [s^4/m^2] (the paper's 1).
    pub control: f64,
}

impl LqrWeights {
    /// The paper's weights.
    pub const PAPER: LqrWeights = LqrWeights {
        position: 1.0,
        rate: 1.0,
        control: 1.0,
    };
}

/// An LQR design on the HCW model.
#[derive(Clone, Debug, PartialEq)]
pub struct HcwLqr {
    /// Mean motion of the model n0 [rad/s].
    pub n0_rad_s: f64,
    /// Whether the radial axis has a thruster (3 inputs) or not (2 inputs: y, z).
    pub radial_thrust: bool,
    /// Gain K (inputs x 6): `u = -K [x - x_r; x' - x_r']`.
    pub k: DMatrix<f64>,
    /// The Riccati solution and its quality.
    pub care: CareSolution,
}

/// The HCW system matrices `(A, B)` for mean motion `n0` (state `[x, y, z, x', y', z']`).
pub fn hcw_matrices(n0_rad_s: f64, radial_thrust: bool) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = n0_rad_s;
    let mut a = DMatrix::<f64>::zeros(6, 6);
    for i in 0..3 {
        a[(i, i + 3)] = 1.0;
    }
    a[(3, 0)] = 3.0 * n * n;
    a[(3, 4)] = 2.0 * n;
    a[(4, 3)] = -2.0 * n;
    a[(5, 2)] = -n * n;
    let axes: &[usize] = if radial_thrust { &[0, 1, 2] } else { &[1, 2] };
    let mut b = DMatrix::<f64>::zeros(6, axes.len());
    for (j, ax) in axes.iter().enumerate() {
        b[(3 + ax, j)] = 1.0;
    }
    (a, b)
}

/// The weight matrices `(Q, R)` of the paper scaled by `w`.
pub fn paper_weights(
    n0_rad_s: f64,
    radial_thrust: bool,
    w: &LqrWeights,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n2 = n0_rad_s * n0_rad_s;
    let mut q = DMatrix::<f64>::zeros(6, 6);
    for i in 0..3 {
        q[(i, i)] = w.position;
        q[(i + 3, i + 3)] = w.rate / n2;
    }
    let m = if radial_thrust { 3 } else { 2 };
    let r = DMatrix::<f64>::identity(m, m) * (w.control / (n2 * n2));
    (q, r)
}

/// Designs the LQR.
///
/// # Errors
/// Non-positive weights or mean motion (reported as [`CareError::RNotPositiveDefinite`] or a
/// shape/stabilisability error from the solver).
pub fn design_hcw_lqr(
    n0_rad_s: f64,
    radial_thrust: bool,
    w: &LqrWeights,
) -> Result<HcwLqr, CareError> {
    if !(n0_rad_s.is_finite() && n0_rad_s > 0.0) {
        return Err(CareError::NonFinite("n0"));
    }
    let (a, b) = hcw_matrices(n0_rad_s, radial_thrust);
    let (q, r) = paper_weights(n0_rad_s, radial_thrust, w);
    let care = solve_care(&a, &b, &q, &r)?;
    Ok(HcwLqr {
        n0_rad_s,
        radial_thrust,
        k: care.k.clone(),
        care,
    })
}

impl HcwLqr {
    /// The feedback `-K e` as an LVLH acceleration `[u_x, u_y, u_z]` [m/s^2] for the error
    /// `e = [x - x_r; x' - x_r']` [m, m/s] (`u_x = 0` without radial thrust).
    pub fn feedback(&self, e: &[f64; 6]) -> [f64; 3] {
        let mut u = [0.0; 3];
        let axes: &[usize] = if self.radial_thrust {
            &[0, 1, 2]
        } else {
            &[1, 2]
        };
        for (j, ax) in axes.iter().enumerate() {
            let mut s = 0.0;
            for i in 0..6 {
                s -= self.k[(j, i)] * e[i];
            }
            u[*ax] = s;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without radial thrust the HCW plant is still stabilisable; the design converges with a
    /// residual at round-off and a Hurwitz closed loop.
    #[test]
    fn paper_design_is_stabilising() {
        // Required by the issue: residual < 1e-9 relative.
        const RESIDUAL: f64 = 1e-9;
        let n = (3.986004418e14f64 / 7.1e6f64.powi(3)).sqrt();
        for radial in [false, true] {
            let d = design_hcw_lqr(n, radial, &LqrWeights::PAPER).unwrap();
            assert!(
                d.care.residual_relative < RESIDUAL,
                "{}",
                d.care.residual_relative
            );
            assert!(d.care.max_closed_loop_real < 0.0);
            // The closed loop is about as fast as the orbit (weights normalised by n0).
            assert!(-d.care.max_closed_loop_real > 0.05 * n);
        }
    }
}
