//! Projected-circular-orbit (PCO) initial conditions of Vadali et al. (Eqs. 24-31): the
//! deputy's mean elements from the chief's mean elements, the PCO radius `rho` and the phase
//! `alpha(0)`, then its osculating elements (first-order Brouwer-Lyddane, [`super::brouwer`]),
//! ECI state and LVLH state, ready for the inertial truth model.
//!
//! The PCO has `y(0) = rho cos(lambda1(0) + alpha(0))`, `z(0) = rho sin(lambda1(0) + alpha(0))`
//! (Eqs. 24-25) and `x = rho/2 sin(...)`. For near-circular chiefs (e0 <= 0.001):
//! - `dlambda(0) + dOmega(0) cos i0 = rho e0 / (2 a0) cos(omega0 + alpha0)` (Eq. 26),
//! - `e1 sin dM(0) = rho / (2 a0) cos(omega0 + alpha0)` (Eq. 27),
//! - `e1 cos dM(0) = e0 - rho / (2 a0) sin(omega0 + alpha0)` (Eq. 28),
//! - `dOmega(0) = -rho / (a0 sin i0) sin alpha0` (Eq. 29), `di = rho / a0 cos alpha0` (Eq. 30),
//! - `da / a0 = -J2/2 (R_e/a0)^2 (3 eta0 + 4)/eta0^4 [(1 - 3 cos^2 i0) e0 de / eta0^2 + di sin 2 i0]`
//!   (Eq. 31, the rate-matching condition `d(lambda' + Omega' cos i0) = 0` of their ref. [29]).

use super::brouwer::{check_brouwer_domain, mean_to_osculating, J2Model};
use super::elements::{ElementsError, OrbitElements};
use super::secular::secular_rates;
use crate::dynamics::{ChiefDynamics, GravityField};
use crate::frames::{eci_to_hybrid, eci_to_lvlh, lvlh_to_eci_rotation, CartesianState};
use nalgebra::{Matrix3, Vector3};

/// A PCO design: radius and initial phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcoDesign {
    /// PCO radius rho(0) in the y-z plane [m].
    pub rho_m: f64,
    /// Initial phase angle alpha(0) [rad].
    pub alpha0_rad: f64,
}

/// The differential mean elements of Eqs. 26-31.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PcoDifferences {
    /// da [m] (Eq. 31).
    pub da_m: f64,
    /// Deputy eccentricity e1 [-] (Eqs. 27-28).
    pub e1: f64,
    /// di [rad] (Eq. 30).
    pub di_rad: f64,
    /// dOmega(0) [rad] (Eq. 29).
    pub draan_rad: f64,
    /// dM(0) [rad] (Eqs. 27-28).
    pub dm_rad: f64,
    /// dlambda(0) [rad] (Eqs. 26, 29).
    pub dlambda_rad: f64,
}

/// An invalid PCO design.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PcoError {
    /// The chief's or the deputy's elements are outside the theory's domain.
    #[error(transparent)]
    Elements(#[from] ElementsError),
    /// The radius is not positive and finite, or too large for the linear theory.
    #[error("PCO radius {rho_m} m is out of range (allowed: > 0 and <= 1% of a0)")]
    Radius {
        /// rho [m].
        rho_m: f64,
    },
    /// The phase is not finite.
    #[error("PCO phase {alpha0_rad} rad is not finite")]
    Phase {
        /// alpha0 [rad].
        alpha0_rad: f64,
    },
    /// The chief is not near-circular (the paper's e0 <= 0.001).
    #[error("chief eccentricity {e0} exceeds the near-circular limit 0.001 of Eqs. 26-31")]
    Eccentric {
        /// e0 [-].
        e0: f64,
    },
}

/// The largest chief eccentricity of the near-circular theory (Vadali et al., "e0 <= 0.001").
pub const MAX_CHIEF_ECCENTRICITY: f64 = 1e-3;

