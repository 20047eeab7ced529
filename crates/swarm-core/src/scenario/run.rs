//! The `run` and `propagate` scenario: the shared tables ([`super::tables`]) plus `[swarm]`,
//! `[guidance]`, `[metrics]` and `[maneuvers]` (a deployed swarm, `swarm-cli run`) or
//! `[[deputy]]` tables (given states, `swarm-cli propagate`).

use super::check::{finite, in_range};
use super::error::ScenarioError;
use super::tables::DeputyStepperName;
use super::tables::{
    check_drag, validate_shared, ChiefConfig, DragConfig, DynamicsConfig, IntegratorConfig,
    OutputConfig,
};
use crate::deploy::Spacing;
use crate::metrics::{CollisionCheck, DeltaVConvention, DriftConvention};
use crate::propagation::Formulation;
use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// `[chief]`: the chief's osculating classical elements at t = 0.
    #[serde(default)]
    pub chief: ChiefConfig,
    /// `[dynamics]`.
    #[serde(default)]
    pub dynamics: DynamicsConfig,
    /// `[integrator]`.
    #[serde(default)]
    pub integrator: IntegratorConfig,
    /// `[output]`.
    #[serde(default)]
    pub output: OutputConfig,
    /// `[drag]`: drag properties and atmosphere (used by `model = "j2_drag"`).
    #[serde(default)]
    pub drag: Option<DragConfig>,
    /// `[[deputy]]`: the deputies' initial LVLH states (`propagate`).
    #[serde(default, rename = "deputy")]
    pub deputies: Vec<DeputyConfig>,
    /// `[swarm]`: a deployed swarm (`run`).
    #[serde(default)]
    pub swarm: Option<SwarmConfig>,
    /// `[guidance]`: the initial burn (`run`).
    #[serde(default)]
    pub guidance: Option<GuidanceConfig>,
    /// `[metrics]`: collision distance and conventions (`run`).
    #[serde(default)]
    pub metrics: Option<MetricsConfig>,
    /// `[maneuvers]`: re-burns after the initial one (`run`; multi-burn guidance).
    #[serde(default)]
    pub maneuvers: Option<ManeuversConfig>,
}

/// `maneuvers.schedule`, a name: each schedule's settings are sibling keys (`theta_deg`,
/// `every_orbits`; `interval_orbits`); [`crate::guidance::BurnSchedule`] is what the plan makes
/// of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScheduleName {
    /// At the chief's crossings of given arguments of latitude (the paper: theta = k pi).
    #[default]
    ArgumentOfLatitude,
    /// At a fixed interval of time.
    Interval,
}

/// Largest |tan(theta)| at which `[maneuvers]` re-burns a law with Eq. 22's tan term without a
/// `guidance.tan_theta0_limit` (theta more than 5.7 deg from +-90 deg).
pub const MAX_REBURN_TAN_THETA: f64 = 10.0;

/// `[maneuvers]`: the multi-burn guidance of Morgan et al., Section V.B: after the initial burn
/// of `[guidance]` at t = 0, `law` is re-applied to every deputy at each burn of the schedule.
/// Default: Eq. 41 once per orbit where the chief crosses the equator northwards (theta = 0),
/// as in the paper's Fig. 11. The law's options (`tan_theta0_limit`, Keplerian frame) are the
/// `[guidance]` table's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManeuversConfig {
    /// The law of the re-burns (default `j2_energy_matching`, Eq. 41).
    #[serde(default = "default_law")]
    pub law: crate::guidance::GuidanceLaw,
    /// `argument_of_latitude` (default) or `interval`.
    #[serde(default)]
    pub schedule: ScheduleName,
    /// Arguments of latitude of the burns [deg], each in [0, 360) (`argument_of_latitude`;
    /// default `[0.0]`; `[0.0, 180.0]` burns at both equator crossings).
    pub theta_deg: Option<Vec<f64>>,
    /// Burn on every m-th crossing of each argument of latitude (`argument_of_latitude`;
    /// default 1: every orbit).
    pub every_orbits: Option<i64>,
    /// Time between burns in periods of the initial chief orbit (`interval`).
    pub interval_orbits: Option<f64>,
}

impl ManeuversConfig {
    /// The arguments of latitude of the schedule [deg] (with the default filled in).
    pub fn theta_deg(&self) -> Vec<f64> {
        self.theta_deg.clone().unwrap_or_else(|| vec![0.0])
    }

