//! Atmospheric density models.
//!
//! The default is the exponential model of Vallado (D. A. Vallado, *Fundamentals of
//! Astrodynamics and Applications*, 4th ed., 2013, Table 8-4; the same 28 bands appear in the
//! 2nd and 3rd editions), valid 0-1000 km and extended above 1000 km with the last band, as
//! Vallado does. Altitude is measured above a sphere of radius [`crate::constants::R_EARTH_M`].
//!
//! The table's density is continuous at the band edges to its printed digits but its slope
//! (the scale height) jumps there, and an integrator stepping across such a kink makes an error
//! its estimate does not see (centimetres over 10 orbits for an eccentric chief; docs/MODELS.md).
//! [`Atmosphere::ExponentialSmooth`], the default, is the table's ln(rho) convolved with a
//! Gaussian of 5 km: an entire function of altitude, within 1.5 % of the table above 200 km and
//! 4 % above 150 km (tests below). Its density is interpolated from a table computed by
//! `build.rs` when the crate is compiled: a density call never allocates or initialises
//! anything, and needs no `exp` (so that a block of deputies evaluates it in SIMD lanes).
//!
//! [`Atmosphere::Nrlmsise00`] is the empirical NRLMSISE-00 ([`nrlmsise00`]) driven by constant
//! space weather and the run's clock ([`thermosphere`]): its density depends on the geodetic
//! position, the local time and the date, not on the altitude alone, so the dynamics evaluate
//! it at the spacecraft's inertial position and time ([`thermosphere::Thermosphere`]).

pub mod nrlmsise00;
mod table;
pub mod thermosphere;
mod vallado;

use crate::math;
use table::SMOOTH_RHO;
use vallado::{band, smooth_log_density, BASE_ALTITUDE_KM, NOMINAL_DENSITY_KG_M3, SCALE_HEIGHT_KM};
use vallado::{SMOOTH_TABLE_STEP_KM, SMOOTH_TABLE_TOP_KM};

/// An atmospheric density model.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Atmosphere {
    /// Vallado's piecewise exponential table, exactly as printed.
    Exponential,
    /// Vallado's table with its ln(rho) smoothed by a 5 km Gaussian (the default).
    #[default]
    ExponentialSmooth,
    /// NRLMSISE-00 under constant space weather, on the run's clock.
    Nrlmsise00(thermosphere::Thermosphere),
}

impl Atmosphere {
    /// The names accepted in scenario files.
    pub const NAMES: &'static str = "exponential, exponential_smooth, nrlmsise00";

    /// True if the density depends on the altitude alone (the exponential tables), so that
    /// [`Atmosphere::density`] is the model itself.
    #[inline]
    pub fn is_altitude_only(&self) -> bool {
        !matches!(self, Atmosphere::Nrlmsise00(_))
    }

    /// Density rho [kg/m^3] and d rho / d altitude [kg/m^4] at geometric altitude `alt_m` [m].
    ///
    /// For [`Atmosphere::Nrlmsise00`], whose density depends on where and when as well, this is
    /// its profile above the point of the equator on the inertial x axis at `t = 0` (the
    /// derivative by a central difference over 1 m); the dynamics use
    /// [`thermosphere::Thermosphere::density_eci`] instead.
    #[inline]
    pub fn density(self, alt_m: f64) -> (f64, f64) {
        let alt_km = alt_m * 1e-3;
        match self {
            Atmosphere::Nrlmsise00(th) => {
                let at = |a: f64| {
                    th.density_eci(0.0, &[crate::constants::R_EARTH_M + a, 0.0, 0.0])
                        .rho_kg_m3
                };
                (at(alt_m), 0.5 * (at(alt_m + 1.0) - at(alt_m - 1.0)))
            }
            Atmosphere::Exponential => {
                let k = band(alt_km);
                let h = SCALE_HEIGHT_KM[k];
                let rho = NOMINAL_DENSITY_KG_M3[k] * math::exp(-(alt_km - BASE_ALTITUDE_KM[k]) / h);
                (rho, -rho / (h * 1e3))
            }
            Atmosphere::ExponentialSmooth => {
                if in_smooth_table(alt_km) {
                    smooth_table_density(alt_km)
                } else {
                    let (ln_rho, slope_per_km) = smooth_log_density(alt_km, band(alt_km));
                    let rho = math::exp(ln_rho);
                    (rho, rho * slope_per_km * 1e-3)
                }
            }
        }
    }
}