/// The rate-matching semi-major-axis difference of Eq. 31 [m].
pub fn rate_matching_da_eq31_m(
    chief: &OrbitElements,
    de: f64,
    di_rad: f64,
    model: &J2Model,
) -> f64 {
    let (a0, e0) = (chief.a_m, chief.e);
    let eta2 = 1.0 - e0 * e0;
    let eta = eta2.sqrt();
    let c = chief.inc_rad.cos();
    -0.5 * model.j2 * (model.radius_m / a0).powi(2) * (3.0 * eta + 4.0) / (eta2 * eta2)
        * ((1.0 - 3.0 * c * c) * e0 * de / eta2 + di_rad * (2.0 * chief.inc_rad).sin())
        * a0
}

/// How the deputy's semi-major axis is matched to the chief's along-track rate
/// (`formation.rate_matching`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RateMatching {
    /// Eq. 31 as printed: linear in `de` and `di`.
    #[default]
    Eq31,
    /// `d(lambda' + Omega' cos i0) = 0` solved with the full first-order secular rates
    /// (Newton on a): Eq. 31 plus its neglected `J2 da` cross term, which leaves
    /// `~0.4 %` of the cancelled rate (about 1.3 m/day of along-track drift for 1 km at
    /// 7100 km and i = 30 deg).
    Secular,
}

/// The semi-major-axis difference [m] that zeroes `d(lambda' + Omega' cos i0)` between the
/// chief and a deputy with elements `deputy` (whose `a_m` is ignored), from the full first-order
/// secular rates, by Newton's method started at Eq. 31.
pub fn rate_matching_da_secular_m(
    chief: &OrbitElements,
    deputy: &OrbitElements,
    model: &J2Model,
) -> f64 {
    let c0 = chief.inc_rad.cos();
    let rate = |el: &OrbitElements| {
        let r = secular_rates(el, model);
        r.lambda_rad_s() + r.raan_rad_s * c0
    };
    let target = rate(chief);
    let de = deputy.e - chief.e;
    let mut da = rate_matching_da_eq31_m(chief, de, deputy.inc_rad - chief.inc_rad, model);
    for _ in 0..20 {
        let el = OrbitElements {
            a_m: chief.a_m + da,
            ..*deputy
        };
        let g = rate(&el) - target;
        let h = 1e-3 * chief.a_m * 1e-6; // 7 mm: the rate is smooth in a
        let dg = (rate(&OrbitElements {
            a_m: el.a_m + h,
            ..el
        }) - rate(&OrbitElements {
            a_m: el.a_m - h,
            ..el
        })) / (2.0 * h);
        let step = g / dg;
        da -= step;
        if step.abs() < 1e-12 * chief.a_m {
            break;
        }
    }
    da
}

/// The differential mean elements of a PCO deputy (Eqs. 26-31).
///
/// # Errors
/// A radius, phase or chief outside the domain of the theory.
pub fn pco_differences(
    chief: &OrbitElements,
    design: &PcoDesign,
    model: &J2Model,
) -> Result<PcoDifferences, PcoError> {
    pco_differences_with(chief, design, model, RateMatching::Eq31)
}

/// [`pco_differences`] with a choice of rate matching.
///
/// # Errors
/// As [`pco_differences`].
pub fn pco_differences_with(
    chief: &OrbitElements,
    design: &PcoDesign,
    model: &J2Model,
    matching: RateMatching,
) -> Result<PcoDifferences, PcoError> {
    check_brouwer_domain(chief)?;
    let (rho, alpha) = (design.rho_m, design.alpha0_rad);
    if !(rho.is_finite() && rho > 0.0 && rho <= 0.01 * chief.a_m) {
        return Err(PcoError::Radius { rho_m: rho });
    }
    if !alpha.is_finite() {
        return Err(PcoError::Phase { alpha0_rad: alpha });
    }
    if chief.e > MAX_CHIEF_ECCENTRICITY {
        return Err(PcoError::Eccentric { e0: chief.e });
    }
    let (a0, e0, i0) = (chief.a_m, chief.e, chief.inc_rad);
    let q = rho / (2.0 * a0);
    let (sw, cw) = (chief.argp_rad + alpha).sin_cos();
    let e1s = q * cw; // Eq. 27
    let e1c = e0 - q * sw; // Eq. 28
    let e1 = e1s.hypot(e1c);
    let dm = e1s.atan2(e1c);
    let draan = -rho / (a0 * i0.sin()) * alpha.sin(); // Eq. 29
    let di = rho / a0 * alpha.cos(); // Eq. 30
    let dlambda = rho * e0 / (2.0 * a0) * cw - draan * i0.cos(); // Eq. 26
    let mut d = PcoDifferences {
        da_m: rate_matching_da_eq31_m(chief, e1 - e0, di, model),
        e1,
        di_rad: di,
        draan_rad: draan,
        dm_rad: dm,
        dlambda_rad: dlambda,
    };
    if matching == RateMatching::Secular {
        d.da_m = rate_matching_da_secular_m(chief, &deputy_mean_elements(chief, &d), model);
    }
    Ok(d)
}

