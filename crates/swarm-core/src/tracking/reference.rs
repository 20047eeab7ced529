//! Reference relative orbits for the tracking controller (Morgan et al., Section V.C), and
//! their common interface:
//! - [`ReferenceKind::J2Invariant`]: the closed J2-invariant reference of Eqs. 43-44
//!   ([`super::j2_invariant::J2InvariantReference`]): Eq. 41's state integrated one orbit under
//!   J2 and closed by a Fourier series in the chief's argument of latitude, as Section V.C
//!   proposes;
//! - [`ReferenceKind::J2Natural`]: the same Eq. 41 orbit integrated over the whole mission and
//!   not closed ([`super::natural::J2NaturalReference`]): the J2-invariant *trajectory* itself;
//! - [`ReferenceKind::HcwPro`]: the HCW concentric PRO of Eq. 14 in the closed form of Eq. 4
//!   ([`HcwProReference`]), the reference the paper compares against.
//!
//! All are evaluated in time through the chief the deputy flies with:
//! [`Reference::state_at`] takes the chief's frame at that time (the J2 references read the
//! argument of latitude and its rates from it; the HCW PRO uses the time).

use super::j2_invariant::J2InvariantReference;
use super::natural::J2NaturalReference;
use crate::dynamics::{
    hcw_closed_form, ChiefDynamics, ChiefFrame, DynamicsError, GravityField, Hcw,
};
use crate::error::ErrorKind;
use crate::guidance::{burn_velocity, GuidanceLaw, GuidanceOptions};
use serde::{Deserialize, Serialize};

/// Which reference a deputy follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceKind {
    /// The closed J2-invariant orbit of Eqs. 43-44: Eq. 41's initial state, one orbit integrated
    /// under J2, closed by a periodic Fourier series in the argument of latitude.
    J2Invariant,
    /// The J2 orbit from Eq. 41's initial state over the whole mission, not closed.
    J2Natural,
    /// The HCW concentric PRO of Eq. 14 (closed form of Eq. 4).
    HcwPro,
}

impl ReferenceKind {
    /// Every kind.
    pub const ALL: [ReferenceKind; 3] = [
        ReferenceKind::J2Invariant,
        ReferenceKind::J2Natural,
        ReferenceKind::HcwPro,
    ];

    /// The name in scenario and output files.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceKind::J2Invariant => "j2_invariant",
            ReferenceKind::J2Natural => "j2_natural",
            ReferenceKind::HcwPro => "hcw_pro",
        }
    }

    /// The guidance law that puts a deputy on this reference's orbit (Eq. 41 or Eq. 14).
    pub fn guidance_law(self) -> GuidanceLaw {
        match self {
            ReferenceKind::J2Invariant | ReferenceKind::J2Natural => GuidanceLaw::J2EnergyMatching,
            ReferenceKind::HcwPro => GuidanceLaw::HcwConcentricPro,
        }
    }
}

/// Why a reference could not be built or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// The guidance law has no real solution at this position (Eq. 41: the deputy sits above
    /// the chief's energy).
    #[error("{law} has no real solution at position {position_m:?} m")]
    NoGuidance {
        /// The law.
        law: GuidanceLaw,
        /// The position [m].
        position_m: [f64; 3],
    },
    /// The chief dynamics failed.
    #[error("chief: {0}")]
    Chief(#[from] DynamicsError),
    /// The integration of Eqs. 43-44 failed.
    #[error("integrating Eqs. 43-44: {0}")]
    Integration(String),
    /// The argument of latitude did not advance as far as needed.
    #[error("the chief's argument of latitude did not complete the orbits needed")]
    NoOrbit,
    /// The reference was asked for an argument of latitude it does not cover.
    #[error("the reference does not cover the argument of latitude {theta_rad} rad")]
    OutsideCoverage {
        /// The argument of latitude [rad].
        theta_rad: f64,
    },
    /// Invalid settings.
    #[error("{0}")]
    Settings(String),
    /// The Fourier fit failed.
    #[error(transparent)]
    Fit(#[from] super::fourier::FitError),
}

impl ReferenceError {
    /// The class of the error: a reference that cannot be built from its inputs is an input
    /// error, a dynamics failure while following it is the dynamics' kind.
    pub fn kind(&self) -> ErrorKind {
        match self {
            ReferenceError::Chief(e) => crate::propagation::FailureKind::from(*e).error_kind(),
            ReferenceError::Integration(_) => ErrorKind::NonFiniteState,
            ReferenceError::OutsideCoverage { .. } => ErrorKind::Internal,
            _ => ErrorKind::Input,
        }
    }
}

/// A reference's state at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ReferenceState {
    /// LVLH position [m].
    pub position_m: [f64; 3],
    /// LVLH velocity (derivative in the rotating frame) [m/s].
    pub velocity_m_s: [f64; 3],
    /// LVLH acceleration [m/s^2].
    pub acceleration_m_s2: [f64; 3],
}

