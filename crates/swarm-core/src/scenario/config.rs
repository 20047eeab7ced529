//! The scenario schema: one struct per TOML table, with defaults and range checks.

use super::error::ScenarioError;
use crate::atmosphere::Atmosphere;
use crate::constants::R_EARTH_M;
use crate::dynamics::DragVelocity;
use crate::integrate::{adams, DenseOutput, Method};
use serde::{Deserialize, Serialize};

/// Chief altitude used when neither `altitude_km` nor `semi_major_axis_km` is given (the paper's
/// nominal chief) [km].
pub const DEFAULT_ALTITUDE_KM: f64 = 500.0;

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

/// Burn schedule names.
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

/// Deployment spacing names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpacingName {
    /// Independent N(0, sigma) draws.
    #[default]
    Random,
    /// Redraw deputies that violate Eq. 42.
    Eq42,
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
    pub spacing: SpacingName,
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
            spacing: SpacingName::default(),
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

/// Collision check names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionCheckName {
    /// At the output samples (the paper's definition).
    #[default]
    Sampled,
    /// Also between samples, on the interpolated motion.
    Continuous,
}

/// Drift convention names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriftName {
    /// max |y| (reproduces the paper).
    #[default]
    AbsY,
    /// max y.
    SignedY,
}

/// Delta-V convention names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeltaVName {
    /// |dx'| + |dy'| + |dz'| (reproduces the paper).
    #[default]
    SumAbs,
    /// Euclidean norm.
    Euclidean,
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
    pub collision_check: CollisionCheckName,
    /// `abs_y` (default) or `signed_y`.
    #[serde(default)]
    pub drift: DriftName,
    /// `sum_abs` (default) or `euclidean`: the delta-V reported as `mean_delta_v_m_s`.
    #[serde(default)]
    pub delta_v: DeltaVName,
}

fn default_collision_distance() -> f64 {
    1.0
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig {
            collision_distance_m: default_collision_distance(),
            collision_check: CollisionCheckName::default(),
            drift: DriftName::default(),
            delta_v: DeltaVName::default(),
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

/// `[chief]`: osculating classical elements at t = 0. Defaults: the paper's nominal chief
/// (500 km, e = 0, i = 45 deg, theta0 = 45 deg).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChiefConfig {
    /// Altitude of the semi-major axis above R_e, `a - R_e` [km].
    pub altitude_km: Option<f64>,
    /// Semi-major axis [km] (instead of `altitude_km`).
    pub semi_major_axis_km: Option<f64>,
    /// Eccentricity [-].
    #[serde(default)]
    pub eccentricity: f64,
    /// Inclination [deg].
    #[serde(default = "default_inclination")]
    pub inclination_deg: f64,
    /// Right ascension of the ascending node [deg].
    #[serde(default)]
    pub raan_deg: f64,
    /// Argument of perigee [deg].
    #[serde(default)]
    pub arg_perigee_deg: f64,
    /// True anomaly [deg].
    #[serde(default = "default_true_anomaly")]
    pub true_anomaly_deg: f64,
}

fn default_inclination() -> f64 {
    45.0
}
fn default_true_anomaly() -> f64 {
    45.0
}

impl Default for ChiefConfig {
    fn default() -> Self {
        ChiefConfig {
            altitude_km: Some(DEFAULT_ALTITUDE_KM),
            semi_major_axis_km: None,
            eccentricity: 0.0,
            inclination_deg: default_inclination(),
            raan_deg: 0.0,
            arg_perigee_deg: 0.0,
            true_anomaly_deg: default_true_anomaly(),
        }
    }
}

/// A number as a reader would write it: plain for ordinary magnitudes, scientific otherwise.
pub(crate) fn show(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn finite(key: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ScenarioError::new(
            key,
            format!("= {v} is not a finite number"),
        ))
    }
}

/// Checks that `v` is finite and `ok` holds; the error names `key` and the `allowed` range.
pub(crate) fn in_range(key: &str, v: f64, ok: bool, allowed: &str) -> Result<(), ScenarioError> {
    finite(key, v)?;
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::new(
            key,
            format!("= {} is out of range (allowed: {allowed})", show(v)),
        ))
    }
}

