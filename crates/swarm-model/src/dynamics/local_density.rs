//! The atmosphere around the chief, as its deputies' drag sees it: the density at the chief and
//! the first and second derivatives of `ln rho` that carry it to a deputy's offset.
//!
//! With the exponential tables a deputy's density is the table's at its own altitude, exactly.
//! NRLMSISE-00 costs about 6 us per evaluation (docs/BENCHMARKS.md), too much for every deputy
//! at every right-hand side, and its density also varies horizontally (with latitude, local
//! time and longitude). The deputies take it from a second-order model of `ln rho` about the
//! chief in its LVLH frame, `ln rho_j = ln rho + g . d + d . H d / 2` with `d = (dr, y, z)`:
//! `dr = r_j - r` the deputy's height above the chief's sphere and `(y, z)` its along- and
//! cross-track offsets. The gradient `g` and the Hessian `H` are central differences over
//! [`DIFFERENCE_STEP_M`], along the radius and along arcs of the chief's sphere. docs/MODELS.md
//! ("NRLMSISE-00 in the dynamics") measures the model against NRLMSISE-00 at the deputy.

use crate::atmosphere::nrlmsise00::MIN_ALTITUDE_KM;
use crate::atmosphere::thermosphere::Thermosphere;
use crate::frames::lvlh_to_eci_rotation;
use crate::math;

/// The density at the chief and the derivatives of `ln rho` about it, in the chief's LVLH
/// directions `(r, y, z)`: radial, along-track and cross-track on the chief's sphere.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LocalDensity {
    /// Density at the chief [kg/m^3].
    pub rho_kg_m3: f64,
    /// `d ln rho / dt` along the chief's motion [1/s].
    pub dln_rho_dt_per_s: f64,
    /// The gradient of `ln rho`, `(d/dr, d/dy, d/dz)` [1/m].
    pub gradient_per_m: [f64; 3],
    /// The Hessian of `ln rho`: `[rr, yy, zz, ry, rz, yz]` [1/m^2].
    pub hessian_per_m2: [f64; 6],
}

/// The difference step of the spatial derivatives [m]: small against the scale height (at
/// least 30 km above 200 km) and the horizontal scales, large against the model's rounding.
pub const DIFFERENCE_STEP_M: f64 = 1_000.0;

/// The time step of `d ln rho / dt` at a fixed inertial point [s] (a central difference of a
/// term that changes over hours).
pub const TIME_STEP_S: f64 = 10.0;

impl LocalDensity {
    /// The density [kg/m^3] a deputy sees `dr_m` above the chief's sphere and `(y_m, z_m)`
    /// along- and cross-track of it (the model of the module documentation).
    #[inline(always)]
    pub fn at_offset(&self, dr_m: f64, y_m: f64, z_m: f64) -> f64 {
        let [gr, gy, gz] = self.gradient_per_m;
        let [hrr, hyy, hzz, hry, hrz, hyz] = self.hessian_per_m2;
        let ln_ratio = dr_m * (gr + 0.5 * hrr * dr_m + hry * y_m + hrz * z_m)
            + y_m * (gy + 0.5 * hyy * y_m + hyz * z_m)
            + z_m * (gz + 0.5 * hzz * z_m);
        self.rho_kg_m3 * math::exp(ln_ratio)
    }

    /// The density alone (no derivatives: every deputy sees the chief's).
    #[inline]
    pub fn uniform(rho_kg_m3: f64) -> Self {
        LocalDensity {
            rho_kg_m3,
            ..LocalDensity::default()
        }
    }
}

/// Why NRLMSISE-00 has no density at the chief: it is below the model's lowest altitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BelowModel {
    /// The geodetic altitude [m].
    pub alt_m: f64,
}

/// The chief's LVLH axes `x_hat, y_hat, z_hat` in ECI for hybrid elements
/// `x = [r, v_x, h, Omega, i, theta]`: the columns of [`lvlh_to_eci_rotation`].
#[inline]
fn lvlh_axes(x: &[f64; 6]) -> [[f64; 3]; 3] {
    lvlh_to_eci_rotation(x[3], x[4], x[5]).into()
}

