//! The part of a plan every kind that propagates a swarm shares (`run`, `propagate`, `track`):
//! the chief, the dynamics, the integration settings and the sample times, from the shared
//! tables ([`crate::scenario::tables`]).

use crate::constants::MU_EARTH_M3_S2;
use crate::dynamics::{ChiefDynamics, Drag, GravityField, Model, RelativeDrag, RelativeModel};
use crate::frames::{elements_to_hybrid, ClassicalElements};
use crate::integrate::{adams, Method};
use crate::propagation::{
    sample_times, DeputyDynamics, DeputyStepper, Formulation, PropagationSettings,
};
use crate::scenario::{
    ChiefConfig, DeputyStepperName, DragConfig, DynamicsConfig, IntegratorConfig, Kind,
    OutputConfig, ScenarioError,
};
use std::f64::consts::TAU;

/// The chief's default tolerance cap. The chief is integrated once, so its accuracy is cheap,
/// and its errors rotate the whole frame: at the deputies' rtol 1e-10 a chief at 1e-10 costs
/// 1.6 cm over 500 orbits, a chief at 1e-13 1.2 mm (docs/BENCHMARKS.md, tolerance study).
pub const DEFAULT_CHIEF_TOL: f64 = 1e-13;

/// Samples per output window: one orbit, or fewer so that a window holds at most about
/// 4 million numbers (32 MB) whatever the swarm size. A failure loses at most the window in
/// progress. (Ten-orbit windows were about 4 % faster end to end for the nominal run, because
/// every window ends in a join of the block threads with the metrics; not worth ten times the
/// loss on a re-entry. docs/BENCHMARKS.md section 4.)
pub fn window_samples(samples_per_orbit: u32, n_deputies: usize) -> usize {
    let cap = (4_000_000 / (6 * n_deputies.max(1))).max(1);
    (samples_per_orbit as usize).min(cap).max(1)
}

/// The chief, the dynamics, the integration settings and the sample times of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedPlan {
    /// The `[chief]` table as given (what summaries echo).
    pub chief: ChiefConfig,
    /// The chief's osculating classical elements at t = 0.
    pub chief_elements: ClassicalElements,
    /// Chief hybrid elements at t = 0.
    pub chief0: [f64; 6],
    /// Period of the initial osculating chief orbit [s] (the unit of `output.orbits`).
    pub period_s: f64,
    /// The dynamics model.
    pub model: Model,
    /// Formulation (relative or inertial).
    pub formulation: Formulation,
    /// The gravity field of the model (used by the guidance laws).
    pub field: GravityField,
    /// Chief dynamics.
    pub chief_dynamics: ChiefDynamics,
    /// Deputy dynamics.
    pub deputy_dynamics: DeputyDynamics,
    /// Integration settings, every default resolved.
    pub settings: PropagationSettings,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// Length of the run [orbits].
    pub orbits: f64,
    /// Output samples per orbit.
    pub samples_per_orbit: u32,
}

