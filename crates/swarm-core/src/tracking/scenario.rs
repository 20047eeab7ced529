//! The tracking scenario of `swarm-cli track` (TOML). It reads the `[chief]`, `[dynamics]`,
//! `[drag]` and `[integrator]` tables of every scenario ([`crate::scenario`], same keys, same
//! checks, same errors) and adds its own. Every table rejects unknown keys; every value is
//! checked before anything runs, and errors name the key and the allowed range.
//!
//! ```toml
//! [chief]                       # as in every scenario; default: the paper's nominal chief
//! [dynamics]
//! model = "j2_drag"             # the truth: "j2" or "j2_drag" (relative formulation only)
//! [drag]                        # as in every scenario; default: the paper's femtosat
//! [integrator]                  # as in every scenario (block_size is not used)
//! [reference]
//! positions_m = [[200.0, -400.0, 200.0]]  # LVLH positions of the deputies at t = 0, or:
//! # swarm = { deputies = 20, sigma_m = 500.0, seed = 1 }   # N(0, sigma) per axis
//! harmonics = 8                 # Fourier harmonics of the closed J2 reference
//! fit_samples_per_orbit = 360
//! [controller]                  # impulsive discrete LQR on the HCW model
//! impulses_per_orbit = 10        # 3 to 1000
//! position_weight_m = 1.0       # Q = I / p^2 on positions
//! velocity_weight_m_s = 1e-3    # Q = I / v^2 on velocities
//! delta_v_weight_m_s = 1e-3     # R = I / dv^2
//! deadband_m_s = 0.0            # commanded impulses below this are not fired
//! [errors]                      # used by the cases with errors
//! seed = 1
//! navigation_position_sigma_m = 0.1
//! navigation_velocity_sigma_m_s = 1e-4
//! actuator_magnitude_sigma = 0.02     # relative
//! actuator_direction_sigma_deg = 1.0  # per axis of the pointing rotation
//! [cases]
//! references = ["j2_invariant", "j2_natural", "hcw_pro"]
//! drag = [true, false]          # default: [true, false] with model = "j2_drag", [false] with "j2"
//! errors = [false, true]        # controlled flights without / with errors
//! free = true                   # also the free drift of each reference
//! [output]
//! orbits = 20.0
//! samples_per_orbit = 100       # metric samples (tracking error, Eq. 1 drift)
//! history = false               # true: history.csv (one row per control instant)
//! ```

use super::errors::ErrorModel;
use super::flight::FlightSettings;
use super::impulsive::ImpulsiveLqrWeights;
use super::j2_invariant::ReferenceSettings;
use super::reference::ReferenceKind;
use crate::dynamics::Model;
use crate::dynamics::{ChiefDynamics, DragProperties, GravityField, RelativeModel};
use crate::plan::SharedPlan;
use crate::propagation::Formulation;
use crate::scenario::check::in_range;
use crate::scenario::{
    deserialize_toml, validate_shared, AtmosphereName, ChiefConfig, DragConfig, DynamicsConfig,
    IntegratorConfig, OutputConfig, ScenarioError, TrackKind,
};
use serde::{Deserialize, Serialize};

/// The default deputy: about 490 m from the chief, off all three axes [m].
pub const DEFAULT_POSITION_M: [f64; 3] = [200.0, -400.0, 200.0];

/// A whole tracking scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingScenario {
    /// `[chief]`.
    #[serde(default)]
    pub chief: ChiefConfig,
    /// `[dynamics]`: the truth model.
    #[serde(default = "default_dynamics")]
    pub dynamics: DynamicsConfig,
    /// `[integrator]`.
    #[serde(default)]
    pub integrator: IntegratorConfig<TrackKind>,
    /// `[drag]`.
    #[serde(default)]
    pub drag: Option<DragConfig>,
    /// `[reference]`.
    #[serde(default)]
    pub reference: ReferenceConfig,
    /// `[controller]`.
    #[serde(default)]
    pub controller: ControllerConfig,
    /// `[errors]`.
    #[serde(default)]
    pub errors: ErrorsConfig,
    /// `[cases]`.
    #[serde(default)]
    pub cases: CasesConfig,
    /// `[output]`.
    #[serde(default)]
    pub output: OutputConfig<TrackKind>,
}

