//! Fundamental frequencies of J2-perturbed relative motion and frequency matching
//! (Vadali et al. Eqs. 21-23 and 32-40).
//!
//! - In-plane: `n_xy = M1'` for circular orbits, bounded by `M1'` and `(M0' + M1')/2` for
//!   `e1 ~ e0` (text under Eq. 17); the paper then takes `n_xy ~ M1' ~ M0'`.
//! - Cross-track: `n_z = M1' + omega1' + psi'` (Eq. 23), `psi'` from Eq. 22.
//! - Mismatch `n_z - n_xy` (Eq. 32), its PCO form (Eq. 36), the special inclination `i*` where
//!   it vanishes (Eq. 37), the PCO phase rate (Eqs. 38-39) and the cross-track amplitude growth
//!   (Eq. 40).
//!
//! `k` is Eq. 35 ([`super::secular::k_rad_s`]); it is negative.

use super::brouwer::J2Model;
use super::elements::{wrap_pi, OrbitElements};
use super::secular::{k_rad_s, secular_rates};

/// The fundamental frequencies of one deputy [rad/s].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FundamentalFrequencies {
    /// In-plane frequency `n_xy = M1'` [rad/s].
    pub n_xy_rad_s: f64,
    /// The other in-plane bound `(M0' + M1')/2` [rad/s] (the `e1 ~ e0` case).
    pub n_xy_bound_rad_s: f64,
    /// Cross-track frequency `n_z` of Eq. 23 [rad/s].
    pub n_z_rad_s: f64,
    /// The cross-track phase rate `psi'` of Eq. 22 [rad/s].
    pub psi_rate_rad_s: f64,
}

/// `psi' = -dOmega' di sin i0 / (di^2 + (dOmega(0) sin i0)^2)` [rad/s] (Eq. 22; Eq. 21 at
/// t = 0).
pub fn psi_rate_eq22_rad_s(
    inc0_rad: f64,
    di_rad: f64,
    d_raan0_rad: f64,
    d_raan_rate_rad_s: f64,
) -> f64 {
    let s = inc0_rad.sin();
    let den = di_rad * di_rad + (d_raan0_rad * s).powi(2);
    if den == 0.0 {
        return 0.0;
    }
    -d_raan_rate_rad_s * di_rad * s / den
}

/// Eq. 21 at time `t_s`: `psi'` with the node difference `dOmega(0) + dOmega' t` [rad/s].
pub fn psi_rate_eq21_rad_s(
    inc0_rad: f64,
    di_rad: f64,
    d_raan0_rad: f64,
    d_raan_rate_rad_s: f64,
    t_s: f64,
) -> f64 {
    psi_rate_eq22_rad_s(
        inc0_rad,
        di_rad,
        d_raan0_rad + d_raan_rate_rad_s * t_s,
        d_raan_rate_rad_s,
    )
}

/// The fundamental frequencies of deputy `d` relative to chief `c` (mean elements), with the
/// differential node rate of the secular theory.
pub fn fundamental_frequencies(
    c: &OrbitElements,
    d: &OrbitElements,
    model: &J2Model,
) -> FundamentalFrequencies {
    let (r0, r1) = (secular_rates(c, model), secular_rates(d, model));
    let di = d.inc_rad - c.inc_rad;
    let dnode = wrap_pi(d.raan_rad - c.raan_rad);
    let psi = psi_rate_eq22_rad_s(c.inc_rad, di, dnode, r1.raan_rad_s - r0.raan_rad_s);
    FundamentalFrequencies {
        n_xy_rad_s: r1.mean_anomaly_rad_s,
        n_xy_bound_rad_s: 0.5 * (r0.mean_anomaly_rad_s + r1.mean_anomaly_rad_s),
        n_z_rad_s: r1.mean_anomaly_rad_s + r1.argp_rad_s + psi,
        psi_rate_rad_s: psi,
    }
}

/// The frequency mismatch of Eq. 36 [rad/s]:
/// `n_z - n_xy = k sin^2 i0 (5/2 + di^2 / (di^2 + (dOmega(0) sin i0)^2)) - 2k`.
pub fn mismatch_eq36_rad_s(
    a0_m: f64,
    inc0_rad: f64,
    di_rad: f64,
    d_raan0_rad: f64,
    model: &J2Model,
) -> f64 {
    let k = k_rad_s(a0_m, model);
    let s = inc0_rad.sin();
    let den = di_rad * di_rad + (d_raan0_rad * s).powi(2);
    let ratio = if den > 0.0 {
        di_rad * di_rad / den
    } else {
        0.0
    };
    k * s * s * (2.5 + ratio) - 2.0 * k
}

