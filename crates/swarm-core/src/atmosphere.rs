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
//! 4 % above 150 km (tests below).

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
                let rho = NOMINAL_DENSITY_KG_M3[k] * (-(alt_km - BASE_ALTITUDE_KM[k]) / h).exp();
                (rho, -rho / (h * 1e3))
            }
            Atmosphere::ExponentialSmooth => {
                let (ln_rho, slope_per_km) = SMOOTH_TABLE
                    .eval(alt_km)
                    .unwrap_or_else(|| smooth_log_density(alt_km, band(alt_km)));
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

/// Width (standard deviation) of the Gaussian that smooths the table in
/// [`Atmosphere::ExponentialSmooth`] [km].
const SMOOTHING_KM: f64 = 5.0;

/// Beyond this many widths from an edge, the smoothed kink equals the sharp one to double
/// precision (`erfc(8 / sqrt 2) / 2 ~ 6e-16`).
const CUTOFF_WIDTHS: f64 = 8.0;

/// ln(rho) and its slope [1/km] of the smooth model.
///
/// The table's ln(rho) is piecewise linear in altitude: the first band's law plus, at each band
/// edge `e`, a value step `dv_e` (the bands agree only to their printed digits) and a slope change
/// `dm_e`. Convolving with a Gaussian of width `s` replaces `step(x)` by `Phi(x/s)` and
/// `max(x, 0)` by `x Phi(x/s) + s phi(x/s)` (`x = h - h_e`), which gives an entire function:
/// all derivatives exist and stay bounded, so the integrator's error estimate stays reliable
/// when a spacecraft crosses an edge (docs/MODELS.md). Edges farther than 8 widths differ from
/// their sharp form by less than double precision, so the sum starts from the sharp law of the
/// band `k` holding `alt_km` and corrects it only for the edges within 8 widths.
fn smooth_log_density(alt_km: f64, k: usize) -> (f64, f64) {
    let (mut value, mut slope) = band_law(k, alt_km);
    let reach = CUTOFF_WIDTHS * SMOOTHING_KM;
    // Edges are BASE_ALTITUDE_KM[1..]; visit those within `reach` of alt_km.
    let mut e = k;
    while e >= 1 && alt_km - BASE_ALTITUDE_KM[e] < reach {
        e -= 1;
    }
    for e in (e + 1).max(1)..BASE_ALTITUDE_KM.len() {
        let x = alt_km - BASE_ALTITUDE_KM[e];
        if x <= -reach {
            break;
        }
        let (l_prev, m_prev) = band_law(e - 1, BASE_ALTITUDE_KM[e]);
        let (l_here, m_here) = band_law(e, BASE_ALTITUDE_KM[e]);
        let (dv, dm) = (l_here - l_prev, m_here - m_prev);
        let u = x / SMOOTHING_KM;
        let cdf = 0.5 * libm::erfc(-u * std::f64::consts::FRAC_1_SQRT_2);
        let pdf = (-0.5 * u * u).exp() / (2.0 * std::f64::consts::PI).sqrt();
        // Smoothed minus sharp contribution of this edge (the sharp one is in band_law(k)).
        let (sharp_v, sharp_m) = if x >= 0.0 {
            (dv + dm * x, dm)
        } else {
            (0.0, 0.0)
        };
        value += dv * cdf + dm * (x * cdf + SMOOTHING_KM * pdf) - sharp_v;
        slope += dv * pdf / SMOOTHING_KM + dm * cdf - sharp_m;
    }
    (value, slope)
}

/// Node spacing of [`SMOOTH_TABLE`] [km].
const SMOOTH_TABLE_STEP_KM: f64 = 0.1;
/// Top of [`SMOOTH_TABLE`] [km]: above it (and below 0) the smooth model is evaluated directly.
const SMOOTH_TABLE_TOP_KM: f64 = 1100.0;

/// ln(rho) of the smooth model and its slope at nodes every 0.1 km, interpolated by cubic
/// Hermite polynomials: the direct sum costs an `erfc` and two `exp` per edge within 40 km,
/// several times the J2 relative acceleration it adds to (docs/BENCHMARKS.md). The
/// interpolation error is `h^4 max|f''''| / 384` with `|f''''|` up to
/// `|dm| |phi''(0)| / s^3 ~ 1e-4 km^-4` for the largest slope change `dm = 0.033 / km`
/// (110 km) and `2e-5` above 200 km: a density error below 3e-11 relative everywhere (5e-12
/// above 200 km; tested), far inside the model's own uncertainty. The interpolant is C1: its
/// curvature jumps at the nodes by a few parts in 1e4 of itself, which moves a drag
/// acceleration of ~1e-6 m/s^2 by nothing an integrator can see.
struct SmoothTable {
    ln_rho: Vec<f64>,
    slope_per_km: Vec<f64>,
}

impl SmoothTable {
    fn build() -> Self {
        let n = (SMOOTH_TABLE_TOP_KM / SMOOTH_TABLE_STEP_KM).round() as usize + 1;
        let (ln_rho, slope_per_km) = (0..n)
            .map(|i| {
                let h = i as f64 * SMOOTH_TABLE_STEP_KM;
                smooth_log_density(h, band(h))
            })
            .unzip();
        SmoothTable {
            ln_rho,
            slope_per_km,
        }
    }

    /// ln(rho) and slope [1/km] at `alt_km`, or `None` outside the table.
    #[inline]
    fn eval(&self, alt_km: f64) -> Option<(f64, f64)> {
        let u = alt_km / SMOOTH_TABLE_STEP_KM;
        if !(0.0..SMOOTH_TABLE_TOP_KM / SMOOTH_TABLE_STEP_KM).contains(&u) {
            return None;
        }
        let i = u as usize;
        let s = u - i as f64;
        let (v0, v1) = (self.ln_rho[i], *self.ln_rho.get(i + 1)?);
        let h = SMOOTH_TABLE_STEP_KM;
        let (m0, m1) = (self.slope_per_km[i] * h, self.slope_per_km[i + 1] * h);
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
}

static SMOOTH_TABLE: std::sync::LazyLock<SmoothTable> =
    std::sync::LazyLock::new(SmoothTable::build);

/// ln of the table's nominal densities, computed once.
static LN_DENSITY: std::sync::LazyLock<[f64; 28]> =
    std::sync::LazyLock::new(|| NOMINAL_DENSITY_KG_M3.map(f64::ln));

/// ln(rho) of band `k`'s law at `alt_km` and its slope [1/km].
#[inline]
fn band_law(k: usize, alt_km: f64) -> (f64, f64) {
    let h = SCALE_HEIGHT_KM[k];
    (LN_DENSITY[k] - (alt_km - BASE_ALTITUDE_KM[k]) / h, -1.0 / h)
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
            let (v, m) = SMOOTH_TABLE.eval(h).unwrap();
            let (v0, m0) = smooth_log_density(h, band(h));
            worst.0 = worst.0.max((v - v0).abs());
            worst.1 = worst.1.max((m - m0).abs() / m0.abs());
        }
        assert!(worst.0 < 5e-11, "ln rho off by {}", worst.0);
        assert!(worst.1 < 1e-6, "slope off by {} relative", worst.1);
        assert!(SMOOTH_TABLE.eval(-1.0).is_none());
        assert!(SMOOTH_TABLE.eval(SMOOTH_TABLE_TOP_KM).is_none());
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
