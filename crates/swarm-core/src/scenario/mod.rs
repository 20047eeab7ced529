//! Scenario files: the TOML schema shared by the CLI and Python, its validation, and the
//! construction of a propagation problem from it.
//!
//! Every table rejects unknown keys, and every value is checked against its allowed range
//! before anything runs; errors name the key (`chief.eccentricity`, `deputy[2].position_m`).
//! Units are in the key names. The schema of `swarm-cli propagate`:
//!
//! ```toml
//! [chief]                      # osculating classical elements at t = 0
//! altitude_km = 500.0          # or semi_major_axis_km; altitude means a - Re
//! eccentricity = 0.0
//! inclination_deg = 45.0
//! raan_deg = 0.0
//! arg_perigee_deg = 0.0
//! true_anomaly_deg = 45.0
//! [dynamics]
//! model = "j2"                 # "hcw" | "kepler" | "j2" | "j2_drag"
//! formulation = "relative"     # or "inertial" (ECI truth model, converted to LVLH)
//! [integrator]
//! method = "dop853"            # "rk45" | "dop853" | "rk4" (fixed step)
//! rtol = 1e-12
//! atol = 1e-9                  # state units (m, m/s)
//! [output]
//! orbits = 10.0                # in periods of the initial osculating chief orbit
//! samples_per_orbit = 60
//! [drag]                       # used by model = "j2_drag"
//! cd = 2.2
//! area_m2 = 0.01
//! mass_kg = 0.1
//! [[deputy]]                   # any number; LVLH (x radial, y along-track, z cross-track)
//! position_m = [100.0, -250.0, 40.0]
//! velocity_m_s = [0.0, -0.22, 0.0]
//! ```

mod config;
mod error;
pub mod sweep;

pub use config::*;
pub use error::ScenarioError;
pub use sweep::{parse_sweep, Sweep, SweepPoint};

use crate::atmosphere::Atmosphere;
use crate::constants::MU_EARTH_M3_S2;
use crate::dynamics::{
    ChiefDynamics, Drag, DragProperties, Gravity, GravityField, RelativeDrag, RelativeModel,
};
use crate::frames::{elements_to_hybrid, ClassicalElements};
use crate::integrate::{adams, Method};
use crate::propagation::{
    sample_times, DeputyDynamics, DeputyStepper, PropagationSettings, SwarmProblem,
};
use std::f64::consts::TAU;

/// Parses and validates a scenario from TOML text.
///
/// # Errors
/// A syntax error, an unknown key, a missing key or a value out of range, naming the key.
pub fn parse_scenario(text: &str) -> Result<Scenario, ScenarioError> {
    let scenario: Scenario = deserialize_toml(text)?;
    scenario.validate()?;
    Ok(scenario)
}

/// Deserializes TOML text into `T`; errors name the key path and the line.
pub(crate) fn deserialize_toml<T: serde::de::DeserializeOwned>(
    text: &str,
) -> Result<T, ScenarioError> {
    let de = toml::Deserializer::new(text);
    serde_path_to_error::deserialize(de).map_err(|e| ScenarioError::from_toml(e, text))
}

/// A scenario made ready to propagate.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedPropagation {
    /// The swarm problem.
    pub problem: SwarmProblem,
    /// Integration settings.
    pub settings: PropagationSettings,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// Period of the initial osculating chief orbit [s].
    pub period_s: f64,
    /// Formulation (relative or inertial).
    pub formulation: Formulation,
}

impl Scenario {
    /// The chief's initial classical elements.
    pub fn chief_elements(&self) -> ClassicalElements {
        self.chief.elements()
    }

    /// Period of the initial osculating chief orbit [s].
    pub fn period_s(&self) -> f64 {
        let a = self.chief_elements().a_m;
        TAU * (a * a * a / MU_EARTH_M3_S2).sqrt()
    }

