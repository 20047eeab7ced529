//! The plan of a `run`: a deployed swarm, its initial burn, the metrics and the re-burns.

use super::shared::SharedPlan;
use crate::deploy::drag_properties;
use crate::dynamics::DragProperties;
use crate::guidance::{BurnSchedule, GuidanceLaw, GuidanceOptions, ManeuverPlan, Reburns};
use crate::propagation::DeputyStepper;
use crate::scenario::{
    DeputyStepperName, DragConfig, ManeuversConfig, MetricsConfig, Scenario, ScenarioError,
    ScheduleName, SwarmConfig, AUTO_ADAMS_MAX_BURNS_PER_ORBIT,
};

/// The re-burns of a multi-burn run (`[maneuvers]`, Morgan et al. Section V.B), as planned.
#[derive(Clone, Debug, PartialEq)]
pub struct ReburnPlan {
    /// The law, its options, the field and the schedule.
    pub plan: ManeuverPlan,
    /// `argument_of_latitude` or `interval`.
    pub schedule: ScheduleName,
    /// The arguments of latitude of the burns [deg], sorted, each once (`argument_of_latitude`).
    pub theta_deg: Option<Vec<f64>>,
    /// Burn on every m-th crossing (`argument_of_latitude`).
    pub every_orbits: Option<u32>,
    /// Time between burns [orbits] (`interval`).
    pub interval_orbits: Option<f64>,
}

impl ReburnPlan {
    /// Re-burns per orbit on average: the burn angles per `every_orbits` crossings, or one per
    /// interval.
    pub fn burns_per_orbit(&self) -> f64 {
        match (&self.theta_deg, self.every_orbits, self.interval_orbits) {
            (Some(theta), Some(every), _) => theta.len() as f64 / f64::from(every.max(1)),
            (_, _, Some(orbits)) if orbits > 0.0 => 1.0 / orbits,
            _ => f64::INFINITY,
        }
    }
}

/// Everything a `run` uses, resolved once from a validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPlan {
    /// Chief, dynamics, integration settings, sample times.
    pub shared: SharedPlan,
    /// The deployment: deputies, sigma, seed, spacing.
    pub swarm: SwarmConfig,
    /// The initial burn's law.
    pub law: GuidanceLaw,
    /// The laws' options (`[guidance]`).
    pub guidance_options: GuidanceOptions,
    /// Collision distance and conventions.
    pub metrics: MetricsConfig,
    /// `1/2 C_d A/m` of each deputy [m^2/kg] (drawn once for a heterogeneous swarm; used with
    /// drag only).
    pub deputy_half_cd_a_over_m_m2_kg: Vec<f64>,
    /// The re-burns, if any.
    pub reburns: Option<ReburnPlan>,
}

