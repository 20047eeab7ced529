//! The closed J2-invariant reference of Morgan et al., Section V.C (Eqs. 43-44).
//!
//! From a deputy position `l_0` and Eq. 41's velocity, the chief (Eq. 44, App. A) and the
//! deputy (Eq. 43, App. B, J2 without drag) are integrated together; the ends of the orbits of
//! the chief's argument of latitude (`theta0 + 2 pi k`) are located by the integrator's event
//! search on the dense output, not at a fixed time.
//!
//! **What closes and what does not.** The paper says the one-orbit trajectory has "a difference
//! between its start and end point of a few mm". At the nominal chief (500 km, e = 0,
//! i = 45 deg, theta0 = 45 deg), for a deputy 490 m away, the state closes to metres (2.9 m
//! after one orbit of theta, 2.0 m after the `2 pi / omega_z` the paper names): the J2 relative
//! orbit is quasi-periodic. J2 turns the relative eccentricity vector at the apsidal rate
//! `omega'`, so the in-plane ellipse advances in phase by
//! `2 pi omega' / n = 2 pi 3/4 J2 (R_e/p)^2 (5 cos^2 i - 1)` (6.58e-3 rad at i = 45 deg; we
//! measure the same to 1e-4 relative) per orbit of the argument of latitude, while the
//! cross-track motion stays in phase with it: the two fundamental frequencies of Vadali et al.
//! What is at the mm level is the drift of the orbit's *centre*: 3.4 mm per orbit, the kind of
//! drift the paper's 7.55 mm/orbit measures. [`OrbitDiagnostics`] reports both.
//!
//! **Closing it.** The pattern changes slowly, so three orbits of theta are fitted at once with
//! `l(u) = p_0(u) + v p_1(u) + v^2 p_2(u)`, `u = theta - theta0`, `v = (u - pi) / 2 pi` (orbits
//! from the middle of the first), each `p_d` a truncated Fourier series
//! ([`FourierSeries3::fit_secular`]). The closed reference is `p_0`: the natural orbit's pattern
//! frozen at the middle of the first orbit, smooth and exactly periodic. `p_1` is its change per
//! orbit (its mean is the centre drift, its first harmonic the ellipse's rotation). No closed
//! curve follows the rotation, so `p_0` departs from the natural orbit by `|v p_1|`, up to
//! 1.5 m over the first orbit, and more on later ones: that departure, not the centre drift, is
//! what a controller tracking the closed reference has to fight.

use super::fourier::FourierSeries3;
use super::reference::{guided_state, ReferenceError};
use crate::dynamics::array6;
use crate::dynamics::{ChiefDynamics, DynamicsError, GravityField, RelativeModel};
use crate::guidance::GuidanceLaw;
use crate::integrate::{
    Direction, ErrorNorm, Event, Integrator, IntegratorOptions, Method, OdeSystem, Outcome,
    Tolerance,
};
use serde::Serialize;
use std::f64::consts::TAU;

/// How the J2 references are integrated and fitted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceSettings {
    /// Harmonics of the Fourier series in the argument of latitude.
    pub harmonics: usize,
    /// Dense-output samples per orbit used by the least-squares fit (three orbits are fitted).
    pub fit_samples: usize,
    /// Integration method.
    pub method: Method,
    /// Relative tolerance of the deputy's state.
    pub rtol: f64,
    /// Absolute tolerance of the deputy's state [m, m/s].
    pub atol: f64,
    /// Tolerance of the chief, relative to its initial r, v, h and in rad for its angles.
    pub chief_tol: f64,
}

impl Default for ReferenceSettings {
    /// 8 harmonics, 360 samples per orbit, DOP853 at rtol 1e-12, atol 1e-10, chief 1e-13.
    ///
    /// The harmonic count, from the amplitudes of `p_0` at the nominal chief (490 m deputy):
    /// harmonic 1 is the PRO ellipse (283, 566, 283 m), 2 and 3 the J2 and nonlinear
    /// distortions (0.01-0.2 m), 4 and 5 are at 1e-5 m, and from 6 on the amplitudes sit at a
    /// 1e-6 m floor (the cubic secular terms the model leaves out). 8 harmonics take everything
    /// above the floor; the truncation residual is then about 3e-5 m, 1e-5 of the metre-level
    /// departure of any closed curve from the natural orbit, so more harmonics buy nothing.
    /// 360 samples per orbit (20 per coefficient of a series) make the discrete least squares a
    /// near-exact projection.
    fn default() -> Self {
        ReferenceSettings {
            harmonics: 8,
            fit_samples: 360,
            method: Method::Dop853,
            rtol: 1e-12,
            atol: 1e-10,
            chief_tol: 1e-13,
        }
    }
}

