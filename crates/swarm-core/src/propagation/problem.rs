//! What a swarm propagation is given: the problem (chief, dynamics, deputies), the integration
//! settings and the sample times.

use super::failure::PropagationError;
use super::grid::{SampleGrid, SampleTimes};
use crate::dynamics::{ChiefDynamics, RelativeModel};
use crate::integrate::{DenseOutput, Method};

/// How deputies are propagated (`dynamics.formulation`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Relative dynamics in the chief's LVLH frame (the default).
    #[default]
    Relative,
    /// Every spacecraft in ECI (the truth model), samples converted to LVLH.
    Inertial,
}

/// How deputies move relative to the chief.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DeputyDynamics {
    /// HCW equations with a constant mean motion [rad/s].
    Hcw {
        /// Mean motion n [rad/s].
        n_rad_s: f64,
    },
    /// Nonlinear relative dynamics (Keplerian, J2, J2 + drag).
    Nonlinear(RelativeModel),
}

/// Integration settings of a swarm run.
#[derive(Clone, Debug, PartialEq)]
pub struct PropagationSettings {
    /// Method (deputies and chief).
    pub method: Method,
    /// Relative tolerance of the deputies' states.
    pub rtol: f64,
    /// Absolute tolerance of the deputies' states [m, m/s].
    pub atol: f64,
    /// Tolerance of the chief, relative to its initial r, v, h and in rad for its angles.
    pub chief_tol: f64,
    /// Fixed step for RK4 [s] (ignored by the adaptive methods).
    pub fixed_step_s: f64,
    /// Largest step of any integrator [s].
    pub h_max_s: f64,
    /// Deputies per block.
    pub block_size: usize,
    /// Dense output of the deputy blocks (the chief always uses its method's own).
    pub dense_output: DenseOutput,
    /// Samples per output window (memory: two buffers of window x n x 6 values, one being
    /// integrated while the sink reads the other).
    pub window_samples: usize,
    /// How the deputy blocks step (the chief always uses `method`).
    pub deputy_stepper: DeputyStepper,
}

/// How the deputy blocks are integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DeputyStepper {
    /// `method` with error control on every deputy; samples from dense output.
    #[default]
    Method,
    /// Fixed-step Adams-Bashforth-Moulton PECE ([`crate::integrate::adams`]) on the sample grid:
    /// `steps_per_sample` equal steps between samples, started by `method` over the first
    /// `order - 1` steps. Needs uniformly spaced samples from t = 0 (a shorter last interval is
    /// integrated by `method`) and no re-burns. The run fails if Milne's estimate of a step's
    /// local error exceeds the tolerance.
    AdamsPece {
        /// Order, `adams::MIN_ORDER..=adams::MAX_ORDER`.
        order: usize,
        /// Steps per sample interval, >= 1.
        steps_per_sample: usize,
    },
}

/// A swarm to propagate.
#[derive(Clone, Debug, PartialEq)]
pub struct SwarmProblem {
    /// Chief hybrid elements at t = 0.
    pub chief0: [f64; 6],
    /// Chief dynamics.
    pub chief_dynamics: ChiefDynamics,
    /// Deputy dynamics.
    pub deputy_dynamics: DeputyDynamics,
    /// Deputy LVLH states at t = 0 [m, m/s].
    pub deputies0: Vec<[f64; 6]>,
    /// `1/2 C_d A/m` of each deputy [m^2/kg] (unused without drag).
    pub deputy_half_cd_a_over_m_m2_kg: Vec<f64>,
}

/// Sample times `k dt` for `k = 0..` up to and including `t_end`, with `t_end` itself last:
/// the output grid of `orbits` periods at `samples_per_orbit`, as a list
/// ([`SampleGrid`] computes the same samples without holding them).
pub fn sample_times(period_s: f64, orbits: f64, samples_per_orbit: u32) -> Vec<f64> {
    SampleGrid::new(period_s, orbits, samples_per_orbit).to_vec()
}

/// Checks a problem and its sample times; returns the number of deputies.
pub(crate) fn check_problem(
    problem: &SwarmProblem,
    times: SampleTimes<'_>,
) -> Result<usize, PropagationError> {
    let n = problem.deputies0.len();
    if n == 0 || problem.deputy_half_cd_a_over_m_m2_kg.len() != n {
        return Err(PropagationError::Problem(
            "the swarm needs at least one deputy and one drag value per deputy".into(),
        ));
    }
    check_times(times)?;
    Ok(n)
}

/// Checks that sample times are non-empty, finite, sorted, >= 0 and end after 0.
fn check_times(times: SampleTimes<'_>) -> Result<(), PropagationError> {
    let ok = match times {
        SampleTimes::List(times) => {
            !times.is_empty()
                && times.iter().all(|t| t.is_finite() && *t >= 0.0)
                && times.windows(2).all(|w| w[0] <= w[1])
                && times[times.len() - 1] > 0.0
        }
        // Sorted and >= 0 by construction when its step and end are.
        SampleTimes::Grid(g) => {
            let (first, last) = (g.at(0), g.end_s());
            let step = if g.len() > 2 { g.at(1) - first } else { 0.0 };
            first.is_finite()
                && last.is_finite()
                && step >= 0.0
                && last > 0.0
                && (g.len() < 2 || g.at(g.len() - 2) <= last)
        }
    };
    if ok {
        Ok(())
    } else {
        Err(PropagationError::Problem(
            "sample times must be finite, sorted, >= 0, and end after t = 0".into(),
        ))
    }
}
