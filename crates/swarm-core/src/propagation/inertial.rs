//! Inertial propagation of a swarm: the chief and every deputy integrated together in ECI
//! ([`InertialBodies`]: two-body + J2 + drag in the rotating atmosphere), with the samples
//! converted to the chief's hybrid elements and the deputies' LVLH states. It is the independent
//! truth against which the relative models are validated, and a propagation mode of its own.

use super::failure::{Body, Failure, PropagationError};
use super::grid::SampleTimes;
use super::problem::{check_problem, DeputyDynamics, PropagationSettings, SwarmProblem};
use super::swarm::PropagationReport;
use super::window::{SampleSink, SampleWindow};
use crate::dynamics::array6;
use crate::dynamics::{Drag, InertialBodies};
use crate::frames::{
    eci_to_hybrid, eci_to_lvlh, hybrid_to_eci, lvlh_to_eci, lvlh_to_eci_rotation, CartesianState,
};
use crate::integrate::{Integrator, IntegratorOptions, Method, Stats};
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// The ECI states `[chief, deputy 0, deputy 1, ...]` (6 values each) of a swarm problem at t = 0.
///
/// # Errors
/// The chief dynamics failing at the initial state.
pub fn initial_eci_states(problem: &SwarmProblem) -> Result<Vec<f64>, PropagationError> {
    let x0 = problem.chief0;
    let chief = hybrid_to_eci(&x0);
    let f = problem
        .chief_dynamics
        .frame(&x0)
        .map_err(|e| Failure::of_dynamics(e, 0.0, Body::Chief))?;
    let c = lvlh_to_eci_rotation(x0[3], x0[4], x0[5]);
    let omega = Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s);
    let mut y = Vec::with_capacity(6 * (problem.deputies0.len() + 1));
    y.extend_from_slice(&chief.to_array());
    for d in &problem.deputies0 {
        y.extend_from_slice(&lvlh_to_eci(&chief, &c, &omega, d).to_array());
    }
    Ok(y)
}

/// The inertial system equivalent to a (nonlinear) swarm problem.
///
/// # Errors
/// [`PropagationError::Problem`] for HCW deputies, which have no inertial counterpart.
pub fn inertial_system(problem: &SwarmProblem) -> Result<InertialBodies, PropagationError> {
    let DeputyDynamics::Nonlinear(model) = problem.deputy_dynamics else {
        return Err(PropagationError::Problem(
            "the inertial formulation needs a nonlinear model (kepler, j2 or j2_drag), not hcw"
                .into(),
        ));
    };
    let mut drag = vec![problem.chief_dynamics.drag];
    for b in &problem.deputy_half_cd_a_over_m_m2_kg {
        drag.push(model.drag.map(|d| Drag {
            half_cd_a_over_m_m2_kg: *b,
            atmosphere: d.atmosphere,
        }));
    }
    Ok(InertialBodies {
        field: problem.chief_dynamics.field,
        drag,
    })
}

/// Unwraps `angle` (in [0, 2 pi)) to the branch closest to `previous`.
fn unwrap(angle: f64, previous: f64) -> f64 {
    angle + TAU * ((previous - angle) / TAU).round()
}

/// Propagates the problem in ECI and streams LVLH samples to `sink`, like
/// [`super::propagate_swarm`].
///
/// # Errors
/// As [`super::propagate_swarm`].
pub fn propagate_inertial<'t>(
    problem: &SwarmProblem,
    settings: &PropagationSettings,
    times: impl Into<SampleTimes<'t>>,
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    propagate(problem, settings, times.into(), sink)
}

/// [`propagate_inertial`] once its sample times are known.
fn propagate(
    problem: &SwarmProblem,
    settings: &PropagationSettings,
    times: SampleTimes<'_>,
    sink: &mut dyn SampleSink,
) -> Result<PropagationReport, PropagationError> {
    let n = check_problem(problem, times)?;
    let t_final = times.at(times.len() - 1);
    let system = inertial_system(problem)?;
    let y0 = initial_eci_states(problem)?;
    let mut opts = IntegratorOptions::new(settings.method, settings.rtol, settings.atol);
    // Every spacecraft meets the tolerance on its own, as in the relative propagator.
    opts.norm = crate::integrate::ErrorNorm::MaxGroupRms { group: 6 };
    opts.h_max_s = settings.h_max_s.min(t_final);
    if settings.method == Method::Rk4 {
        opts.h_init_s = settings.fixed_step_s;
    }
    let dynamics = problem.chief_dynamics;
    let mut integ = Integrator::new(system, settings.method, opts)?;
    let body = Body::Deputies {
        first: 0,
        end: n,
        deputy: None,
    };
    let fail = |o: crate::integrate::Outcome<crate::dynamics::DynamicsError>| {
        PropagationError::from(Failure::of_outcome(&o, body))
    };
    integ.reset(0.0, &y0).map_err(fail)?;

    let w_max = settings.window_samples.max(1);
    let mut buffer = vec![0.0; w_max.min(times.len()) * n * 6];
    let mut chief_states: Vec<[f64; 6]> = Vec::with_capacity(w_max);
    let mut window_times: Vec<f64> = Vec::with_capacity(w_max.min(times.len()));
    let mut prev_angles = (problem.chief0[3], problem.chief0[5]);
    let mut next = 0;
    let mut s0 = 0;
    let mut conversion_error: Option<Failure> = None;
    while s0 < times.len() {
        let s1 = (s0 + w_max).min(times.len());
        let w = s1 - s0;
        chief_states.clear();
        times.fill(s0, s1, &mut window_times);
        // The integrator reads the window's samples, indexed from s0.
        let mut next_in_window = next - s0;
        let buf = &mut buffer[..w * n * 6];
        // `k`: the sample's index in the window.
        let mut on_sample = |k: usize, t: f64, y: &[f64]| {
            let chief = CartesianState::from_array(&array6(&y[..6]));
            let mut x = eci_to_hybrid(&chief);
            x[3] = unwrap(x[3], prev_angles.0);
            x[5] = unwrap(x[5], prev_angles.1);
            prev_angles = (x[3], x[5]);
            chief_states.push(x);
            let f = match dynamics.rates_at(t, &x) {
                Ok(f) => f,
                Err(e) => {
                    conversion_error.get_or_insert(Failure::of_dynamics(e, t, Body::Chief));
                    return;
                }
            };
            let c = lvlh_to_eci_rotation(x[3], x[4], x[5]);
            let omega = Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s);
            for j in 0..n {
                let d = CartesianState::from_array(&array6(&y[6 * (j + 1)..6 * (j + 2)]));
                let rel = eci_to_lvlh(&chief, &c, &omega, &d);
                buf[(k * n + j) * 6..(k * n + j + 1) * 6].copy_from_slice(&rel);
            }
        };
        let outcome = integ.advance(
            times.at(s1 - 1),
            t_final,
            &window_times,
            &mut next_in_window,
            &[],
            &mut on_sample,
        );
        next = s0 + next_in_window;
        if !outcome.is_ok() {
            return Err(fail(outcome));
        }
        if let Some(e) = conversion_error.take() {
            return Err(e.into());
        }
        let window = SampleWindow::new(s0, &window_times, &chief_states, buf, n, n);
        sink.on_window(&window).map_err(PropagationError::Sink)?;
        s0 = s1;
    }
    Ok(PropagationReport {
        chief: Stats::default(),
        deputies: integ.stats(),
        blocks: 1,
    })
}