/// Eq. 36 for a PCO of phase `alpha0_rad` (Eqs. 29-30 give `di^2/(...) = cos^2 alpha0`) [rad/s].
pub fn pco_mismatch_rad_s(a0_m: f64, inc0_rad: f64, alpha0_rad: f64, model: &J2Model) -> f64 {
    let k = k_rad_s(a0_m, model);
    k * inc0_rad.sin().powi(2) * (2.5 + alpha0_rad.cos().powi(2)) - 2.0 * k
}

/// The special inclinations `i*` of Eq. 37 [rad]: `asin(sqrt(2 / (2.5 + cos^2 alpha0)))` and its
/// supplement (49.11/130.89 deg for alpha0 = 0, 63.43/116.57 deg for 90 deg).
pub fn special_inclinations_rad(alpha0_rad: f64) -> (f64, f64) {
    let i = (2.0 / (2.5 + alpha0_rad.cos().powi(2))).sqrt().asin();
    (i, std::f64::consts::PI - i)
}

/// The natural cross-track phase rate of a PCO deputy, `psi' = k sin^2 i0 cos^2 alpha0`
/// (Eq. 38) [rad/s].
pub fn pco_psi_rate_eq38_rad_s(a0_m: f64, inc0_rad: f64, alpha0_rad: f64, model: &J2Model) -> f64 {
    k_rad_s(a0_m, model) * inc0_rad.sin().powi(2) * alpha0_rad.cos().powi(2)
}

/// The formation average `psi'_av = k sin^2 i0 / 2` (Eq. 39) [rad/s].
pub fn pco_psi_rate_average_eq39_rad_s(a0_m: f64, inc0_rad: f64, model: &J2Model) -> f64 {
    0.5 * k_rad_s(a0_m, model) * inc0_rad.sin().powi(2)
}

