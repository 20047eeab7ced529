//! The formation scenario file of `swarm-cli formation` (TOML): a chief in mean elements, a PCO
//! formation, an optional controller, and the run length. Like [`crate::scenario`], every table
//! rejects unknown keys and every value is range-checked before anything runs; errors name the
//! key ([`ScenarioError`]).
//!
//! ```toml
//! [chief]                       # mean classical elements at t = 0
//! semi_major_axis_km = 7100.0   # or altitude_km (a - R_e)
//! eccentricity = 0.0            # <= 0.001 (near-circular theory)
//! inclination_deg = 49.11
//! raan_deg = 0.0
//! arg_perigee_deg = 0.0
//! mean_anomaly_deg = 0.0
//! [formation]
//! radius_m = 1000.0
//! phases_deg = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
//! rate_matching = "eq31"        # or "secular"
//! [control]                     # omit for free flight
//! phase_rate = "formation_optimum"  # "zero" | "formation_optimum" (Eq. 69)
//!                                   # | "satellite_optimum" (Eq. 70) | "fixed"
//! # phase_rate_deg_day = 1.84   # with phase_rate = "fixed" only
//! radial_thrust = false
//! feedforward = true
//! filter = "averaged"           # or "osculating"
//! reference_bias = "eq64"       # or "eq31"
//! forcing_phase = "initial"     # or "rotating"
//! position_weight = 1.0         # times the paper's weights
//! rate_weight = 1.0
//! control_weight = 1.0
//! updates_per_orbit = 100
//! bias_refresh_orbits = 1.0
//! [integrator]                  # the shared table: method, rtol and atol apply
//! rtol = 1e-12
//! atol = 1e-6                   # the formation default (ECI truth states)
//! [output]
//! orbits = 1500.0               # in periods 2 pi / n0 of the chief's mean orbit
//! samples_per_orbit = 4         # rows of cost.csv (and states.csv); divides updates_per_orbit
//! history_orbits = 15.0         # controls.csv: every control update up to this time
//! states = false                # also write states.csv
//! ```

use super::filter::{FilterKind, ReferenceBias};
use super::lqr::LqrWeights;
use super::reference::ForcingPhase;
use super::simulation::{ControlSettings, FormationSimulation, PhaseRate};
use crate::constants::R_EARTH_M;
use crate::formation::brouwer::{check_brouwer_domain, J2Model};
use crate::formation::pco::MAX_CHIEF_ECCENTRICITY;
use crate::formation::{OrbitElements, PcoDesign, RateMatching};
use crate::scenario::check::in_range;
use crate::scenario::{
    deserialize_toml, FormationKind, IntegratorConfig, OutputConfig, ScenarioError,
    MAX_APOGEE_RADIUS_KM,
};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A whole formation scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormationScenario {
    /// `[chief]`.
    pub chief: MeanChiefConfig,
    /// `[formation]`.
    pub formation: FormationConfig,
    /// `[control]` (absent: free flight).
    #[serde(default)]
    pub control: Option<ControlConfig>,
    /// `[integrator]`: the shared table; `method`, `rtol` and `atol` apply (default atol 1e-6,
    /// [`FormationKind`]).
    #[serde(default)]
    pub integrator: IntegratorConfig<FormationKind>,
    /// `[output]`: the shared table with `history_orbits` and `states`.
    #[serde(default)]
    pub output: OutputConfig<FormationKind>,
}

/// `[chief]`: the chief's mean classical elements at t = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeanChiefConfig {
    /// Mean semi-major axis [km].
    pub semi_major_axis_km: Option<f64>,
    /// Mean altitude `a - R_e` [km] (instead of `semi_major_axis_km`).
    pub altitude_km: Option<f64>,
    /// Mean eccentricity [-] (default 0).
    #[serde(default)]
    pub eccentricity: f64,
    /// Mean inclination [deg].
    pub inclination_deg: f64,
    /// Mean RAAN [deg] (default 0).
    #[serde(default)]
    pub raan_deg: f64,
    /// Mean argument of perigee [deg] (default 0).
    #[serde(default)]
    pub arg_perigee_deg: f64,
    /// Mean anomaly [deg] (default 0).
    #[serde(default)]
    pub mean_anomaly_deg: f64,
}

/// `[formation]`: the PCO.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormationConfig {
    /// PCO radius rho [m].
    pub radius_m: f64,
    /// Initial phases alpha(0), one deputy each [deg].
    pub phases_deg: Vec<f64>,
    /// Semi-major-axis matching (default `eq31`).
    #[serde(default)]
    pub rate_matching: RateMatching,
}