impl ChiefConfig {
    /// The classical elements of this table (SI units). `ChiefConfig::default().elements()` is
    /// the paper's nominal chief.
    pub fn elements(&self) -> crate::frames::ClassicalElements {
        let a_m = match (self.altitude_km, self.semi_major_axis_km) {
            (_, Some(a)) => a * 1e3,
            (Some(h), None) => R_EARTH_M + h * 1e3,
            (None, None) => R_EARTH_M + DEFAULT_ALTITUDE_KM * 1e3,
        };
        crate::frames::ClassicalElements {
            a_m,
            e: self.eccentricity,
            inc_rad: self.inclination_deg.to_radians(),
            raan_rad: self.raan_deg.to_radians(),
            argp_rad: self.arg_perigee_deg.to_radians(),
            nu_rad: self.true_anomaly_deg.to_radians(),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        let a_km = match (self.altitude_km, self.semi_major_axis_km) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::new(
                    "chief.altitude_km",
                    "give either chief.altitude_km or chief.semi_major_axis_km, not both",
                ))
            }
            (Some(h), None) => {
                in_range("chief.altitude_km", h, h > 0.0, "> 0")?;
                R_EARTH_M * 1e-3 + h
            }
            (None, Some(a)) => {
                in_range(
                    "chief.semi_major_axis_km",
                    a,
                    a * 1e3 > R_EARTH_M,
                    "> R_e = 6378.137",
                )?;
                a
            }
            (None, None) => R_EARTH_M * 1e-3 + DEFAULT_ALTITUDE_KM,
        };
        let e = self.eccentricity;
        in_range(
            "chief.eccentricity",
            e,
            (0.0..1.0).contains(&e),
            "0 <= e < 1",
        )?;
        let i = self.inclination_deg;
        in_range(
            "chief.inclination_deg",
            i,
            (0.0..=180.0).contains(&i),
            "0 to 180",
        )?;
        finite("chief.raan_deg", self.raan_deg)?;
        finite("chief.arg_perigee_deg", self.arg_perigee_deg)?;
        finite("chief.true_anomaly_deg", self.true_anomaly_deg)?;
        let perigee_alt_km = a_km * (1.0 - e) - R_EARTH_M * 1e-3;
        if perigee_alt_km <= 0.0 {
            return Err(ScenarioError::new(
                "chief.eccentricity",
                format!(
                    "puts the perigee below the surface (perigee altitude {perigee_alt_km:.1} km); \
                     lower the eccentricity or raise the orbit"
                ),
            ));
        }
        Ok(())
    }
}

/// Names of the dynamics models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelName {
    /// HCW equations (linear, circular reference orbit, no J2).
    Hcw,
    /// Nonlinear relative motion about a Keplerian chief.
    Kepler,
    /// Nonlinear relative motion with J2 (Xu & Wang; Morgan Eqs. 62-63 without drag).
    #[default]
    J2,
    /// Nonlinear relative motion with J2 and drag (Morgan Eqs. 62-64).
    J2Drag,
}

impl ModelName {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ModelName::Hcw => "hcw",
            ModelName::Kepler => "kepler",
            ModelName::J2 => "j2",
            ModelName::J2Drag => "j2_drag",
        }
    }
}

/// How deputies are propagated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Relative dynamics in the chief's LVLH frame (the default).
    #[default]
    Relative,
    /// Every spacecraft in ECI (the truth model), samples converted to LVLH.
    Inertial,
}

/// `[dynamics]`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// The model (default `j2`).
    #[serde(default)]
    pub model: ModelName,
    /// The formulation (default `relative`).
    #[serde(default)]
    pub formulation: Formulation,
}

/// `[integrator]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorConfig {
    /// Method (default `dop853`).
    #[serde(default = "default_method")]
    pub method: Method,
    /// Relative tolerance (default 1e-12).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance in state units, m and m/s (default 1e-9).
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Chief tolerance, relative to its initial r, v, h and in rad for its angles
    /// (default: `min(rtol, 1e-13)`).
    pub chief_tol: Option<f64>,
    /// Fixed step of `rk4` [s] (default: period / 200).
    pub step_s: Option<f64>,
    /// Largest step [s] (default: period / 4).
    pub h_max_s: Option<f64>,
    /// Deputies integrated together in one block (default 64: the chief's frame, computed once
    /// per block stage, is shared by more deputies; docs/BENCHMARKS.md section 4). Results do not depend on the
    /// thread count; they depend on the block size only at the tolerance level.
    #[serde(default = "default_block_size")]
    pub block_size: usize,
    /// Dense output of the deputies between steps, where the samples come from (default
    /// `second_order_hermite`; `method` for the method's own, DOP853's 7th-order polynomial).
    #[serde(default = "default_dense_output")]
    pub dense_output: DenseOutput,
    /// How the deputies step (default `method`: `method` with error control and dense output;
    /// `adams_pece`: fixed-step Adams-Bashforth-Moulton on the sample grid, docs/MODELS.md).
    #[serde(default)]
    pub deputy_stepper: DeputyStepperName,
    /// Order of `adams_pece` (default 10; allowed 5 to 11).
    #[serde(default = "default_adams_order")]
    pub adams_order: usize,
    /// Steps of `adams_pece` per sample interval (default: the fewest that keep the step within
    /// 3/4 of the method's stability limit at the chief's perigee rate).
    pub adams_steps_per_sample: Option<usize>,
}

