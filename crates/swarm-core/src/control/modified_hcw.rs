//! The HCW equations with J2-induced accelerations for a PCO deputy (Vadali et al. Eqs. 41-49)
//! and the fourth-order along-track equation without radial thrust (Eq. 58).
//!
//! HCW (Eqs. 41-43): `x'' - 2 n0 y' - 3 n0^2 x = u_xJ2 + u_xc`, `y'' + 2 n0 x' = u_yJ2 + u_yc`,
//! `z'' + n0^2 z = u_zJ2 + u_zc`, with the J2 parts of Eqs. 44-46:
//! - `u_xJ2 = 3 (M0'^2 - n0^2) x + 2 (M0' - n0) y' - 3 n0^2 da`,
//! - `u_yJ2 = -2 (M0' - n0) x'`,
//! - `u_zJ2 = (n0^2 - M0'^2 - 2 n0 omega0') z - 2 rho k n0 sin^2 i0 cos alpha0 sin lambda0`.
//!
//! **Eq. 49 as printed has the wrong sign on `2 n0 omega0' z`.** Substituting Eq. 46 into Eq. 43
//! gives `z'' + M0'^2 z = -2 n0 omega0' z - 2 rho k n0 sin^2 i0 cos alpha0 sin lambda0 + u_zc`;
//! Eq. 49 prints `+2 n0 omega0' z`. The minus sign is the right one: the natural cross-track
//! motion for alpha0 = 90 deg (no node forcing) has frequency `M0' + omega0'`, so
//! `z'' + M0'^2 z = -2 M0' omega0' z` to first order, and the feed-forward of Eq. 55 (with
//! `omega0' - alpha'`) follows from the minus sign only. [`modified_hcw_acceleration`] uses
//! Eq. 43 + Eq. 46; the unit tests show both facts.

use super::model::ChiefRates;

/// The PCO parameters that enter the J2 forcing: `rho` [m], `alpha0` [rad] and `da` [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcoForcing {
    /// PCO radius rho(0) [m].
    pub rho_m: f64,
    /// Initial phase alpha(0) [rad].
    pub alpha0_rad: f64,
    /// Semi-major-axis difference da [m] (Eq. 31).
    pub da_m: f64,
}

/// The J2-induced accelerations of Eqs. 44-46 [m/s^2] at LVLH state `s` [m, m/s] and time `t_s`.
pub fn j2_acceleration_eq44_46(c: &ChiefRates, p: &PcoForcing, s: &[f64; 6], t_s: f64) -> [f64; 3] {
    let (n, md, wd) = (c.n0_rad_s, c.m_dot_rad_s, c.argp_dot_rad_s);
    let lam0 = c.lambda0_at_rad(t_s);
    [
        3.0 * (md * md - n * n) * s[0] + 2.0 * (md - n) * s[4] - 3.0 * n * n * p.da_m,
        -2.0 * (md - n) * s[3],
        (n * n - md * md - 2.0 * n * wd) * s[2]
            - 2.0 * p.rho_m * c.k_sin2_rad_s() * n * p.alpha0_rad.cos() * lam0.sin(),
    ]
}

/// The relative acceleration `[x'', y'', z'']` [m/s^2] of the modified HCW model: Eqs. 41-43
/// with the J2 terms of Eqs. 44-46 and the control `u` [m/s^2] (Eqs. 47-48, and Eq. 49 with the
/// sign of `2 n0 omega0' z` corrected; see the module notes).
pub fn modified_hcw_acceleration(
    c: &ChiefRates,
    p: &PcoForcing,
    s: &[f64; 6],
    u: &[f64; 3],
    t_s: f64,
) -> [f64; 3] {
    let n = c.n0_rad_s;
    let j = j2_acceleration_eq44_46(c, p, s, t_s);
    [
        2.0 * n * s[4] + 3.0 * n * n * s[0] + j[0] + u[0],
        -2.0 * n * s[3] + j[1] + u[1],
        -n * n * s[2] + j[2] + u[2],
    ]
}

/// The cross-track acceleration of Eq. 49 exactly as printed (`+2 n0 omega0' z`), kept to show
/// that it disagrees with Eq. 46 and Eq. 55 [m/s^2].
pub fn printed_eq49_cross_track_acceleration(
    c: &ChiefRates,
    p: &PcoForcing,
    z_m: f64,
    u_z: f64,
    t_s: f64,
) -> f64 {
    let md = c.m_dot_rad_s;
    let lam0 = c.lambda0_at_rad(t_s);
    -md * md * z_m + 2.0 * c.n0_rad_s * c.argp_dot_rad_s * z_m
        - 2.0 * p.rho_m * c.k_sin2_rad_s() * c.n0_rad_s * p.alpha0_rad.cos() * lam0.sin()
        + u_z
}

/// The residual of Eq. 58, `y'''' + M0'^2 y'' - (u_y'' - 3 M0'^2 u_y)` [m/s^4], from the
/// along-track motion's second and fourth derivatives and the along-track control with its
/// second derivative: zero when `x` follows the in-plane equations (47-48) with `u_x = 0`.
pub fn eq58_residual(c: &ChiefRates, y_dd: f64, y_dddd: f64, u_y: f64, u_y_dd: f64) -> f64 {
    let m2 = c.m_dot_rad_s * c.m_dot_rad_s;
    y_dddd + m2 * y_dd - (u_y_dd - 3.0 * m2 * u_y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates(inc_deg: f64) -> ChiefRates {
        crate::control::test_chief_rates(inc_deg, 0.3)
    }

    /// The natural cross-track motion `z = rho sin(lambda1 + pi/2)` (alpha0 = 90 deg: no node
    /// forcing) at frequency `M0' + omega0'` satisfies Eq. 43 + Eq. 46 to first order in J2, and
    /// not the printed Eq. 49.
    #[test]
    fn eq46_not_printed_eq49_holds_for_the_natural_motion() {
        let c = rates(70.0);
        let p = PcoForcing {
            rho_m: 1000.0,
            alpha0_rad: std::f64::consts::FRAC_PI_2,
            da_m: 0.0,
        };
        let w = c.m_dot_rad_s + c.argp_dot_rad_s;
        let mut worst_46: f64 = 0.0;
        let mut worst_49: f64 = 0.0;
        for k in 0..20 {
            let t = 300.0 * f64::from(k);
            let ph = c.lambda0_at_rad(t) + p.alpha0_rad;
            let (z, zdd) = (1000.0 * ph.sin(), -w * w * 1000.0 * ph.sin());
            let s = [0.0, 0.0, z, 0.0, 0.0, 0.0];
            let a = modified_hcw_acceleration(&c, &p, &s, &[0.0; 3], t);
            worst_46 = worst_46.max((a[2] - zdd).abs());
            worst_49 = worst_49
                .max((printed_eq49_cross_track_acceleration(&c, &p, z, 0.0, t) - zdd).abs());
        }
        // What Eq. 46 leaves is O(J2^2): (2 (n0 - M0') omega0' - omega0'^2) rho ~ 3e-10 m/s^2
        // at 70 deg; the sign error of Eq. 49 is O(J2): 4 n0 omega0' rho ~ 1.2e-6 m/s^2.
        const SECOND_ORDER_M_S2: f64 = 1e-9;
        assert!(worst_46 < SECOND_ORDER_M_S2, "Eq. 46: {worst_46:e}");
        assert!(
            worst_49 > 100.0 * SECOND_ORDER_M_S2,
            "printed Eq. 49: {worst_49:e}"
        );
    }
}