/// `control.phase_rate`, a name: the fixed rate's value is the sibling key
/// `phase_rate_deg_day`; [`PhaseRate`] is what the scenario makes of the two.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseRateName {
    /// alpha' = 0.
    Zero,
    /// Eq. 69.
    #[default]
    FormationOptimum,
    /// Eq. 70.
    SatelliteOptimum,
    /// `phase_rate_deg_day`.
    Fixed,
}

/// `[control]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// How alpha' is chosen (default `formation_optimum`).
    #[serde(default)]
    pub phase_rate: PhaseRateName,
    /// alpha' [deg/day], with `phase_rate = "fixed"` only.
    pub phase_rate_deg_day: Option<f64>,
    /// Radial thrust (default false: the paper's simulations).
    #[serde(default)]
    pub radial_thrust: bool,
    /// Add the feed-forward (default true).
    #[serde(default = "yes")]
    pub feedforward: bool,
    /// The state fed back (default `averaged`).
    #[serde(default)]
    pub filter: FilterKind,
    /// The reference's radial offset (default `eq64`).
    #[serde(default)]
    pub reference_bias: ReferenceBias,
    /// The alpha of Eqs. 55 and 64 (default `initial`, as printed).
    #[serde(default)]
    pub forcing_phase: ForcingPhase,
    /// Position weight, times the paper's 1 (default 1).
    #[serde(default = "one")]
    pub position_weight: f64,
    /// Rate weight, times the paper's n0^-2 (default 1).
    #[serde(default = "one")]
    pub rate_weight: f64,
    /// Control weight, times the paper's n0^-4 (default 1).
    #[serde(default = "one")]
    pub control_weight: f64,
    /// Control updates per orbit (default 100).
    #[serde(default = "default_updates")]
    pub updates_per_orbit: u32,
    /// Orbits between recomputations of the filter's short-periodic averages (default 1).
    #[serde(default = "one")]
    pub bias_refresh_orbits: f64,
}

fn yes() -> bool {
    true
}
fn one() -> f64 {
    1.0
}
fn default_updates() -> u32 {
    100
}

/// Parses and validates a formation scenario from TOML text.
///
/// # Errors
/// A syntax error, an unknown key, a missing key or a value out of range, naming the key.
pub fn parse_formation_scenario(text: &str) -> Result<FormationScenario, ScenarioError> {
    let s: FormationScenario = deserialize_toml(text)?;
    s.validate()?;
    Ok(s)
}

/// Control updates per orbit without a controller (the free-flight loop's sampling grid).
const FREE_FLIGHT_UPDATES: u32 = 100;

impl FormationScenario {
    /// The chief's mean elements.
    pub fn chief_mean(&self) -> OrbitElements {
        let c = &self.chief;
        let a_km = match (c.semi_major_axis_km, c.altitude_km) {
            (Some(a), _) => a,
            (None, Some(h)) => R_EARTH_M * 1e-3 + h,
            (None, None) => f64::NAN,
        };
        OrbitElements {
            a_m: a_km * 1e3,
            e: c.eccentricity,
            inc_rad: c.inclination_deg.to_radians(),
            raan_rad: c.raan_deg.to_radians(),
            argp_rad: c.arg_perigee_deg.to_radians(),
            mean_anomaly_rad: c.mean_anomaly_deg.to_radians(),
        }
    }

    /// The mean period `2 pi / n0` of the chief [s] (the unit of `orbits`).
    pub fn period_s(&self) -> f64 {
        let a = self.chief_mean().a_m;
        TAU * (a * a * a / J2Model::EARTH.mu_m3_s2).sqrt()
    }

    fn updates_per_orbit(&self) -> u32 {
        self.control
            .as_ref()
            .map_or(FREE_FLIGHT_UPDATES, |c| c.updates_per_orbit)
    }