fn default_dynamics() -> DynamicsConfig {
    DynamicsConfig {
        model: Model::J2Drag,
        formulation: Formulation::Relative,
    }
}

/// A seeded N(0, sigma) draw of deputy positions ([`crate::deploy::gaussian_positions`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwarmDraw {
    /// Number of deputies.
    pub deputies: usize,
    /// Standard deviation per LVLH axis [m].
    pub sigma_m: f64,
    /// Seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

/// `[reference]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceConfig {
    /// LVLH positions at t = 0 [m] (default: one deputy at [`DEFAULT_POSITION_M`]).
    pub positions_m: Option<Vec<[f64; 3]>>,
    /// Or a seeded draw.
    pub swarm: Option<SwarmDraw>,
    /// Harmonics of the closed J2 reference (default 8).
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    /// Fit samples per orbit (default 360).
    #[serde(default = "default_fit_samples")]
    pub fit_samples_per_orbit: usize,
}

fn default_harmonics() -> usize {
    ReferenceSettings::default().harmonics
}
fn default_fit_samples() -> usize {
    ReferenceSettings::default().fit_samples
}
fn default_seed() -> u64 {
    1
}

impl Default for ReferenceConfig {
    fn default() -> Self {
        ReferenceConfig {
            positions_m: None,
            swarm: None,
            harmonics: default_harmonics(),
            fit_samples_per_orbit: default_fit_samples(),
        }
    }
}

/// `[controller]`: the impulsive discrete LQR on the HCW model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Impulses per orbit, 3 to 1000 (default 10).
    #[serde(default = "default_impulses")]
    pub impulses_per_orbit: u32,
    /// Position error that costs as much as the impulse weight [m] (default 1).
    #[serde(default = "default_position_weight")]
    pub position_weight_m: f64,
    /// Velocity error that costs as much [m/s] (default 1e-3).
    #[serde(default = "default_velocity_weight")]
    pub velocity_weight_m_s: f64,
    /// Impulse that costs as much [m/s] (default 1e-3).
    #[serde(default = "default_dv_weight")]
    pub delta_v_weight_m_s: f64,
    /// Commanded impulses smaller than this are not fired [m/s] (default 0).
    #[serde(default)]
    pub deadband_m_s: f64,
}

fn default_impulses() -> u32 {
    10
}
fn default_position_weight() -> f64 {
    ImpulsiveLqrWeights::default().position_m
}
fn default_velocity_weight() -> f64 {
    ImpulsiveLqrWeights::default().velocity_m_s
}
fn default_dv_weight() -> f64 {
    ImpulsiveLqrWeights::default().delta_v_m_s
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            impulses_per_orbit: default_impulses(),
            position_weight_m: default_position_weight(),
            velocity_weight_m_s: default_velocity_weight(),
            delta_v_weight_m_s: default_dv_weight(),
            deadband_m_s: 0.0,
        }
    }
}

/// `[errors]`: navigation and actuator errors of the cases with errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorsConfig {
    /// Seed (default 1); deputy `j` uses stream `j`.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// [m] (default 0.1).
    #[serde(default = "default_nav_p")]
    pub navigation_position_sigma_m: f64,
    /// [m/s] (default 1e-4).
    #[serde(default = "default_nav_v")]
    pub navigation_velocity_sigma_m_s: f64,
    /// Relative (default 0.02).
    #[serde(default = "default_act_m")]
    pub actuator_magnitude_sigma: f64,
    /// [deg] (default 1).
    #[serde(default = "default_act_d")]
    pub actuator_direction_sigma_deg: f64,
}

fn default_nav_p() -> f64 {
    0.1
}
fn default_nav_v() -> f64 {
    1e-4
}
fn default_act_m() -> f64 {
    0.02
}
fn default_act_d() -> f64 {
    1.0
}

impl Default for ErrorsConfig {
    fn default() -> Self {
        ErrorsConfig {
            seed: default_seed(),
            navigation_position_sigma_m: default_nav_p(),
            navigation_velocity_sigma_m_s: default_nav_v(),
            actuator_magnitude_sigma: default_act_m(),
            actuator_direction_sigma_deg: default_act_d(),
        }
    }
}

