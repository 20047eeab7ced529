//! Relative-motion geometry of Vadali et al.: the unit-sphere expressions (Eqs. 1-3), their
//! small-motion forms (Eqs. 4-6), the first-order eccentricity expansions (Eqs. 7-13) and the
//! amplitude/phase forms of the in-plane and cross-track motion (Eqs. 14-20).
//!
//! `x, y, z` are the radial, along-track and cross-track separations in the chief's LVLH frame
//! (the Hill axes of [`crate::frames`]); subscript 0 is the chief and 1 the deputy.

use super::elements::{wrap_pi, OrbitElements};

/// One satellite on the unit sphere: its radius [m], inclination [rad] and argument of
/// latitude [rad] (the node enters Eqs. 1-3 only through the difference `Omega1 - Omega0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpherePoint {
    /// Geocentric distance R [m].
    pub r_m: f64,
    /// Inclination i [rad].
    pub inc_rad: f64,
    /// Argument of latitude theta [rad].
    pub argl_rad: f64,
}

/// The exact relative position `[x, y, z]` [m] of Eqs. 1-3 (unit-sphere approach), for the
/// chief `c`, the deputy `d` and the node difference `d_raan_rad = Omega1 - Omega0` [rad].
pub fn unit_sphere_position_m(c: &SpherePoint, d: &SpherePoint, d_raan_rad: f64) -> [f64; 3] {
    let (i0, i1, th0) = (c.inc_rad, d.inc_rad, c.argl_rad);
    let dth = d.argl_rad - c.argl_rad;
    let do_ = d_raan_rad;
    let (c0, s0) = ((0.5 * i0).cos().powi(2), (0.5 * i0).sin().powi(2));
    let (c1, s1) = ((0.5 * i1).cos().powi(2), (0.5 * i1).sin().powi(2));
    let sisi = 0.5 * i0.sin() * i1.sin();
    let x = -c.r_m
        + d.r_m
            * (c0 * c1 * (dth + do_).cos()
                + s0 * s1 * (dth - do_).cos()
                + s0 * c1 * (2.0 * th0 + dth + do_).cos()
                + c0 * s1 * (2.0 * th0 + dth - do_).cos()
                + sisi * (dth.cos() - (2.0 * th0 + dth).cos()));
    let y = d.r_m
        * (c0 * c1 * (dth + do_).sin() + s0 * s1 * (dth - do_).sin()
            - s0 * c1 * (2.0 * th0 + dth + do_).sin()
            - c0 * s1 * (2.0 * th0 + dth - do_).sin()
            + sisi * (dth.sin() + (2.0 * th0 + dth).sin()));
    let z = d.r_m
        * ((i1.sin() * i0.cos() - i1.cos() * i0.sin() * do_.cos()) * d.argl_rad.sin()
            - i0.sin() * do_.sin() * d.argl_rad.cos());
    [x, y, z]
}

/// The small-motion forms of Eqs. 4-6 [m]: `x = R1 - R0`,
/// `y = R0 (dtheta + dOmega cos i0)`, `z = R0 (di sin theta1 - sin i0 dOmega cos theta1)`.
pub fn small_motion_position_m(c: &SpherePoint, d: &SpherePoint, d_raan_rad: f64) -> [f64; 3] {
    let dth = wrap_pi(d.argl_rad - c.argl_rad);
    let di = d.inc_rad - c.inc_rad;
    [
        d.r_m - c.r_m,
        c.r_m * (dth + d_raan_rad * c.inc_rad.cos()),
        c.r_m * (di * d.argl_rad.sin() - c.inc_rad.sin() * d_raan_rad * d.argl_rad.cos()),
    ]
}

/// Eqs. 11-13: the relative position [m] of near-circular orbits from mean elements of chief
/// `c` and deputy `d`, to first order in eccentricity and in the element differences (higher
/// harmonics neglected).
pub fn near_circular_position_m(c: &OrbitElements, d: &OrbitElements) -> [f64; 3] {
    let a0 = c.a_m;
    let (e0, e1) = (c.e, d.e);
    let dm = wrap_pi(d.mean_anomaly_rad - c.mean_anomaly_rad);
    let dlam = wrap_pi(d.mean_argument_of_latitude_rad() - c.mean_argument_of_latitude_rad());
    let dnode = wrap_pi(d.raan_rad - c.raan_rad);
    let di = d.inc_rad - c.inc_rad;
    let (sm0, cm0) = c.mean_anomaly_rad.sin_cos();
    let (e1s, e1c) = (e1 * dm.sin(), e1 * dm.cos());
    let lam1 = d.mean_argument_of_latitude_rad();
    let x = (d.a_m - a0) + a0 * (e1s * sm0 + (e0 - e1c) * cm0);
    let y = a0 * (dlam + dnode * c.inc_rad.cos() - e0 * e1s)
        + 2.0 * a0 * (-(e0 - e1c) * sm0 + e1s * cm0);
    let z = a0
        * (di * lam1.sin()
            - c.inc_rad.sin() * dnode * lam1.cos()
            - 1.5 * e0 * (di * d.argp_rad.sin() - c.inc_rad.sin() * dnode * d.argp_rad.cos()));
    [x, y, z]
}

/// The in-plane amplitude `rho_x = a0 sqrt((e1 sin dM)^2 + (e0 - e1 cos dM)^2)` [m] (Eq. 16).
pub fn in_plane_amplitude_m(a0_m: f64, e0: f64, e1: f64, dm_rad: f64) -> f64 {
    a0_m * (e1 * dm_rad.sin()).hypot(e0 - e1 * dm_rad.cos())
}

