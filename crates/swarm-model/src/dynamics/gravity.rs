//! Earth gravity with the J2 zonal term, in the form of Morgan et al. Eq. 63 (after Xu & Wang):
//! the acceleration at position `R` is `-(eta^2 R + zeta Z_hat)` with
//! `eta^2 = mu/R^3 + k_J2/R^5 - 5 k_J2 Z^2/R^7` and `zeta = 2 k_J2 Z/R^5`, `Z = R . Z_hat`.
//!
//! Note: Morgan Eq. 63 prints the last term of `eta_j^2` as `5 k_J2 r_jZ^2 / r_j^5`, which is
//! dimensionally inconsistent; the gradient of the potential of Eq. 37 gives `r_j^7` (see
//! docs/MODELS.md; the relative-vs-inertial test fails by metres with the printed power).

use crate::constants::{K_J2_M5_S2, MU_EARTH_M3_S2};

/// The gravity field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Gravity {
    /// Point mass.
    Kepler,
    /// Point mass plus the J2 zonal harmonic.
    J2,
}

/// Gravity constants: mu [m^3/s^2] and k_J2 [m^5/s^2] (zero for [`Gravity::Kepler`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityField {
    /// Gravitational parameter [m^3/s^2].
    pub mu_m3_s2: f64,
    /// k_J2 = 3/2 J2 mu Re^2 [m^5/s^2]; 0 for a point mass.
    pub k_j2_m5_s2: f64,
}

impl GravityField {
    /// Earth's field with or without J2.
    pub fn earth(g: Gravity) -> Self {
        GravityField {
            mu_m3_s2: MU_EARTH_M3_S2,
            k_j2_m5_s2: match g {
                Gravity::Kepler => 0.0,
                Gravity::J2 => K_J2_M5_S2,
            },
        }
    }

    /// `(eta^2, zeta)` at distance `r` [m] with polar component `z = R . Z_hat` [m] (Eq. 63).
    #[inline]
    pub fn eta2_zeta(&self, r: f64, z: f64) -> (f64, f64) {
        let r2 = r * r;
        let inv_r3 = 1.0 / (r2 * r);
        let inv_r5 = inv_r3 / r2;
        let eta2 = self.mu_m3_s2 * inv_r3 + self.k_j2_m5_s2 * inv_r5 * (1.0 - 5.0 * z * z / r2);
        (eta2, 2.0 * self.k_j2_m5_s2 * z * inv_r5)
    }

    /// Potential energy per unit mass U [m^2/s^2] (Morgan Eqs. 36-37):
    /// `U = -mu/R - k_J2/R^3 (1/3 - Z^2/R^2)`.
    #[inline]
    pub fn potential(&self, r: f64, z: f64) -> f64 {
        -self.mu_m3_s2 / r - self.k_j2_m5_s2 / (r * r * r) * (1.0 / 3.0 - z * z / (r * r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::{J2_EARTH, R_EARTH_M};

    /// The acceleration is minus the gradient of the potential (central differences).
    #[test]
    fn acceleration_is_the_gradient_of_the_potential() {
        let g = GravityField::earth(Gravity::J2);
        let p: [f64; 3] = [4.1e6, -3.3e6, 4.4e6];
        let u = |q: [f64; 3]| {
            let r = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
            g.potential(r, q[2])
        };
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let (eta2, zeta) = g.eta2_zeta(r, p[2]);
        let acc = [-eta2 * p[0], -eta2 * p[1], -eta2 * p[2] - zeta];
        for k in 0..3 {
            let d = 1.0;
            let (mut a, mut b) = (p, p);
            a[k] += d;
            b[k] -= d;
            let grad = (u(a) - u(b)) / (2.0 * d);
            assert!((acc[k] + grad).abs() < 1e-8 * acc[k].abs().max(1e-3), "{k}");
        }
    }

    /// Matches the textbook J2 acceleration (Vallado Eq. 8-30).
    #[test]
    fn matches_textbook_j2_acceleration() {
        let g = GravityField::earth(Gravity::J2);
        let (x, y, z): (f64, f64, f64) = (3.0e6, 5.0e6, 3.5e6);
        let r = (x * x + y * y + z * z).sqrt();
        let (eta2, zeta) = g.eta2_zeta(r, z);
        let f = 1.5 * J2_EARTH * (R_EARTH_M / r).powi(2);
        let mu_r3 = MU_EARTH_M3_S2 / r.powi(3);
        let ax = -mu_r3 * x * (1.0 - f * (5.0 * z * z / (r * r) - 1.0));
        let az = -mu_r3 * z * (1.0 - f * (5.0 * z * z / (r * r) - 3.0));
        assert!((-eta2 * x - ax).abs() < 1e-14 * ax.abs());
        assert!((-eta2 * z - zeta - az).abs() < 1e-14 * az.abs());
    }
}