impl SharedPlan {
    /// The shared part of a run of `n_deputies` whose chief has `1/2 C_d A/m = chief_half_b`
    /// (used with drag), from tables the caller has validated.
    ///
    /// # Errors
    /// A combination of values that is out of range (RK4's step above the largest step, the
    /// Adams steps below the stability limit).
    pub fn new<K: Kind>(
        chief: &ChiefConfig,
        dynamics: &DynamicsConfig,
        integrator: &IntegratorConfig<K>,
        drag: &DragConfig,
        output: &OutputConfig<K>,
        n_deputies: usize,
        chief_half_b: f64,
    ) -> Result<Self, ScenarioError> {
        let el = chief.elements();
        let chief0 = elements_to_hybrid(&el, MU_EARTH_M3_S2);
        let period_s = chief.period_s();
        let atmosphere = drag.atmosphere;
        let model = dynamics.model;
        let field = GravityField::earth(model.gravity());
        let with_drag = model.has_drag();
        let chief_dynamics = ChiefDynamics {
            field,
            drag: with_drag.then_some(Drag {
                half_cd_a_over_m_m2_kg: chief_half_b,
                atmosphere,
            }),
        };
        let deputy_dynamics = match model {
            Model::Hcw => DeputyDynamics::Hcw {
                n_rad_s: TAU / period_s,
            },
            _ => DeputyDynamics::Nonlinear(RelativeModel {
                field,
                drag: with_drag.then_some(RelativeDrag {
                    atmosphere,
                    velocity: drag.deputy_velocity,
                }),
            }),
        };
        let i = integrator;
        let settings = PropagationSettings {
            method: i.method,
            rtol: i.rtol,
            atol: i.atol,
            chief_tol: i.chief_tol.unwrap_or(i.rtol.min(DEFAULT_CHIEF_TOL)),
            fixed_step_s: i.step_s.unwrap_or(period_s / 200.0),
            h_max_s: i.h_max_s.unwrap_or(period_s / 4.0),
            block_size: i.block_size,
            dense_output: i.dense_output,
            window_samples: window_samples(output.samples_per_orbit, n_deputies),
            deputy_stepper: deputy_stepper(i, &el, period_s, output.samples_per_orbit)?,
        };
        if settings.method == Method::Rk4 && settings.fixed_step_s > settings.h_max_s {
            return Err(ScenarioError::new(
                "integrator.step_s",
                format!(
                    "{} s exceeds integrator.h_max_s ({} s)",
                    settings.fixed_step_s, settings.h_max_s
                ),
            ));
        }
        let times = sample_times(period_s, output.orbits, output.samples_per_orbit);
        Ok(SharedPlan {
            chief: chief.clone(),
            chief_elements: el,
            chief0,
            period_s,
            model,
            formulation: dynamics.formulation,
            field,
            chief_dynamics,
            deputy_dynamics,
            settings,
            times,
            orbits: output.orbits,
            samples_per_orbit: output.samples_per_orbit,
        })
    }

    /// The end of the run [s].
    pub fn t_end_s(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// The deputy stepper of `[integrator]`. For `adams_pece`, the steps per sample interval are
/// checked against (or, by default, chosen from) the stability limit of the order: the step
/// times the chief's angular rate at perigee, the fastest rate of the relative motion, stays
/// within 3/4 of [`adams::stability_limit`] (the margin covers the J2 and drag terms).
fn deputy_stepper<K: Kind>(
    i: &IntegratorConfig<K>,
    el: &ClassicalElements,
    period_s: f64,
    samples_per_orbit: u32,
) -> Result<DeputyStepper, ScenarioError> {
    if i.deputy_stepper == DeputyStepperName::Method {
        return Ok(DeputyStepper::Method);
    }
    let r_p = el.a_m * (1.0 - el.e);
    let rate_rad_s = (MU_EARTH_M3_S2 * el.a_m * (1.0 - el.e * el.e)).sqrt() / (r_p * r_p);
    let dt_s = period_s / f64::from(samples_per_orbit);
    let h_max_s = 0.75 * adams::stability_limit(i.adams_order) / rate_rad_s;
    let fewest = (dt_s / h_max_s).ceil().max(1.0) as usize;
    let steps_per_sample = match i.adams_steps_per_sample {
        None => fewest,
        Some(m) if m >= fewest => m,
        Some(m) => {
            return Err(ScenarioError::new(
                "integrator.adams_steps_per_sample",
                format!(
                    "= {m} gives steps of {:.1} s, beyond the stable {h_max_s:.1} s of order {} \
                     at this orbit's perigee rate (allowed: >= {fewest})",
                    dt_s / m as f64,
                    i.adams_order
                ),
            ));
        }
    };
    Ok(DeputyStepper::AdamsPece {
        order: i.adams_order,
        steps_per_sample,
    })
}
