//! The J2-invariant trajectory itself as a reference: Eqs. 43-44 from Eq. 41's initial state,
//! integrated under J2 (no drag) for as many orbits as the mission needs and kept as dense
//! output, *not* closed. It is what Section V.C's argument is about ("the feedback controller
//! will only have to fight against a drift rate of 7.55 mm per orbit"): it has that drift, but
//! none of the metre-level departure that closing the orbit costs
//! ([`super::j2_invariant`], module doc).
//!
//! It is parameterised by the argument of latitude of its own (J2) chief, `l_d(theta)`, and
//! evaluated at the argument of latitude of the chief the deputy flies with, so that a chief
//! whose orbit decays under drag (and whose theta runs ahead) carries the reference along.

use super::j2_invariant::{eqs_43_44_integrator, ReferenceSettings};
use super::reference::{guided_state, theta_ddot_rad_s2, ReferenceError};
use crate::dynamics::array6;
use crate::dynamics::{ChiefDynamics, GravityField, RelativeModel};
use crate::guidance::GuidanceLaw;
use crate::integrate::event::brent_root;
use crate::integrate::solver::dense_eval;
use std::f64::consts::TAU;

/// One accepted step of the integration: its time span, theta span and dense coefficients.
#[derive(Clone, Debug, PartialEq)]
struct Segment {
    t0: f64,
    t1: f64,
    theta0: f64,
    theta1: f64,
    coef: Vec<f64>,
}

/// The J2 orbit of Eq. 41's initial state, as dense output in the argument of latitude.
#[derive(Clone, Debug, PartialEq)]
pub struct J2NaturalReference {
    /// The deputy's LVLH state at t = 0 (Eq. 41) [m, m/s].
    pub initial_state: [f64; 6],
    /// The covered range of the argument of latitude [rad].
    pub theta_range_rad: [f64; 2],
    chief: ChiefDynamics,
    model: RelativeModel,
    segments: Vec<Segment>,
}

impl J2NaturalReference {
    /// Integrates Eqs. 43-44 from the chief's hybrid state `chief0` and Eq. 41's state at
    /// `position_m` [m] until the chief's argument of latitude passes `theta_max_rad`.
    ///
    /// # Errors
    /// [`ReferenceError`] for invalid settings, no energy match, or a failed integration.
    pub fn build(
        field: GravityField,
        chief0: &[f64; 6],
        position_m: &[f64; 3],
        theta_max_rad: f64,
        settings: &ReferenceSettings,
    ) -> Result<Self, ReferenceError> {
        settings.validate()?;
        if !(theta_max_rad.is_finite() && theta_max_rad > chief0[5]) {
            return Err(ReferenceError::Settings(format!(
                "the reference must extend past theta0 = {} rad (asked {theta_max_rad})",
                chief0[5]
            )));
        }
        let s0 = guided_state(GuidanceLaw::J2EnergyMatching, field, chief0, position_m)?;
        let mut y0 = [0.0; 12];
        y0[..6].copy_from_slice(chief0);
        y0[6..].copy_from_slice(&s0);
        let (mut integ, period) = eqs_43_44_integrator(field, chief0, settings)?;
        let fail = |o| ReferenceError::Integration(format!("{o}"));
        integ.reset(0.0, &y0).map_err(fail)?;
        // theta advances by about 2 pi per period; allow twice that.
        let t_limit = 2.0 * period * (1.0 + (theta_max_rad - chief0[5]) / TAU);
        let mut segments = Vec::new();
        let mut theta_prev = chief0[5];
        while theta_prev <= theta_max_rad {
            if integ.t() > t_limit {
                return Err(ReferenceError::NoOrbit);
            }
            integ.step(t_limit).map_err(fail)?;
            let theta1 = integ.y()[5];
            let (t0, t1, coef) = integ.dense_coefficients().map_err(fail)?;
            segments.push(Segment {
                t0,
                t1,
                theta0: theta_prev,
                theta1,
                coef: coef.to_vec(),
            });
            if theta1 <= theta_prev {
                return Err(ReferenceError::Integration(
                    "the argument of latitude stopped increasing".into(),
                ));
            }
            theta_prev = theta1;
        }
        Ok(J2NaturalReference {
            initial_state: s0,
            theta_range_rad: [chief0[5], theta_prev],
            chief: ChiefDynamics { field, drag: None },
            model: RelativeModel { field, drag: None },
            segments,
        })
    }