    /// Checks every value against its allowed range.
    ///
    /// # Errors
    /// The first offending key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.chief.validate()?;
        self.integrator.validate()?;
        self.output.validate()?;
        if let Some(d) = &self.drag {
            d.validate()?;
        }
        for (j, d) in self.deputies.iter().enumerate() {
            d.validate(j)?;
        }
        if let Some(s) = &self.swarm {
            s.validate()?;
        }
        if let Some(m) = &self.metrics {
            m.validate()?;
        }
        if let Some(g) = &self.guidance {
            g.validate()?;
        }
        if self.integrator.deputy_stepper == DeputyStepperName::AdamsPece {
            let why = if self.maneuvers.is_some() {
                Some("cannot apply the re-burns of [maneuvers] (its history would span a burn)")
            } else if self.dynamics.formulation == Formulation::Inertial {
                Some("applies to dynamics.formulation = \"relative\" only")
            } else {
                None
            };
            if let Some(why) = why {
                return Err(ScenarioError::new(
                    "integrator.deputy_stepper",
                    format!("= \"adams_pece\" {why} (allowed here: \"method\")"),
                ));
            }
        }
        if let Some(m) = &self.maneuvers {
            m.validate()?;
            let tan_limit = self.guidance.as_ref().and_then(|g| g.tan_theta0_limit);
            m.validate_tan_theta(tan_limit)?;
            if self.dynamics.formulation == Formulation::Inertial {
                return Err(ScenarioError::new(
                    "maneuvers",
                    "multi-burn runs need dynamics.formulation = \"relative\" (the inertial \
                     formulation has no re-burns yet)",
                ));
            }
        }
        if let Some(d) = self.drag.as_ref().filter(|d| d.is_heterogeneous()) {
            let key = if d.cd_sigma.is_some() {
                "drag.cd_sigma"
            } else if d.area_sigma_m2.is_some() {
                "drag.area_sigma_m2"
            } else {
                "drag.mass_sigma_kg"
            };
            if self.dynamics.model != ModelName::J2Drag {
                return Err(ScenarioError::new(
                    key,
                    format!(
                        "draws drag properties, but dynamics.model = \"{}\" has no drag (allowed: \
                         model = \"j2_drag\")",
                        self.dynamics.model.name()
                    ),
                ));
            }
            if !self.deputies.is_empty() {
                return Err(ScenarioError::new(
                    key,
                    "applies to a deployed [swarm] (`run`); give each [[deputy]] its own cd, \
                     area_m2, mass_kg instead",
                ));
            }
        }
        if let Some(m) = &self.metrics {
            // The continuous check interpolates between samples; below 20 per orbit the cubic
            // Hermite error, (2 pi / spo)^4 / 384 |l|, reaches 1 % of a kilometre orbit.
            if m.collision_check == CollisionCheckName::Continuous
                && self.output.samples_per_orbit < 20
            {
                return Err(ScenarioError::new(
                    "output.samples_per_orbit",
                    format!(
                        "= {} is too coarse for metrics.collision_check = \"continuous\" (allowed: >= 20)",
                        self.output.samples_per_orbit
                    ),
                ));
            }
        }
        if self.dynamics.model == ModelName::Hcw
            && self.dynamics.formulation == Formulation::Inertial
        {
            return Err(ScenarioError::new(
                "dynamics.formulation",
                "\"inertial\" needs a nonlinear model (kepler, j2 or j2_drag), not hcw",
            ));
        }
        Ok(())
    }

    /// Drag properties of deputy `j` (its own keys over the `[drag]` table's).
    pub fn deputy_drag(&self, j: usize) -> DragProperties {
        let base = self.drag.clone().unwrap_or_default();
        let d = &self.deputies[j];
        DragProperties {
            cd: d.cd.unwrap_or(base.cd),
            area_m2: d.area_m2.unwrap_or(base.area_m2),
            mass_kg: d.mass_kg.unwrap_or(base.mass_kg),
        }
    }

    /// The chief's `1/2 C_d A/m` [m^2/kg]: from `[drag.chief]` if given, else the deputies' mean,
    /// which keeps the chief orbit inside the swarm (Morgan et al., Section V.A).
    pub fn chief_half_b(&self) -> f64 {
        match self.drag.as_ref().and_then(|d| d.chief) {
            Some(c) => DragProperties {
                cd: c.cd,
                area_m2: c.area_m2,
                mass_kg: c.mass_kg,
            }
            .half_cd_area_over_mass_m2_kg(),
            // A deployed swarm (`run`): the mean of its deputies.
            None if self.deputies.is_empty() => {
                let b = self.swarm_deputy_half_b();
                b.iter().sum::<f64>() / (b.len().max(1) as f64)
            }
            None => {
                let n = self.deputies.len() as f64;
                (0..self.deputies.len())
                    .map(|j| self.deputy_drag(j).half_cd_area_over_mass_m2_kg())
                    .sum::<f64>()
                    / n
            }
        }
    }

    /// The chief, the dynamics, the integration settings and the sample times shared by
    /// `propagate` and `run`, for `n_deputies` deputies with `1/2 C_d A/m` of the chief
    /// `chief_half_b`.
    ///
    /// # Errors
    /// A value out of range.
    pub fn prepare_common(
        &self,
        n_deputies: usize,
        chief_half_b: f64,
    ) -> Result<Common, ScenarioError> {
        self.validate()?;
        let el = self.chief_elements();
        let chief0 = elements_to_hybrid(&el, MU_EARTH_M3_S2);
        let period_s = self.period_s();
        let drag_cfg = self.drag.clone().unwrap_or_default();
        let atmosphere: Atmosphere = drag_cfg.atmosphere;
        let gravity = match self.dynamics.model {
            ModelName::Kepler | ModelName::Hcw => Gravity::Kepler,
            ModelName::J2 | ModelName::J2Drag => Gravity::J2,
        };
        let field = GravityField::earth(gravity);
        let with_drag = self.dynamics.model == ModelName::J2Drag;
        let chief_dynamics = ChiefDynamics {
            field,
            drag: with_drag.then_some(Drag {
                half_cd_a_over_m_m2_kg: chief_half_b,
                atmosphere,
            }),
        };
        let deputy_dynamics = match self.dynamics.model {
            ModelName::Hcw => DeputyDynamics::Hcw {
                n_rad_s: TAU / period_s,
            },
            _ => DeputyDynamics::Nonlinear(RelativeModel {
                field,
                drag: with_drag.then_some(RelativeDrag {
                    atmosphere,
                    velocity: drag_cfg.deputy_velocity,
                }),
            }),
        };
        let i = &self.integrator;
        let settings = PropagationSettings {
            method: i.method,
            rtol: i.rtol,
            atol: i.atol,
            chief_tol: i.chief_tol.unwrap_or(i.rtol.min(DEFAULT_CHIEF_TOL)),
            fixed_step_s: i.step_s.unwrap_or(period_s / 200.0),
            h_max_s: i.h_max_s.unwrap_or(period_s / 4.0),
            block_size: i.block_size,
            dense_output: i.dense_output,
            window_samples: window_samples(self.output.samples_per_orbit, n_deputies),
            deputy_stepper: self.deputy_stepper(period_s)?,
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
        let times = sample_times(period_s, self.output.orbits, self.output.samples_per_orbit);
        Ok(Common {
            chief0,
            chief_dynamics,
            deputy_dynamics,
            field,
            settings,
            times,
            period_s,
            formulation: self.dynamics.formulation,
        })
    }

    /// The deputy stepper of `[integrator]`. For `adams_pece`, the steps per sample interval are
    /// checked against (or, by default, chosen from) the stability limit of the order: the step
    /// times the chief's angular rate at perigee, the fastest rate of the relative motion, stays
    /// within 3/4 of [`adams::stability_limit`] (the margin covers the J2 and drag terms).
    fn deputy_stepper(&self, period_s: f64) -> Result<DeputyStepper, ScenarioError> {
        let i = &self.integrator;
        if i.deputy_stepper == DeputyStepperName::Method {
            return Ok(DeputyStepper::Method);
        }
        let el = self.chief_elements();
        let r_p = el.a_m * (1.0 - el.e);
        let rate_rad_s = (MU_EARTH_M3_S2 * el.a_m * (1.0 - el.e * el.e)).sqrt() / (r_p * r_p);
        let dt_s = period_s / f64::from(self.output.samples_per_orbit);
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

    /// The drag properties of every deputy of a deployed swarm (`run`): the `[drag]` table's
    /// (the paper's femtosat by default), or, with a spread (`cd_sigma`, ...), drawn around them
    /// with `drag.seed` (default `swarm.seed`).
    pub fn swarm_deputy_drag(&self) -> Vec<DragProperties> {
        let d = self.drag.clone().unwrap_or_default();
        let swarm = self.swarm.clone().unwrap_or_default();
        let mean = d.deputy_properties();
        if d.is_heterogeneous() {
            crate::deploy::drag_properties(
                swarm.deputies,
                &mean,
                &d.spread(),
                d.seed.unwrap_or(swarm.seed),
            )
        } else {
            vec![mean; swarm.deputies]
        }
    }

    /// The multi-burn plan of `[maneuvers]` (none without the table), with the `[guidance]`
    /// table's law options and the model's gravity field `common.field`.
    pub fn maneuver_plan(&self, common: &Common) -> Option<crate::guidance::ManeuverPlan> {
        use crate::guidance::{BurnSchedule, ManeuverPlan};
        let m = self.maneuvers.as_ref()?;
        let schedule = match m.schedule {
            ScheduleName::ArgumentOfLatitude => {
                let mut theta_rad: Vec<f64> =
                    m.theta_deg().iter().map(|d| d.to_radians()).collect();
                theta_rad.sort_by(f64::total_cmp);
                theta_rad.dedup();
                BurnSchedule::ArgumentOfLatitude {
                    theta_rad,
                    every: m.every_orbits(),
                }
            }
            ScheduleName::Interval => BurnSchedule::Interval {
                interval_s: m.interval_orbits.unwrap_or(1.0) * common.period_s,
            },
        };
        Some(ManeuverPlan {
            law: m.law,
            options: self.guidance.clone().unwrap_or_default().options(),
            field: common.field,
            schedule,
        })
    }

    /// `1/2 C_d A/m` [m^2/kg] of every deputy of a deployed swarm ([`Scenario::swarm_deputy_drag`]).
    pub fn swarm_deputy_half_b(&self) -> Vec<f64> {
        self.swarm_deputy_drag()
            .iter()
            .map(DragProperties::half_cd_area_over_mass_m2_kg)
            .collect()
    }

    /// Builds the propagation problem of `swarm-cli propagate`: the `[[deputy]]` states as
    /// given.
    ///
    /// # Errors
    /// No deputy, a `[swarm]` table (which is for `run`), or a value out of range.
    pub fn prepare(&self) -> Result<PreparedPropagation, ScenarioError> {
        if self.swarm.is_some()
            || self.guidance.is_some()
            || self.metrics.is_some()
            || self.maneuvers.is_some()
        {
            let key = if self.swarm.is_some() {
                "swarm"
            } else if self.guidance.is_some() {
                "guidance"
            } else if self.metrics.is_some() {
                "metrics"
            } else {
                "maneuvers"
            };
            return Err(ScenarioError::new(
                key,
                format!("[{key}] belongs to `swarm-cli run`; `propagate` takes [[deputy]] tables"),
            ));
        }
        if self.deputies.is_empty() {
            return Err(ScenarioError::new(
                "deputy",
                "the scenario has no deputy; add at least one [[deputy]] table",
            ));
        }
        let c = self.prepare_common(self.deputies.len(), self.chief_half_b())?;
        let deputies0 = self
            .deputies
            .iter()
            .map(|d| {
                let (p, v) = (d.position_m, d.velocity_m_s);
                [p[0], p[1], p[2], v[0], v[1], v[2]]
            })
            .collect();
        let deputy_half_cd_a_over_m_m2_kg = (0..self.deputies.len())
            .map(|j| self.deputy_drag(j).half_cd_area_over_mass_m2_kg())
            .collect();
        Ok(PreparedPropagation {
            problem: SwarmProblem {
                chief0: c.chief0,
                chief_dynamics: c.chief_dynamics,
                deputy_dynamics: c.deputy_dynamics,
                deputies0,
                deputy_half_cd_a_over_m_m2_kg,
            },
            settings: c.settings,
            times: c.times,
            period_s: c.period_s,
            formulation: c.formulation,
        })
    }
}

/// What `propagate` and `run` share: chief, dynamics, settings and sample times.
#[derive(Clone, Debug, PartialEq)]
pub struct Common {
    /// Chief hybrid elements at t = 0.
    pub chief0: [f64; 6],
    /// Chief dynamics.
    pub chief_dynamics: ChiefDynamics,
    /// Deputy dynamics.
    pub deputy_dynamics: DeputyDynamics,
    /// The gravity field of the model (used by the guidance laws).
    pub field: GravityField,
    /// Integration settings.
    pub settings: PropagationSettings,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// Period of the initial osculating chief orbit [s].
    pub period_s: f64,
    /// Formulation.
    pub formulation: Formulation,
}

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

#[cfg(test)]
mod tests;