    /// The every-m-th-crossing factor (with the default filled in).
    pub fn every_orbits(&self) -> u32 {
        self.every_orbits
            .and_then(|m| u32::try_from(m).ok())
            .unwrap_or(1)
    }

    /// Refuses re-burns where the law's `-n z tan(theta)` term (Eq. 22, used by Eqs. 34 and 41)
    /// diverges, unless `guidance.tan_theta0_limit` caps it: arguments of latitude with
    /// `|tan theta| > MAX_REBURN_TAN_THETA`, and interval schedules, whose burns fall at any
    /// theta. At theta = 90 deg a deputy's z is nearly, but not exactly, zero, and
    /// `z / cos(theta)` sends it off at km/s (a run burning there fails after a few hundred
    /// orbits with a step-size underflow).
    pub(crate) fn validate_tan_theta(&self, tan_limit: Option<f64>) -> Result<(), ScenarioError> {
        if !self.law.uses_tan_theta() || tan_limit.is_some() {
            return Ok(());
        }
        match self.schedule {
            ScheduleName::ArgumentOfLatitude => {
                for (k, t) in self.theta_deg().iter().enumerate() {
                    if t.to_radians().tan().abs() > MAX_REBURN_TAN_THETA {
                        return Err(ScenarioError::new(
                            &format!("maneuvers.theta_deg[{k}]"),
                            format!(
                                "= {t} is where {}'s -n z tan(theta) term diverges (allowed: \
                                 |tan theta| <= {MAX_REBURN_TAN_THETA}, i.e. more than 5.7 deg \
                                 from 90 and 270, or set guidance.tan_theta0_limit)",
                                self.law
                            ),
                        ));
                    }
                }
                Ok(())
            }
            ScheduleName::Interval => Err(ScenarioError::new(
                "maneuvers.schedule",
                format!(
                    "= \"interval\" burns at any argument of latitude, where {}'s -n z \
                     tan(theta) term can diverge: set guidance.tan_theta0_limit (the paper \
                     recommends 1) or use schedule = \"argument_of_latitude\"",
                    self.law
                ),
            )),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        if self.law == crate::guidance::GuidanceLaw::None {
            return Err(ScenarioError::new(
                "maneuvers.law",
                "= \"none\" makes no burn (allowed: any other guidance law; remove [maneuvers] \
                 for a single initial burn)",
            ));
        }
        let (own, other): (&[&str], &[&str]) = match self.schedule {
            ScheduleName::ArgumentOfLatitude => {
                (&["theta_deg", "every_orbits"], &["interval_orbits"])
            }
            ScheduleName::Interval => (&["interval_orbits"], &["theta_deg", "every_orbits"]),
        };
        let given = |k: &str| match k {
            "theta_deg" => self.theta_deg.is_some(),
            "every_orbits" => self.every_orbits.is_some(),
            _ => self.interval_orbits.is_some(),
        };
        let schedule = match self.schedule {
            ScheduleName::ArgumentOfLatitude => "argument_of_latitude",
            ScheduleName::Interval => "interval",
        };
        if let Some(k) = other.iter().find(|k| given(k)) {
            return Err(ScenarioError::new(
                &format!("maneuvers.{k}"),
                format!(
                    "does not apply to maneuvers.schedule = \"{schedule}\" (its keys: {})",
                    own.join(", ")
                ),
            ));
        }
        match self.schedule {
            ScheduleName::ArgumentOfLatitude => {
                let th = self.theta_deg();
                if th.is_empty() || th.len() > 360 {
                    return Err(ScenarioError::new(
                        "maneuvers.theta_deg",
                        "needs 1 to 360 arguments of latitude",
                    ));
                }
                for (k, t) in th.iter().enumerate() {
                    in_range(
                        &format!("maneuvers.theta_deg[{k}]"),
                        *t,
                        (0.0..360.0).contains(t),
                        "0 <= theta < 360",
                    )?;
                }
                if let Some(m) = self.every_orbits {
                    if !(1..=1_000_000).contains(&m) {
                        return Err(ScenarioError::new(
                            "maneuvers.every_orbits",
                            format!("= {m} is out of range (allowed: 1 to 1000000)"),
                        ));
                    }
                }
            }
            ScheduleName::Interval => {
                let Some(p) = self.interval_orbits else {
                    return Err(ScenarioError::new(
                        "maneuvers.interval_orbits",
                        "is required with maneuvers.schedule = \"interval\" (time between burns in orbits, > 0)",
                    ));
                };
                in_range(
                    "maneuvers.interval_orbits",
                    p,
                    (1e-3..=1e6).contains(&p),
                    ">= 0.001 and <= 1e6",
                )?;
            }
        }
        Ok(())
    }
}

/// `[swarm]`: `deputies` positions drawn N(0, `sigma_m`) per LVLH axis with `seed`, zero
/// relative velocity before the burn (Morgan et al., Section II).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmConfig {
    /// Number of deputies (default 500).
    #[serde(default = "default_deputies")]
    pub deputies: usize,
    /// Standard deviation of the deployment per axis [m] (default 500).
    #[serde(default = "default_sigma")]
    pub sigma_m: f64,
    /// Seed of the generator (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `random` (default) or `eq42`.
    #[serde(default)]
    pub spacing: Spacing,
}

