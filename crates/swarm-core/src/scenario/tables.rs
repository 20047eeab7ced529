//! The tables every scenario kind shares: `[chief]`, `[dynamics]`, `[integrator]`, `[output]`
//! and `[drag]`, with their defaults and range checks: one definition, read by `run`,
//! `propagate` and `track` (docs/ARCHITECTURE.md lists where a kind differs, and why).

use super::check::{finite, in_range, show};
use super::error::ScenarioError;
use crate::atmosphere::nrlmsise00::SpaceWeather;
use crate::atmosphere::thermosphere::{EarthClock, Thermosphere};
use crate::atmosphere::Atmosphere;
use crate::constants::R_EARTH_M;
use crate::dynamics::{DragVelocity, Model};
use crate::epoch::RunEpoch;
use crate::integrate::{adams, DenseOutput, Method};
use crate::propagation::Formulation;
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Chief altitude used when neither `altitude_km` nor `semi_major_axis_km` is given (the paper's
/// nominal chief) [km].
pub const DEFAULT_ALTITUDE_KM: f64 = 500.0;

/// Largest apogee radius of the chief [km]: about the radius of the Earth's Hill sphere
/// (1.5e6 km), beyond which the Sun's gravity, which no model here has, dominates the Earth's.
pub const MAX_APOGEE_RADIUS_KM: f64 = 1.5e6;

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
    /// The instant of t = 0: ISO 8601 with a time scale (`"2025-03-01T12:00:00 UTC"`; UTC if
    /// none; UTC, TAI, TT, TDB or GPS), read by [`crate::epoch::RunEpoch::parse`]. Optional:
    /// without it, time runs from 0 with no date, and OEM export is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epoch: Option<String>,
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
            epoch: None,
        }
    }
}

impl ChiefConfig {
    /// Period of the initial osculating orbit of these elements [s].
    pub fn period_s(&self) -> f64 {
        let a = self.elements().a_m;
        std::f64::consts::TAU * (a * a * a / crate::constants::MU_EARTH_M3_S2).sqrt()
    }

    /// The altitude as the file gives it (or its default), or `a - Re` of a given semi-major
    /// axis [km]: what summaries echo.
    pub fn altitude_as_given_km(&self) -> f64 {
        match (self.altitude_km, self.semi_major_axis_km) {
            (Some(h), _) => h,
            (None, Some(a)) => a - R_EARTH_M * 1e-3,
            (None, None) => DEFAULT_ALTITUDE_KM,
        }
    }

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