impl ErrorsConfig {
    /// The error model (SI units).
    pub fn model(&self) -> ErrorModel {
        ErrorModel {
            navigation_position_sigma_m: self.navigation_position_sigma_m,
            navigation_velocity_sigma_m_s: self.navigation_velocity_sigma_m_s,
            actuator_magnitude_sigma: self.actuator_magnitude_sigma,
            actuator_direction_sigma_rad: self.actuator_direction_sigma_deg.to_radians(),
        }
    }
}

/// `[cases]`: which flights to make.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CasesConfig {
    /// References (default: all three).
    #[serde(default = "default_references")]
    pub references: Vec<ReferenceKind>,
    /// Drag on/off (default: both with `model = "j2_drag"`, off with `"j2"`).
    pub drag: Option<Vec<bool>>,
    /// Controlled flights without/with errors (default `[false, true]`).
    #[serde(default = "default_errors")]
    pub errors: Vec<bool>,
    /// Free flights (default true).
    #[serde(default = "default_true")]
    pub free: bool,
}

fn default_references() -> Vec<ReferenceKind> {
    ReferenceKind::ALL.to_vec()
}
fn default_errors() -> Vec<bool> {
    vec![false, true]
}
fn default_true() -> bool {
    true
}

impl Default for CasesConfig {
    fn default() -> Self {
        CasesConfig {
            references: default_references(),
            drag: None,
            errors: default_errors(),
            free: true,
        }
    }
}

/// What a flight is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct CaseSpec {
    /// The reference.
    pub reference: ReferenceKind,
    /// Drag in the truth model.
    pub drag: bool,
    /// Under the controller (false: free flight).
    pub controlled: bool,
    /// With navigation and actuator errors.
    pub errors: bool,
}

/// The truth model of one drag setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Drag on.
    pub drag: bool,
    /// The chief's dynamics.
    pub chief: ChiefDynamics,
    /// The relative model.
    pub relative: RelativeModel,
}

/// A validated scenario, ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedTracking {
    /// The chief's hybrid elements at t = 0.
    pub chief0: [f64; 6],
    /// The gravity field (J2).
    pub field: GravityField,
    /// The truth models, one per drag setting, in `cases.drag` order.
    pub truths: Vec<Truth>,
    /// The deputies' `1/2 C_d A / m` [m^2/kg].
    pub deputy_half_b_m2_kg: f64,
    /// The chief's `1/2 C_d A / m` [m^2/kg] (with drag).
    pub chief_half_b_m2_kg: f64,
    /// Chief integration tolerance.
    pub chief_tol: f64,
    /// Deputy positions at t = 0 [m].
    pub positions_m: Vec<[f64; 3]>,
    /// J2 reference settings.
    pub reference: ReferenceSettings,
    /// Flight settings.
    pub flight: FlightSettings,
    /// LQR weights.
    pub weights: ImpulsiveLqrWeights,
    /// Error model.
    pub errors: ErrorModel,
    /// Error seed.
    pub seed: u64,
    /// The flights, in the order of the summary and history.
    pub cases: Vec<CaseSpec>,
}

/// Parses and validates a tracking scenario from TOML text.
///
/// # Errors
/// A syntax error, an unknown key or a value out of range, naming the key.
pub fn parse_tracking_scenario(text: &str) -> Result<TrackingScenario, ScenarioError> {
    let s: TrackingScenario = deserialize_toml(text)?;
    s.validate()?;
    Ok(s)
}

fn positive(key: &str, v: f64) -> Result<(), ScenarioError> {
    in_range(key, v, v > 0.0, "> 0")
}

impl TrackingScenario {
    /// The drag settings to fly.
    pub fn drag_cases(&self) -> Vec<bool> {
        self.cases
            .drag
            .clone()
            .unwrap_or_else(|| match self.dynamics.model {
                Model::J2Drag => vec![true, false],
                _ => vec![false],
            })
    }

