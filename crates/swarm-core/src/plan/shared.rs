//! The part of a plan every kind that propagates a swarm shares (`run`, `propagate`, `track`):
//! the chief, the dynamics, the integration settings and the sample times, from the shared
//! tables ([`crate::scenario::tables`]).

use crate::atmosphere::Atmosphere;
use crate::constants::MU_EARTH_M3_S2;
use crate::dynamics::{ChiefDynamics, Drag, GravityField, Model, RelativeDrag, RelativeModel};
use crate::epoch::RunEpoch;
use crate::frames::{elements_to_hybrid, ClassicalElements};
use crate::integrate::{adams, Method};
use crate::propagation::{
    DeputyDynamics, DeputyStepper, Formulation, PropagationSettings, SampleGrid, SampleStride,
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

/// Most integration steps per orbit that `integrator.step_s` (RK4's step) or
/// `integrator.h_max_s` (the adaptive methods' largest step) may force. The chief's dense
/// output keeps every step of the output window in progress (about 270 bytes a step, a window
/// being at most an orbit): 10^6 steps per orbit hold it to about 270 MB.
pub const MAX_STEPS_PER_ORBIT: f64 = 1e6;

/// Most integration steps a whole run may be forced to take by `integrator.step_s` or
/// `integrator.h_max_s` (days of computation for a swarm: refused rather than started).
pub const MAX_RUN_STEPS: f64 = 1e10;

/// Refuses a step `h_s` (the value of `key`) that forces more than [`MAX_STEPS_PER_ORBIT`] steps
/// per orbit of `period_s`, or more than [`MAX_RUN_STEPS`] over `orbits`, naming the smallest
/// step allowed.
fn check_step_count(key: &str, h_s: f64, period_s: f64, orbits: f64) -> Result<(), ScenarioError> {
    let per_orbit = period_s / h_s;
    let total = per_orbit * orbits;
    if per_orbit <= MAX_STEPS_PER_ORBIT && total <= MAX_RUN_STEPS {
        return Ok(());
    }
    let smallest_s = (period_s / MAX_STEPS_PER_ORBIT).max(period_s * orbits / MAX_RUN_STEPS);
    Err(ScenarioError::new(
        key,
        format!(
            "= {} s forces {per_orbit:.3e} steps per orbit, {total:.3e} in the run (allowed: at \
             most {MAX_STEPS_PER_ORBIT:e} per orbit and {MAX_RUN_STEPS:e} in all: a step of at \
             least {smallest_s:.3e} s here)",
            crate::scenario::check::show(h_s)
        ),
    ))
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
    /// Sample times [s], computed on demand (three numbers whatever the length of the run).
    pub times: SampleGrid,
    /// Length of the run [orbits].
    pub orbits: f64,
    /// Output samples per orbit.
    pub samples_per_orbit: u32,
    /// `output.trajectory_every` (1: every sample).
    pub trajectory_every: u32,
    /// The instant of t = 0 (`chief.epoch`), if given.
    pub epoch: Option<RunEpoch>,
    /// `output.time_utc`: the trajectories written carry a `time_utc` column.
    pub time_utc: bool,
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
        let epoch = chief.run_epoch()?;
        let model = dynamics.model;
        let field = GravityField::earth(model.gravity());
        let with_drag = model.has_drag();
        let atmosphere = if with_drag {
            drag.atmosphere(epoch.as_ref())?
        } else {
            Atmosphere::default()
        };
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
            deputy_stepper: deputy_stepper(
                i,
                dynamics.formulation,
                &el,
                period_s,
                output.samples_per_orbit,
            )?,
        };
        for (key, step_s) in [
            ("integrator.step_s", i.step_s),
            ("integrator.h_max_s", i.h_max_s),
        ] {
            if let Some(h) = step_s {
                check_step_count(key, h, period_s, output.orbits)?;
            }
        }
        if settings.method == Method::Rk4 && settings.fixed_step_s > settings.h_max_s {
            return Err(ScenarioError::new(
                "integrator.step_s",
                format!(
                    "{} s exceeds integrator.h_max_s ({} s)",
                    settings.fixed_step_s, settings.h_max_s
                ),
            ));
        }
        let times = SampleGrid::new(period_s, output.orbits, output.samples_per_orbit);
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
            trajectory_every: output.trajectory_every.unwrap_or(1),
            epoch,
            time_utc: output.time_utc.unwrap_or(false),
        })
    }

    /// The end of the run [s].
    pub fn t_end_s(&self) -> f64 {
        self.times.end_s()
    }

    /// The epoch that labels the trajectories written with their UTC times, with
    /// `output.time_utc` (validated to come with `chief.epoch`).
    pub fn time_labels(&self) -> Option<RunEpoch> {
        self.time_utc.then_some(self.epoch).flatten()
    }

    /// The samples a trajectory output keeps (`output.trajectory_every`).
    pub fn trajectory_stride(&self) -> SampleStride {
        SampleStride::new(self.trajectory_every as usize, self.times.len())
    }
}