    /// The epoch of t = 0, if one is given.
    ///
    /// # Errors
    /// `chief.epoch` cannot be read, or is outside the allowed scales or years.
    pub fn run_epoch(&self) -> Result<Option<RunEpoch>, ScenarioError> {
        self.epoch
            .as_deref()
            .map(|text| RunEpoch::parse(text).map_err(|e| ScenarioError::new("chief.epoch", e)))
            .transpose()
    }

    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        self.run_epoch()?;
        let a_km = match (self.altitude_km, self.semi_major_axis_km) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::new(
                    "chief.altitude_km",
                    "give either chief.altitude_km or chief.semi_major_axis_km, not both",
                ))
            }
            (Some(h), None) => {
                let max_h = MAX_APOGEE_RADIUS_KM - R_EARTH_M * 1e-3;
                in_range(
                    "chief.altitude_km",
                    h,
                    h > 0.0 && h <= max_h,
                    &format!("> 0 and <= {max_h}, within the Earth's Hill sphere"),
                )?;
                R_EARTH_M * 1e-3 + h
            }
            (None, Some(a)) => {
                in_range(
                    "chief.semi_major_axis_km",
                    a,
                    a * 1e3 > R_EARTH_M && a <= MAX_APOGEE_RADIUS_KM,
                    &format!(
                        "> R_e = 6378.137 and <= {MAX_APOGEE_RADIUS_KM}, within the Earth's Hill \
                         sphere"
                    ),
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
        let apogee_km = a_km * (1.0 + e);
        if apogee_km > MAX_APOGEE_RADIUS_KM {
            return Err(ScenarioError::new(
                "chief.eccentricity",
                format!(
                    "puts the apogee at {apogee_km:.0} km from the Earth's centre, beyond the \
                     Earth's Hill sphere (allowed: apogee radius <= {MAX_APOGEE_RADIUS_KM} km); \
                     lower the eccentricity or the orbit"
                ),
            ));
        }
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

/// `[dynamics]`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// The model (default `j2`).
    #[serde(default)]
    pub model: Model,
    /// The formulation (default `relative`).
    #[serde(default)]
    pub formulation: Formulation,
}

/// The scenario kinds, for the defaults and the keys of the shared `[integrator]` and
/// `[output]` tables that differ between them (docs/ARCHITECTURE.md, "One schema"):
/// - `run` and `propagate` ([`RunKind`]): 10 orbits at 60 samples per orbit;
/// - `track` ([`TrackKind`]): 20 orbits at 100 samples per orbit (the paper's Section V.C
///   horizon), `output.history`; the flights use `method`, the tolerances and the steps, not
///   the block and Adams keys of the swarm propagator;
/// - `formation` ([`FormationKind`]): 15 mean orbits at 4 samples per orbit (samples divide
///   the control updates), `output.history_orbits` and `output.states`, and `atol = 1e-6`:
///   its truth model integrates the ECI states of the chief and the deputies (positions of
///   7e6 m, speeds of 7.5 km/s), where 1e-9 would ask for about 1e-16 of each, below double
///   precision; only `method`, `rtol` and `atol` apply.
pub trait Kind:
    Clone + Copy + std::fmt::Debug + Default + PartialEq + Send + Sync + 'static
{
    /// The command.
    const NAME: &'static str;
    /// Default `output.orbits`.
    fn orbits() -> f64;
    /// Default `output.samples_per_orbit`.
    fn samples_per_orbit() -> u32;
    /// Default `integrator.atol` [m, m/s].
    fn atol() -> f64 {
        1e-9
    }
    /// Default `output.history` (`None`: the key does not apply).
    fn history() -> Option<bool> {
        None
    }
    /// Default `output.history_orbits` (`None`: the key does not apply).
    fn history_orbits() -> Option<f64> {
        None
    }
    /// Default `output.states` (`None`: the key does not apply).
    fn states() -> Option<bool> {
        None
    }
    /// True if the swarm propagator's own `[integrator]` keys apply (`block_size`,
    /// `dense_output`, `deputy_stepper`, `adams_*`).
    const SWARM_KEYS: bool = false;
    /// True if the chief-and-steps keys apply (`chief_tol`, `step_s`, `h_max_s`).
    const STEP_KEYS: bool = true;
    /// True if `output.trajectory_every` applies (the commands that write trajectories of
    /// every deputy: `run`, `propagate` and `sweep`).
    const TRAJECTORY_KEYS: bool = false;
}

/// `swarm-cli run` and `propagate`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunKind;
/// `swarm-cli track`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackKind;
/// `swarm-cli formation`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FormationKind;

impl Kind for RunKind {
    const NAME: &'static str = "run";
    const SWARM_KEYS: bool = true;
    const TRAJECTORY_KEYS: bool = true;
    fn orbits() -> f64 {
        10.0
    }
    fn samples_per_orbit() -> u32 {
        60
    }
}

impl Kind for TrackKind {
    const NAME: &'static str = "track";
    fn orbits() -> f64 {
        20.0
    }
    fn samples_per_orbit() -> u32 {
        100
    }
    fn history() -> Option<bool> {
        Some(false)
    }
}

impl Kind for FormationKind {
    const NAME: &'static str = "formation";
    const STEP_KEYS: bool = false;
    fn orbits() -> f64 {
        15.0
    }
    fn samples_per_orbit() -> u32 {
        4
    }
    fn atol() -> f64 {
        1e-6
    }
    fn history_orbits() -> Option<f64> {
        Some(15.0)
    }
    fn states() -> Option<bool> {
        Some(false)
    }
}

/// `[integrator]`, with the defaults of kind `K`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound = "")]
pub struct IntegratorConfig<K: Kind = RunKind> {
    /// Method (default `dop853`).
    #[serde(default = "default_method")]
    pub method: Method,
    /// Relative tolerance (default 1e-12).
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance in state units, m and m/s (default 1e-9; 1e-6 for `formation`).
    #[serde(default = "K::atol")]
    pub atol: f64,
    /// Chief tolerance, relative to its initial r, v, h and in rad for its angles
    /// (default: `min(rtol, 1e-13)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chief_tol: Option<f64>,
    /// Fixed step of `rk4` [s] (default: period / 200).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_s: Option<f64>,
    /// Largest step [s] (default: period / 4).
    #[serde(skip_serializing_if = "Option::is_none")]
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
    /// How the deputies step (default `auto`: `adams_pece` where it is the faster accurate
    /// stepper, `method` elsewhere, [`DeputyStepperName::Auto`]; `method`: `method` with error
    /// control and dense output; `adams_pece`: fixed-step Adams-Bashforth-Moulton on the sample
    /// grid, docs/MODELS.md).
    #[serde(default)]
    pub deputy_stepper: DeputyStepperName,
    /// Order of `adams_pece` (default 10; allowed 5 to 11).
    #[serde(default = "default_adams_order")]
    pub adams_order: usize,
    /// Steps of `adams_pece` per sample interval (default: the fewest that keep the step within
    /// 3/4 of the method's stability limit at the chief's perigee rate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adams_steps_per_sample: Option<usize>,
    #[serde(skip)]
    kind: PhantomData<K>,
}

/// `integrator.deputy_stepper` (a name: the stepper's own settings are the sibling keys
/// `adams_order` and `adams_steps_per_sample`; [`crate::propagation::DeputyStepper`] is what
/// the plan makes of them).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeputyStepperName {
    /// The faster of the two where both are accurate (the default; docs/BENCHMARKS.md
    /// section 6): `adams_pece` for relative dynamics with `method = "dop853"` and re-burns no
    /// more often than [`AUTO_ADAMS_MAX_BURNS_PER_ORBIT`]; `method` otherwise (an inertial
    /// formulation, a method chosen for itself, frequent re-burns, each of which restarts the
    /// Adams history at the cost of about two orbits of its savings). Its steps per sample
    /// are the fewest that meet both the stability limit of `adams_pece` and the tolerance
    /// with a factor 10 to spare (`plan::shared`, `AUTO_ADAMS_ERROR_AT_NOMINAL_STEP`).
    #[default]
    Auto,
    /// `integrator.method` with error control.
    Method,
    /// Fixed-step Adams-Bashforth-Moulton PECE.
    AdamsPece,
}

