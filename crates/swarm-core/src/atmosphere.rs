//! Atmospheric density models.
//!
//! The default is the exponential model of Vallado (D. A. Vallado, *Fundamentals of
//! Astrodynamics and Applications*, 4th ed., 2013, Table 8-4; the same 28 bands appear in the
//! 2nd and 3rd editions), valid 0-1000 km and extended above 1000 km with the last band, as
//! Vallado does. Altitude is measured above a sphere of radius [`crate::constants::R_EARTH_M`].
//!
//! The table's density is continuous at the band edges to its printed digits but its slope
//! (the scale height) jumps there. [`Atmosphere::ExponentialSmooth`] interpolates the logarithm
//! of the density through the same nodes with a C1 cubic Hermite, so the integrator never
//! sees a kink; see docs/MODELS.md for the effect of either choice.

use serde::{Deserialize, Serialize};

/// Base altitudes of Vallado's exponential model [km].
const BASE_ALTITUDE_KM: [f64; 28] = [
    0.0, 25.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0,
    180.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0, 600.0, 700.0, 800.0, 900.0, 1000.0,
];

/// Nominal densities at the base altitudes [kg/m^3].
const NOMINAL_DENSITY_KG_M3: [f64; 28] = [
    1.225, 3.899e-2, 1.774e-2, 3.972e-3, 1.057e-3, 3.206e-4, 8.770e-5, 1.905e-5, 3.396e-6,
    5.297e-7, 9.661e-8, 2.438e-8, 8.484e-9, 3.845e-9, 2.070e-9, 5.464e-10, 2.789e-10, 7.248e-11,
    2.418e-11, 9.518e-12, 3.725e-12, 1.585e-12, 6.967e-13, 1.454e-13, 3.614e-14, 1.170e-14,
    5.245e-15, 3.019e-15,
];

/// Scale heights of the bands [km].
const SCALE_HEIGHT_KM: [f64; 28] = [
    7.249, 6.349, 6.682, 7.554, 8.382, 7.714, 6.549, 5.799, 5.382, 5.877, 7.263, 9.473, 12.636,
    16.149, 22.523, 29.740, 37.105, 45.546, 53.628, 53.298, 58.515, 60.828, 63.822, 71.835, 88.667,
    124.64, 181.05, 268.00,
];

/// An atmospheric density model: density and its derivative with respect to altitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Atmosphere {
    /// Vallado's piecewise exponential table (the default).
    #[default]
    Exponential,
    /// The same nodes, with ln(rho) interpolated by a C1 cubic Hermite (node slopes: the mean of
    /// the two adjacent bands' -1/H).
    ExponentialSmooth,
}

impl Atmosphere {
    /// The names accepted in scenario files.
    pub const NAMES: &'static str = "exponential, exponential_smooth";

    /// Density rho [kg/m^3] and d rho / d altitude [kg/m^4] at geometric altitude `alt_m` [m].
    #[inline]
    pub fn density(self, alt_m: f64) -> (f64, f64) {
        let alt_km = alt_m * 1e-3;
        let k = band(alt_km);
        match self {
            Atmosphere::Exponential => {
                let h = SCALE_HEIGHT_KM[k];
                let rho = NOMINAL_DENSITY_KG_M3[k] * (-(alt_km - BASE_ALTITUDE_KM[k]) / h).exp();
                (rho, -rho / (h * 1e3))
            }
            Atmosphere::ExponentialSmooth => {
                let (ln_rho, slope_per_km) = smooth_log_density(alt_km, k);
                let rho = ln_rho.exp();
                (rho, rho * slope_per_km * 1e-3)
            }
        }
    }
}

/// Index of the band containing `alt_km` (band k covers [h_k, h_{k+1}); below 0 the first band,
/// above 1000 km the last).
#[inline]
fn band(alt_km: f64) -> usize {
    // partition_point: number of base altitudes <= alt.
    let p = BASE_ALTITUDE_KM.partition_point(|&b| b <= alt_km);
    p.saturating_sub(1)
}

/// Node slope of ln(rho) [1/km]: mean of the adjacent bands' slopes, one-sided at the ends.
fn node_slope(k: usize) -> f64 {
    let right = -1.0 / SCALE_HEIGHT_KM[k];
    if k == 0 {
        right
    } else {
        0.5 * (right - 1.0 / SCALE_HEIGHT_KM[k - 1])
    }
}

fn smooth_log_density(alt_km: f64, k: usize) -> (f64, f64) {
    let last = BASE_ALTITUDE_KM.len() - 1;
    let l0 = NOMINAL_DENSITY_KG_M3[k].ln();
    if k == last || alt_km < 0.0 {
        // Linear in ln(rho) beyond the table, with the end band's slope.
        let m = -1.0 / SCALE_HEIGHT_KM[k];
        return (l0 + m * (alt_km - BASE_ALTITUDE_KM[k]), m);
    }
    let (x0, x1) = (BASE_ALTITUDE_KM[k], BASE_ALTITUDE_KM[k + 1]);
    let l1 = NOMINAL_DENSITY_KG_M3[k + 1].ln();
    let (m0, m1) = (node_slope(k), node_slope(k + 1));
    let w = x1 - x0;
    let s = (alt_km - x0) / w;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let value = h00 * l0 + h10 * w * m0 + h01 * l1 + h11 * w * m1;
    let d00 = 6.0 * s2 - 6.0 * s;
    let d10 = 3.0 * s2 - 4.0 * s + 1.0;
    let d01 = -6.0 * s2 + 6.0 * s;
    let d11 = 3.0 * s2 - 2.0 * s;
    let slope = (d00 * l0 + d01 * l1) / w + d10 * m0 + d11 * m1;
    (value, slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_values_at_nodes() {
        for (i, &h) in BASE_ALTITUDE_KM.iter().enumerate() {
            let (rho, _) = Atmosphere::Exponential.density(h * 1e3);
            assert!((rho / NOMINAL_DENSITY_KG_M3[i] - 1.0).abs() < 1e-12);
            let (rho_s, _) = Atmosphere::ExponentialSmooth.density(h * 1e3);
            assert!((rho_s / NOMINAL_DENSITY_KG_M3[i] - 1.0).abs() < 1e-12);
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
                assert!((drho - fd).abs() <= 1e-6 * drho.abs(), "{model:?} {alt_km}: {drho} vs {fd}");
                assert!(rho > 0.0);
            }
        }
    }

    #[test]
    fn smooth_model_is_continuous_with_continuous_slope() {
        for &h in &BASE_ALTITUDE_KM[1..27] {
            let a = h * 1e3;
            let (l, dl) = Atmosphere::ExponentialSmooth.density(a - 1e-6);
            let (r, dr) = Atmosphere::ExponentialSmooth.density(a + 1e-6);
            assert!((l / r - 1.0).abs() < 1e-9);
            assert!((dl / dr - 1.0).abs() < 1e-6, "slope jump at {h} km");
        }
        // Within 10 % of the table everywhere in 100..1000 km.
        let mut a = 100e3;
        while a < 1000e3 {
            let (t, _) = Atmosphere::Exponential.density(a);
            let (s, _) = Atmosphere::ExponentialSmooth.density(a);
            assert!((s / t - 1.0).abs() < 0.1, "at {a} m: {s} vs {t}");
            a += 7e3;
        }
    }
}
