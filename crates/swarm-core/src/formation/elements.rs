//! Classical orbital elements with the mean anomaly, Kepler's equation, and the conversions to
//! the true-anomaly elements and ECI states of [`crate::frames`].
//!
//! Vadali et al. work with mean classical elements `(a, e, i, Omega, omega, M)` and the mean
//! argument of latitude `lambda = M + omega` (their Eqs. 7-10); this module holds that element
//! set and its validation. Nothing here knows about J2: the mean/osculating map is in
//! [`super::brouwer`].

use crate::frames::{eci_to_elements, elements_to_eci, CartesianState, ClassicalElements};
use std::f64::consts::{PI, TAU};

/// Classical orbital elements with the mean anomaly (osculating or mean, depending on use).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitElements {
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
    /// Mean anomaly M [rad].
    pub mean_anomaly_rad: f64,
}

/// An element set that cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ElementsError {
    /// An element is NaN or infinite.
    #[error("element '{name}' is not finite ({value})")]
    NonFinite {
        /// Which element.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The semi-major axis is not positive.
    #[error("semi-major axis {a_m} m is not positive")]
    SemiMajorAxis {
        /// a [m].
        a_m: f64,
    },
    /// The eccentricity is outside [0, 1).
    #[error("eccentricity {e} is outside [0, 1)")]
    Eccentricity {
        /// e [-].
        e: f64,
    },
    /// The orbit is (nearly) equatorial: the theory of Vadali et al. and Brouwer's
    /// transformation in the form used here need a node (|sin i| >= 1e-6).
    #[error("inclination {inc_deg} deg is (nearly) equatorial; the formation theory needs a node")]
    Equatorial {
        /// i [deg].
        inc_deg: f64,
    },
    /// The inclination is within the margin of the critical inclination (63.43 or 116.57 deg),
    /// where the long-period terms of Brouwer's transformation are singular (`1/(1 - 5 cos^2 i)`).
    #[error(
        "inclination {inc_deg} deg is at the critical inclination, where Brouwer's long-period \
         terms are singular (|1 - 5 cos^2 i| = {margin:e} < {limit:e})"
    )]
    CriticalInclination {
        /// i [deg].
        inc_deg: f64,
        /// |1 - 5 cos^2 i|.
        margin: f64,
        /// The smallest margin accepted.
        limit: f64,
    },
    /// A state with `r <= 0` or `h <= 0` (no orbit, no LVLH frame).
    #[error("degenerate state: no orbit plane or radius")]
    DegenerateState,
    /// The iterative osculating-to-mean inversion did not converge.
    #[error("osculating-to-mean iteration did not converge in {iterations} iterations (last correction {correction:e})")]
    NotConverged {
        /// Iterations made.
        iterations: usize,
        /// Size of the last correction (relative).
        correction: f64,
    },
}

impl OrbitElements {
    /// A circular orbit of semi-major axis `a_m` [m] and inclination `inc_rad` [rad], with the
    /// node, perigee and mean anomaly at zero (change them with struct update syntax).
    pub fn circular(a_m: f64, inc_rad: f64) -> Self {
        OrbitElements {
            a_m,
            e: 0.0,
            inc_rad,
            raan_rad: 0.0,
            argp_rad: 0.0,
            mean_anomaly_rad: 0.0,
        }
    }

    /// Checks that every element is finite, `a > 0` and `0 <= e < 1`.
    ///
    /// # Errors
    /// The first offending element.
    pub fn validate(&self) -> Result<(), ElementsError> {
        let named = [
            ("a_m", self.a_m),
            ("e", self.e),
            ("inc_rad", self.inc_rad),
            ("raan_rad", self.raan_rad),
            ("argp_rad", self.argp_rad),
            ("mean_anomaly_rad", self.mean_anomaly_rad),
        ];
        for (name, value) in named {
            if !value.is_finite() {
                return Err(ElementsError::NonFinite { name, value });
            }
        }
        if self.a_m <= 0.0 {
            return Err(ElementsError::SemiMajorAxis { a_m: self.a_m });
        }
        if !(0.0..1.0).contains(&self.e) {
            return Err(ElementsError::Eccentricity { e: self.e });
        }
        Ok(())
    }