/// The most re-burns per orbit for which [`DeputyStepperName::Auto`] takes the Adams stepper:
/// each restart of its history costs about 180 right-hand-side evaluations per block against
/// a saving of about 90 per orbit (120 instead of 210), so Adams is the faster below one burn
/// per two orbits; one per three keeps a margin (docs/BENCHMARKS.md section 6).
pub const AUTO_ADAMS_MAX_BURNS_PER_ORBIT: f64 = 1.0 / 3.0;

fn default_adams_order() -> usize {
    10
}

fn default_method() -> Method {
    Method::Dop853
}
fn default_rtol() -> f64 {
    1e-12
}
fn default_block_size() -> usize {
    64
}
fn default_dense_output() -> DenseOutput {
    DenseOutput::SecondOrderHermite
}

impl<K: Kind> Default for IntegratorConfig<K> {
    fn default() -> Self {
        IntegratorConfig {
            method: default_method(),
            rtol: default_rtol(),
            atol: K::atol(),
            chief_tol: None,
            step_s: None,
            h_max_s: None,
            block_size: default_block_size(),
            dense_output: default_dense_output(),
            deputy_stepper: DeputyStepperName::default(),
            adams_order: default_adams_order(),
            adams_steps_per_sample: None,
            kind: PhantomData,
        }
    }
}

/// The error of a shared-table key that the kind `K` does not use.
fn not_for<K: Kind>(key: &str, why: &str) -> ScenarioError {
    ScenarioError::new(
        key,
        format!("does not apply to `swarm-cli {}` ({why})", K::NAME),
    )
}

