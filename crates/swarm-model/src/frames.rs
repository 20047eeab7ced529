//! Frames and state representations: classical elements, ECI, the chief's hybrid elements and
//! the LVLH frame of Morgan et al. (x radial outward, y along-track, z along the orbit normal:
//! the Hill/RTN axes).
//!
//! Conventions: ECI is the Earth-centred inertial frame with Z towards the north pole. The
//! hybrid elements are `[r, v_x, h, Omega, i, theta]` (Morgan et al., Section II and App. A):
//! geocentric distance [m], radial velocity [m/s], specific angular momentum [m^2/s], right
//! ascension of the ascending node [rad], inclination [rad] and argument of latitude [rad].
//! The LVLH-to-ECI rotation is `R3(-Omega) R1(-i) R3(-theta)`; its columns are the LVLH axes in
//! ECI. Relative velocity is the time derivative of the relative position *in* the rotating
//! frame, so conversions need the frame's angular velocity `(omega_x_rad_s, 0, omega_z_rad_s)` (Morgan
//! Eqs. 51-53), which depends on the force model; see [`crate::dynamics::chief`].

use crate::math;
use core::f64::consts::TAU;
use nalgebra::{Matrix3, Vector3};

/// Indices of the hybrid element vector `[r, v_x, h, Omega, i, theta]`.
pub mod hybrid_index {
    /// Geocentric distance r [m].
    pub const R: usize = 0;
    /// Radial velocity v_x [m/s].
    pub const VX: usize = 1;
    /// Specific angular momentum h [m^2/s].
    pub const H: usize = 2;
    /// Right ascension of the ascending node Omega [rad].
    pub const RAAN: usize = 3;
    /// Inclination i [rad].
    pub const INC: usize = 4;
    /// Argument of latitude theta [rad].
    pub const ARGL: usize = 5;
}

/// Classical (Keplerian) orbital elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassicalElements {
    /// Semi-major axis a [m].
    pub a_m: f64,
    /// Eccentricity e [-], 0 <= e < 1.
    pub e: f64,
    /// Inclination i [rad].
    pub inc_rad: f64,
    /// Right ascension of the ascending node Omega [rad].
    pub raan_rad: f64,
    /// Argument of perigee omega [rad].
    pub argp_rad: f64,
    /// True anomaly nu [rad].
    pub nu_rad: f64,
}

/// Position [m] and velocity [m/s] in ECI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianState {
    /// Position [m].
    pub r_m: Vector3<f64>,
    /// Velocity [m/s].
    pub v_m_s: Vector3<f64>,
}

impl CartesianState {
    /// As `[x, y, z, vx, vy, vz]`.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.r_m.x,
            self.r_m.y,
            self.r_m.z,
            self.v_m_s.x,
            self.v_m_s.y,
            self.v_m_s.z,
        ]
    }

    /// From `[x, y, z, vx, vy, vz]`.
    pub fn from_array(s: &[f64; 6]) -> Self {
        CartesianState {
            r_m: Vector3::new(s[0], s[1], s[2]),
            v_m_s: Vector3::new(s[3], s[4], s[5]),
        }
    }
}

