// Vallado's exponential table and the smoothed law built from it: shared by the crate
// (atmosphere/vallado.rs) and by build.rs, which tabulates the smoothed law at compile time.
// It uses `m::{exp, erfc, sqrt}` and `LN_DENSITY` from the including scope.

/// Base altitudes of Vallado's exponential model [km].
pub(crate) const BASE_ALTITUDE_KM: [f64; 28] = [
    0.0, 25.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0, 140.0, 150.0,
    180.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0, 600.0, 700.0, 800.0, 900.0, 1000.0,
];

/// Nominal densities at the base altitudes [kg/m^3].
pub(crate) const NOMINAL_DENSITY_KG_M3: [f64; 28] = [
    1.225, 3.899e-2, 1.774e-2, 3.972e-3, 1.057e-3, 3.206e-4, 8.770e-5, 1.905e-5, 3.396e-6,
    5.297e-7, 9.661e-8, 2.438e-8, 8.484e-9, 3.845e-9, 2.070e-9, 5.464e-10, 2.789e-10, 7.248e-11,
    2.418e-11, 9.518e-12, 3.725e-12, 1.585e-12, 6.967e-13, 1.454e-13, 3.614e-14, 1.170e-14,
    5.245e-15, 3.019e-15,
];

/// Scale heights of the bands [km].
pub(crate) const SCALE_HEIGHT_KM: [f64; 28] = [
    7.249, 6.349, 6.682, 7.554, 8.382, 7.714, 6.549, 5.799, 5.382, 5.877, 7.263, 9.473, 12.636,
    16.149, 22.523, 29.740, 37.105, 45.546, 53.628, 53.298, 58.515, 60.828, 63.822, 71.835, 88.667,
    124.64, 181.05, 268.00,
];

/// Index of the band containing `alt_km` (band k covers [h_k, h_{k+1}); below 0 the first band,
/// above 1000 km the last).
#[inline]
pub(crate) fn band(alt_km: f64) -> usize {
    // partition_point: number of base altitudes <= alt.
    let p = BASE_ALTITUDE_KM.partition_point(|&b| b <= alt_km);
    p.saturating_sub(1)
}

/// Width (standard deviation) of the Gaussian that smooths the table in
/// [`Atmosphere::ExponentialSmooth`] [km].
pub(crate) const SMOOTHING_KM: f64 = 5.0;

/// Beyond this many widths from an edge, the smoothed kink equals the sharp one to double
/// precision (`erfc(8 / sqrt 2) / 2 ~ 6e-16`).
pub(crate) const CUTOFF_WIDTHS: f64 = 8.0;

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
pub(crate) fn smooth_log_density(alt_km: f64, k: usize) -> (f64, f64) {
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
        let cdf = 0.5 * m::erfc(-u * core::f64::consts::FRAC_1_SQRT_2);
        let pdf = m::exp(-0.5 * u * u) / m::sqrt(2.0 * core::f64::consts::PI);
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

/// ln(rho) of band `k`'s law at `alt_km` and its slope [1/km].
#[inline]
pub(crate) fn band_law(k: usize, alt_km: f64) -> (f64, f64) {
    let h = SCALE_HEIGHT_KM[k];
    (LN_DENSITY[k] - (alt_km - BASE_ALTITUDE_KM[k]) / h, -1.0 / h)
}

/// Node spacing of the smooth table [km].
pub(crate) const SMOOTH_TABLE_STEP_KM: f64 = 0.1;
/// Top of the smooth table [km]: above it (and below 0) the smooth model is evaluated directly.
pub(crate) const SMOOTH_TABLE_TOP_KM: f64 = 1100.0;