impl RunPlan {
    /// The plan of `scenario`: validates it (once), draws the deputies' drag properties (once)
    /// and resolves every default.
    ///
    /// # Errors
    /// An invalid scenario, `[[deputy]]` tables (they belong to `propagate`), or no `[swarm]`.
    pub fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        if !scenario.deputies.is_empty() {
            return Err(ScenarioError::new(
                "deputy",
                "`run` deploys the swarm of [swarm]; [[deputy]] tables belong to `propagate`",
            ));
        }
        let Some(swarm) = scenario.swarm.clone() else {
            return Err(ScenarioError::new(
                "swarm",
                "the scenario has no [swarm] table (deputies, sigma_m, seed)",
            ));
        };
        let drag = scenario.drag.clone().unwrap_or_default();
        let half_b: Vec<f64> = deputy_drag(&drag, &swarm)
            .iter()
            .map(DragProperties::half_cd_area_over_mass_m2_kg)
            .collect();
        let shared = SharedPlan::new(
            &scenario.chief,
            &scenario.dynamics,
            &scenario.integrator,
            &drag,
            &scenario.output,
            swarm.deputies,
            chief_half_b(&drag, &half_b),
        )?;
        let guidance = scenario.guidance.clone().unwrap_or_default();
        let guidance_options = guidance.options();
        let reburns = scenario
            .maneuvers
            .as_ref()
            .map(|m| reburn_plan(m, guidance_options, &shared));
        let mut shared = shared;
        if scenario.integrator.deputy_stepper == DeputyStepperName::Auto
            && reburns
                .as_ref()
                .is_some_and(|r| r.burns_per_orbit() > AUTO_ADAMS_MAX_BURNS_PER_ORBIT)
        {
            shared.settings.deputy_stepper = DeputyStepper::Method;
        }
        Ok(RunPlan {
            shared,
            swarm,
            law: guidance.law,
            guidance_options,
            metrics: scenario.metrics.clone().unwrap_or_default(),
            deputy_half_cd_a_over_m_m2_kg: half_b,
            reburns,
        })
    }

    /// Number of deputies.
    pub fn n_deputies(&self) -> usize {
        self.swarm.deputies
    }

    /// The propagator's hook for the re-burns, if any.
    pub fn reburn_hook(&self) -> Option<Reburns> {
        self.reburns
            .as_ref()
            .map(|r| Reburns::new(&r.plan, self.shared.chief0[5]))
    }
}

/// The `[drag]` properties of every deputy of a deployed swarm: the table's (the paper's
/// femtosat by default), or, with a spread (`cd_sigma`, ...), drawn around them with
/// `drag.seed` (default `swarm.seed`).
fn deputy_drag(d: &DragConfig, swarm: &SwarmConfig) -> Vec<DragProperties> {
    crate::instrument::count_drag_draw();
    let mean = d.deputy_properties();
    if d.is_heterogeneous() {
        drag_properties(
            swarm.deputies,
            &mean,
            &d.spread(),
            d.seed.unwrap_or(swarm.seed),
        )
    } else {
        vec![mean; swarm.deputies]
    }
}

/// The chief's `1/2 C_d A/m` [m^2/kg]: `[drag.chief]` if given, else the mean of the deputies'
/// `half_b`, which keeps the chief orbit inside the swarm (Morgan et al., Section V.A).
pub(super) fn chief_half_b(drag: &DragConfig, half_b: &[f64]) -> f64 {
    match drag.chief {
        Some(c) => DragProperties {
            cd: c.cd,
            area_m2: c.area_m2,
            mass_kg: c.mass_kg,
        }
        .half_cd_area_over_mass_m2_kg(),
        None => half_b.iter().sum::<f64>() / (half_b.len().max(1) as f64),
    }
}

/// The re-burns of `[maneuvers]`, with the `[guidance]` table's options and the model's field.
fn reburn_plan(m: &ManeuversConfig, options: GuidanceOptions, shared: &SharedPlan) -> ReburnPlan {
    let (schedule, theta_deg, every_orbits, interval_orbits) = match m.schedule {
        ScheduleName::ArgumentOfLatitude => {
            let mut theta_deg = m.theta_deg();
            theta_deg.sort_by(f64::total_cmp);
            theta_deg.dedup();
            let every = m.every_orbits();
            let theta_rad = theta_deg.iter().map(|d| d.to_radians()).collect();
            (
                BurnSchedule::ArgumentOfLatitude { theta_rad, every },
                Some(theta_deg),
                Some(every),
                None,
            )
        }
        ScheduleName::Interval => {
            let orbits = m.interval_orbits.unwrap_or(1.0);
            (
                BurnSchedule::Interval {
                    interval_s: orbits * shared.period_s,
                },
                None,
                None,
                Some(orbits),
            )
        }
    };
    ReburnPlan {
        plan: ManeuverPlan {
            law: m.law,
            options,
            field: shared.field,
            schedule,
        },
        schedule: m.schedule,
        theta_deg,
        every_orbits,
        interval_orbits,
    }
}