impl<K: Kind> IntegratorConfig<K> {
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
        self.validate_keys_of_kind()
    }

    /// Refuses the keys kind `K` does not use (given, or other than their defaults).
    fn validate_keys_of_kind(&self) -> Result<(), ScenarioError> {
        if !K::STEP_KEYS {
            let why = "its truth model integrates the chief and the deputies together with \
                       `method`, `rtol` and `atol`";
            for (key, given) in [
                ("integrator.chief_tol", self.chief_tol.is_some()),
                ("integrator.step_s", self.step_s.is_some()),
                ("integrator.h_max_s", self.h_max_s.is_some()),
            ] {
                if given {
                    return Err(not_for::<K>(key, why));
                }
            }
        }
        if !K::SWARM_KEYS {
            let why = "a key of the swarm propagator's deputy blocks";
            let d = IntegratorConfig::<K>::default();
            for (key, other) in [
                ("integrator.block_size", self.block_size != d.block_size),
                (
                    "integrator.dense_output",
                    self.dense_output != d.dense_output,
                ),
                (
                    "integrator.deputy_stepper",
                    self.deputy_stepper != d.deputy_stepper,
                ),
                ("integrator.adams_order", self.adams_order != d.adams_order),
                (
                    "integrator.adams_steps_per_sample",
                    self.adams_steps_per_sample.is_some(),
                ),
            ] {
                if other {
                    return Err(not_for::<K>(key, why));
                }
            }
        }
        Ok(())
    }
}

/// `[output]`, with the defaults and keys of kind `K`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, bound = "")]
pub struct OutputConfig<K: Kind = RunKind> {
    /// Length of the run in orbits (default 10; 20 for `track`, 15 for `formation`): periods
    /// of the initial osculating chief orbit, or of the mean orbit `2 pi / n0` for
    /// `formation`.
    #[serde(default = "K::orbits")]
    pub orbits: f64,
    /// Output samples per orbit (default 60; 100 for `track`, 4 for `formation`).
    #[serde(default = "K::samples_per_orbit")]
    pub samples_per_orbit: u32,
    /// Write history.csv (`track` only; default false).
    #[serde(default = "K::history", skip_serializing_if = "Option::is_none")]
    pub history: Option<bool>,
    /// controls.csv covers the run up to this many orbits (`formation` only; default 15).
    #[serde(default = "K::history_orbits", skip_serializing_if = "Option::is_none")]
    pub history_orbits: Option<f64>,
    /// Write states.csv (`formation` only; default false).
    #[serde(default = "K::states", skip_serializing_if = "Option::is_none")]
    pub states: Option<bool>,
    /// The trajectories written (`--keep-trajectories`, `propagate`'s states, Python's
    /// `keep_trajectories`) keep every k-th sample from the first, and the last (`run`,
    /// `propagate` and `sweep`; default: every sample). The metrics use every sample.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory_every: Option<u32>,
    /// Add a `time_utc` column (ISO 8601 in UTC, to the nanosecond) after `t_s` to the
    /// trajectories written (states and chief, CSV or Parquet; `run`, `propagate` and `sweep`;
    /// needs `chief.epoch`; default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_utc: Option<bool>,
    #[serde(skip)]
    kind: PhantomData<K>,
}

impl<K: Kind> Default for OutputConfig<K> {
    fn default() -> Self {
        OutputConfig {
            orbits: K::orbits(),
            samples_per_orbit: K::samples_per_orbit(),
            history: K::history(),
            history_orbits: K::history_orbits(),
            states: K::states(),
            trajectory_every: None,
            time_utc: None,
            kind: PhantomData,
        }
    }
}

impl<K: Kind> OutputConfig<K> {
    /// `orbits` and `samples_per_orbit`, the other keys at kind `K`'s defaults.
    pub fn new(orbits: f64, samples_per_orbit: u32) -> Self {
        OutputConfig {
            orbits,
            samples_per_orbit,
            ..OutputConfig::default()
        }
    }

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
        if let Some(k) = self.trajectory_every {
            if !(1..=100_000_000).contains(&k) {
                return Err(ScenarioError::new(
                    "output.trajectory_every",
                    format!("= {k} is out of range (allowed: 1 to 100000000)"),
                ));
            }
        }
        if let Some(h) = self.history_orbits {
            // At most the longest run (the fuzzer's 1e308 made the history's end infinite).
            in_range(
                "output.history_orbits",
                h,
                (0.0..=1e6).contains(&h),
                ">= 0 and <= 1e6",
            )?;
        }
        for (key, given, applies) in [
            (
                "output.history",
                self.history.is_some(),
                K::history().is_some(),
            ),
            (
                "output.history_orbits",
                self.history_orbits.is_some(),
                K::history_orbits().is_some(),
            ),
            (
                "output.states",
                self.states.is_some(),
                K::states().is_some(),
            ),
            (
                "output.trajectory_every",
                self.trajectory_every.is_some(),
                K::TRAJECTORY_KEYS,
            ),
            (
                "output.time_utc",
                self.time_utc.is_some(),
                K::TRAJECTORY_KEYS,
            ),
        ] {
            if given && !applies {
                return Err(not_for::<K>(key, "a key of another command's outputs"));
            }
        }
        Ok(())
    }
}

