//! Physical constants of the Earth model, in SI units, with their sources.
//!
//! Every quantity inside swarmrs is SI (m, s, rad, kg) unless its name says otherwise.

/// Earth's gravitational parameter mu [m^3/s^2].
///
/// 398600.4418 km^3/s^2, the value in Morgan et al.'s nomenclature (it is also the
/// WGS-84 / EGM96 value).
pub const MU_EARTH_M3_S2: f64 = 3.986_004_418e14;

/// Earth's equatorial radius R_e [m] (WGS-84 semi-major axis, 6378.137 km).
///
/// Morgan et al. do not print R_e; this is the radius that, with [`J2_EARTH`], reproduces
/// their k_J2 = 2.633e10 km^5/s^2 (see [`K_J2_M5_S2`]). Altitudes are measured from a
/// sphere of this radius.
pub const R_EARTH_M: f64 = 6_378_137.0;

/// Earth's second zonal harmonic J2 [-] (unnormalised; EGM96/EGM2008 C20 = -4.84165371736e-4
/// normalised, times -sqrt(5)).
pub const J2_EARTH: f64 = 1.082_626_68e-3;

/// The J2 constant k_J2 = 3/2 J2 mu R_e^2 [m^5/s^2] of Morgan et al.'s nomenclature
/// (2.633e10 km^5/s^2 = 2.633e25 m^5/s^2).
pub const K_J2_M5_S2: f64 = 1.5 * J2_EARTH * MU_EARTH_M3_S2 * R_EARTH_M * R_EARTH_M;

/// Earth's rotation rate omega_e [rad/s], the value of Morgan et al., Eq. 58.
pub const OMEGA_EARTH_RAD_S: f64 = 7.2921e-5;

/// WGS-84 flattening of the reference ellipsoid [-] (1 / 298.257223563, NIMA TR8350.2), for
/// geodetic latitude and altitude ([`crate::geodetic`]); the dynamics' altitudes are above the
/// sphere of [`R_EARTH_M`].
pub const WGS84_FLATTENING: f64 = 1.0 / 298.257_223_563;

/// Seconds per (mean solar) day [s].
pub const SECONDS_PER_DAY_S: f64 = 86_400.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k_j2_matches_the_papers_nomenclature() {
        // Morgan et al., nomenclature: k_J2 = 2.633e10 km^5/s^2, printed to 4 digits.
        let k_km5_s2 = K_J2_M5_S2 * 1e-15;
        assert!(
            (k_km5_s2 - 2.633e10).abs() < 0.0005e10,
            "k_J2 = {k_km5_s2:e} km^5/s^2"
        );
    }

    #[test]
    fn mu_matches_the_papers_value() {
        assert_eq!(MU_EARTH_M3_S2 / 1e9, 398_600.441_8);
    }
}