impl ReferenceState {
    /// `[position, velocity]` [m, m/s].
    pub fn state(&self) -> [f64; 6] {
        let (p, v) = (self.position_m, self.velocity_m_s);
        [p[0], p[1], p[2], v[0], v[1], v[2]]
    }

    /// The state of a curve given in the argument of latitude, `[l, dl/dtheta, d2l/dtheta2]`
    /// [m, m/rad, m/rad^2], at `theta' = w` [rad/s] and `theta''` [rad/s^2]:
    /// `l' = dl/dtheta theta'`, `l'' = d2l/dtheta2 theta'^2 + dl/dtheta theta''`.
    #[inline]
    pub fn from_argument_of_latitude(d: &[[f64; 3]; 3], w: f64, wdot: f64) -> Self {
        ReferenceState {
            position_m: d[0],
            velocity_m_s: d[1].map(|v| v * w),
            acceleration_m_s2: std::array::from_fn(|i| d[2][i] * w * w + d[1][i] * wdot),
        }
    }
}

/// `theta''` of the chief [rad/s^2]: the derivative of Eq. 50 along the flow, by a central
/// difference of `theta'` at `x -+ dt x'` (dt = 1 s: the error is `O((n dt)^2)`, about 2e-7
/// relative, and `theta''` enters a reference's acceleration at the 1e-3 level).
///
/// # Errors
/// The chief dynamics' error at the displaced states.
pub fn theta_ddot_rad_s2(chief: &ChiefDynamics, f: &ChiefFrame) -> Result<f64, DynamicsError> {
    const DT_S: f64 = 1.0;
    let at = |s: f64| {
        let x: [f64; 6] = std::array::from_fn(|k| f.x[k] + s * DT_S * f.xdot[k]);
        chief.frame(&x).map(|g| g.xdot[5])
    };
    Ok((at(1.0)? - at(-1.0)?) / (2.0 * DT_S))
}

/// The deputy's state right after the burn of `law` at LVLH `position_m` [m] from rest, for the
/// chief at hybrid state `chief0` in `field` (J2, no drag).
///
/// # Errors
/// The chief's error, or a law without a real solution.
pub fn guided_state(
    law: GuidanceLaw,
    field: GravityField,
    chief0: &[f64; 6],
    position_m: &[f64; 3],
) -> Result<[f64; 6], ReferenceError> {
    let f0 = ChiefDynamics { field, drag: None }.frame(chief0)?;
    let v = burn_velocity(
        law,
        &field,
        &f0,
        position_m,
        &[0.0; 3],
        &GuidanceOptions::default(),
    )
    .ok_or(ReferenceError::NoGuidance {
        law,
        position_m: *position_m,
    })?;
    let p = position_m;
    Ok([p[0], p[1], p[2], v[0], v[1], v[2]])
}

/// The HCW concentric PRO of Eq. 14 in the closed form of Eq. 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HcwProReference {
    /// Mean motion of the HCW model, `sqrt(mu / r0^3)` at the chief's initial radius (the n of
    /// Eq. 14, as the guidance law computes it) [rad/s].
    pub n_rad_s: f64,
    /// `l_0` and Eq. 14's velocity `(n y0 / 2, -2 n x0, 0)` [m, m/s].
    pub initial_state: [f64; 6],
}

impl HcwProReference {
    /// The PRO through `position_m` [m] for the chief at hybrid state `chief0` in `field`.
    ///
    /// # Errors
    /// [`ReferenceError::Chief`] if the chief's state is degenerate.
    pub fn new(
        field: GravityField,
        chief0: &[f64; 6],
        position_m: &[f64; 3],
    ) -> Result<Self, ReferenceError> {
        let initial_state = guided_state(GuidanceLaw::HcwConcentricPro, field, chief0, position_m)?;
        let r0 = chief0[0];
        Ok(HcwProReference {
            n_rad_s: (field.mu_m3_s2 / (r0 * r0 * r0)).sqrt(),
            initial_state,
        })
    }

    /// The reference at time `t_s` [s] (Eq. 4).
    #[inline]
    pub fn state(&self, t_s: f64) -> ReferenceState {
        let s = hcw_closed_form(self.n_rad_s, &self.initial_state, t_s);
        let a = Hcw {
            n_rad_s: self.n_rad_s,
            n_deputies: 1,
        }
        .acceleration(&s);
        ReferenceState {
            position_m: [s[0], s[1], s[2]],
            velocity_m_s: [s[3], s[4], s[5]],
            acceleration_m_s2: a,
        }
    }
}

/// A reference relative orbit.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference {
    /// The closed J2-invariant orbit (Eqs. 43-44, Fourier-closed).
    J2Invariant(Box<J2InvariantReference>),
    /// The J2 orbit of Eq. 41's state over the mission, not closed.
    J2Natural(Box<J2NaturalReference>),
    /// Eq. 14.
    HcwPro(HcwProReference),
}

impl Reference {
    /// The kind.
    pub fn kind(&self) -> ReferenceKind {
        match self {
            Reference::J2Invariant(_) => ReferenceKind::J2Invariant,
            Reference::J2Natural(_) => ReferenceKind::J2Natural,
            Reference::HcwPro(_) => ReferenceKind::HcwPro,
        }
    }