/// The deputy's mean elements from the chief's and the differences.
pub fn deputy_mean_elements(chief: &OrbitElements, d: &PcoDifferences) -> OrbitElements {
    let m1 = chief.mean_anomaly_rad + d.dm_rad;
    let lambda1 = chief.mean_argument_of_latitude_rad() + d.dlambda_rad;
    OrbitElements {
        a_m: chief.a_m + d.da_m,
        e: d.e1,
        inc_rad: chief.inc_rad + d.di_rad,
        raan_rad: chief.raan_rad + d.draan_rad,
        argp_rad: lambda1 - m1,
        mean_anomaly_rad: m1,
    }
}

/// A deputy (or the chief) set up from mean elements: mean, osculating, ECI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spacecraft {
    /// Mean elements.
    pub mean: OrbitElements,
    /// Osculating elements (first-order Brouwer-Lyddane).
    pub osculating: OrbitElements,
    /// ECI state of the osculating elements [m, m/s].
    pub eci: CartesianState,
}

impl Spacecraft {
    /// From mean elements.
    ///
    /// # Errors
    /// Elements outside the domain of the transformation.
    pub fn from_mean(mean: &OrbitElements, model: &J2Model) -> Result<Self, ElementsError> {
        let osculating = mean_to_osculating(mean, model)?;
        Ok(Spacecraft {
            mean: *mean,
            osculating,
            eci: osculating.to_eci(model.mu_m3_s2),
        })
    }
}

/// A PCO formation at t = 0: the chief and one deputy per phase, with LVLH states.
#[derive(Clone, Debug, PartialEq)]
pub struct PcoFormation {
    /// The chief.
    pub chief: Spacecraft,
    /// The chief's hybrid elements `[r, v_x, h, Omega, i, theta]` (osculating).
    pub chief_hybrid: [f64; 6],
    /// The deputies, in the order of the designs.
    pub deputies: Vec<Spacecraft>,
    /// The designs.
    pub designs: Vec<PcoDesign>,
    /// The differential mean elements of each deputy.
    pub differences: Vec<PcoDifferences>,
    /// Deputy LVLH states `[x, y, z, x', y', z']` [m, m/s] in the chief's J2 frame (angular
    /// velocity of Morgan Eq. 61, the convention of the propagators).
    pub lvlh: Vec<[f64; 6]>,
}

/// The J2 gravity field of a model, as the truth model uses it.
pub fn gravity_field(model: &J2Model) -> GravityField {
    GravityField {
        mu_m3_s2: model.mu_m3_s2,
        k_j2_m5_s2: 1.5 * model.j2 * model.mu_m3_s2 * model.radius_m * model.radius_m,
    }
}

/// A chief's LVLH frame at one instant: its ECI state, the LVLH-to-ECI rotation and the
/// frame's angular velocity in LVLH axes, computed once and applied to any number of deputies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LvlhFrame {
    /// The chief's ECI state [m, m/s].
    pub chief: CartesianState,
    /// LVLH-to-ECI rotation (columns: the LVLH axes in ECI).
    pub rotation: Matrix3<f64>,
    /// Angular velocity of the frame in LVLH axes [rad/s].
    pub omega_rad_s: Vector3<f64>,
}