/// True if the smooth model's table covers `alt_km` (0 to 1100 km, top excluded): there
/// [`smooth_table_density`] gives its density.
#[inline(always)]
pub(crate) fn in_smooth_table(alt_km: f64) -> bool {
    (0.0..SMOOTH_TABLE_TOP_KM / SMOOTH_TABLE_STEP_KM).contains(&(alt_km / SMOOTH_TABLE_STEP_KM))
}

/// The smooth model's density rho [kg/m^3] and d rho / d altitude [kg/m^4] at `alt_km`, from
/// the compile-time table ([`table`]); `alt_km` must be [`in_smooth_table`] (outside, the
/// nearest interval's polynomial is extrapolated).
///
/// The table holds rho and its derivative at nodes every 0.1 km from 0 to 1100 km, interpolated
/// by cubic Hermite polynomials: no branch and no `exp`, so that the deputies of a block
/// evaluate it in SIMD lanes (the direct sum costs an `erfc` and two `exp` per edge within
/// 40 km). The interpolation error is `h^4 max|rho^(4)| / 384`, and `rho^(4) / rho ~ 1/H^4`
/// for a scale height `H`, plus the curvature of ln(rho) at the smoothed edges (up to
/// `|dm| |phi''(0)| / s^3 ~ 1e-4 km^-4`): with `H >= 5.4 km` everywhere and `H >= 30 km`
/// above 200 km, a relative density error below 4e-10 everywhere and 1e-11 above 200 km
/// (tested), far inside the model's own uncertainty; the derivative within
/// `sqrt(3) h^3 max|rho^(4)| / 216`, 6e-8 of itself (1.2e-8 above 200 km). The interpolant is
/// C1: its curvature
/// jumps at the nodes by about `h^2 rho^(4) / rho`, a part in 1e5 of the curvature itself,
/// which moves a drag acceleration of ~1e-6 m/s^2 by nothing an integrator can see.
#[inline(always)]
pub(crate) fn smooth_table_density(alt_km: f64) -> (f64, f64) {
    let (i, s) = smooth_table_node(alt_km);
    let knots = smooth_table_knots(i);
    (
        hermite_density(s, &knots),
        hermite_slope(s, &knots) / (SMOOTH_TABLE_STEP_KM * 1e3),
    )
}

/// The table interval holding `alt_km` ([`in_smooth_table`]) and the position `s` in [0, 1)
/// within it: the first step of [`smooth_table_density`], in floating-point and bit operations
/// only, so that it vectorises even in baseline x86-64 (no saturating conversion): the floor
/// by the round-to-integer of adding 2^52 (exact below 2^51), clamped to the table's
/// intervals (a no-op inside it; outside, and for NaN, any interval).
#[inline(always)]
pub(crate) fn smooth_table_node(alt_km: f64) -> (usize, f64) {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let u = alt_km / SMOOTH_TABLE_STEP_KM;
    let rounded = (u + TWO_52) - TWO_52;
    let floor = rounded - if rounded > u { 1.0 } else { 0.0 };
    let last = (SMOOTH_RHO.len() - 1) as f64;
    let node = floor.min(last).max(0.0);
    // The low bits of node + 2^52 are node itself.
    let i = ((node + TWO_52).to_bits() & 0xffff_ffff) as usize;
    (i, u - floor)
}

/// `[rho_i, rho'_i h, rho_i+1, rho'_i+1 h]`: the two nodes of table interval `i`, slopes per
/// node step (the second step of [`smooth_table_density`], a lookup).
#[inline(always)]
pub(crate) fn smooth_table_knots(i: usize) -> [f64; 4] {
    SMOOTH_RHO[i.min(SMOOTH_RHO.len() - 1)]
}

/// The cubic Hermite interpolant of the density at position `s` of an interval with `knots`
/// (from [`smooth_table_knots`]).
#[inline(always)]
pub(crate) fn hermite_density(s: f64, knots: &[f64; 4]) -> f64 {
    let [v0, m0, v1, m1] = *knots;
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * v0
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * v1
        + (s3 - s2) * m1
}