/// The Adams error guard's ratio (Milne's estimate over the tolerance) times `rtol`, for
/// order 10 at one step per 1/60 of the orbit's perigee period: measured 3.43 at rtol 1e-12,
/// atol 1e-10 on the nominal swarm (9.5 at rtol 1e-13; below 1 at rtol 1e-10 with atol down
/// to 1e-9). The relative motion's errors scale with the offsets, as does `rtol` times them,
/// so the ratio is at most this over `rtol` whatever the swarm's size; it scales with the step
/// as `h^(order + 1)`. `auto` takes steps that hold it to 0.1: one per sample at 60 samples
/// per orbit for rtol >= 1e-10, two at 1e-12 and 1e-13, three at 1e-14.
const AUTO_ADAMS_ERROR_AT_NOMINAL_STEP: f64 = 3.4e-12;

/// The deputy stepper of `[integrator]` (`auto` resolved as far as the shared keys tell: the
/// run plan also looks at the re-burns). For `adams_pece`, the steps per sample interval are
/// checked against (or, by default, chosen from) the stability limit of the order: the step
/// times the chief's angular rate at perigee, the fastest rate of the relative motion, stays
/// within 3/4 of [`adams::stability_limit`] (the margin covers the J2 and drag terms).
fn deputy_stepper<K: Kind>(
    i: &IntegratorConfig<K>,
    formulation: Formulation,
    el: &ClassicalElements,
    period_s: f64,
    samples_per_orbit: u32,
) -> Result<DeputyStepper, ScenarioError> {
    let auto = i.deputy_stepper == DeputyStepperName::Auto;
    if i.deputy_stepper == DeputyStepperName::Method
        || (auto && (i.method != Method::Dop853 || formulation != Formulation::Relative))
    {
        return Ok(DeputyStepper::Method);
    }
    let r_p = el.a_m * (1.0 - el.e);
    let rate_rad_s = (MU_EARTH_M3_S2 * el.a_m * (1.0 - el.e * el.e)).sqrt() / (r_p * r_p);
    let dt_s = period_s / f64::from(samples_per_orbit);
    let h_max_s = 0.75 * adams::stability_limit(i.adams_order) / rate_rad_s;
    let fewest = (dt_s / h_max_s).ceil().max(1.0) as usize;
    // `auto` also holds the error guard's expected ratio to 1/10 (see the constant).
    let nominal_step_s = TAU / 60.0 / rate_rad_s;
    let h_accurate_s = nominal_step_s
        * (0.1 * i.rtol / AUTO_ADAMS_ERROR_AT_NOMINAL_STEP).powf(1.0 / (i.adams_order + 1) as f64);
    let fewest_auto = (dt_s / h_max_s.min(h_accurate_s)).ceil().max(1.0) as usize;
    let steps_per_sample = match i.adams_steps_per_sample {
        None if auto => fewest_auto,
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