impl ReferenceSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`ReferenceError::Settings`] naming the value.
    pub fn validate(&self) -> Result<(), ReferenceError> {
        let needed = 2 * (2 * self.harmonics + 1);
        if self.harmonics == 0 || self.fit_samples < needed {
            return Err(ReferenceError::Settings(format!(
                "{} harmonics need at least {needed} fit samples (got {})",
                self.harmonics, self.fit_samples
            )));
        }
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(self.rtol) && ok(self.atol) && ok(self.chief_tol)) {
            return Err(ReferenceError::Settings(
                "tolerances must be finite and > 0".into(),
            ));
        }
        Ok(())
    }
}

/// The difference between the end and the start of an integrated orbit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Closure {
    /// Time at which the end state is taken [s].
    pub time_s: f64,
    /// End minus start position [m].
    pub position_m: [f64; 3],
    /// End minus start velocity [m/s].
    pub velocity_m_s: [f64; 3],
    /// `|position_m|` [m].
    pub position_error_m: f64,
    /// `|velocity_m_s|` [m/s].
    pub velocity_error_m_s: f64,
}

impl Closure {
    fn between(time_s: f64, start: &[f64], end: &[f64]) -> Self {
        let d: [f64; 6] = std::array::from_fn(|i| end[i] - start[i]);
        Closure {
            time_s,
            position_m: [d[0], d[1], d[2]],
            velocity_m_s: [d[3], d[4], d[5]],
            position_error_m: norm3(&d[..3]),
            velocity_error_m_s: norm3(&d[3..]),
        }
    }
}

/// How well the series reproduce the integrated orbit, at the fit samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FitQuality {
    /// Harmonics of each series.
    pub harmonics: usize,
    /// Samples (three orbits).
    pub samples: usize,
    /// Largest `|p_0 + v p_1 + v^2 p_2 - l|` over the three orbits: the truncation error of the
    /// secular model [m].
    pub max_truncation_residual_m: f64,
    /// Largest `|p_0(u) - l(u)|` over the first orbit: the departure of the closed reference
    /// from the natural orbit [m].
    pub max_position_residual_m: f64,
    /// Largest `|dp_0/du theta' - l'(u)|` over the first orbit [m/s].
    pub max_velocity_residual_m_s: f64,
    /// Amplitude `|(a_K, b_K)|` of the last harmonic of `p_0` (largest component) [m].
    pub last_harmonic_amplitude_m: f64,
}

/// The slow change of the J2 relative orbit (see the module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct OrbitDiagnostics {
    /// Change per orbit of the orbit-mean position (the mean of `p_1`) [m]: the drift of the
    /// relative orbit's centre.
    pub centre_drift_m: [f64; 3],
    /// `|centre_drift_m|` [m].
    pub centre_drift_norm_m: f64,
    /// Change per orbit of the phase of the first harmonic of `x` [rad]: the in-plane ellipse's
    /// rotation.
    pub inplane_phase_shift_rad: f64,
    /// The same for `z` [rad].
    pub crosstrack_phase_shift_rad: f64,
    /// `2 pi 3/4 J2 (R_e/p)^2 (5 cos^2 i - 1)`: the first-order secular apsidal rotation per
    /// orbit of the chief [rad].
    pub predicted_inplane_phase_shift_rad: f64,
    /// Closure of the second orbit (end of the second minus end of the first) [m, m/s].
    pub second_orbit_closure: Closure,
}