    /// The mean argument of latitude `lambda = M + omega` [rad] (Vadali et al., below Eq. 10).
    pub fn mean_argument_of_latitude_rad(&self) -> f64 {
        self.mean_anomaly_rad + self.argp_rad
    }

    /// The true-anomaly elements of [`crate::frames`].
    pub fn to_classical(&self) -> ClassicalElements {
        ClassicalElements {
            a_m: self.a_m,
            e: self.e,
            inc_rad: self.inc_rad,
            raan_rad: self.raan_rad,
            argp_rad: self.argp_rad,
            nu_rad: true_anomaly_from_mean_rad(self.mean_anomaly_rad, self.e),
        }
    }

    /// From true-anomaly elements.
    pub fn from_classical(el: &ClassicalElements) -> Self {
        OrbitElements {
            a_m: el.a_m,
            e: el.e,
            inc_rad: el.inc_rad,
            raan_rad: el.raan_rad,
            argp_rad: el.argp_rad,
            mean_anomaly_rad: mean_anomaly_from_true_rad(el.nu_rad, el.e),
        }
    }

    /// The ECI state of these elements taken as osculating Keplerian elements for `mu`
    /// [m^3/s^2].
    pub fn to_eci(&self, mu_m3_s2: f64) -> CartesianState {
        elements_to_eci(&self.to_classical(), mu_m3_s2)
    }

    /// The osculating Keplerian elements of an ECI state (angles in [0, 2 pi); for a circular
    /// state the argument of perigee is 0, as in [`crate::frames::eci_to_elements`]).
    pub fn from_eci(s: &CartesianState, mu_m3_s2: f64) -> Self {
        Self::from_classical(&eci_to_elements(s, mu_m3_s2))
    }

    /// The nonsingular set `[a, i, Omega, q1 = e cos omega, q2 = e sin omega, lambda]`
    /// (Gim and Alfriend's `q1, q2` with the mean argument of latitude), defined for e = 0.
    pub fn to_nonsingular(&self) -> [f64; 6] {
        let (s, c) = self.argp_rad.sin_cos();
        [
            self.a_m,
            self.inc_rad,
            self.raan_rad,
            self.e * c,
            self.e * s,
            self.mean_argument_of_latitude_rad(),
        ]
    }

    /// The inverse of [`OrbitElements::to_nonsingular`]; for `q1 = q2 = 0` the argument of
    /// perigee is 0 and the mean anomaly is `lambda`.
    pub fn from_nonsingular(x: &[f64; 6]) -> Self {
        let e = x[3].hypot(x[4]);
        let argp = if e > 0.0 { x[4].atan2(x[3]) } else { 0.0 };
        OrbitElements {
            a_m: x[0],
            e,
            inc_rad: x[1],
            raan_rad: x[2],
            argp_rad: argp,
            mean_anomaly_rad: x[5] - argp,
        }
    }
}

/// `angle` wrapped to [-pi, pi) (returned unchanged when it is already there; one addition of
/// 2 pi when it is within a turn of it, the usual case along a trajectory).
pub fn wrap_pi(angle: f64) -> f64 {
    if (-PI..PI).contains(&angle) {
        return angle;
    }
    let once = angle - TAU.copysign(angle);
    if (-PI..PI).contains(&once) {
        once
    } else {
        (angle + PI).rem_euclid(TAU) - PI
    }
}

/// Newton's method for Kepler's equation `E - e sin E = m` with `m` in [-pi, pi), given
/// `sin m`, `cos m`; returns `(E, sin E, cos E)`.
///
/// Starts from `E = m + e sin m` (or `pi` for e > 0.8). Newton's error after a correction `d`
/// is at most `e d^2 / (2 (1 - e))`; the iteration stops when that is below half an ulp of
/// `1 + |E|` (one iteration for the near-circular orbits of the formation theory, e ~ 1e-3),
/// or when the correction itself is. After a small correction (|d| < 1e-4) the sine and cosine
/// are updated by the angle-difference formulas with the series of `sin d`, `cos d` (exact to
/// round-off there) instead of being recomputed.
fn kepler_newton(m: f64, e: f64, sin_m: f64) -> (f64, f64, f64) {
    let mut ea = if e > 0.8 {
        PI.copysign(m)
    } else {
        m + e * sin_m
    };
    let (mut s, mut c) = ea.sin_cos();
    for _ in 0..60 {
        let d = (ea - e * s - m) / (1.0 - e * c);
        ea -= d;
        if d.abs() < 1e-4 {
            let d2 = d * d;
            let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
            let cd = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0);
            (s, c) = (s * cd - c * sd, c * cd + s * sd);
        } else {
            (s, c) = ea.sin_cos();
        }
        let ulp = f64::EPSILON * (1.0 + ea.abs());
        if d.abs() <= 4.0 * ulp || (e <= 0.8 && e * d * d <= (1.0 - e) * ulp) {
            break;
        }
    }
    (ea, s, c)
}