    /// The state of Eqs. 43-44 (`[chief; deputy]`) where the chief's argument of latitude is
    /// `theta_rad`, with its time [s] (theta located by Brent's method on the dense output, to
    /// 1e-14 of a step).
    ///
    /// # Errors
    /// [`ReferenceError::OutsideCoverage`] outside [`J2NaturalReference::theta_range_rad`].
    pub fn state_at_theta(&self, theta_rad: f64) -> Result<(f64, [f64; 12]), ReferenceError> {
        let [lo, hi] = self.theta_range_rad;
        if !(theta_rad >= lo && theta_rad <= hi) {
            return Err(ReferenceError::OutsideCoverage { theta_rad });
        }
        let k = self
            .segments
            .partition_point(|s| s.theta1 < theta_rad)
            .min(self.segments.len() - 1);
        let seg = &self.segments[k];
        let mut y = [0.0; 12];
        let mut g = |s: f64| {
            dense_eval(&seg.coef, 12, s, &mut y);
            y[5] - theta_rad
        };
        let (g0, g1) = (seg.theta0 - theta_rad, seg.theta1 - theta_rad);
        let s = brent_root(&mut g, 0.0, 1.0, g0, g1, 1e-14);
        dense_eval(&seg.coef, 12, s, &mut y);
        Ok((seg.t0 + s * (seg.t1 - seg.t0), y))
    }

    /// `[l_d, dl_d/dtheta, d2l_d/dtheta2]` at the argument of latitude `theta_rad`
    /// [m, m/rad, m/rad^2]: `dl/dtheta = l' / theta'`,
    /// `d2l/dtheta2 = (l'' - dl/dtheta theta'') / theta'^2` with the rates of the J2 chief and
    /// `l''` from the relative model.
    ///
    /// # Errors
    /// Outside the coverage, or the dynamics' error.
    pub fn at_argument_of_latitude(&self, theta_rad: f64) -> Result<[[f64; 3]; 3], ReferenceError> {
        let (_, y) = self.state_at_theta(theta_rad)?;
        let x: [f64; 6] = std::array::from_fn(|k| y[k]);
        let f = self.chief.frame(&x)?;
        let a = self.model.acceleration(&f, 0.0, &array6(&y[6..]))?;
        let w = f.xdot[5];
        let wdot = theta_ddot_rad_s2(&self.chief, &f)?;
        let d1: [f64; 3] = std::array::from_fn(|i| y[9 + i] / w);
        let d2: [f64; 3] = std::array::from_fn(|i| (a[i] - d1[i] * wdot) / (w * w));
        Ok([[y[6], y[7], y[8]], d1, d2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Gravity;
    use crate::tracking::reference::tests::{nominal_chief, DEPUTY_M};
    use crate::tracking::reference::ReferenceState;

    /// Evaluated through its own chief, the reference returns the integrated state: position
    /// and velocity to round-off, acceleration to the accuracy of theta''.
    #[test]
    fn evaluated_through_its_own_chief_it_is_the_integrated_orbit() {
        let field = GravityField::earth(Gravity::J2);
        let x0 = nominal_chief();
        let r = J2NaturalReference::build(
            field,
            &x0,
            &DEPUTY_M,
            x0[5] + 3.0 * TAU,
            &ReferenceSettings::default(),
        )
        .unwrap();
        assert!(r.theta_range_rad[1] >= x0[5] + 3.0 * TAU);
        let chief = ChiefDynamics { field, drag: None };
        let model = RelativeModel { field, drag: None };
        // At t = 0: Eq. 41's state.
        let f0 = chief.frame(&x0).unwrap();
        let d = r.at_argument_of_latitude(x0[5]).unwrap();
        let s = ReferenceState::from_argument_of_latitude(&d, f0.xdot[5], 0.0);
        for i in 0..6 {
            assert!(
                (s.state()[i] - r.initial_state[i]).abs() < 1e-9 * (1.0 + r.initial_state[i].abs())
            );
        }
        for th in [x0[5] + 0.3, x0[5] + 7.0, x0[5] + 3.0 * TAU - 1e-3] {
            let (_, y) = r.state_at_theta(th).unwrap();
            assert!((y[5] - th).abs() < 1e-12);
            let x: [f64; 6] = std::array::from_fn(|k| y[k]);
            let f = chief.frame(&x).unwrap();
            let wdot = theta_ddot_rad_s2(&chief, &f).unwrap();
            let d = r.at_argument_of_latitude(th).unwrap();
            let s = ReferenceState::from_argument_of_latitude(&d, f.xdot[5], wdot);
            let a = model.acceleration(&f, 0.0, &array6(&y[6..])).unwrap();
            for i in 0..3 {
                assert!((s.position_m[i] - y[6 + i]).abs() < 1e-9);
                assert!((s.velocity_m_s[i] - y[9 + i]).abs() < 1e-12);
                assert!((s.acceleration_m_s2[i] - a[i]).abs() < 1e-12);
            }
        }
        assert!(matches!(
            r.state_at_theta(x0[5] - 0.1),
            Err(ReferenceError::OutsideCoverage { .. })
        ));
        assert!(matches!(
            r.state_at_theta(f64::NAN),
            Err(ReferenceError::OutsideCoverage { .. })
        ));
    }
}