/// The cross-track amplitude of a PCO at time `t_s` (Eq. 40) [m]:
/// `rho sqrt(1 + k^2 t^2 sin^4 i0 cos^2 alpha0 + k t sin^2 i0 sin 2 alpha0)`.
pub fn pco_cross_track_amplitude_eq40_m(
    rho_m: f64,
    a0_m: f64,
    inc0_rad: f64,
    alpha0_rad: f64,
    t_s: f64,
    model: &J2Model,
) -> f64 {
    let kt = k_rad_s(a0_m, model) * t_s * inc0_rad.sin().powi(2);
    let c = alpha0_rad.cos();
    rho_m * (1.0 + kt * kt * c * c + kt * (2.0 * alpha0_rad).sin()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formation::geometry::cross_track_amplitude_m;

    /// Eq. 37 gives the paper's values: 49.11 and 130.89 deg for alpha0 = 0, the critical
    /// inclinations 63.43 and 116.57 deg for alpha0 = 90 deg.
    #[test]
    fn eq37_gives_the_printed_inclinations() {
        // The tolerance; the printed values are rounded to 0.01 deg.
        const PRINTED_DEG: f64 = 0.01;
        for (alpha_deg, lo, hi) in [(0.0f64, 49.11, 130.89), (90.0, 63.43, 116.57)] {
            let (i1, i2) = special_inclinations_rad(alpha_deg.to_radians());
            assert!(
                (i1.to_degrees() - lo).abs() < PRINTED_DEG,
                "{}",
                i1.to_degrees()
            );
            assert!(
                (i2.to_degrees() - hi).abs() < PRINTED_DEG,
                "{}",
                i2.to_degrees()
            );
        }
    }

    /// Eq. 37 is where Eq. 36 vanishes, and Eq. 36 is Eq. 32 with Eqs. 33-34.
    #[test]
    fn special_inclination_zeroes_the_mismatch() {
        // Round-off of k ~ 1e-6 rad/s.
        const RATE_RAD_S: f64 = 1e-18;
        let m = J2Model::EARTH;
        let a = 7.1e6;
        for alpha in [0.0f64, 0.4, 1.0, std::f64::consts::FRAC_PI_2] {
            let (i1, i2) = special_inclinations_rad(alpha);
            assert!(pco_mismatch_rad_s(a, i1, alpha, &m).abs() < RATE_RAD_S);
            assert!(pco_mismatch_rad_s(a, i2, alpha, &m).abs() < RATE_RAD_S);
            // The general Eq. 36 with the PCO differences of Eqs. 29-30.
            let rho_a = 1e3 / a;
            let i0: f64 = 0.9;
            let (di, dn) = (rho_a * alpha.cos(), -rho_a * alpha.sin() / i0.sin());
            let g = mismatch_eq36_rad_s(a, i0, di, dn, &m);
            assert!((g - pco_mismatch_rad_s(a, i0, alpha, &m)).abs() < RATE_RAD_S);
        }
    }

    /// Eq. 23 with the secular rates of a PCO deputy gives the mismatch of Eq. 36 (which
    /// neglects the deputy's perigee-rate difference), and the bounds of n_xy are within
    /// O(J2 rho/a) of each other.
    #[test]
    fn eq23_gives_eq36_for_a_pco() {
        use crate::formation::pco::{deputy_mean_elements, pco_differences, PcoDesign};
        let m = J2Model::EARTH;
        for inc in [40.0f64, 49.11, 90.0] {
            let c = OrbitElements::circular(7.1e6, inc.to_radians());
            for alpha in [0.0f64, 0.7] {
                let design = PcoDesign {
                    rho_m: 1000.0,
                    alpha0_rad: alpha,
                };
                let d = deputy_mean_elements(&c, &pco_differences(&c, &design, &m).unwrap());
                let f = fundamental_frequencies(&c, &d, &m);
                let eq36 = pco_mismatch_rad_s(c.a_m, c.inc_rad, alpha, &m);
                // Eq. 36 neglects d(omega') (~5e-10 rad/s) and Eq. 34 keeps only the di part of
                // dOmega', not the J2 da term of the secular rates: O(J2) relative, measured
                // 0.9 % of |k| ~ 1.4e-6 rad/s.
                let neglected_rad_s = 2e-2 * crate::formation::k_rad_s(c.a_m, &m).abs();
                // The n_xy bounds differ by dM'/2 = O(n da/a, J2 n di) ~ 3e-10 rad/s.
                const NEGLECTED_RAD_S: f64 = 5e-10;
                assert!(
                    (f.n_z_rad_s - f.n_xy_rad_s - eq36).abs() < neglected_rad_s,
                    "{inc} {alpha}: {:e} vs {eq36:e}",
                    f.n_z_rad_s - f.n_xy_rad_s
                );
                assert!((f.n_xy_rad_s - f.n_xy_bound_rad_s).abs() < NEGLECTED_RAD_S);
            }
        }
    }

    /// Eq. 38 is Eq. 22 with the PCO differences (Eqs. 29-30) and Eq. 34; Eq. 39 is its
    /// average over alpha0.
    #[test]
    fn eqs_38_39_are_eq22_for_a_pco() {
        // Round-off of rates ~1e-6 rad/s.
        const RATE_RAD_S: f64 = 1e-18;
        let m = J2Model::EARTH;
        let (a, rho) = (7.1e6, 1000.0);
        for i0 in [0.7f64, 0.857, 1.2] {
            let mut sum = 0.0;
            for k in 0..360 {
                let alpha = f64::from(k).to_radians();
                let di = rho / a * alpha.cos();
                let dn = -rho / (a * i0.sin()) * alpha.sin();
                let rate =
                    crate::formation::secular::differential_raan_rate_eq34_rad_s(a, i0, di, &m);
                let eq22 = psi_rate_eq22_rad_s(i0, di, dn, rate);
                let eq38 = pco_psi_rate_eq38_rad_s(a, i0, alpha, &m);
                assert!((eq22 - eq38).abs() < RATE_RAD_S, "{i0} {k}");
                sum += eq38;
            }
            let eq39 = pco_psi_rate_average_eq39_rad_s(a, i0, &m);
            assert!((sum / 360.0 - eq39).abs() < RATE_RAD_S);
        }
    }

    /// Eq. 40 is Eq. 19 with the PCO differences (Eqs. 29-30) and Eq. 34.
    #[test]
    fn eq40_is_eq19_for_a_pco() {
        // Round-off of metre-sized amplitudes.
        const AMPLITUDE_M: f64 = 1e-9;
        let m = J2Model::EARTH;
        let (a, i0, rho): (f64, f64, f64) = (7.1e6, 0.95, 1000.0);
        for alpha in [0.0f64, 0.3, 1.2, 2.5] {
            let di = rho / a * alpha.cos();
            let dn = -rho / (a * i0.sin()) * alpha.sin();
            let rate = crate::formation::secular::differential_raan_rate_eq34_rad_s(a, i0, di, &m);
            for t in [0.0, 3e4, 9e4] {
                let r19 = cross_track_amplitude_m(a, i0, di, dn, rate, t);
                let r40 = pco_cross_track_amplitude_eq40_m(rho, a, i0, alpha, t, &m);
                assert!((r19 - r40).abs() < AMPLITUDE_M, "{alpha} {t}: {r19} {r40}");
            }
        }
    }
}