    /// Checks every value, naming the first offending key.
    ///
    /// # Errors
    /// The offending key and why.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let c = &self.chief;
        match (c.semi_major_axis_km, c.altitude_km) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::new(
                    "chief.altitude_km",
                    "give either chief.altitude_km or chief.semi_major_axis_km, not both",
                ))
            }
            (None, None) => {
                return Err(ScenarioError::new(
                    "chief.semi_major_axis_km",
                    "is missing (or give chief.altitude_km)",
                ))
            }
            // Within the Earth's Hill sphere, as every other command's chief (the fuzzer's
            // semi_major_axis_km = 1e100 gave an infinite period in an accepted simulation).
            (Some(a), None) => in_range(
                "chief.semi_major_axis_km",
                a,
                a * 1e3 > R_EARTH_M + 1e5 && a <= MAX_APOGEE_RADIUS_KM,
                &format!(
                    "> R_e + 100 km and <= {MAX_APOGEE_RADIUS_KM}, within the Earth's Hill sphere"
                ),
            )?,
            (None, Some(h)) => {
                let max_h = MAX_APOGEE_RADIUS_KM - R_EARTH_M * 1e-3;
                in_range(
                    "chief.altitude_km",
                    h,
                    h > 100.0 && h <= max_h,
                    &format!("> 100 and <= {max_h}, within the Earth's Hill sphere"),
                )?
            }
        }
        in_range(
            "chief.eccentricity",
            c.eccentricity,
            (0.0..=MAX_CHIEF_ECCENTRICITY).contains(&c.eccentricity),
            "0 to 0.001, the near-circular theory of Eqs. 26-31",
        )?;
        in_range(
            "chief.inclination_deg",
            c.inclination_deg,
            (0.0..=180.0).contains(&c.inclination_deg),
            "0 to 180",
        )?;
        for (key, v) in [
            ("chief.raan_deg", c.raan_deg),
            ("chief.arg_perigee_deg", c.arg_perigee_deg),
            ("chief.mean_anomaly_deg", c.mean_anomaly_deg),
        ] {
            in_range(key, v, true, "finite")?;
        }
        check_brouwer_domain(&self.chief_mean())
            .map_err(|e| ScenarioError::new("chief.inclination_deg", e.to_string()))?;
        let f = &self.formation;
        let a_m = self.chief_mean().a_m;
        in_range(
            "formation.radius_m",
            f.radius_m,
            f.radius_m > 0.0 && f.radius_m <= 0.01 * a_m,
            "> 0 and <= 1 % of the semi-major axis",
        )?;
        if f.phases_deg.is_empty() || f.phases_deg.len() > 1000 {
            return Err(ScenarioError::new(
                "formation.phases_deg",
                format!(
                    "has {} phases (allowed: 1 to 1000, one per deputy)",
                    f.phases_deg.len()
                ),
            ));
        }
        for (j, p) in f.phases_deg.iter().enumerate() {
            in_range(&format!("formation.phases_deg[{j}]"), *p, true, "finite")?;
        }
        if let Some(k) = &self.control {
            match (k.phase_rate, k.phase_rate_deg_day) {
                (PhaseRateName::Fixed, None) => {
                    return Err(ScenarioError::new(
                        "control.phase_rate_deg_day",
                        "is required with control.phase_rate = \"fixed\"",
                    ))
                }
                (PhaseRateName::Fixed, Some(v)) => in_range(
                    "control.phase_rate_deg_day",
                    v,
                    v.abs() <= 360.0,
                    "-360 to 360",
                )?,
                (_, Some(_)) => {
                    return Err(ScenarioError::new(
                        "control.phase_rate_deg_day",
                        "is only used with control.phase_rate = \"fixed\"",
                    ))
                }
                (_, None) => {}
            }
            for (key, v) in [
                ("control.position_weight", k.position_weight),
                ("control.rate_weight", k.rate_weight),
                ("control.control_weight", k.control_weight),
            ] {
                in_range(key, v, v > 0.0 && v <= 1e12, "> 0 and <= 1e12")?;
            }
            if !(4..=100_000).contains(&k.updates_per_orbit) {
                return Err(ScenarioError::new(
                    "control.updates_per_orbit",
                    format!(
                        "= {} is out of range (allowed: 4 to 100000)",
                        k.updates_per_orbit
                    ),
                ));
            }
            in_range(
                "control.bias_refresh_orbits",
                k.bias_refresh_orbits,
                k.bias_refresh_orbits > 0.0 && k.bias_refresh_orbits <= 1e4,
                "> 0 and <= 1e4",
            )?;
        }
        self.integrator.validate()?;
        if self.integrator.method == crate::integrate::Method::Rk4 {
            return Err(ScenarioError::new(
                "integrator.method",
                "= \"rk4\" needs a fixed step, which `swarm-cli formation` does not take \
                 (allowed here: \"dop853\", \"rk45\")",
            ));
        }
        let o = &self.output;
        o.validate()?;
        let upo = self.updates_per_orbit();
        if o.samples_per_orbit == 0
            || o.samples_per_orbit > upo
            || !upo.is_multiple_of(o.samples_per_orbit)
        {
            return Err(ScenarioError::new(
                "output.samples_per_orbit",
                format!(
                    "= {} must divide the {upo} control updates per orbit",
                    o.samples_per_orbit
                ),
            ));
        }
        Ok(())
    }

    /// The simulation this scenario describes.
    ///
    /// # Errors
    /// As [`FormationScenario::validate`].
    pub fn prepare(&self) -> Result<FormationSimulation, ScenarioError> {
        self.validate()?;
        let period = self.period_s();
        let upo = self.updates_per_orbit();
        let control = self.control.as_ref().map(|k| ControlSettings {
            phase_rate: match k.phase_rate {
                PhaseRateName::Zero => PhaseRate::Zero,
                PhaseRateName::FormationOptimum => PhaseRate::FormationOptimum,
                PhaseRateName::SatelliteOptimum => PhaseRate::SatelliteOptimum,
                PhaseRateName::Fixed => PhaseRate::Fixed(
                    k.phase_rate_deg_day.unwrap_or(0.0).to_radians()
                        / crate::constants::SECONDS_PER_DAY_S,
                ),
            },
            radial_thrust: k.radial_thrust,
            feedforward: k.feedforward,
            filter: k.filter,
            reference_bias: k.reference_bias,
            forcing_phase: k.forcing_phase,
            weights: LqrWeights {
                position: k.position_weight,
                rate: k.rate_weight,
                control: k.control_weight,
            },
            bias_refresh_s: k.bias_refresh_orbits * period,
        });
        Ok(FormationSimulation {
            model: J2Model::EARTH,
            chief_mean: self.chief_mean(),
            designs: self
                .formation
                .phases_deg
                .iter()
                .map(|p| PcoDesign {
                    rho_m: self.formation.radius_m,
                    alpha0_rad: p.to_radians(),
                })
                .collect(),
            rate_matching: self.formation.rate_matching,
            control,
            duration_s: self.output.orbits * period,
            control_step_s: period / f64::from(upo),
            sample_every: (upo / self.output.samples_per_orbit) as usize,
            history_s: self.output.history_orbits.unwrap_or(0.0) * period,
            method: self.integrator.method,
            rtol: self.integrator.rtol,
            atol: self.integrator.atol,
            parallel_min_deputies: super::simulation::DEFAULT_PARALLEL_MIN_DEPUTIES,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[chief]
semi_major_axis_km = 7100.0
inclination_deg = 49.11
[formation]
radius_m = 1000.0
phases_deg = [0.0, 45.0]
[control]
"#;

    #[test]
    fn minimal_scenario_uses_the_papers_defaults() {
        let s = parse_formation_scenario(MINIMAL).unwrap();
        let sim = s.prepare().unwrap();
        let c = sim.control.unwrap();
        assert_eq!(c.phase_rate, PhaseRate::FormationOptimum);
        assert!(!c.radial_thrust && c.feedforward);
        assert_eq!(c.weights, LqrWeights::PAPER);
        assert_eq!(sim.designs.len(), 2);
        assert_eq!(sim.sample_every, 25);
        assert!((sim.duration_s - 15.0 * s.period_s()).abs() < 1e-9);
    }

    fn err(text: &str) -> ScenarioError {
        parse_formation_scenario(text).unwrap_err()
    }

    #[test]
    fn errors_name_the_key() {
        let unknown =
            err(&MINIMAL.replace("radius_m = 1000.0", "radius_m = 1000.0\nradius_km = 1.0"));
        assert_eq!(unknown.key, "formation.radius_km");
        assert!(
            unknown.message.contains("unknown field"),
            "{}",
            unknown.message
        );
        assert_eq!(
            err(&MINIMAL.replace("[control]", "[control]\nfilter = \"kalman\"")).key,
            "control.filter"
        );
        assert_eq!(
            err(&MINIMAL.replace("[0.0, 45.0]", "[0.0, nan]")).key,
            "formation.phases_deg[1]"
        );
        assert_eq!(
            err(&MINIMAL.replace("inclination_deg = 49.11", "inclination_deg = 63.4349488")).key,
            "chief.inclination_deg"
        );
        assert_eq!(
            err(&MINIMAL.replace("[control]", "[control]\nphase_rate = \"fixed\"")).key,
            "control.phase_rate_deg_day"
        );
        assert_eq!(
            err(&MINIMAL.replace("[control]", "[control]\nphase_rate_deg_day = 1.0")).key,
            "control.phase_rate_deg_day"
        );
        assert_eq!(
            err(&format!("{MINIMAL}[output]\nsamples_per_orbit = 3\n")).key,
            "output.samples_per_orbit"
        );
        assert_eq!(
            err(&MINIMAL.replace(
                "inclination_deg = 49.11",
                "inclination_deg = 49.11\neccentricity = 0.01"
            ))
            .key,
            "chief.eccentricity"
        );
        assert_eq!(
            err(&MINIMAL.replace("semi_major_axis_km = 7100.0\n", "")).key,
            "chief.semi_major_axis_km"
        );
    }
}