fn default_deputies() -> usize {
    500
}
fn default_sigma() -> f64 {
    500.0
}
fn default_seed() -> u64 {
    1
}

impl Default for SwarmConfig {
    fn default() -> Self {
        SwarmConfig {
            deputies: default_deputies(),
            sigma_m: default_sigma(),
            seed: default_seed(),
            spacing: Spacing::default(),
        }
    }
}

impl SwarmConfig {
    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        if self.deputies == 0 || self.deputies > 10_000_000 {
            return Err(ScenarioError::new(
                "swarm.deputies",
                format!(
                    "= {} is out of range (allowed: 1 to 10000000)",
                    self.deputies
                ),
            ));
        }
        let s = self.sigma_m;
        in_range("swarm.sigma_m", s, s > 0.0 && s <= 1e5, "> 0 and <= 1e5")
    }
}

/// `[guidance]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceConfig {
    /// The law (default `j2_energy_matching`); `eqN` aliases accepted.
    #[serde(default = "default_law")]
    pub law: crate::guidance::GuidanceLaw,
    /// Frame rotation of the Keplerian energy laws (Eqs. 13, 17): `paper` (default, omega_x_rad_s = 0
    /// as printed) or `actual`.
    #[serde(default)]
    pub keplerian_energy_frame: crate::guidance::KeplerianEnergyFrame,
    /// Cap on |tan(theta0)| in Eqs. 22, 34, 41 (the paper recommends 1 off the equator);
    /// absent: no cap.
    pub tan_theta0_limit: Option<f64>,
}

impl GuidanceConfig {
    /// The options of the guidance functions.
    pub fn options(&self) -> crate::guidance::GuidanceOptions {
        crate::guidance::GuidanceOptions {
            keplerian_energy_frame: self.keplerian_energy_frame,
            tan_theta0_limit: self.tan_theta0_limit.unwrap_or(f64::INFINITY),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        if let Some(t) = self.tan_theta0_limit {
            in_range("guidance.tan_theta0_limit", t, t > 0.0, "> 0")?;
        }
        Ok(())
    }
}

fn default_law() -> crate::guidance::GuidanceLaw {
    crate::guidance::GuidanceLaw::J2EnergyMatching
}

impl Default for GuidanceConfig {
    fn default() -> Self {
        GuidanceConfig {
            law: default_law(),
            keplerian_energy_frame: Default::default(),
            tan_theta0_limit: None,
        }
    }
}

/// `[metrics]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// The paper's X [m] (default 1).
    #[serde(default = "default_collision_distance")]
    pub collision_distance_m: f64,
    /// `sampled` (default) or `continuous`.
    #[serde(default)]
    pub collision_check: CollisionCheck,
    /// `abs_y` (default) or `signed_y`.
    #[serde(default)]
    pub drift: DriftConvention,
    /// `sum_abs` (default) or `euclidean`: the delta-V reported as `mean_delta_v_m_s`.
    #[serde(default)]
    pub delta_v: DeltaVConvention,
}

fn default_collision_distance() -> f64 {
    1.0
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig {
            collision_distance_m: default_collision_distance(),
            collision_check: CollisionCheck::default(),
            drift: DriftConvention::default(),
            delta_v: DeltaVConvention::default(),
        }
    }
}