/// `drag.atmosphere`: the density model a scenario names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereName {
    /// Vallado's exponential table as printed.
    Exponential,
    /// The table smoothed by a 5 km Gaussian (the default).
    #[default]
    ExponentialSmooth,
    /// NRLMSISE-00 under `[drag.space_weather]` (needs `chief.epoch`).
    Nrlmsise00,
}

/// `[drag.space_weather]`: NRLMSISE-00's drivers, constant over the run. Defaults: moderate
/// activity (F10.7 = F10.7a = 150 sfu, Ap = 15).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceWeatherConfig {
    /// F10.7 of the previous day [sfu].
    #[serde(default = "default_f107")]
    pub f107_sfu: f64,
    /// 81-day centred mean of F10.7 [sfu].
    #[serde(default = "default_f107")]
    pub f107a_sfu: f64,
    /// Daily Ap.
    #[serde(default = "default_ap")]
    pub ap: f64,
}

fn default_f107() -> f64 {
    SpaceWeather::MODERATE.f107_sfu
}
fn default_ap() -> f64 {
    SpaceWeather::MODERATE.ap
}

impl Default for SpaceWeatherConfig {
    fn default() -> Self {
        SpaceWeatherConfig {
            f107_sfu: default_f107(),
            f107a_sfu: default_f107(),
            ap: default_ap(),
        }
    }
}

/// The range of F10.7 and its mean the scenario accepts [sfu]: the solar cycle's span with a
/// margin (daily values from about 60 to 400 sfu were observed since 1947; NRLMSISE-00 was
/// fitted within it).
pub const F107_RANGE_SFU: (f64, f64) = (50.0, 400.0);

/// The range of the daily Ap the scenario accepts (the index's definition).
pub const AP_RANGE: (f64, f64) = (0.0, 400.0);

impl SpaceWeatherConfig {
    pub(crate) fn validate(&self) -> Result<(), ScenarioError> {
        let (lo, hi) = F107_RANGE_SFU;
        for (key, v) in [
            ("drag.space_weather.f107_sfu", self.f107_sfu),
            ("drag.space_weather.f107a_sfu", self.f107a_sfu),
        ] {
            in_range(key, v, (lo..=hi).contains(&v), &format!("{lo} to {hi}"))?;
        }
        let (lo, hi) = AP_RANGE;
        in_range(
            "drag.space_weather.ap",
            self.ap,
            (lo..=hi).contains(&self.ap),
            &format!("{lo} to {hi}"),
        )
    }

    /// As the model takes it.
    pub fn weather(&self) -> SpaceWeather {
        SpaceWeather {
            f107_sfu: self.f107_sfu,
            f107a_sfu: self.f107a_sfu,
            ap: self.ap,
        }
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
    /// Density model: `exponential_smooth` (default), `exponential` or `nrlmsise00`.
    #[serde(default)]
    pub atmosphere: AtmosphereName,
    /// NRLMSISE-00's space weather (only with `atmosphere = "nrlmsise00"`).
    pub space_weather: Option<SpaceWeatherConfig>,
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
            atmosphere: AtmosphereName::default(),
            space_weather: None,
            deputy_velocity: DragVelocity::default(),
            cd_sigma: None,
            area_sigma_m2: None,
            mass_sigma_kg: None,
            seed: None,
        }
    }
}

/// Largest `1/2 C_d A/m` of a spacecraft [m^2/kg]: far above any spacecraft (the paper's
/// femtosat has 0.11, a solar sail about 100), and what keeps the value finite (the fuzzer's
/// `area_m2 = 1e308` made it infinite in an accepted plan).
pub const MAX_HALF_CD_A_OVER_M_M2_KG: f64 = 1e4;