/// The closed J2-invariant reference orbit of Eqs. 43-44.
#[derive(Clone, Debug, PartialEq)]
pub struct J2InvariantReference {
    /// The deputy's LVLH state at t = 0 from Eq. 41: `l_0` and `l_0'` [m, m/s]. The closed
    /// reference starts near it, not on it (see [`FitQuality`]).
    pub eq41_state: [f64; 6],
    /// The chief's argument of latitude at t = 0 [rad].
    pub theta0_rad: f64,
    /// Duration of one orbit of the argument of latitude (theta0 -> theta0 + 2 pi) [s].
    pub orbit_time_s: f64,
    /// Closure after one orbit of the argument of latitude.
    pub closure: Closure,
    /// Closure after `T = 2 pi / omega_z(0)` (the period Section V.C names).
    pub closure_at_period: Closure,
    /// The fit.
    pub fit: FitQuality,
    /// Diagnostics from the second orbit.
    pub diagnostics: OrbitDiagnostics,
    /// The closed reference `l_d(u) = p_0(u)`, `u = theta - theta0` [m].
    pub series: FourierSeries3,
    /// `p_1(u)`: the natural orbit's change per orbit of theta [m].
    pub change_per_orbit: FourierSeries3,
}

/// Eqs. 43-44 as one ODE: the chief's hybrid elements, then the deputy's LVLH state.
pub(crate) struct ChiefAndDeputy {
    pub(crate) chief: ChiefDynamics,
    pub(crate) model: RelativeModel,
}

impl OdeSystem for ChiefAndDeputy {
    type Error = DynamicsError;
    fn dim(&self) -> usize {
        12
    }
    #[inline]
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), DynamicsError> {
        let x: &[f64; 6] = y[..6].try_into().map_err(|_| DynamicsError::Dimension)?;
        let f = self.chief.frame(x)?;
        d[..6].copy_from_slice(&f.xdot);
        let a = self.model.acceleration(&f, 0.0, &array6(&y[6..12]))?;
        d[6..9].copy_from_slice(&y[9..12]);
        d[9..12].copy_from_slice(&a);
        Ok(())
    }
}

/// The integrator of Eqs. 43-44 for `field` (no drag) from the chief's hybrid state `chief0`:
/// the chief's error on its own scales (as the swarm's chief propagator: `chief_tol` times the
/// initial r, v, h and rad for the angles), the deputy's in m and m/s, each group meeting its
/// tolerance. Returns it with the Keplerian period of the chief [s].
pub(crate) fn eqs_43_44_integrator(
    field: GravityField,
    chief0: &[f64; 6],
    settings: &ReferenceSettings,
) -> Result<(Integrator<ChiefAndDeputy>, f64), ReferenceError> {
    let v_chief = chief0[2] / chief0[0];
    let chief_scale = [chief0[0], v_chief, chief0[2], 1.0, 1.0, 1.0];
    let mut opts = IntegratorOptions::new(settings.method, settings.rtol, settings.atol);
    let mut rtol = vec![0.0; 12];
    let mut atol = vec![0.0; 12];
    for i in 0..6 {
        atol[i] = settings.chief_tol * chief_scale[i];
        rtol[6 + i] = settings.rtol;
        atol[6 + i] = settings.atol;
    }
    opts.rtol = Tolerance::PerComponent(rtol);
    opts.atol = Tolerance::PerComponent(atol);
    opts.norm = ErrorNorm::MaxGroupRms { group: 6 };
    let period = kepler_period_s(field.mu_m3_s2, chief0);
    if !(period.is_finite() && period > 0.0) {
        return Err(ReferenceError::Settings(
            "the chief's orbit is not bound".into(),
        ));
    }
    opts.h_max_s = period / 8.0;
    if settings.method == Method::Rk4 {
        opts.h_init_s = period / 2000.0;
    }
    let system = ChiefAndDeputy {
        chief: ChiefDynamics { field, drag: None },
        model: RelativeModel { field, drag: None },
    };
    let integ = Integrator::new(system, settings.method, opts)
        .map_err(|e| ReferenceError::Settings(e.to_string()))?;
    Ok((integ, period))
}

/// The Keplerian period of the osculating orbit of hybrid state `x` [s].
pub(crate) fn kepler_period_s(mu: f64, x: &[f64; 6]) -> f64 {
    let v2 = x[1] * x[1] + (x[2] / x[0]).powi(2);
    let a = 1.0 / (2.0 / x[0] - v2 / mu);
    TAU * (a * a * a / mu).sqrt()
}

/// Orbits of the argument of latitude integrated for the secular fit (degree 2 needs three).
const FIT_ORBITS: usize = 3;