/// The eccentric anomaly E [rad] solving Kepler's equation `E - e sin E = M` for `0 <= e < 1`
/// by Newton's method ([`TrueAnomaly::of_mean`] has the details), on the branch of `M`.
pub fn eccentric_anomaly_rad(mean_anomaly_rad: f64, e: f64) -> f64 {
    let m = wrap_pi(mean_anomaly_rad);
    kepler_newton(m, e, m.sin()).0 + (mean_anomaly_rad - m)
}

/// The true anomaly `f` of a mean anomaly with its sine and cosine, from one solution of
/// Kepler's equation: `cos f = (cos E - e) / (1 - e cos E)`,
/// `sin f = sqrt(1 - e^2) sin E / (1 - e cos E)`; also the sine and cosine of `M`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrueAnomaly {
    /// f [rad], on the branch of the mean anomaly.
    pub f_rad: f64,
    /// sin f.
    pub sin_f: f64,
    /// cos f.
    pub cos_f: f64,
    /// sin M.
    pub sin_m: f64,
    /// cos M.
    pub cos_m: f64,
}

impl TrueAnomaly {
    /// The true anomaly of mean anomaly `M` [rad] and eccentricity `0 <= e < 1`.
    ///
    /// Kepler's equation is solved by Newton's method from `E = M + e sin M` (or `pi` for
    /// e > 0.8); Newton's error after a correction `d` is at most `e d^2 / (2 (1 - e))`, and
    /// the iteration stops when that, or the correction, is below round-off (one iteration for
    /// e ~ 1e-3).
    pub fn of_mean(mean_anomaly_rad: f64, e: f64) -> Self {
        let m = wrap_pi(mean_anomaly_rad);
        let (sin_m, cos_m) = m.sin_cos();
        let (_, s, c) = kepler_newton(m, e, sin_m);
        let den = 1.0 - e * c;
        let cos_f = (c - e) / den;
        let sin_f = (1.0 - e * e).sqrt() * s / den;
        // f and M lie in the same half-turn, so |f - M| < pi picks atan2's branch.
        let mut f = sin_f.atan2(cos_f);
        if f - m > PI {
            f -= TAU;
        } else if f - m < -PI {
            f += TAU;
        }
        TrueAnomaly {
            f_rad: f + (mean_anomaly_rad - m),
            sin_f,
            cos_f,
            sin_m,
            cos_m,
        }
    }
}

/// The true anomaly [rad] of mean anomaly `M` [rad], on the branch of `M`.
pub fn true_anomaly_from_mean_rad(mean_anomaly_rad: f64, e: f64) -> f64 {
    TrueAnomaly::of_mean(mean_anomaly_rad, e).f_rad
}