pub(crate) fn check_drag(prefix: &str, cd: f64, area: f64, mass: f64) -> Result<(), ScenarioError> {
    in_range(
        &format!("{prefix}cd"),
        cd,
        cd > 0.0 && cd <= 10.0,
        "> 0 and <= 10",
    )?;
    in_range(&format!("{prefix}area_m2"), area, area > 0.0, "> 0")?;
    in_range(&format!("{prefix}mass_kg"), mass, mass > 0.0, "> 0")?;
    let half_b = crate::dynamics::DragProperties {
        cd,
        area_m2: area,
        mass_kg: mass,
    }
    .half_cd_area_over_mass_m2_kg();
    if half_b <= MAX_HALF_CD_A_OVER_M_M2_KG {
        return Ok(());
    }
    // The key that moved the ratio farthest from the femtosat's.
    let f = crate::dynamics::DragProperties::MORGAN_FEMTOSAT;
    let key = if area / f.area_m2 >= f.mass_kg / mass {
        "area_m2"
    } else {
        "mass_kg"
    };
    Err(ScenarioError::new(
        &format!("{prefix}{key}"),
        format!(
            "gives 1/2 C_d A/m = {} m^2/kg with {prefix}cd = {}, {prefix}area_m2 = {} and \
             {prefix}mass_kg = {} (allowed: <= {}, a solar sail has about 100)",
            show(half_b),
            show(cd),
            show(area),
            show(mass),
            show(MAX_HALF_CD_A_OVER_M_M2_KG)
        ),
    ))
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
        if let Some(w) = &self.space_weather {
            if self.atmosphere != AtmosphereName::Nrlmsise00 {
                return Err(ScenarioError::new(
                    "drag.space_weather",
                    "applies to drag.atmosphere = \"nrlmsise00\" only",
                ));
            }
            w.validate()?;
        }
        Ok(())
    }

    /// The density model of a run whose t = 0 is `epoch`.
    ///
    /// # Errors
    /// NRLMSISE-00 without an epoch (it needs the date and the Earth's orientation).
    pub fn atmosphere(&self, epoch: Option<&RunEpoch>) -> Result<Atmosphere, ScenarioError> {
        Ok(match self.atmosphere {
            AtmosphereName::Exponential => Atmosphere::Exponential,
            AtmosphereName::ExponentialSmooth => Atmosphere::ExponentialSmooth,
            AtmosphereName::Nrlmsise00 => {
                let Some(epoch) = epoch else {
                    return Err(ScenarioError::new(
                        "drag.atmosphere",
                        "\"nrlmsise00\" needs chief.epoch (the date and the Earth's \
                         orientation set its density)",
                    ));
                };
                let (day, seconds) = epoch.utc_day_of_year_and_seconds(0.0);
                Atmosphere::Nrlmsise00(Thermosphere {
                    weather: self.space_weather.unwrap_or_default().weather(),
                    clock: EarthClock {
                        earth_rotation_angle0_rad: epoch.earth_rotation_angle_rad(0.0),
                        day_of_year0: f64::from(day)
                            + seconds / crate::constants::SECONDS_PER_DAY_S,
                        days_in_year: f64::from(epoch.utc_days_in_year()),
                    },
                })
            }
        })
    }
}

/// Checks the shared tables of a scenario of kind `K`: each against its ranges, and the rules
/// between them that hold for every kind.
///
/// # Errors
/// The first offending key.
pub fn validate_shared<K: Kind>(
    chief: &ChiefConfig,
    dynamics: &DynamicsConfig,
    integrator: &IntegratorConfig<K>,
    output: &OutputConfig<K>,
    drag: Option<&DragConfig>,
) -> Result<(), ScenarioError> {
    chief.validate()?;
    integrator.validate()?;
    output.validate()?;
    if output.time_utc == Some(true) && chief.epoch.is_none() {
        return Err(ScenarioError::new(
            "output.time_utc",
            "needs chief.epoch (the instant of t = 0), e.g. epoch = \"2025-03-01T12:00:00 UTC\"",
        ));
    }
    if let Some(d) = drag {
        d.validate()?;
        if dynamics.model.has_drag() {
            d.atmosphere(chief.run_epoch()?.as_ref())?;
        }
    }
    if dynamics.model == Model::Hcw && dynamics.formulation == Formulation::Inertial {
        return Err(ScenarioError::new(
            "dynamics.formulation",
            "\"inertial\" needs a nonlinear model (kepler, j2 or j2_drag), not hcw",
        ));
    }
    Ok(())
}