/// The NRLMSISE-00 density around a chief at hybrid state `x` `t_s` after the epoch, with
/// every derivative if `full` (fifteen evaluations: the chief, two per axis, two per pair of
/// axes, two in time), the density alone if not (one).
///
/// # Errors
/// [`BelowModel`] if the chief is below [`MIN_ALTITUDE_KM`].
pub fn nrlmsise00_local_density(
    th: &Thermosphere,
    t_s: f64,
    x: &[f64; 6],
    full: bool,
) -> Result<LocalDensity, BelowModel> {
    let axes = lvlh_axes(x);
    let r = x[0];
    let centre_point = axes[0].map(|c| r * c);
    let centre = th.density_eci(t_s, &centre_point);
    if centre.alt_m.is_nan() || centre.alt_m < MIN_ALTITUDE_KM * 1e3 {
        return Err(BelowModel {
            alt_m: centre.alt_m,
        });
    }
    let rho = centre.rho_kg_m3;
    if !full {
        return Ok(LocalDensity::uniform(rho));
    }
    let d = DIFFERENCE_STEP_M;
    let f0 = math::ln(rho);
    // ln rho at offsets (a, b, c) steps along (r, y, z): at the distance r + a d from the
    // Earth's centre exactly, as `at_offset` counts the height (a horizontal step of d off the
    // radius would otherwise also climb d^2 / 2r, 7 cm, which the mixed derivatives see).
    let f = |a: f64, b: f64, c: f64| {
        let (radial, along, cross) = (r + a * d, b * d, c * d);
        let scale = radial / math::sqrt(radial * radial + along * along + cross * cross);
        let [xh, yh, zh] = axes;
        let p = [
            scale * (radial * xh[0] + along * yh[0] + cross * zh[0]),
            scale * (radial * xh[1] + along * yh[1] + cross * zh[1]),
            scale * (radial * xh[2] + along * yh[2] + cross * zh[2]),
        ];
        math::ln(th.density_eci(t_s, &p).rho_kg_m3)
    };
    // ln rho two steps along each axis, each pair of axes; written out, so that no index is
    // computed (and no bounds check can panic).
    let [rp, rm] = [f(1.0, 0.0, 0.0), f(-1.0, 0.0, 0.0)];
    let [yp, ym] = [f(0.0, 1.0, 0.0), f(0.0, -1.0, 0.0)];
    let [zp, zm] = [f(0.0, 0.0, 1.0), f(0.0, 0.0, -1.0)];
    let gradient_per_m = [
        (rp - rm) / (2.0 * d),
        (yp - ym) / (2.0 * d),
        (zp - zm) / (2.0 * d),
    ];
    let second = |p: f64, m: f64| (p - 2.0 * f0 + m) / (d * d);
    // Mixed second derivatives from the axis points and (+, +), (-, -):
    // f_ij = (f(+,+) + f(-,-) - f(+i) - f(-i) - f(+j) - f(-j) + 2 f0) / (2 d^2).
    let mixed = |pp: f64, mm: f64, axis_i: f64, axis_j: f64| {
        (pp + mm - axis_i - axis_j + 2.0 * f0) / (2.0 * d * d)
    };
    let ry = mixed(f(1.0, 1.0, 0.0), f(-1.0, -1.0, 0.0), rp + rm, yp + ym);
    let rz = mixed(f(1.0, 0.0, 1.0), f(-1.0, 0.0, -1.0), rp + rm, zp + zm);
    let yz = mixed(f(0.0, 1.0, 1.0), f(0.0, -1.0, -1.0), yp + ym, zp + zm);
    let hessian_per_m2 = [second(rp, rm), second(yp, ym), second(zp, zm), ry, rz, yz];
    let [later, earlier] = [1.0, -1.0].map(|s| {
        math::ln(
            th.density_eci(t_s + s * TIME_STEP_S, &centre_point)
                .rho_kg_m3,
        )
    });
    // The chief moves at v_x along x_hat and h / r along y_hat.
    let dln_dt = gradient_per_m[0] * x[1]
        + gradient_per_m[1] * (x[2] / r)
        + (later - earlier) / (2.0 * TIME_STEP_S);
    Ok(LocalDensity {
        rho_kg_m3: rho,
        dln_rho_dt_per_s: dln_dt,
        gradient_per_m,
        hessian_per_m2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::nrlmsise00::SpaceWeather;
    use crate::atmosphere::thermosphere::EarthClock;

    /// The local model against NRLMSISE-00 evaluated at the deputy, on the 27 corners, edge
    /// and face centres of a cube of +-2 km about a 500 km chief at 40 places along its orbit
    /// and times, at low and high activity. Measured: 6.0e-7 (low) and 6.3e-8 (high) of the
    /// density, where the gradient alone errs by 1.8e-4 and 2.6e-5 and the gradient with the
    /// radial curvature alone by 4.5e-6 and 3.2e-6. Bounds 2x.
    #[test]
    fn local_model_matches_the_model_at_the_deputy() {
        for (weather, bound) in [(SpaceWeather::LOW, 1.2e-6), (SpaceWeather::HIGH, 1.3e-7)] {
            let th = Thermosphere {
                weather,
                clock: EarthClock {
                    earth_rotation_angle0_rad: 2.93,
                    day_of_year0: 60.5,
                    days_in_year: 365.0,
                },
            };
            let mut worst = 0.0f64;
            for k in 0..40 {
                let x = [6.878e6, 0.0, 5.236e10, 0.3, 0.785, 0.157 * k as f64];
                let t = 300.0 * k as f64;
                let l = nrlmsise00_local_density(&th, t, &x, true).unwrap();
                let axes = lvlh_axes(&x);
                for j in 0..27 {
                    let o = [j % 3, (j / 3) % 3, j / 9].map(|v| (v as f64 - 1.0) * 2000.0);
                    let p = [0, 1, 2].map(|c| {
                        (x[0] + o[0]) * axes[0][c] + o[1] * axes[1][c] + o[2] * axes[2][c]
                    });
                    let rj = math::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
                    let exact = th.density_eci(t, &p).rho_kg_m3;
                    worst = worst.max((l.at_offset(rj - x[0], o[1], o[2]) / exact - 1.0).abs());
                }
            }
            assert!(worst < bound, "{weather:?}: {worst:e}");
        }
    }

    /// Below the model's lowest altitude there is no density.
    #[test]
    fn below_the_model_is_an_error() {
        let th = Thermosphere {
            weather: SpaceWeather::MODERATE,
            clock: EarthClock {
                earth_rotation_angle0_rad: 0.0,
                day_of_year0: 1.0,
                days_in_year: 365.0,
            },
        };
        let x = [
            crate::constants::R_EARTH_M + 60e3,
            0.0,
            5.0e10,
            0.0,
            0.0,
            0.0,
        ];
        assert!(nrlmsise00_local_density(&th, 0.0, &x, false).is_err());
    }
}
