//! The plan of a `propagate`: given deputies, no burn, no metrics.

use super::run::chief_half_b;
use super::shared::SharedPlan;
use crate::dynamics::DragProperties;
use crate::propagation::{Formulation, PropagationSettings, SwarmProblem};
use crate::scenario::{Scenario, ScenarioError};

/// Everything a `propagate` uses, resolved once from a validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct PropagatePlan {
    /// Chief, dynamics, settings, sample times.
    pub shared: SharedPlan,
    /// The swarm problem: chief, dynamics and the `[[deputy]]` states and drag.
    pub problem: SwarmProblem,
}

impl PropagatePlan {
    /// The plan of `scenario`: validates it (once) and resolves every default.
    ///
    /// # Errors
    /// An invalid scenario, no `[[deputy]]`, or a `run` table (`[swarm]`, `[guidance]`,
    /// `[metrics]`, `[maneuvers]`).
    pub fn new(scenario: &Scenario) -> Result<Self, ScenarioError> {
        scenario.validate()?;
        let s = scenario;
        let run_table = [
            ("swarm", s.swarm.is_some()),
            ("guidance", s.guidance.is_some()),
            ("metrics", s.metrics.is_some()),
            ("maneuvers", s.maneuvers.is_some()),
        ]
        .into_iter()
        .find(|(_, given)| *given);
        if let Some((key, _)) = run_table {
            return Err(ScenarioError::new(
                key,
                format!("[{key}] belongs to `swarm-cli run`; `propagate` takes [[deputy]] tables"),
            ));
        }
        if s.deputies.is_empty() {
            return Err(ScenarioError::new(
                "deputy",
                "the scenario has no deputy; add at least one [[deputy]] table",
            ));
        }
        let drag = s.drag.clone().unwrap_or_default();
        let half_b: Vec<f64> = s
            .deputies
            .iter()
            .map(|d| {
                DragProperties {
                    cd: d.cd.unwrap_or(drag.cd),
                    area_m2: d.area_m2.unwrap_or(drag.area_m2),
                    mass_kg: d.mass_kg.unwrap_or(drag.mass_kg),
                }
                .half_cd_area_over_mass_m2_kg()
            })
            .collect();
        let shared = SharedPlan::new(
            &s.chief,
            &s.dynamics,
            &s.integrator,
            &drag,
            &s.output,
            s.deputies.len(),
            chief_half_b(&drag, &half_b),
        )?;
        let deputies0 = s
            .deputies
            .iter()
            .map(|d| {
                let (p, v) = (d.position_m, d.velocity_m_s);
                [p[0], p[1], p[2], v[0], v[1], v[2]]
            })
            .collect();
        let problem = SwarmProblem {
            chief0: shared.chief0,
            chief_dynamics: shared.chief_dynamics,
            deputy_dynamics: shared.deputy_dynamics,
            deputies0,
            deputy_half_cd_a_over_m_m2_kg: half_b,
        };
        Ok(PropagatePlan { shared, problem })
    }

    /// Integration settings.
    pub fn settings(&self) -> &PropagationSettings {
        &self.shared.settings
    }

    /// Sample times [s].
    pub fn times(&self) -> &[f64] {
        &self.shared.times
    }

    /// Period of the initial osculating chief orbit [s].
    pub fn period_s(&self) -> f64 {
        self.shared.period_s
    }

    /// Formulation (relative or inertial).
    pub fn formulation(&self) -> Formulation {
        self.shared.formulation
    }
}