impl MetricsConfig {
    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        let x = self.collision_distance_m;
        in_range(
            "metrics.collision_distance_m",
            x,
            x > 0.0 && x <= 1e4,
            "> 0 and <= 1e4",
        )
    }
}

/// `[[deputy]]`: one deputy's LVLH state at t = 0 and optional drag properties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeputyConfig {
    /// Position `[x, y, z]` in LVLH (radial, along-track, cross-track) [m].
    pub position_m: [f64; 3],
    /// Velocity relative to the LVLH frame [m/s] (default zero).
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// Drag coefficient (default: `drag.cd`).
    pub cd: Option<f64>,
    /// Area [m^2] (default: `drag.area_m2`).
    pub area_m2: Option<f64>,
    /// Mass [kg] (default: `drag.mass_kg`).
    pub mass_kg: Option<f64>,
}

impl DeputyConfig {
    pub(crate) fn validate(&self, j: usize) -> Result<(), ScenarioError> {
        for (k, v) in self.position_m.iter().enumerate() {
            finite(&format!("deputy[{j}].position_m[{k}]"), *v)?;
        }
        for (k, v) in self.velocity_m_s.iter().enumerate() {
            finite(&format!("deputy[{j}].velocity_m_s[{k}]"), *v)?;
        }
        let p = self.position_m;
        let dist = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        if dist > 1e6 {
            return Err(ScenarioError::new(
                &format!("deputy[{j}].position_m"),
                format!("is {dist:.0} m from the chief (allowed: <= 1000 km for relative motion)"),
            ));
        }
        let prefix = format!("deputy[{j}].");
        let d = DragConfig::default();
        check_drag(
            &prefix,
            self.cd.unwrap_or(d.cd),
            self.area_m2.unwrap_or(d.area_m2),
            self.mass_kg.unwrap_or(d.mass_kg),
        )
    }
}

impl Scenario {
    /// Refuses an initial burn where the law's `-n z tan(theta0)` term (Eq. 22, used by
    /// Eqs. 34 and 41) diverges, by the rule of the re-burns
    /// ([`ManeuversConfig::validate_tan_theta`]): `|tan theta0| <= MAX_REBURN_TAN_THETA`
    /// unless `guidance.tan_theta0_limit` caps the term. (At theta0 = 90 deg the burn was
    /// 15 km/s per deputy.)
    fn validate_initial_tan_theta(&self) -> Result<(), ScenarioError> {
        let g = self.guidance.clone().unwrap_or_default();
        if !g.law.uses_tan_theta() || g.tan_theta0_limit.is_some() {
            return Ok(());
        }
        let theta0_deg = self.chief.arg_perigee_deg + self.chief.true_anomaly_deg;
        if theta0_deg.to_radians().tan().abs() <= MAX_REBURN_TAN_THETA {
            return Ok(());
        }
        Err(ScenarioError::new(
            "chief.true_anomaly_deg",
            format!(
                "puts the chief at argument of latitude theta0 = arg_perigee_deg + \
                 true_anomaly_deg = {} deg, where {}'s -n z tan(theta0) term diverges \
                 (allowed: |tan theta0| <= {MAX_REBURN_TAN_THETA}, i.e. more than 5.7 deg from \
                 90 and 270, or set guidance.tan_theta0_limit)",
                super::check::show(theta0_deg),
                g.law
            ),
        ))
    }

    /// The chief's initial classical elements.
    pub fn chief_elements(&self) -> crate::frames::ClassicalElements {
        self.chief.elements()
    }

    /// Period of the initial osculating chief orbit [s].
    pub fn period_s(&self) -> f64 {
        self.chief.period_s()
    }

    /// Checks every value against its allowed range.
    ///
    /// # Errors
    /// The first offending key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        crate::instrument::count_validation();
        validate_shared(
            &self.chief,
            &self.dynamics,
            &self.integrator,
            &self.output,
            self.drag.as_ref(),
        )?;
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
        if self.swarm.is_some() {
            self.validate_initial_tan_theta()?;
        }
        if self.integrator.deputy_stepper == DeputyStepperName::AdamsPece {
            let why = if self.dynamics.formulation == Formulation::Inertial {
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
            if !self.dynamics.model.has_drag() {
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
            if m.collision_check == CollisionCheck::Continuous && self.output.samples_per_orbit < 20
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
        Ok(())
    }
}