/// `integrator.deputy_stepper`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeputyStepperName {
    /// `integrator.method` with error control.
    #[default]
    Method,
    /// Fixed-step Adams-Bashforth-Moulton PECE.
    AdamsPece,
}

fn default_adams_order() -> usize {
    10
}

fn default_method() -> Method {
    Method::Dop853
}
fn default_rtol() -> f64 {
    1e-12
}
fn default_atol() -> f64 {
    1e-9
}
fn default_block_size() -> usize {
    64
}
fn default_dense_output() -> DenseOutput {
    DenseOutput::SecondOrderHermite
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        IntegratorConfig {
            method: default_method(),
            rtol: default_rtol(),
            atol: default_atol(),
            chief_tol: None,
            step_s: None,
            h_max_s: None,
            block_size: default_block_size(),
            dense_output: default_dense_output(),
            deputy_stepper: DeputyStepperName::default(),
            adams_order: default_adams_order(),
            adams_steps_per_sample: None,
        }
    }
}

impl IntegratorConfig {
    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        let tol_range = "1e-15 to 1e-2";
        let tol_ok = |v: f64| (1e-15..=1e-2).contains(&v);
        in_range("integrator.rtol", self.rtol, tol_ok(self.rtol), tol_range)?;
        in_range(
            "integrator.atol",
            self.atol,
            self.atol > 0.0 && self.atol <= 1.0,
            "> 0 and <= 1",
        )?;
        if let Some(t) = self.chief_tol {
            in_range("integrator.chief_tol", t, tol_ok(t), tol_range)?;
        }
        if let Some(s) = self.step_s {
            in_range("integrator.step_s", s, s > 0.0, "> 0")?;
        }
        if let Some(h) = self.h_max_s {
            in_range("integrator.h_max_s", h, h > 0.0, "> 0")?;
        }
        if self.block_size == 0 || self.block_size > 4096 {
            return Err(ScenarioError::new(
                "integrator.block_size",
                format!("= {} is out of range (allowed: 1 to 4096)", self.block_size),
            ));
        }
        let (lo, hi) = (adams::MIN_ORDER, adams::MAX_ORDER);
        if !(lo..=hi).contains(&self.adams_order) {
            return Err(ScenarioError::new(
                "integrator.adams_order",
                format!(
                    "= {} is out of range (allowed: {lo} to {hi})",
                    self.adams_order
                ),
            ));
        }
        if let Some(m) = self.adams_steps_per_sample {
            if m == 0 || m > 1000 {
                return Err(ScenarioError::new(
                    "integrator.adams_steps_per_sample",
                    format!("= {m} is out of range (allowed: 1 to 1000)"),
                ));
            }
        }
        Ok(())
    }
}

/// `[output]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Length of the run in periods of the initial osculating chief orbit (default 10).
    #[serde(default = "default_orbits")]
    pub orbits: f64,
    /// Output samples per orbit (default 60).
    #[serde(default = "default_samples_per_orbit")]
    pub samples_per_orbit: u32,
}

fn default_orbits() -> f64 {
    10.0
}
fn default_samples_per_orbit() -> u32 {
    60
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            orbits: default_orbits(),
            samples_per_orbit: default_samples_per_orbit(),
        }
    }
}

impl OutputConfig {
    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        let o = self.orbits;
        in_range("output.orbits", o, o > 0.0 && o <= 1e6, "> 0 and <= 1e6")?;
        let s = self.samples_per_orbit;
        if !(1..=100_000).contains(&s) {
            return Err(ScenarioError::new(
                "output.samples_per_orbit",
                format!("= {s} is out of range (allowed: 1 to 100000)"),
            ));
        }
        if o * f64::from(s) > 1e8 {
            return Err(ScenarioError::new(
                "output.samples_per_orbit",
                "orbits x samples_per_orbit exceeds 1e8 samples",
            ));
        }
        Ok(())
    }
}

/// Drag properties of one spacecraft, as a TOML table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacecraftDrag {
    /// Drag coefficient [-].
    pub cd: f64,
    /// Cross-sectional area [m^2].
    pub area_m2: f64,
    /// Mass [kg].
    pub mass_kg: f64,
}

