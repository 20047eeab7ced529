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
//! 4 % above 150 km (tests below). Its table is computed by `build.rs` when the crate is
//! compiled: a density call never allocates or initialises anything.

mod table;
mod vallado;

use crate::math;
use table::{SMOOTH_LN_RHO, SMOOTH_SLOPE_PER_KM};
use vallado::{band, smooth_log_density, BASE_ALTITUDE_KM, NOMINAL_DENSITY_KG_M3, SCALE_HEIGHT_KM};
use vallado::{SMOOTH_TABLE_STEP_KM, SMOOTH_TABLE_TOP_KM};

/// An atmospheric density model: density and its derivative with respect to altitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Atmosphere {
    /// Vallado's piecewise exponential table, exactly as printed.
    Exponential,
    /// Vallado's table with its ln(rho) smoothed by a 5 km Gaussian (the default).
    #[default]
    ExponentialSmooth,
}

impl Atmosphere {
    /// The names accepted in scenario files.
    pub const NAMES: &'static str = "exponential, exponential_smooth";

    /// Density rho [kg/m^3] and d rho / d altitude [kg/m^4] at geometric altitude `alt_m` [m].
    #[inline]
    pub fn density(self, alt_m: f64) -> (f64, f64) {
        let alt_km = alt_m * 1e-3;
        match self {
            Atmosphere::Exponential => {
                let k = band(alt_km);
                let h = SCALE_HEIGHT_KM[k];
                let rho = NOMINAL_DENSITY_KG_M3[k] * math::exp(-(alt_km - BASE_ALTITUDE_KM[k]) / h);
                (rho, -rho / (h * 1e3))
            }
            Atmosphere::ExponentialSmooth => {
                let (ln_rho, slope_per_km) = smooth_table_eval(alt_km)
                    .unwrap_or_else(|| smooth_log_density(alt_km, band(alt_km)));
                let rho = math::exp(ln_rho);
                (rho, rho * slope_per_km * 1e-3)
            }
        }
    }
}

/// ln(rho) and slope [1/km] of the smooth model at `alt_km` from the compile-time table
/// ([`table`]), or `None` outside it.
///
/// The table holds ln(rho) and its slope at nodes every 0.1 km from 0 to 1100 km, interpolated
/// by cubic Hermite polynomials: the direct sum costs an `erfc` and two `exp` per edge within
/// 40 km, several times the J2 relative acceleration it adds to (docs/BENCHMARKS.md). The
/// interpolation error is `h^4 max|f| / 384` with `|f|` up to
/// `|dm| |phi''(0)| / s^3 ~ 1e-4 km^-4` for the largest slope change `dm = 0.033 / km`
/// (110 km) and `2e-5` above 200 km: a density error below 3e-11 relative everywhere (5e-12
/// above 200 km; tested), far inside the model's own uncertainty. The interpolant is C1: its
/// curvature jumps at the nodes by a few parts in 1e4 of itself, which moves a drag
/// acceleration of ~1e-6 m/s^2 by nothing an integrator can see.
#[inline]
fn smooth_table_eval(alt_km: f64) -> Option<(f64, f64)> {
    let u = alt_km / SMOOTH_TABLE_STEP_KM;
    if !(0.0..SMOOTH_TABLE_TOP_KM / SMOOTH_TABLE_STEP_KM).contains(&u) {
        return None;
    }
    let i = u as usize;
    let s = u - i as f64;
    let (v0, v1) = (*SMOOTH_LN_RHO.get(i)?, *SMOOTH_LN_RHO.get(i + 1)?);
    let h = SMOOTH_TABLE_STEP_KM;
    let (m0, m1) = (
        *SMOOTH_SLOPE_PER_KM.get(i)? * h,
        *SMOOTH_SLOPE_PER_KM.get(i + 1)? * h,
    );
    // Cubic Hermite basis on [0, 1].
    let s2 = s * s;
    let s3 = s2 * s;
    let value = (2.0 * s3 - 3.0 * s2 + 1.0) * v0
        + (s3 - 2.0 * s2 + s) * m0
        + (-2.0 * s3 + 3.0 * s2) * v1
        + (s3 - s2) * m1;
    let d = (6.0 * s2 - 6.0 * s) * v0
        + (3.0 * s2 - 4.0 * s + 1.0) * m0
        + (-6.0 * s2 + 6.0 * s) * v1
        + (3.0 * s2 - 2.0 * s) * m1;
    Some((value, d / h))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolated table follows the smooth model to within its error bound,
    /// `h^4 |f''''| / 384 = 2.6e-7 km^4 x 1e-4 km^-4 ~ 3e-11` in ln(rho) at the sharpest edges
    /// (110-120 km), and its slope within `h^3 |f''''| / 72 ~ 1.4e-9 / km`, i.e. 1e-6 of the
    /// smallest slope (1 / 268 km), at 200,000 altitudes between and on the nodes.
    #[test]
    fn smooth_table_reproduces_the_smooth_model() {
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..200_000 {
            let h = k as f64 * (SMOOTH_TABLE_TOP_KM / 200_000.0) * 0.999_999_7;
            let (v, m) = smooth_table_eval(h).unwrap();
            let (v0, m0) = smooth_log_density(h, band(h));
            worst.0 = worst.0.max((v - v0).abs());
            worst.1 = worst.1.max((m - m0).abs() / m0.abs());
        }
        assert!(worst.0 < 5e-11, "ln rho off by {}", worst.0);
        assert!(worst.1 < 1e-6, "slope off by {} relative", worst.1);
        assert!(smooth_table_eval(-1.0).is_none());
        assert!(smooth_table_eval(SMOOTH_TABLE_TOP_KM).is_none());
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