/// The in-plane phase `phi = atan[(e0 - e1 cos dM) / (e1 sin dM)]` [rad] (Eq. 17), taken with
/// the quadrant that makes Eq. 14, `x = da + rho_x sin(M0 + phi)`, reproduce Eq. 11.
pub fn in_plane_phase_rad(e0: f64, e1: f64, dm_rad: f64) -> f64 {
    (e0 - e1 * dm_rad.cos()).atan2(e1 * dm_rad.sin())
}

/// The cross-track amplitude `rho_z = a0 sqrt(di^2 + (dOmega(0) + dOmega' t)^2 sin^2 i0)` [m]
/// (Eq. 19) at time `t_s` [s].
pub fn cross_track_amplitude_m(
    a0_m: f64,
    inc0_rad: f64,
    di_rad: f64,
    d_raan0_rad: f64,
    d_raan_rate_rad_s: f64,
    t_s: f64,
) -> f64 {
    let node = (d_raan0_rad + d_raan_rate_rad_s * t_s) * inc0_rad.sin();
    a0_m * di_rad.hypot(node)
}

/// The cross-track phase `psi = atan[-(dOmega(0) + dOmega' t) sin i0 / di]` [rad] (Eq. 20),
/// with the quadrant that makes Eq. 18, `z = rho_z sin(lambda1 + psi)`, reproduce Eq. 13.
pub fn cross_track_phase_rad(
    inc0_rad: f64,
    di_rad: f64,
    d_raan0_rad: f64,
    d_raan_rate_rad_s: f64,
    t_s: f64,
) -> f64 {
    let node = (d_raan0_rad + d_raan_rate_rad_s * t_s) * inc0_rad.sin();
    (-node).atan2(di_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eqs. 4-6 are Eqs. 1-3 to first order in the differences: for a 1 km separation the
    /// difference is O(rho^2 / R) ~ 0.14 m, and it shrinks 100-fold when the separation does
    /// 10-fold.
    #[test]
    fn small_motion_is_first_order_of_the_unit_sphere() {
        let c = SpherePoint {
            r_m: 7.1e6,
            inc_rad: 0.9,
            argl_rad: 1.3,
        };
        let err = |scale: f64| {
            let d = SpherePoint {
                r_m: 7.1e6 + 300.0 * scale,
                inc_rad: 0.9 + 1e-4 * scale,
                argl_rad: 1.3 + 8e-5 * scale,
            };
            let dn = -6e-5 * scale;
            let (e, s) = (
                unit_sphere_position_m(&c, &d, dn),
                small_motion_position_m(&c, &d, dn),
            );
            (0..3).map(|k| (e[k] - s[k]).abs()).fold(0.0, f64::max)
        };
        let (e1, e10) = (err(1.0), err(10.0));
        println!(
            "Eqs. 4-6 vs 1-3: {e1:.3} m at ~1 km, ratio {:.1} for 10x",
            e10 / e1
        );
        // O(rho^2/R) for rho ~ 1 km: 0.14 m.
        const SECOND_ORDER_M: f64 = 0.5;
        assert!(e1 < SECOND_ORDER_M, "{e1}");
        // Quadratic: 100x for 10x, within the third-order part.
        assert!((e10 / e1 - 100.0).abs() < 10.0, "{}", e10 / e1);
    }

    /// Eq. 14 with Eqs. 16-17 is Eq. 11, and Eq. 18 with Eqs. 19-20 (t = 0, e0 = 0) is Eq. 13.
    #[test]
    fn amplitude_phase_forms_reproduce_eqs_11_and_13() {
        // Round-off of a 7e6 m semi-major axis times small elements.
        const ROUND_OFF_M: f64 = 1e-8;
        let c = OrbitElements {
            a_m: 7.1e6,
            e: 2e-4,
            inc_rad: 0.8,
            raan_rad: 0.1,
            argp_rad: 0.5,
            mean_anomaly_rad: 1.3,
        };
        let d = OrbitElements {
            a_m: 7.1e6 + 3.0,
            e: 1.5e-4,
            inc_rad: 0.8 + 1e-4,
            raan_rad: 0.1 - 5e-5,
            argp_rad: 2.0,
            mean_anomaly_rad: -0.2,
        };
        let p = near_circular_position_m(&c, &d);
        let dm = d.mean_anomaly_rad - c.mean_anomaly_rad;
        let rho_x = in_plane_amplitude_m(c.a_m, c.e, d.e, dm);
        let phi = in_plane_phase_rad(c.e, d.e, dm);
        let x14 = (d.a_m - c.a_m) + rho_x * (c.mean_anomaly_rad + phi).sin();
        assert!((x14 - p[0]).abs() < ROUND_OFF_M);
        let c0 = OrbitElements { e: 0.0, ..c };
        let z = near_circular_position_m(&c0, &d)[2];
        let di = d.inc_rad - c.inc_rad;
        let dn = d.raan_rad - c.raan_rad;
        let rho_z = cross_track_amplitude_m(c.a_m, c.inc_rad, di, dn, 0.0, 0.0);
        let psi = cross_track_phase_rad(c.inc_rad, di, dn, 0.0, 0.0);
        let z18 = rho_z * (d.mean_argument_of_latitude_rad() + psi).sin();
        assert!((z18 - z).abs() < ROUND_OFF_M);
    }
}