/// The mean anomaly [rad] of true anomaly `nu` [rad], on the branch of `nu`.
pub fn mean_anomaly_from_true_rad(nu_rad: f64, e: f64) -> f64 {
    let w = wrap_pi(nu_rad);
    let (s, c) = (0.5 * w).sin_cos();
    let ea = 2.0 * ((1.0 - e).sqrt() * s).atan2((1.0 + e).sqrt() * c);
    ea - e * ea.sin() + (nu_rad - w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::MU_EARTH_M3_S2;

    /// Kepler's equation is solved to round-off for every eccentricity class.
    #[test]
    fn kepler_equation_is_solved() {
        // Round-off of E - e sin E for |E| <= pi plus one branch of 2 pi.
        const KEPLER_RESIDUAL_RAD: f64 = 1e-14;
        for e in [0.0, 1e-5, 0.1, 0.5, 0.9, 0.99] {
            for k in -20..=20 {
                let m = 0.37 * f64::from(k);
                let ea = eccentric_anomaly_rad(m, e);
                assert!(
                    (ea - e * ea.sin() - m).abs() < KEPLER_RESIDUAL_RAD,
                    "e {e} M {m}"
                );
            }
        }
    }

    /// True and mean anomalies invert each other and keep the branch of the input.
    #[test]
    fn anomalies_round_trip_on_their_branch() {
        // A few ulps of angles up to ~10 rad.
        const ROUND_TRIP_RAD: f64 = 1e-12;
        for e in [0.0, 0.01, 0.3, 0.8] {
            for k in -15..=15 {
                let m = 0.61 * f64::from(k);
                let nu = true_anomaly_from_mean_rad(m, e);
                assert!((mean_anomaly_from_true_rad(nu, e) - m).abs() < ROUND_TRIP_RAD);
            }
        }
    }

    /// At the apsides (M = k pi) the true anomaly is M itself, on M's branch, including
    /// M = +-pi where the floating-point sine of the wrapped angle decides the half-turn.
    #[test]
    fn true_anomaly_keeps_the_branch_at_the_apsides() {
        // A few ulps of angles up to 3 pi.
        const BRANCH_RAD: f64 = 1e-14;
        for e in [0.0, 7e-5, 0.3] {
            for k in -3..=3 {
                let m = PI * f64::from(k);
                let t = TrueAnomaly::of_mean(m, e);
                assert!(
                    (t.f_rad - m).abs() < BRANCH_RAD,
                    "e {e} M {m}: f {}",
                    t.f_rad
                );
                assert!((t.sin_f - t.f_rad.sin()).abs() < BRANCH_RAD);
                assert!((t.cos_f - t.f_rad.cos()).abs() < BRANCH_RAD);
            }
            for k in -20..=20 {
                let t = TrueAnomaly::of_mean(0.37 * f64::from(k), e);
                assert!((t.sin_f - t.f_rad.sin()).abs() < BRANCH_RAD);
                assert!((t.cos_f - t.f_rad.cos()).abs() < BRANCH_RAD);
            }
        }
    }

    /// ECI and nonsingular conversions round-trip.
    #[test]
    fn eci_and_nonsingular_round_trip() {
        // Micrometre and femto-radian levels: round-off of 7e6 m states.
        const A_M: f64 = 1e-6;
        const ANGLE_RAD: f64 = 1e-10;
        let el = OrbitElements {
            a_m: 7.1e6,
            e: 0.02,
            inc_rad: 0.9,
            raan_rad: 0.4,
            argp_rad: 2.0,
            mean_anomaly_rad: 5.0,
        };
        let back = OrbitElements::from_eci(&el.to_eci(MU_EARTH_M3_S2), MU_EARTH_M3_S2);
        assert!((back.a_m - el.a_m).abs() < A_M);
        assert!(wrap_pi(back.mean_anomaly_rad - el.mean_anomaly_rad).abs() < ANGLE_RAD);
        assert!(wrap_pi(back.argp_rad - el.argp_rad).abs() < ANGLE_RAD);
        let ns = OrbitElements::from_nonsingular(&el.to_nonsingular());
        assert!(wrap_pi(ns.argp_rad - el.argp_rad).abs() < ANGLE_RAD);
        assert!(wrap_pi(ns.mean_anomaly_rad - el.mean_anomaly_rad).abs() < ANGLE_RAD);
        assert!((ns.e - el.e).abs() < 1e-16);
    }

    #[test]
    fn validation_names_the_element() {
        let mut el = OrbitElements::circular(7.1e6, 0.9);
        assert!(el.validate().is_ok());
        el.e = 1.0;
        assert_eq!(el.validate(), Err(ElementsError::Eccentricity { e: 1.0 }));
        el.e = 0.0;
        el.raan_rad = f64::NAN;
        assert!(matches!(
            el.validate(),
            Err(ElementsError::NonFinite {
                name: "raan_rad",
                ..
            })
        ));
    }
}
