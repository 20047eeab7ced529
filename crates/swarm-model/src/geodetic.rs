//! Earth-fixed positions and geodetic coordinates on the WGS-84 ellipsoid (semi-major axis
//! [`R_EARTH_M`], flattening [`WGS84_FLATTENING`]): what an atmosphere model such as
//! NRLMSISE-00 is evaluated at.
//!
//! The Earth-fixed frame is the inertial frame turned about its Z axis by the Earth's rotation
//! angle (the angle from the inertial X axis to the Greenwich meridian, GMST in swarm-core's
//! epochs): precession, nutation and polar motion are neglected, as in the frame itself.

use crate::constants::{R_EARTH_M, WGS84_FLATTENING};
use crate::math;

/// Geodetic coordinates of a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude [rad], -pi/2 to pi/2.
    pub lat_rad: f64,
    /// East longitude [rad], -pi to pi.
    pub lon_rad: f64,
    /// Height above the ellipsoid along its normal [m].
    pub alt_m: f64,
}

/// The Earth-fixed position of the inertial position `r_eci_m` when the Earth has turned by
/// `earth_rotation_angle_rad`: `R3(angle) r`.
pub fn eci_to_ecef_position(r_eci_m: &[f64; 3], earth_rotation_angle_rad: f64) -> [f64; 3] {
    let (s, c) = math::sin_cos(earth_rotation_angle_rad);
    [
        c * r_eci_m[0] + s * r_eci_m[1],
        -s * r_eci_m[0] + c * r_eci_m[1],
        r_eci_m[2],
    ]
}

/// Geodetic latitude, longitude and height of the Earth-fixed position `r_ecef_m`, by
/// Bowring's iteration on the parametric latitude (B. R. Bowring, Survey Review 23(181),
/// 1976): three iterations from the geocentric guess, below 1e-12 rad (6 micrometres on the
/// ground) for any point from the surface to beyond geostationary altitude (tested). The
/// height is `p cos(lat) + z sin(lat) - a sqrt(1 - e^2 sin^2(lat))`, exact at the poles too.
pub fn ecef_to_geodetic(r_ecef_m: &[f64; 3]) -> Geodetic {
    let [x, y, z] = *r_ecef_m;
    let a = R_EARTH_M;
    let f = WGS84_FLATTENING;
    let b = a * (1.0 - f);
    let e2 = f * (2.0 - f);
    let ep2 = e2 / ((1.0 - f) * (1.0 - f));
    let p = math::sqrt(x * x + y * y);
    let mut beta = math::atan2(z, (1.0 - f) * p);
    let mut lat = beta;
    for _ in 0..3 {
        let (sb, cb) = math::sin_cos(beta);
        lat = math::atan2(z + ep2 * b * sb * sb * sb, p - e2 * a * cb * cb * cb);
        let (sl, cl) = math::sin_cos(lat);
        beta = math::atan2((1.0 - f) * sl, cl);
    }
    let (sl, cl) = math::sin_cos(lat);
    Geodetic {
        lat_rad: lat,
        lon_rad: math::atan2(y, x),
        alt_m: p * cl + z * sl - a * math::sqrt(1.0 - e2 * sl * sl),
    }
}

/// The Earth-fixed position of geodetic coordinates `g` (the closed form that
/// [`ecef_to_geodetic`] inverts).
pub fn geodetic_to_ecef(g: &Geodetic) -> [f64; 3] {
    let f = WGS84_FLATTENING;
    let e2 = f * (2.0 - f);
    let (sl, cl) = math::sin_cos(g.lat_rad);
    let (so, co) = math::sin_cos(g.lon_rad);
    let n = R_EARTH_M / math::sqrt(1.0 - e2 * sl * sl);
    [
        (n + g.alt_m) * cl * co,
        (n + g.alt_m) * cl * so,
        (n * (1.0 - e2) + g.alt_m) * sl,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geodetic_coordinates_round_trip_from_the_surface_to_geostationary_altitude() {
        let mut worst = (0.0f64, 0.0f64);
        for alt_km in [0.0, 0.5, 100.0, 500.0, 2000.0, 36_000.0] {
            for lat_deg in [
                -90.0, -89.9, -60.0, -45.0, -1e-9, 0.0, 10.0, 45.0, 63.4, 89.99, 90.0,
            ] {
                for lon_deg in [-179.0, -90.0, 0.0, 33.0, 120.0, 180.0] {
                    let g = Geodetic {
                        lat_rad: f64::to_radians(lat_deg),
                        lon_rad: f64::to_radians(lon_deg),
                        alt_m: alt_km * 1e3,
                    };
                    let back = ecef_to_geodetic(&geodetic_to_ecef(&g));
                    worst.0 = worst.0.max((back.lat_rad - g.lat_rad).abs());
                    worst.1 = worst.1.max((back.alt_m - g.alt_m).abs());
                    if lat_deg.abs() < 90.0 {
                        let dlon = (back.lon_rad - g.lon_rad + std::f64::consts::PI)
                            .rem_euclid(std::f64::consts::TAU)
                            - std::f64::consts::PI;
                        assert!(dlon.abs() < 1e-12, "{lat_deg} {lon_deg}: {dlon}");
                    }
                }
            }
        }
        assert!(worst.0 < 1e-12 && worst.1 < 1e-6, "{worst:?}");
    }

    #[test]
    fn the_earth_fixed_frame_is_the_inertial_one_turned_by_the_rotation_angle() {
        let r = [7.0e6, 0.0, 1.0e6];
        let quarter = eci_to_ecef_position(&r, core::f64::consts::FRAC_PI_2);
        // After a quarter turn the inertial X axis points to longitude -90 deg.
        assert!((quarter[0]).abs() < 1e-6 && (quarter[1] + 7.0e6).abs() < 1e-6);
        assert_eq!(quarter[2], 1.0e6);
        let g = ecef_to_geodetic(&[R_EARTH_M + 500e3, 0.0, 0.0]);
        assert_eq!((g.lat_rad, g.lon_rad), (0.0, 0.0));
        assert!((g.alt_m - 500e3).abs() < 1e-6);
    }
}