    /// The reference at time `t_s` [s], for the chief `chief` whose frame at `t_s` is `f` (the
    /// chief the deputy actually flies with: with drag, its argument of latitude runs ahead of
    /// the J2 chief the J2 references were built on, and they follow it).
    ///
    /// # Errors
    /// The chief dynamics' error (for `theta''`), or an argument of latitude beyond the natural
    /// reference's coverage.
    pub fn state_at(
        &self,
        t_s: f64,
        chief: &ChiefDynamics,
        f: &ChiefFrame,
    ) -> Result<ReferenceState, ReferenceError> {
        match self {
            Reference::J2Invariant(r) => {
                let d = r.at_argument_of_latitude(f.x[5]);
                Ok(ReferenceState::from_argument_of_latitude(
                    &d,
                    f.xdot[5],
                    theta_ddot_rad_s2(chief, f)?,
                ))
            }
            Reference::J2Natural(r) => {
                let d = r.at_argument_of_latitude(f.x[5])?;
                Ok(ReferenceState::from_argument_of_latitude(
                    &d,
                    f.xdot[5],
                    theta_ddot_rad_s2(chief, f)?,
                ))
            }
            Reference::HcwPro(r) => Ok(r.state(t_s)),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dynamics::Gravity;
    use crate::scenario::ChiefConfig;

    /// The paper's nominal chief: 500 km, e = 0, i = 45 deg, theta0 = 45 deg.
    pub(crate) fn nominal_chief() -> [f64; 6] {
        crate::frames::elements_to_hybrid(
            &ChiefConfig::default().elements(),
            crate::constants::MU_EARTH_M3_S2,
        )
    }

    /// A deputy about 490 m from the chief, off all three axes.
    pub(crate) const DEPUTY_M: [f64; 3] = [200.0, -400.0, 200.0];

    /// The HCW reference starts at Eq. 14's state, satisfies the HCW equations and is periodic.
    #[test]
    fn hcw_pro_reference_is_eq_14_and_periodic() {
        let field = GravityField::earth(Gravity::J2);
        let r = HcwProReference::new(field, &nominal_chief(), &DEPUTY_M).unwrap();
        let n = r.n_rad_s;
        let s0 = r.initial_state;
        assert_eq!(&s0[..3], &DEPUTY_M);
        assert!((s0[3] - 0.5 * n * DEPUTY_M[1]).abs() < 1e-15);
        assert!((s0[4] + 2.0 * n * DEPUTY_M[0]).abs() < 1e-15);
        assert_eq!(s0[5], 0.0);
        let t = std::f64::consts::TAU / n;
        let (a, b) = (r.state(123.0), r.state(123.0 + t));
        for i in 0..3 {
            assert!((a.position_m[i] - b.position_m[i]).abs() < 1e-9);
        }
        // The acceleration is the derivative of the velocity.
        let h = 0.5;
        let (p, m) = (r.state(400.0 + h), r.state(400.0 - h));
        let c = r.state(400.0);
        for i in 0..3 {
            let fd = (p.velocity_m_s[i] - m.velocity_m_s[i]) / (2.0 * h);
            // Central-difference error h^2/6 |a'''| ~ 3e-11 m/s^2.
            assert!((fd - c.acceleration_m_s2[i]).abs() < 1e-10, "{fd} {c:?}");
        }
    }

    /// theta'' by central differences agrees with a difference of theta' along the integrated
    /// chief (drag on, where theta'' is largest).
    #[test]
    fn theta_ddot_matches_the_integrated_chief() {
        use crate::atmosphere::Atmosphere;
        use crate::dynamics::{Drag, DragProperties};
        use crate::integrate::{Integrator, IntegratorOptions, Method};
        let chief = ChiefDynamics {
            field: GravityField::earth(Gravity::J2),
            drag: Some(Drag::new(
                &DragProperties::MORGAN_FEMTOSAT,
                Atmosphere::ExponentialSmooth,
            )),
        };
        let x0 = nominal_chief();
        let mut integ = Integrator::new(
            chief,
            Method::Dop853,
            IntegratorOptions::new(Method::Dop853, 1e-13, 1e-13),
        )
        .unwrap();
        integ.reset(0.0, &x0).unwrap();
        let times = [1000.0 - 5.0, 1000.0, 1000.0 + 5.0];
        let mut th = Vec::new();
        let mut next = 0;
        integ.advance(1100.0, 1100.0, &times, &mut next, &[], &mut |_, _, y| {
            let x: [f64; 6] = y.try_into().unwrap();
            th.push(chief.frame(&x).unwrap());
        });
        let fd = (th[2].xdot[5] - th[0].xdot[5]) / 10.0;
        let got = theta_ddot_rad_s2(&chief, &th[1]).unwrap();
        assert!((fd - got).abs() < 1e-4 * got.abs(), "{fd} vs {got}");
    }
}