/// The derivative of [`hermite_density`] with respect to `s` (per node step).
#[inline(always)]
fn hermite_slope(s: f64, knots: &[f64; 4]) -> f64 {
    let [v0, m0, v1, m1] = *knots;
    let s2 = s * s;
    (6.0 * s2 - 6.0 * s) * v0
        + (3.0 * s2 - 4.0 * s + 1.0) * m0
        + (-6.0 * s2 + 6.0 * s) * v1
        + (3.0 * s2 - 2.0 * s) * m1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolated table follows the smooth model within its error bound (see
    /// [`smooth_table_density`]): density within 4e-10 relative everywhere (the bound at the
    /// smallest scale height, 5.4 km near 90 km; measured 2.9e-10) and 1e-11 above 200 km
    /// (measured 4.3e-12); its derivative within `sqrt(3) h^3 max|rho^(4)| / 216`, which is
    /// `0.008 (h/H)^3 ~ 5.1e-8` of itself at `H = 5.4 km` (measured 5.3e-8; bound 6e-8) and,
    /// with the smoothed edges' curvature, 1.2e-8 above 200 km (measured 9.8e-9); at 200,000
    /// altitudes between and on the nodes.
    #[test]
    fn smooth_table_reproduces_the_smooth_model() {
        let mut worst = [(0.0f64, 0.0f64); 2];
        for k in 0..200_000 {
            let h = k as f64 * (SMOOTH_TABLE_TOP_KM / 200_000.0) * 0.999_999_7;
            assert!(in_smooth_table(h));
            let (rho, drho) = smooth_table_density(h);
            let (v0, m0) = smooth_log_density(h, band(h));
            let rho0 = math::exp(v0);
            let drho0 = rho0 * m0 * 1e-3;
            let w = &mut worst[usize::from(h >= 200.0)];
            w.0 = w.0.max((rho / rho0 - 1.0).abs());
            w.1 = w.1.max((drho / drho0 - 1.0).abs());
        }
        assert!(worst[0].0 < 4e-10, "rho off by {} relative", worst[0].0);
        assert!(worst[1].0 < 1e-11, "rho above 200 km off by {}", worst[1].0);
        assert!(worst[0].1 < 6e-8, "slope off by {} relative", worst[0].1);
        assert!(
            worst[1].1 < 1.2e-8,
            "slope above 200 km off by {}",
            worst[1].1
        );
        assert!(!in_smooth_table(-1.0));
        assert!(!in_smooth_table(SMOOTH_TABLE_TOP_KM));
        assert!(!in_smooth_table(f64::NAN));
    }

    #[test]
    fn table_values_at_nodes() {
        for (i, &h) in BASE_ALTITUDE_KM.iter().enumerate() {
            let (rho, _) = Atmosphere::Exponential.density(h * 1e3);
            assert!((rho / NOMINAL_DENSITY_KG_M3[i] - 1.0).abs() < 1e-12);
        }
        // Vallado's worked value: 500 km -> 6.967e-13 kg/m^3.
        let (rho, _) = Atmosphere::Exponential.density(500e3);
        assert_eq!(rho, 6.967e-13);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for model in [Atmosphere::Exponential, Atmosphere::ExponentialSmooth] {
            for alt_km in [10.0, 123.0, 333.3, 470.0, 512.0, 777.0, 950.0, 1200.0] {
                let a = alt_km * 1e3;
                let d = 1.0;
                let (rho, drho) = model.density(a);
                let fd = (model.density(a + d).0 - model.density(a - d).0) / (2.0 * d);
                assert!(
                    (drho - fd).abs() <= 1e-6 * drho.abs(),
                    "{model:?} {alt_km}: {drho} vs {fd}"
                );
                assert!(rho > 0.0);
            }
        }
    }

    fn worst_difference(from_m: f64, to_m: f64) -> f64 {
        let mut a = from_m;
        let mut worst: f64 = 0.0;
        while a < to_m {
            let (t, _) = Atmosphere::Exponential.density(a);
            let (s, _) = Atmosphere::ExponentialSmooth.density(a);
            worst = worst.max((s / t - 1.0).abs());
            a += 0.25e3;
        }
        worst
    }

    #[test]
    fn smooth_model_stays_close_to_the_table() {
        // The smoothing shifts ln(rho) by about 0.4 * 5 km * (slope change) at each edge.
        let above_200 = worst_difference(200e3, 1500e3);
        let above_150 = worst_difference(150e3, 1500e3);
        assert!(above_200 < 0.015, "above 200 km: {above_200}");
        assert!(above_150 < 0.04, "above 150 km: {above_150}");
    }

    /// The smooth model's log-slope `rho'/rho` is continuous (sampled every 10 m across each
    /// edge of the orbital range; the largest change over 10 m is about 3e-4 of it, at 150 km).
    #[test]
    fn smooth_model_slope_is_continuous() {
        let log_slope = |a: f64| {
            let (r, d) = Atmosphere::ExponentialSmooth.density(a);
            d / r
        };
        for &h in &BASE_ALTITUDE_KM[14..] {
            let mut a = (h - 20.0) * 1e3;
            let mut prev = log_slope(a);
            while a < (h + 20.0) * 1e3 {
                a += 10.0;
                let s = log_slope(a);
                assert!((s / prev - 1.0).abs() < 1e-3, "slope jump near {h} km");
                prev = s;
            }
        }
    }
}