pub(crate) fn norm3(v: &[f64]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn integration_error(o: Outcome<DynamicsError>) -> ReferenceError {
    ReferenceError::Integration(o.to_string())
}

impl J2InvariantReference {
    /// Builds the reference for a deputy at LVLH `position_m` [m] about a chief at hybrid state
    /// `chief0` in gravity `field` (J2 for the paper's reference; no drag: the reference is the
    /// conservative orbit, drag is what the controller fights).
    ///
    /// # Errors
    /// [`ReferenceError`] for invalid settings, a position with no energy match, or a failed
    /// integration or fit.
    pub fn build(
        field: GravityField,
        chief0: &[f64; 6],
        position_m: &[f64; 3],
        settings: &ReferenceSettings,
    ) -> Result<Self, ReferenceError> {
        settings.validate()?;
        let s0 = guided_state(GuidanceLaw::J2EnergyMatching, field, chief0, position_m)?;
        let chief = ChiefDynamics { field, drag: None };
        let f0 = chief.frame(chief0)?;
        let mut y0 = [0.0; 12];
        y0[..6].copy_from_slice(chief0);
        y0[6..].copy_from_slice(&s0);
        let (mut integ, period) = eqs_43_44_integrator(field, chief0, settings)?;
        integ.reset(0.0, &y0).map_err(integration_error)?;

        // Dense samples every period / fit_samples over 3.5 periods (three orbits of theta end
        // before), plus the paper's T = 2 pi / omega_z(0).
        let t_paper = TAU / f0.omega_z_rad_s;
        let dt = period / settings.fit_samples as f64;
        let n_grid = ((FIT_ORBITS as f64 + 0.5) * settings.fit_samples as f64).ceil() as usize;
        let mut times: Vec<f64> = (0..=n_grid).map(|j| j as f64 * dt).collect();
        let paper_index = times.partition_point(|&t| t < t_paper);
        times.insert(paper_index, t_paper);
        let t_last = times[times.len() - 1];
        let mut samples: Vec<(f64, [f64; 12])> = Vec::with_capacity(times.len());
        let mut next = 0;
        let theta0 = chief0[5];
        let target = std::cell::Cell::new(theta0 + TAU);
        let g = |_t: f64, y: &[f64]| y[5] - target.get();
        let events = [Event {
            g: &g,
            direction: Direction::Rising,
            tol_s: 1e-9,
        }];
        let mut keep = |_i: usize, t: f64, y: &[f64]| {
            let mut s = [0.0; 12];
            s.copy_from_slice(y);
            samples.push((t, s));
        };
        // The ends of the first three orbits of theta.
        let mut ends: Vec<(f64, [f64; 12])> = Vec::with_capacity(FIT_ORBITS);
        while ends.len() < FIT_ORBITS {
            match integ.advance(t_last, t_last, &times, &mut next, &events, &mut keep) {
                Outcome::Event { t_s, .. } => {
                    let mut e = [0.0; 12];
                    e.copy_from_slice(integ.y());
                    ends.push((t_s, e));
                    target.set(target.get() + TAU);
                }
                Outcome::Finished => return Err(ReferenceError::NoOrbit),
                o => return Err(integration_error(o)),
            }
        }
        let outcome = integ.advance(t_last, t_last, &times, &mut next, &[], &mut keep);
        if outcome != Outcome::Finished {
            return Err(integration_error(outcome));
        }
        let (t_end, end1) = ends[0];
        let (t_end2, end2) = ends[1];
        let end3 = ends[FIT_ORBITS - 1].1;
        let closure = Closure::between(t_end, &s0, &end1[6..]);
        let at_paper = samples
            .iter()
            .find(|(t, _)| *t == t_paper)
            .map(|(_, s)| *s)
            .ok_or_else(|| ReferenceError::Integration("no sample at 2 pi / omega_z".into()))?;
        let closure_at_period = Closure::between(t_paper, &s0, &at_paper[6..]);
        // The fit uses the three orbits of theta, without the extra sample.
        samples.retain(|(t, s)| *t != t_paper && s[5] < end3[5]);

        // The secular fit over three orbits: l(u) = p0(u) + v p1(u) + v^2 p2(u), v in orbits
        // from the middle of the first.
        let pi = std::f64::consts::PI;
        let u: Vec<f64> = samples.iter().map(|(_, s)| s[5] - theta0).collect();
        let v: Vec<f64> = u.iter().map(|u| (u - pi) / TAU).collect();
        let l: Vec<[f64; 3]> = samples.iter().map(|(_, s)| [s[6], s[7], s[8]]).collect();
        let fitted = FourierSeries3::fit_secular(&u, &v, &l, settings.harmonics, 2)?;
        let (series, trend) = (&fitted[0], &fitted[1]);
        let mut fit = FitQuality {
            harmonics: settings.harmonics,
            samples: u.len(),
            last_harmonic_amplitude_m: series
                .amplitude(settings.harmonics)
                .into_iter()
                .fold(0.0, f64::max),
            ..FitQuality::default()
        };
        for (((_, s), &uj), &vj) in samples.iter().zip(&u).zip(&v) {
            let p: Vec<[[f64; 3]; 3]> = fitted.iter().map(|f| f.eval(uj)).collect();
            let model: [f64; 3] =
                std::array::from_fn(|i| p[0][0][i] + vj * (p[1][0][i] + vj * p[2][0][i]));
            let dm = [model[0] - s[6], model[1] - s[7], model[2] - s[8]];
            fit.max_truncation_residual_m = fit.max_truncation_residual_m.max(norm3(&dm));
            if s[5] < end1[5] {
                let x: [f64; 6] = std::array::from_fn(|k| s[k]);
                let w = chief.frame(&x)?.xdot[5];
                let [p0, d0, _] = p[0];
                let dpos = [p0[0] - s[6], p0[1] - s[7], p0[2] - s[8]];
                let dvel = [d0[0] * w - s[9], d0[1] * w - s[10], d0[2] * w - s[11]];
                fit.max_position_residual_m = fit.max_position_residual_m.max(norm3(&dpos));
                fit.max_velocity_residual_m_s = fit.max_velocity_residual_m_s.max(norm3(&dvel));
            }
        }
        // Phase change per orbit of a first harmonic (a cos u + b sin u, phase atan2(b, a)).
        let (c, t) = (series.coefficients(), trend.coefficients());
        let dphase = |i: usize| {
            let (a, b, da, db) = (c[1][i], c[2][i], t[1][i], t[2][i]);
            (a * db - b * da) / (a * a + b * b)
        };
        let centre_drift_m = t[0];
        let p = chief0[2] * chief0[2] / field.mu_m3_s2;
        let ci2 = chief0[4].cos().powi(2);
        let diagnostics = OrbitDiagnostics {
            centre_drift_m,
            centre_drift_norm_m: norm3(&centre_drift_m),
            inplane_phase_shift_rad: dphase(0),
            crosstrack_phase_shift_rad: dphase(2),
            // 3/4 J2 R_e^2 = k_J2 / (2 mu).
            predicted_inplane_phase_shift_rad: TAU * field.k_j2_m5_s2
                / (2.0 * field.mu_m3_s2 * p * p)
                * (5.0 * ci2 - 1.0),
            second_orbit_closure: Closure::between(t_end2 - t_end, &end1[6..], &end2[6..]),
        };
        let (series, change_per_orbit) = (series.clone(), trend.clone());
        Ok(J2InvariantReference {
            eq41_state: s0,
            theta0_rad: theta0,
            orbit_time_s: t_end,
            closure,
            closure_at_period,
            fit,
            diagnostics,
            series,
            change_per_orbit,
        })
    }

    /// `[l_d, dl_d/dtheta, d2l_d/dtheta2]` at the chief's argument of latitude `theta_rad`
    /// [m, m/rad, m/rad^2] (periodic in `theta_rad`).
    #[inline]
    pub fn at_argument_of_latitude(&self, theta_rad: f64) -> [[f64; 3]; 3] {
        self.series.eval(theta_rad - self.theta0_rad)
    }

    /// The closed reference's own state at t = 0 (at `theta0`), with the chief's `theta'` there
    /// [m, m/s].
    pub fn initial_state(&self, theta_dot0_rad_s: f64) -> [f64; 6] {
        let [p, d, _] = self.at_argument_of_latitude(self.theta0_rad);
        let w = theta_dot0_rad_s;
        [p[0], p[1], p[2], d[0] * w, d[1] * w, d[2] * w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Gravity;
    use crate::tracking::reference::tests::{nominal_chief, DEPUTY_M};

    fn nominal() -> J2InvariantReference {
        J2InvariantReference::build(
            GravityField::earth(Gravity::J2),
            &nominal_chief(),
            &DEPUTY_M,
            &ReferenceSettings::default(),
        )
        .unwrap()
    }

    /// The paper (Section V.C) says the one-orbit trajectory of Eqs. 43-44 closes to "a few mm".
    /// At the nominal chief with a 490 m deputy:
    /// - the drift of the orbit's centre is at that level: 3.4 mm per orbit, required between
    ///   1 and 10 mm;
    /// - the state itself does not close: the in-plane ellipse turns per orbit by the apsidal
    ///   rotation `2 pi omega'/n`, required within 1 % of the first-order secular value (it
    ///   agrees to 1e-4), while the cross-track phase stays within 1e-6 rad; the closure error
    ///   is that rotation times the in-plane rate of the ellipse at theta0 (within 2 %), metres
    ///   (required between 1 and 5 m), the same on the next orbit (secular, within 1 %).
    #[test]
    fn the_centre_closes_to_mm_and_the_ellipse_turns_at_the_apsidal_rate() {
        let r = nominal();
        let d = r.diagnostics;
        eprintln!("closure after one orbit of theta: {:?}", r.closure);
        eprintln!("closure after 2 pi / omega_z: {:?}", r.closure_at_period);
        eprintln!("diagnostics: {d:?}");
        eprintln!("fit: {:?}", r.fit);
        for k in 0..=r.series.harmonics() {
            eprintln!("harmonic {k}: {:?}", r.series.amplitude(k));
        }
        assert!(
            d.centre_drift_norm_m > 1e-3 && d.centre_drift_norm_m < 1e-2,
            "{d:?}"
        );
        let rel = (d.inplane_phase_shift_rad - d.predicted_inplane_phase_shift_rad).abs()
            / d.predicted_inplane_phase_shift_rad;
        assert!(rel < 0.01, "{d:?}");
        assert!(d.crosstrack_phase_shift_rad.abs() < 1e-6, "{d:?}");
        let e = r.closure.position_error_m;
        assert!(e > 1.0 && e < 5.0, "{e}");
        let rate = r.at_argument_of_latitude(r.theta0_rad)[1];
        let predicted = d.inplane_phase_shift_rad * rate[0].hypot(rate[1]);
        assert!(
            (e - predicted).abs() < 0.02 * predicted,
            "{e} vs {predicted}"
        );
        let e2 = d.second_orbit_closure.position_error_m;
        assert!((e2 - e).abs() < 0.01 * e, "{e2} vs {e}");
    }

    /// The secular model reproduces the three integrated orbits to 1e-4 m (8 harmonics; the
    /// measured 3e-5 m is the floor of the cubic terms it leaves out). The closed reference
    /// `p_0` departs from the first orbit by `|v p_1 + v^2 p_2|`, `|v| <= 1/2`: at most
    /// `max|p_1| / 2 + max|p_2| / 4` (plus the residual), and at least a third of `max|p_1|/2`
    /// (it really departs: it is closed, the orbit is not). It is exactly periodic, and its
    /// velocity and acceleration are its derivatives along the chief.
    #[test]
    fn the_fit_reproduces_the_integrated_orbit() {
        let r = nominal();
        let q = r.fit;
        assert!(q.max_truncation_residual_m < 1e-4, "{q:?}");
        let max_p1 = (0..720)
            .map(|k| norm3(&r.change_per_orbit.eval(TAU * k as f64 / 720.0)[0]))
            .fold(0.0, f64::max);
        let bound = 0.5 * max_p1 + 0.01 + 1e-4;
        assert!(q.max_position_residual_m < bound, "{q:?} vs {bound}");
        assert!(
            q.max_position_residual_m > max_p1 / 6.0,
            "{q:?} vs {max_p1}"
        );
        assert!(
            q.max_velocity_residual_m_s < 2.0 * r.closure.velocity_error_m_s,
            "{q:?}"
        );
        let a = r.at_argument_of_latitude(1.0);
        let b = r.at_argument_of_latitude(1.0 + 3.0 * TAU);
        for i in 0..3 {
            assert!((a[0][i] - b[0][i]).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_settings_are_errors() {
        let s = ReferenceSettings {
            harmonics: 10,
            fit_samples: 20,
            ..ReferenceSettings::default()
        };
        assert!(matches!(s.validate(), Err(ReferenceError::Settings(_))));
        let e = J2InvariantReference::build(
            GravityField::earth(Gravity::J2),
            &nominal_chief(),
            &DEPUTY_M,
            &s,
        );
        assert!(matches!(e, Err(ReferenceError::Settings(_))));
    }
}