impl LvlhFrame {
    /// The frame of a chief flying under J2: angular velocity `(omega_x, 0, omega_z)` of the J2
    /// chief dynamics (Morgan Eqs. 51-53, 61), the convention of the truth propagators.
    ///
    /// # Errors
    /// A degenerate chief state (r <= 0 or h <= 0).
    pub fn j2(
        chief: &CartesianState,
        model: &J2Model,
    ) -> Result<Self, crate::dynamics::DynamicsError> {
        let x = eci_to_hybrid(chief);
        let f = ChiefDynamics {
            field: gravity_field(model),
            drag: None,
        }
        .frame(&x)?;
        Ok(LvlhFrame {
            chief: *chief,
            rotation: lvlh_to_eci_rotation(x[3], x[4], x[5]),
            omega_rad_s: Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s),
        })
    }

    /// The frame of a Keplerian chief: angular velocity `h / r^2` about z.
    pub fn keplerian(chief: &CartesianState) -> Self {
        let x = eci_to_hybrid(chief);
        LvlhFrame {
            chief: *chief,
            rotation: lvlh_to_eci_rotation(x[3], x[4], x[5]),
            omega_rad_s: Vector3::new(0.0, 0.0, x[2] / (x[0] * x[0])),
        }
    }

    /// The LVLH state `[x, y, z, x', y', z']` of a deputy's ECI state in this frame [m, m/s].
    pub fn relative(&self, deputy: &CartesianState) -> [f64; 6] {
        eci_to_lvlh(&self.chief, &self.rotation, &self.omega_rad_s, deputy)
    }
}

/// The LVLH state of `deputy` in the frame of `chief` (ECI states), with the frame's angular
/// velocity from the J2 chief dynamics ([`LvlhFrame::j2`]).
///
/// # Errors
/// A degenerate chief state.
pub fn lvlh_state(
    chief: &CartesianState,
    deputy: &CartesianState,
    model: &J2Model,
) -> Result<[f64; 6], crate::dynamics::DynamicsError> {
    Ok(LvlhFrame::j2(chief, model)?.relative(deputy))
}