    /// Checks every value against its allowed range.
    ///
    /// # Errors
    /// The first offending key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        validate_shared(
            &self.chief,
            &self.dynamics,
            &self.integrator,
            &self.output,
            self.drag.as_ref(),
        )?;
        if self
            .drag
            .as_ref()
            .is_some_and(|d| d.atmosphere == AtmosphereName::Nrlmsise00)
        {
            return Err(ScenarioError::new(
                "drag.atmosphere",
                "\"nrlmsise00\" is not available to `track` yet (its references and controllers \
                 take the chief's frame without a time); use exponential or exponential_smooth, \
                 or `run` / `propagate`",
            ));
        }
        if self.drag.as_ref().is_some_and(DragConfig::is_heterogeneous) {
            return Err(ScenarioError::new(
                "drag",
                "cd_sigma, area_sigma_m2 and mass_sigma_kg draw the drag of a deployed [swarm] \
                 (`run`); every tracked deputy has the [drag] table's properties",
            ));
        }
        match self.dynamics.model {
            Model::J2 | Model::J2Drag => {}
            m => {
                return Err(ScenarioError::new(
                    "dynamics.model",
                    format!(
                        "= \"{}\" cannot be a tracking truth model (allowed: \"j2\", \"j2_drag\")",
                        m.name()
                    ),
                ))
            }
        }
        if self.dynamics.formulation != Formulation::Relative {
            return Err(ScenarioError::new(
                "dynamics.formulation",
                "tracking flies the relative formulation only (allowed: \"relative\")",
            ));
        }
        if let Some(d) = &self.drag {
            let drawn = [
                ("drag.cd_sigma", d.cd_sigma.is_some()),
                ("drag.area_sigma_m2", d.area_sigma_m2.is_some()),
                ("drag.mass_sigma_kg", d.mass_sigma_kg.is_some()),
                ("drag.seed", d.seed.is_some()),
            ];
            if let Some((key, _)) = drawn.iter().find(|(_, set)| *set) {
                return Err(ScenarioError::new(
                    key,
                    "heterogeneous drag draws are not used by `track` (every deputy has the \
                     [drag] table's cd, area_m2 and mass_kg)",
                ));
            }
        }
        let r = &self.reference;
        match (&r.positions_m, &r.swarm) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::new(
                    "reference.swarm",
                    "give either reference.positions_m or reference.swarm, not both",
                ))
            }
            (Some(p), None) => {
                if p.is_empty() || p.len() > 10_000 {
                    return Err(ScenarioError::new(
                        "reference.positions_m",
                        format!("has {} positions (allowed: 1 to 10000)", p.len()),
                    ));
                }
                for (j, p) in p.iter().enumerate() {
                    let d = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
                    in_range(
                        &format!("reference.positions_m[{j}]"),
                        d,
                        d > 0.0 && d <= 1e5,
                        "a distance from the chief > 0 and <= 1e5 m",
                    )?;
                }
            }
            (None, Some(s)) => {
                if s.deputies == 0 || s.deputies > 10_000 {
                    return Err(ScenarioError::new(
                        "reference.swarm.deputies",
                        format!("= {} is out of range (allowed: 1 to 10000)", s.deputies),
                    ));
                }
                in_range(
                    "reference.swarm.sigma_m",
                    s.sigma_m,
                    s.sigma_m > 0.0 && s.sigma_m <= 2e4,
                    "> 0 and <= 2e4",
                )?;
            }
            (None, None) => {}
        }
        if !(1..=64).contains(&r.harmonics) {
            return Err(ScenarioError::new(
                "reference.harmonics",
                format!("= {} is out of range (allowed: 1 to 64)", r.harmonics),
            ));
        }
        let needed = 2 * (2 * r.harmonics + 1);
        if r.fit_samples_per_orbit < needed || r.fit_samples_per_orbit > 100_000 {
            return Err(ScenarioError::new(
                "reference.fit_samples_per_orbit",
                format!(
                    "= {} is out of range (allowed: {needed} (2 per coefficient) to 100000)",
                    r.fit_samples_per_orbit
                ),
            ));
        }
        let c = &self.controller;
        // With 1 or 2 impulses per orbit sin(n dt) = 0: on the HCW model an impulse then
        // cannot move the cross-track position at the next instant, so no gain stabilises it.
        if !(3..=1000).contains(&c.impulses_per_orbit) {
            return Err(ScenarioError::new(
                "controller.impulses_per_orbit",
                format!(
                    "= {} is out of range (allowed: 3 to 1000; with 1 or 2 per orbit the \
                     cross-track position is not controllable on the HCW model)",
                    c.impulses_per_orbit
                ),
            ));
        }
        positive("controller.position_weight_m", c.position_weight_m)?;
        positive("controller.velocity_weight_m_s", c.velocity_weight_m_s)?;
        positive("controller.delta_v_weight_m_s", c.delta_v_weight_m_s)?;
        in_range(
            "controller.deadband_m_s",
            c.deadband_m_s,
            c.deadband_m_s >= 0.0 && c.deadband_m_s <= 1.0,
            ">= 0 and <= 1",
        )?;
        let e = &self.errors;
        let sigma = |key: &str, v: f64, max: f64| {
            in_range(key, v, v >= 0.0 && v <= max, &format!(">= 0 and <= {max}"))
        };
        sigma(
            "errors.navigation_position_sigma_m",
            e.navigation_position_sigma_m,
            1e3,
        )?;
        sigma(
            "errors.navigation_velocity_sigma_m_s",
            e.navigation_velocity_sigma_m_s,
            1.0,
        )?;
        sigma(
            "errors.actuator_magnitude_sigma",
            e.actuator_magnitude_sigma,
            1.0,
        )?;
        sigma(
            "errors.actuator_direction_sigma_deg",
            e.actuator_direction_sigma_deg,
            90.0,
        )?;
        let cs = &self.cases;
        if cs.references.is_empty() {
            return Err(ScenarioError::new(
                "cases.references",
                "is empty (allowed: any of \"j2_invariant\", \"j2_natural\", \"hcw_pro\")",
            ));
        }
        for (j, k) in cs.references.iter().enumerate() {
            if cs.references[..j].contains(k) {
                return Err(ScenarioError::new(
                    &format!("cases.references[{j}]"),
                    format!("\"{}\" is listed twice", k.name()),
                ));
            }
        }
        let drag = self.drag_cases();
        if drag.is_empty() || (drag.len() == 2 && drag[0] == drag[1]) || drag.len() > 2 {
            return Err(ScenarioError::new(
                "cases.drag",
                "must list true, false or both, once each",
            ));
        }
        if drag.contains(&true) && self.dynamics.model != Model::J2Drag {
            return Err(ScenarioError::new(
                "cases.drag",
                "contains true but dynamics.model is \"j2\" (set model = \"j2_drag\")",
            ));
        }
        let errs = &cs.errors;
        if errs.len() > 2 || (errs.len() == 2 && errs[0] == errs[1]) {
            return Err(ScenarioError::new(
                "cases.errors",
                "must list true, false, both (once each) or nothing",
            ));
        }
        if errs.is_empty() && !cs.free {
            return Err(ScenarioError::new(
                "cases.free",
                "= false with cases.errors = [] leaves nothing to fly",
            ));
        }
        let o = &self.output;
        let instants = o.orbits * f64::from(c.impulses_per_orbit);
        if instants > 1e7 {
            return Err(ScenarioError::new(
                "controller.impulses_per_orbit",
                "output.orbits x impulses_per_orbit exceeds 1e7 control instants",
            ));
        }
        if o.history == Some(true) {
            let deputies = match (&r.positions_m, &r.swarm) {
                (Some(p), _) => p.len(),
                (None, Some(s)) => s.deputies,
                (None, None) => 1,
            };
            let flights = (drag.len() * cs.references.len() * (errs.len() + usize::from(cs.free)))
                as f64
                * deputies as f64;
            if flights * instants > 2e7 {
                return Err(ScenarioError::new(
                    "output.history",
                    format!(
                        "= true would keep {:.0} rows (allowed: <= 2e7); set history = false or \
                         fly fewer deputies, cases or orbits",
                        flights * instants
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The deputies' positions [m].
    pub fn positions_m(&self) -> Vec<[f64; 3]> {
        match (&self.reference.positions_m, &self.reference.swarm) {
            (Some(p), _) => p.clone(),
            (None, Some(s)) => crate::deploy::gaussian_positions(s.deputies, s.sigma_m, s.seed),
            (None, None) => vec![DEFAULT_POSITION_M],
        }
    }

    /// Validates and builds everything a run needs.
    ///
    /// # Errors
    /// The first offending key.
    pub fn prepare(&self) -> Result<PreparedTracking, ScenarioError> {
        self.validate()?;
        let d = self.drag.clone().unwrap_or_default();
        let deputy_half_b = DragProperties {
            cd: d.cd,
            area_m2: d.area_m2,
            mass_kg: d.mass_kg,
        }
        .half_cd_area_over_mass_m2_kg();
        // [drag.chief], or the deputies' own (Morgan et al., Section V.A: the swarm mean).
        let chief_half_b = d.chief.map_or(deputy_half_b, |c| {
            DragProperties {
                cd: c.cd,
                area_m2: c.area_m2,
                mass_kg: c.mass_kg,
            }
            .half_cd_area_over_mass_m2_kg()
        });
        let common = SharedPlan::new(
            &self.chief,
            &self.dynamics,
            &self.integrator,
            &d,
            &self.output,
            1,
            chief_half_b,
        )?;
        let truths = self
            .drag_cases()
            .into_iter()
            .map(|drag| {
                let relative = match common.deputy_dynamics {
                    crate::propagation::DeputyDynamics::Nonlinear(m) if drag => m,
                    _ => RelativeModel {
                        field: common.field,
                        drag: None,
                    },
                };
                let chief = if drag {
                    common.chief_dynamics
                } else {
                    ChiefDynamics {
                        field: common.field,
                        drag: None,
                    }
                };
                Truth {
                    drag,
                    chief,
                    relative,
                }
            })
            .collect::<Vec<_>>();
        let mut cases = Vec::new();
        for t in &truths {
            for &reference in &self.cases.references {
                if self.cases.free {
                    cases.push(CaseSpec {
                        reference,
                        drag: t.drag,
                        controlled: false,
                        errors: false,
                    });
                }
                for &errors in &self.cases.errors {
                    cases.push(CaseSpec {
                        reference,
                        drag: t.drag,
                        controlled: true,
                        errors,
                    });
                }
            }
        }
        let st = &common.settings;
        let c = &self.controller;
        Ok(PreparedTracking {
            chief0: common.chief0,
            field: common.field,
            truths,
            deputy_half_b_m2_kg: deputy_half_b,
            chief_half_b_m2_kg: chief_half_b,
            chief_tol: st.chief_tol,
            positions_m: self.positions_m(),
            reference: ReferenceSettings {
                harmonics: self.reference.harmonics,
                fit_samples: self.reference.fit_samples_per_orbit,
                method: st.method,
                rtol: st.rtol,
                atol: st.atol,
                chief_tol: st.chief_tol,
            },
            flight: FlightSettings {
                orbits: self.output.orbits,
                period_s: common.period_s,
                impulses_per_orbit: c.impulses_per_orbit,
                samples_per_orbit: self.output.samples_per_orbit,
                method: st.method,
                rtol: st.rtol,
                atol: st.atol,
                h_max_s: st.h_max_s,
                fixed_step_s: st.fixed_step_s,
                deadband_m_s: c.deadband_m_s,
                keep_history: self.output.history.unwrap_or(false),
            },
            weights: ImpulsiveLqrWeights {
                position_m: c.position_weight_m,
                velocity_m_s: c.velocity_weight_m_s,
                delta_v_m_s: c.delta_v_weight_m_s,
            },
            errors: self.errors.model(),
            seed: self.errors.seed,
            cases,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> ScenarioError {
        parse_tracking_scenario(text)
            .and_then(|s| s.prepare().map(|_| ()))
            .unwrap_err()
    }

    /// NRLMSISE-00 is refused, naming the key (the references take the frame without a time).
    #[test]
    fn nrlmsise00_is_refused() {
        let e = err(
            "[chief]\nepoch = \"2025-03-01T12:00:00 UTC\"\n[drag]\natmosphere = \"nrlmsise00\"\n",
        );
        assert_eq!(e.key, "drag.atmosphere");
        assert!(e.to_string().contains("not available to `track`"), "{e}");
    }

    /// An empty file is the nominal comparison: drag on and off, all three references, free and
    /// controlled with and without errors, one deputy.
    #[test]
    fn an_empty_file_is_the_nominal_comparison() {
        let p = parse_tracking_scenario("").unwrap().prepare().unwrap();
        assert_eq!(p.truths.len(), 2);
        assert!(p.truths[0].drag && p.truths[0].chief.drag.is_some());
        assert!(!p.truths[1].drag && p.truths[1].relative.drag.is_none());
        assert_eq!(p.cases.len(), 2 * 3 * 3);
        assert_eq!(p.positions_m, vec![DEFAULT_POSITION_M]);
        assert_eq!(p.flight.orbits, 20.0);
        assert!((p.deputy_half_b_m2_kg - 0.11).abs() < 1e-15);
        assert_eq!(p.chief_half_b_m2_kg, p.deputy_half_b_m2_kg);
    }

    /// Bad input names the key and the allowed range.
    #[test]
    fn bad_input_names_the_key_and_the_range() {
        let cases = [
            (
                "[controller]\nimpulses_per_orbit = 0",
                "controller.impulses_per_orbit",
                "3 to 1000",
            ),
            (
                "[controller]\ndelta_v_weight_m_s = -1.0",
                "controller.delta_v_weight_m_s",
                "> 0",
            ),
            (
                "[errors]\nnavigation_position_sigma_m = -0.1",
                "errors.navigation_position_sigma_m",
                ">= 0",
            ),
            (
                "[errors]\nactuator_direction_sigma_deg = 100.0",
                "errors.actuator_direction_sigma_deg",
                "<= 90",
            ),
            (
                "[reference]\nharmonics = 0",
                "reference.harmonics",
                "1 to 64",
            ),
            (
                "[reference]\nharmonics = 8\nfit_samples_per_orbit = 10",
                "reference.fit_samples_per_orbit",
                "34",
            ),
            (
                "[reference]\npositions_m = [[0.0, 0.0, 0.0]]",
                "reference.positions_m[0]",
                "> 0",
            ),
            (
                "[reference]\nswarm = { deputies = 0, sigma_m = 500.0 }",
                "reference.swarm.deputies",
                "1 to 10000",
            ),
            (
                "[dynamics]\nmodel = \"hcw\"",
                "dynamics.model",
                "\"j2\", \"j2_drag\"",
            ),
            (
                "[dynamics]\nmodel = \"j2\"\n[cases]\ndrag = [true]",
                "cases.drag",
                "j2_drag",
            ),
            (
                "[cases]\nreferences = [\"ellipse\"]",
                "cases.references[0]",
                "j2_invariant",
            ),
            ("[cases]\nreferences = []", "cases.references", "hcw_pro"),
            ("[output]\norbits = 0.0", "output.orbits", "> 0"),
            (
                "[chief]\neccentricity = 1.5",
                "chief.eccentricity",
                "0 <= e < 1",
            ),
            (
                "[integrator]\nrtol = 0.5",
                "integrator.rtol",
                "1e-15 to 1e-2",
            ),
            (
                "[controler]\nimpulses_per_orbit = 3",
                "controler",
                "unknown field",
            ),
        ];
        for (text, key, allowed) in cases {
            let e = err(text);
            assert_eq!(e.key, key, "{text}: {e}");
            assert!(e.message.contains(allowed), "{text}: {e}");
        }
    }

    /// `[reference] swarm` draws the deployment's generator; `[cases]` selects the flights.
    #[test]
    fn swarm_and_case_selection() {
        let p = parse_tracking_scenario(
            "[dynamics]\nmodel = \"j2\"\n[reference]\nswarm = { deputies = 3, sigma_m = 500.0, seed = 2 }\n\
             [cases]\nreferences = [\"hcw_pro\"]\nerrors = [true]\nfree = false",
        )
        .unwrap()
        .prepare()
        .unwrap();
        assert_eq!(
            p.positions_m,
            crate::deploy::gaussian_positions(3, 500.0, 2)
        );
        assert_eq!(
            p.cases,
            vec![CaseSpec {
                reference: ReferenceKind::HcwPro,
                drag: false,
                controlled: true,
                errors: true
            }]
        );
    }
}