/// Rotation about axis 1 by `a` (frame rotation, as in Vallado's ROT1).
fn rot1(a: f64) -> Matrix3<f64> {
    let (s, c) = math::sin_cos(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Rotation about axis 3 by `a` (frame rotation, as in Vallado's ROT3).
fn rot3(a: f64) -> Matrix3<f64> {
    let (s, c) = math::sin_cos(a);
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Classical elements to ECI position and velocity for gravitational parameter `mu` [m^3/s^2].
pub fn elements_to_eci(el: &ClassicalElements, mu: f64) -> CartesianState {
    let p = el.a_m * (1.0 - el.e * el.e);
    let (sn, cn) = math::sin_cos(el.nu_rad);
    let r = p / (1.0 + el.e * cn);
    let r_pf = Vector3::new(r * cn, r * sn, 0.0);
    let k = math::sqrt(mu / p);
    let v_pf = Vector3::new(-k * sn, k * (el.e + cn), 0.0);
    let q = (rot3(el.argp_rad) * rot1(el.inc_rad) * rot3(el.raan_rad)).transpose();
    CartesianState {
        r_m: q * r_pf,
        v_m_s: q * v_pf,
    }
}

/// ECI position and velocity to classical elements. For circular orbits the argument of perigee
/// is 0 and the true anomaly is the argument of latitude; for equatorial orbits Omega is 0 and
/// angles are measured from ECI X. Angles are in [0, 2 pi).
pub fn eci_to_elements(s: &CartesianState, mu: f64) -> ClassicalElements {
    let (r, v) = (s.r_m, s.v_m_s);
    let rn = r.norm();
    let h = r.cross(&v);
    let hn = h.norm();
    let e_vec = v.cross(&h) / mu - r / rn;
    let e = e_vec.norm();
    let energy = 0.5 * v.norm_squared() - mu / rn;
    let a = -mu / (2.0 * energy);
    let inc = math::acos((h.z / hn).clamp(-1.0, 1.0));
    let node = Vector3::new(-h.y, h.x, 0.0);
    let nn = node.norm();
    let equatorial = nn <= 1e-12 * hn;
    let raan = if equatorial {
        0.0
    } else {
        math::rem_euclid(math::atan2(node.y, node.x), TAU)
    };
    let node_hat = if equatorial { Vector3::x() } else { node / nn };
    let h_hat = h / hn;
    let ahead = h_hat.cross(&node_hat);
    let argl = math::rem_euclid(math::atan2(r.dot(&ahead), r.dot(&node_hat)), TAU);
    let (argp, nu) = if e <= 1e-12 {
        (0.0, argl)
    } else {
        let argp = math::rem_euclid(math::atan2(e_vec.dot(&ahead), e_vec.dot(&node_hat)), TAU);
        (argp, math::rem_euclid(argl - argp, TAU))
    };
    ClassicalElements {
        a_m: a,
        e,
        inc_rad: inc,
        raan_rad: raan,
        argp_rad: argp,
        nu_rad: nu,
    }
}

/// The LVLH-to-ECI rotation for node `raan`, inclination `inc` and argument of latitude `argl`
/// [rad]: columns are the LVLH unit vectors x (radial), y (along-track), z (normal) in ECI.
pub fn lvlh_to_eci_rotation(raan: f64, inc: f64, argl: f64) -> Matrix3<f64> {
    (rot3(argl) * rot1(inc) * rot3(raan)).transpose()
}

/// Hybrid elements `[r, v_x, h, Omega, i, theta]` to ECI position and velocity
/// (`r = r x`, `v = v_x x + h/r y`, Morgan Eq. 57).
pub fn hybrid_to_eci(x: &[f64; 6]) -> CartesianState {
    use hybrid_index::*;
    let c = lvlh_to_eci_rotation(x[RAAN], x[INC], x[ARGL]);
    let (xh, yh) = (c.column(0).into_owned(), c.column(1).into_owned());
    CartesianState {
        r_m: xh * x[R],
        v_m_s: xh * x[VX] + yh * (x[H] / x[R]),
    }
}

/// ECI position and velocity to hybrid elements. Omega is 0 for an equatorial orbit
/// (theta then measured from ECI X); theta is in [0, 2 pi).
pub fn eci_to_hybrid(s: &CartesianState) -> [f64; 6] {
    let (r, v) = (s.r_m, s.v_m_s);
    let rn = r.norm();
    let h = r.cross(&v);
    let hn = h.norm();
    let inc = math::acos((h.z / hn).clamp(-1.0, 1.0));
    let node = Vector3::new(-h.y, h.x, 0.0);
    let nn = node.norm();
    let equatorial = nn <= 1e-12 * hn;
    let raan = if equatorial {
        0.0
    } else {
        math::rem_euclid(math::atan2(node.y, node.x), TAU)
    };
    let node_hat = if equatorial { Vector3::x() } else { node / nn };
    let ahead = (h / hn).cross(&node_hat);
    let argl = math::rem_euclid(math::atan2(r.dot(&ahead), r.dot(&node_hat)), TAU);
    [rn, r.dot(&v) / rn, hn, raan, inc, argl]
}

/// Classical elements to hybrid elements (through ECI).
pub fn elements_to_hybrid(el: &ClassicalElements, mu: f64) -> [f64; 6] {
    eci_to_hybrid(&elements_to_eci(el, mu))
}

/// A deputy's relative state in the chief's LVLH frame, `[x, y, z, xdot, ydot, zdot]`
/// [m, m/s], to its ECI state, given the chief's ECI state, the LVLH-to-ECI rotation `c` and
/// the frame's angular velocity `omega` in LVLH coordinates [rad/s]:
/// `r_d = r + C l`, `v_d = v + C (l' + omega x l)`.
///
/// ```
/// use swarm_model::frames::{eci_to_lvlh, hybrid_to_eci, lvlh_to_eci, lvlh_to_eci_rotation};
/// use swarm_model::nalgebra::Vector3;
///
/// // A chief at r = 7000 km on a circular orbit (h = sqrt(mu r)), i = 0.9 rad, theta = 1.2 rad.
/// let r_m: f64 = 7.0e6;
/// let x = [r_m, 0.0, (3.986_004_418e14 * r_m).sqrt(), 0.4, 0.9, 1.2];
/// let chief = hybrid_to_eci(&x);
/// let c = lvlh_to_eci_rotation(x[3], x[4], x[5]);
/// let omega = Vector3::new(0.0, 0.0, x[2] / (r_m * r_m));
/// let rel = [120.0, -40.0, 15.0, 0.01, -0.2, 0.003];
/// let back = eci_to_lvlh(&chief, &c, &omega, &lvlh_to_eci(&chief, &c, &omega, &rel));
/// for (a, b) in rel.iter().zip(&back) {
///     assert!((a - b).abs() < 1e-8);
/// }
/// ```
pub fn lvlh_to_eci(
    chief: &CartesianState,
    c: &Matrix3<f64>,
    omega: &Vector3<f64>,
    rel: &[f64; 6],
) -> CartesianState {
    let l = Vector3::new(rel[0], rel[1], rel[2]);
    let ld = Vector3::new(rel[3], rel[4], rel[5]);
    CartesianState {
        r_m: chief.r_m + c * l,
        v_m_s: chief.v_m_s + c * (ld + omega.cross(&l)),
    }
}

/// The inverse of [`lvlh_to_eci`]: `l = C^T (r_d - r)`, `l' = C^T (v_d - v) - omega x l`.
pub fn eci_to_lvlh(
    chief: &CartesianState,
    c: &Matrix3<f64>,
    omega: &Vector3<f64>,
    deputy: &CartesianState,
) -> [f64; 6] {
    let ct = c.transpose();
    let l = ct * (deputy.r_m - chief.r_m);
    let ld = ct * (deputy.v_m_s - chief.v_m_s) - omega.cross(&l);
    [l.x, l.y, l.z, ld.x, ld.y, ld.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::MU_EARTH_M3_S2 as MU;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn elements_round_trip() {
        let cases = [
            (7e6, 0.01, 0.7, 1.1, 2.3, 0.4),
            (6.9e6, 0.3, 1.7, 5.0, 0.2, 3.0),
            (8e6, 0.001, 3.0, 0.1, 4.0, 6.0),
        ];
        for (a, e, i, o, w, nu) in cases {
            let el = ClassicalElements {
                a_m: a,
                e,
                inc_rad: i,
                raan_rad: o,
                argp_rad: w,
                nu_rad: nu,
            };
            let back = eci_to_elements(&elements_to_eci(&el, MU), MU);
            assert!(close(back.a_m, a, 1e-6));
            assert!(close(back.e, e, 1e-12));
            assert!(close(back.inc_rad, i, 1e-12));
            assert!(close(back.raan_rad, o, 1e-12));
            assert!(close(back.argp_rad, w, 1e-9));
            assert!(close(back.nu_rad, nu, 1e-9));
        }
    }

    #[test]
    fn hybrid_round_trip_and_geometry() {
        let el = ClassicalElements {
            a_m: 6878.137e3,
            e: 0.0,
            inc_rad: 45f64.to_radians(),
            raan_rad: 0.3,
            argp_rad: 0.0,
            nu_rad: 45f64.to_radians(),
        };
        let s = elements_to_eci(&el, MU);
        let x = eci_to_hybrid(&s);
        assert!(close(x[0], 6878.137e3, 1e-6));
        assert!(close(x[1], 0.0, 1e-9));
        assert!(close(x[2], (MU * 6878.137e3).sqrt(), 1e-3));
        assert!(close(x[3], 0.3, 1e-14));
        assert!(close(x[4], 45f64.to_radians(), 1e-14));
        assert!(close(x[5], 45f64.to_radians(), 1e-13));
        let s2 = hybrid_to_eci(&x);
        assert!((s2.r_m - s.r_m).norm() < 1e-6);
        assert!((s2.v_m_s - s.v_m_s).norm() < 1e-9);
        // Earth's axis in LVLH is (sin th sin i, cos th sin i, cos i) (Morgan Eq. 57).
        let c = lvlh_to_eci_rotation(x[3], x[4], x[5]);
        let z_lvlh = c.transpose() * Vector3::z();
        let (st, ct) = x[5].sin_cos();
        let (si, ci) = x[4].sin_cos();
        assert!((z_lvlh - Vector3::new(st * si, ct * si, ci)).norm() < 1e-15);
    }

    #[test]
    fn equatorial_hybrid_measures_theta_from_x() {
        let el = ClassicalElements {
            a_m: 7e6,
            e: 0.0,
            inc_rad: 0.0,
            raan_rad: 0.0,
            argp_rad: 0.0,
            nu_rad: 1.0,
        };
        let x = elements_to_hybrid(&el, MU);
        assert_eq!(x[3], 0.0);
        assert!(close(x[5], 1.0, 1e-14));
    }

    #[test]
    fn lvlh_round_trip() {
        let x = [6.9e6, 10.0, 5.2e10, 0.4, 0.9, 2.0];
        let chief = hybrid_to_eci(&x);
        let c = lvlh_to_eci_rotation(x[3], x[4], x[5]);
        let omega = Vector3::new(1e-6, 0.0, x[2] / (x[0] * x[0]));
        let rel = [100.0, -250.0, 40.0, 0.01, -0.22, 0.03];
        let d = lvlh_to_eci(&chief, &c, &omega, &rel);
        let back = eci_to_lvlh(&chief, &c, &omega, &d);
        for k in 0..6 {
            assert!(
                close(back[k], rel[k], 1e-8),
                "{k}: {} vs {}",
                back[k],
                rel[k]
            );
        }
    }
}