/// `[drag]`: defaults for every deputy, the chief's own properties, and the atmosphere.
/// Defaults: the paper's femtosat (A = 0.01 m^2, m = 0.1 kg) with C_d = 2.2 (assumed; the
/// paper does not state it), the smoothed Vallado atmosphere, the exact deputy velocity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragConfig {
    /// Deputies' drag coefficient [-].
    #[serde(default = "default_cd")]
    pub cd: f64,
    /// Deputies' cross-sectional area [m^2].
    #[serde(default = "default_area")]
    pub area_m2: f64,
    /// Deputies' mass [kg].
    #[serde(default = "default_mass")]
    pub mass_kg: f64,
    /// The chief's properties (default: the deputies' mean `1/2 C_d A/m`).
    pub chief: Option<SpacecraftDrag>,
    /// Density model: `exponential_smooth` (default) or `exponential`.
    #[serde(default)]
    pub atmosphere: Atmosphere,
    /// Deputy velocity relative to the atmosphere: `exact` (default) or `paper_eq70`.
    #[serde(default)]
    pub deputy_velocity: DragVelocity,
    /// Standard deviation of the deputies' C_d [-] (a heterogeneous swarm; default: none).
    pub cd_sigma: Option<f64>,
    /// Standard deviation of the deputies' area [m^2].
    pub area_sigma_m2: Option<f64>,
    /// Standard deviation of the deputies' mass [kg].
    pub mass_sigma_kg: Option<f64>,
    /// Seed of the drag draws (default: `swarm.seed`; its own generator stream, so the
    /// positions of a seed do not change).
    pub seed: Option<u64>,
}

fn default_cd() -> f64 {
    crate::dynamics::DragProperties::MORGAN_FEMTOSAT.cd
}
fn default_area() -> f64 {
    crate::dynamics::DragProperties::MORGAN_FEMTOSAT.area_m2
}
fn default_mass() -> f64 {
    crate::dynamics::DragProperties::MORGAN_FEMTOSAT.mass_kg
}

impl Default for DragConfig {
    fn default() -> Self {
        DragConfig {
            cd: default_cd(),
            area_m2: default_area(),
            mass_kg: default_mass(),
            chief: None,
            atmosphere: Atmosphere::default(),
            deputy_velocity: DragVelocity::default(),
            cd_sigma: None,
            area_sigma_m2: None,
            mass_sigma_kg: None,
            seed: None,
        }
    }
}

fn check_drag(prefix: &str, cd: f64, area: f64, mass: f64) -> Result<(), ScenarioError> {
    in_range(
        &format!("{prefix}cd"),
        cd,
        cd > 0.0 && cd <= 10.0,
        "> 0 and <= 10",
    )?;
    in_range(&format!("{prefix}area_m2"), area, area > 0.0, "> 0")?;
    in_range(&format!("{prefix}mass_kg"), mass, mass > 0.0, "> 0")
}

impl DragConfig {
    /// True if any spread key is given: the deputies' properties are drawn.
    pub fn is_heterogeneous(&self) -> bool {
        self.cd_sigma.is_some() || self.area_sigma_m2.is_some() || self.mass_sigma_kg.is_some()
    }

    /// The deputies' mean properties (the table's `cd`, `area_m2`, `mass_kg`).
    pub fn deputy_properties(&self) -> crate::dynamics::DragProperties {
        crate::dynamics::DragProperties {
            cd: self.cd,
            area_m2: self.area_m2,
            mass_kg: self.mass_kg,
        }
    }

    /// The spread of the draws (zero where not given).
    pub fn spread(&self) -> crate::deploy::DragSpread {
        crate::deploy::DragSpread {
            cd: self.cd_sigma.unwrap_or(0.0),
            area_m2: self.area_sigma_m2.unwrap_or(0.0),
            mass_kg: self.mass_sigma_kg.unwrap_or(0.0),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        check_drag("drag.", self.cd, self.area_m2, self.mass_kg)?;
        // At most half the mean: the truncation at zero stays 2 sigma away (redraws < 2.3 %),
        // so the draws keep the stated mean and spread.
        for (key, sigma, mean) in [
            ("drag.cd_sigma", self.cd_sigma, self.cd),
            ("drag.area_sigma_m2", self.area_sigma_m2, self.area_m2),
            ("drag.mass_sigma_kg", self.mass_sigma_kg, self.mass_kg),
        ] {
            if let Some(s) = sigma {
                in_range(
                    key,
                    s,
                    s >= 0.0 && s <= 0.5 * mean,
                    &format!(">= 0 and <= half the mean, {}", show(0.5 * mean)),
                )?;
            }
        }
        if let Some(c) = &self.chief {
            check_drag("drag.chief.", c.cd, c.area_m2, c.mass_kg)?;
        }
        Ok(())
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
