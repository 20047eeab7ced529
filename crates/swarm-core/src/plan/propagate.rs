//! The plan of a `propagate`: given deputies, no burn, no metrics.

use super::run::chief_half_b;
use super::shared::SharedPlan;
use crate::dynamics::DragProperties;
use crate::integrate::Stats;
use crate::propagation::{
    Formulation, PropagationReport, PropagationSettings, SampleGrid, SwarmProblem,
};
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
    pub fn times(&self) -> SampleGrid {
        self.shared.times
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

/// What a propagation did (report.json): its size, model, method, wall time and the
/// integrators' work.
#[derive(Clone, Debug, PartialEq)]
pub struct PropagateReport {
    /// Number of deputies.
    pub n_deputies: usize,
    /// Length of the run [orbits].
    pub orbits: f64,
    /// Number of samples.
    pub samples: usize,
    /// Period of the initial osculating chief orbit [s].
    pub period_s: f64,
    /// The dynamics model's name.
    pub model: &'static str,
    /// The method's name.
    pub method: &'static str,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// The integrators' work.
    pub report: PropagationReport,
    /// The instant of t = 0 as ISO 8601 and time scale, and the Greenwich mean sidereal time
    /// then [deg] (as in summary.json; absent without `chief.epoch`).
    pub epoch: Option<(String, f64)>,
}

fn stats_json(s: &Stats) -> String {
    format!(
        "{{\"steps\": {}, \"accepted\": {}, \"rejected\": {}, \"rhs_evaluations\": {}, \"dense_evaluations\": {}}}",
        s.steps, s.accepted, s.rejected, s.rhs_evaluations, s.dense_evaluations
    )
}

impl PropagateReport {
    /// The report as JSON (the keys of report.json, in order).
    pub fn to_json(&self) -> String {
        // The epoch's keys only with an epoch, so no other report changes.
        let epoch = self.epoch.as_ref().map_or(String::new(), |(text, gmst)| {
            format!(
                ",\n  \"epoch\": {},\n  \"gmst_at_epoch_deg\": {gmst}",
                serde_json::Value::from(text.as_str())
            )
        });
        format!(
            "{{\n  \"n_deputies\": {},\n  \"orbits\": {},\n  \"samples\": {},\n  \"period_s\": {},\n  \
             \"model\": \"{}\",\n  \"method\": \"{}\",\n  \"wall_time_s\": {},\n  \"blocks\": {},\n  \
             \"chief_stats\": {},\n  \"deputy_stats\": {}{epoch}\n}}",
            self.n_deputies,
            self.orbits,
            self.samples,
            self.period_s,
            self.model,
            self.method,
            self.wall_time_s,
            self.report.blocks,
            stats_json(&self.report.chief),
            stats_json(&self.report.deputies)
        )
    }
}

impl PropagatePlan {
    /// The report of a propagation of this plan that took `wall_time_s` and did `report`.
    pub fn report(&self, wall_time_s: f64, report: &PropagationReport) -> PropagateReport {
        PropagateReport {
            n_deputies: self.problem.deputies0.len(),
            orbits: self.shared.orbits,
            samples: self.shared.times.len(),
            period_s: self.shared.period_s,
            model: self.shared.model.name(),
            method: self.shared.settings.method.name(),
            wall_time_s,
            report: *report,
            epoch: self
                .shared
                .epoch
                .map(|e| (e.text(), e.gmst_at_epoch_rad().to_degrees())),
        }
    }
}