/// Sets up a PCO formation from the chief's mean elements and one design per deputy.
///
/// # Errors
/// A design or chief outside the theory's domain.
pub fn pco_formation(
    chief_mean: &OrbitElements,
    designs: &[PcoDesign],
    model: &J2Model,
    matching: RateMatching,
) -> Result<PcoFormation, PcoError> {
    let chief = Spacecraft::from_mean(chief_mean, model)?;
    let chief_hybrid = eci_to_hybrid(&chief.eci);
    let mut deputies = Vec::with_capacity(designs.len());
    let mut differences = Vec::with_capacity(designs.len());
    let mut lvlh = Vec::with_capacity(designs.len());
    for d in designs {
        let diff = pco_differences_with(chief_mean, d, model, matching)?;
        let dep = Spacecraft::from_mean(&deputy_mean_elements(chief_mean, &diff), model)?;
        let rel = lvlh_state(&chief.eci, &dep.eci, model)
            .map_err(|_| PcoError::Elements(ElementsError::DegenerateState))?;
        deputies.push(dep);
        differences.push(diff);
        lvlh.push(rel);
    }
    Ok(PcoFormation {
        chief,
        chief_hybrid,
        deputies,
        designs: designs.to_vec(),
        differences,
        lvlh,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formation::geometry::near_circular_position_m;

    fn chief(inc_deg: f64) -> OrbitElements {
        OrbitElements {
            raan_rad: 0.2,
            mean_anomaly_rad: 0.4,
            ..OrbitElements::circular(7.1e6, inc_deg.to_radians())
        }
    }

    /// The mean differences put the deputy on the PCO of Eqs. 24-25 in the near-circular
    /// expansion (Eqs. 11-13), over a whole orbit: x = rho/2 sin, y = rho cos, z = rho sin.
    #[test]
    fn differences_give_the_pco_in_eqs_11_to_13() {
        // Eqs. 11-13 drop O(rho^2/a) = 0.14 m and O(rho e1) terms; da of Eq. 31 (~3 m) is
        // removed from x before comparing.
        const LINEAR_M: f64 = 0.2;
        let m = J2Model::EARTH;
        let c0 = chief(49.11);
        for alpha_deg in [0.0f64, 30.0, 90.0, 200.0] {
            let design = PcoDesign {
                rho_m: 1000.0,
                alpha0_rad: alpha_deg.to_radians(),
            };
            let d = pco_differences(&c0, &design, &m).unwrap();
            let d0 = deputy_mean_elements(&c0, &d);
            for k in 0..12 {
                let dt = f64::from(k) * 0.5;
                let c = OrbitElements {
                    mean_anomaly_rad: c0.mean_anomaly_rad + dt,
                    ..c0
                };
                let dep = OrbitElements {
                    mean_anomaly_rad: d0.mean_anomaly_rad + dt,
                    ..d0
                };
                let p = near_circular_position_m(&c, &dep);
                let ph = dep.mean_argument_of_latitude_rad() + design.alpha0_rad;
                assert!(
                    (p[0] - d.da_m - 500.0 * ph.sin()).abs() < LINEAR_M,
                    "x {alpha_deg}"
                );
                assert!((p[1] - 1000.0 * ph.cos()).abs() < LINEAR_M, "y {alpha_deg}");
                assert!((p[2] - 1000.0 * ph.sin()).abs() < LINEAR_M, "z {alpha_deg}");
            }
        }
    }

    /// Eq. 31 cancels the differential rate `lambda' + Omega' cos i0` to first order in the
    /// differences, and [`RateMatching::Secular`] cancels it exactly.
    #[test]
    fn eq31_matches_the_along_track_rates() {
        // Eq. 31 drops the J2 da cross term: O(J2) of the cancelled rate; 1 % is 2.5x the
        // largest value found (0.4 % at i = 30 deg).
        const EQ31_RESIDUAL: f64 = 1e-2;
        // Newton's converged residual: round-off of rates ~1e-3 rad/s.
        const SECULAR_RESIDUAL_RAD_S: f64 = 1e-17;
        let m = J2Model::EARTH;
        for inc in [30.0, 49.11, 70.0, 100.0] {
            let c0 = chief(inc);
            let design = PcoDesign {
                rho_m: 1000.0,
                alpha0_rad: 0.3,
            };
            let drift = |matching| {
                let d = pco_differences_with(&c0, &design, &m, matching).unwrap();
                let dep = deputy_mean_elements(&c0, &d);
                let (r0, r1) = (secular_rates(&c0, &m), secular_rates(&dep, &m));
                let ci = c0.inc_rad.cos();
                let drift = (r1.lambda_rad_s() + r1.raan_rad_s * ci)
                    - (r0.lambda_rad_s() + r0.raan_rad_s * ci);
                (drift, 1.5 * r0.n_rad_s * d.da_m.abs() / c0.a_m)
            };
            let (d31, cancelled) = drift(RateMatching::Eq31);
            assert!(
                d31.abs() < EQ31_RESIDUAL * cancelled,
                "i {inc}: {d31:e} vs {cancelled:e}"
            );
            let (dsec, _) = drift(RateMatching::Secular);
            assert!(dsec.abs() < SECULAR_RESIDUAL_RAD_S, "i {inc}: {dsec:e}");
        }
    }

    #[test]
    fn bad_designs_are_errors() {
        let m = J2Model::EARTH;
        let c0 = chief(49.11);
        let bad = PcoDesign {
            rho_m: -1.0,
            alpha0_rad: 0.0,
        };
        assert!(matches!(
            pco_differences(&c0, &bad, &m),
            Err(PcoError::Radius { .. })
        ));
        let eccentric = OrbitElements { e: 0.01, ..c0 };
        let ok = PcoDesign {
            rho_m: 1000.0,
            alpha0_rad: 0.0,
        };
        assert!(matches!(
            pco_differences(&eccentric, &ok, &m),
            Err(PcoError::Eccentric { .. })
        ));
    }
}
