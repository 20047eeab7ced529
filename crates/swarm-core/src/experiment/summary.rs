//! The summary of a run: the contents of `summary.json`, in a fixed key order.
//!
//! Conventions (docs/REPRODUCTION.md): the drift rate is the mean drift divided by the number
//! of orbits run; `mean_delta_v_m_s` is in the `[metrics] delta_v` convention (default: the
//! sum of the absolute LVLH components, which reproduces the paper) and both conventions are
//! always reported; `collision_fraction_final` and `min_pair_distance_m` follow the
//! `[metrics] collision_check` (default: at the samples, the paper's definition). Timing keys
//! end in `time_s`; every other value is a deterministic function of the scenario.

use super::InitialSwarm;
use crate::metrics::{
    BurnAccumulator, CollisionAccumulator, CollisionCheck, DriftAccumulator, DriftConvention,
};
use crate::plan::{ReburnPlan, RunPlan};
use crate::propagation::{DeputyStepper, Formulation};
use crate::scenario::ScheduleName;
use serde::Serialize;

/// The summary of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Number of deputies.
    pub n_deputies: usize,
    /// Orbits run (periods of the initial osculating chief orbit).
    pub orbits: f64,
    /// Output samples per orbit.
    pub samples_per_orbit: u32,
    /// Guidance law name.
    pub law: String,
    /// Dynamics model name.
    pub model: String,
    /// Formulation name.
    pub formulation: String,
    /// Integration method.
    pub method: String,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance [m, m/s].
    pub atol: f64,
    /// Dense output the samples come from (`integrator.dense_output`).
    pub dense_output: String,
    /// Deputies per integration block (`integrator.block_size`).
    pub block_size: usize,
    /// How the deputies step (`integrator.deputy_stepper`: `method` or `adams_pece`).
    pub deputy_stepper: String,
    /// Order of `adams_pece` (absent with `method`).
    pub adams_order: Option<usize>,
    /// Steps of `adams_pece` per sample interval, as used (absent with `method`).
    pub adams_steps_per_sample: Option<usize>,
    /// The chief's tolerance, as used (`integrator.chief_tol`, default `min(rtol, 1e-13)`).
    pub chief_tol: f64,
    /// The largest step of any integrator [s], as used (`integrator.h_max_s`, default a
    /// quarter period, never beyond the run).
    pub h_max_s: f64,
    /// RK4's fixed step [s], as used (`integrator.step_s`, default period / 200; absent with
    /// the adaptive methods).
    pub rk4_step_s: Option<f64>,
    /// Samples per output window (one orbit, fewer for very large swarms): what a failure
    /// loses at most.
    pub window_samples: usize,
    /// Deployment seed.
    pub seed: u64,
    /// Deployment standard deviation [m].
    pub sigma_m: f64,
    /// Spacing name.
    pub spacing: String,
    /// Deputies redrawn to satisfy Eq. 42.
    pub redrawn_for_eq42: usize,
    /// Chief altitude of the semi-major axis [km].
    pub chief_altitude_km: f64,
    /// Chief eccentricity.
    pub chief_eccentricity: f64,
    /// Chief inclination [deg].
    pub chief_inclination_deg: f64,
    /// The instant of t = 0 as ISO 8601 and time scale (absent without `chief.epoch`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub epoch: Option<String>,
    /// Greenwich mean sidereal time at the epoch [deg] (absent without `chief.epoch`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gmst_at_epoch_deg: Option<f64>,
    /// Period of the initial osculating chief orbit [s].
    pub period_s: f64,
    /// Drift convention (`abs_y` or `signed_y`).
    pub drift_convention: String,
    /// Mean drift / orbits [m/orbit], in the drift convention.
    pub drift_rate_m_per_orbit: f64,
    /// Mean drift D-bar (Eq. 1) [m], in the drift convention.
    pub mean_drift_m: f64,
    /// Largest drift of a deputy [m], in the drift convention.
    pub max_drift_m: f64,
    /// Mean drift with max |y| [m].
    pub mean_drift_abs_y_m: f64,
    /// Mean drift with max y [m].
    pub mean_drift_signed_y_m: f64,
    /// Collision distance X [m].
    pub collision_distance_m: f64,
    /// Collision check (`sampled` or `continuous`).
    pub collision_check: String,
    /// CF at the end of the run under the check [0..1].
    pub collision_fraction_final: f64,
    /// CF at the end from the samples only.
    pub collision_fraction_final_sampled: f64,
    /// CF at the end with the continuous check (null if not run).
    pub collision_fraction_final_continuous: Option<f64>,
    /// Deputies that collided under the check.
    pub collided_deputies: usize,
    /// Orbit of the first collision under the check (null: none).
    pub first_collision_orbit: Option<f64>,
    /// Closest approach under the check [m] (null: a single deputy).
    pub min_pair_distance_m: Option<f64>,
    /// Closest approach at the samples [m].
    pub min_pair_distance_sampled_m: Option<f64>,
    /// Closest approach between samples [m] (null if not run).
    pub min_pair_distance_continuous_m: Option<f64>,
    /// Orbit of the closest approach under the check.
    pub min_pair_distance_orbit: Option<f64>,
    /// Delta-V convention (`sum_abs` or `euclidean`).
    pub delta_v_convention: String,
    /// Mean delta-V per deputy [m/s], in the delta-V convention.
    pub mean_delta_v_m_s: f64,
    /// Mean of |dx'| + |dy'| + |dz'| [m/s].
    pub mean_delta_v_sum_abs_m_s: f64,
    /// Mean Euclidean delta-V [m/s].
    pub mean_delta_v_euclidean_m_s: f64,
    /// Largest delta-V of a deputy [m/s], in the delta-V convention.
    pub max_delta_v_m_s: f64,
    /// Chief `1/2 C_d A/m` [m^2/kg] (null without drag).
    pub chief_half_cd_a_over_m_m2_kg: Option<f64>,
    /// Re-burns of `[maneuvers]` (absent without the table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maneuvers: Option<ManeuverSummary>,
    /// `completed`, or `failed after N orbits: why` (the metrics then cover the samples before
    /// the failure).
    pub status: String,
    /// Orbits covered by the metrics.
    pub completed_orbits: f64,
    /// Wall time of the run [s].
    pub wall_time_s: f64,
    /// Part of it spent in the metrics [s].
    pub metrics_time_s: f64,
}

/// The re-burns of a multi-burn run. Delta-V values are in the `[metrics] delta_v` convention
/// unless the key names one; "total" adds the initial burn.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ManeuverSummary {
    /// Law of the re-burns.
    pub law: String,
    /// `argument_of_latitude` or `interval`.
    pub schedule: String,
    /// Arguments of latitude of the burns [deg] (`argument_of_latitude`).
    pub theta_deg: Option<Vec<f64>>,
    /// Every m-th crossing (`argument_of_latitude`).
    pub every_orbits: Option<u32>,
    /// Time between burns [orbits] (`interval`).
    pub interval_orbits: Option<f64>,
    /// Distinct burn times.
    pub burn_epochs: usize,
    /// Re-burns of all deputies together.
    pub burns: u64,
    /// Mean re-burns per deputy.
    pub burns_per_deputy_mean: f64,
    /// Mean delta-V of one re-burn [m/s].
    pub delta_v_per_burn_mean_m_s: f64,
    /// Mean over deputies of the sum of their re-burns [m/s].
    pub reburn_delta_v_per_deputy_mean_m_s: f64,
    /// Largest sum of re-burns of a deputy [m/s].
    pub reburn_delta_v_per_deputy_max_m_s: f64,
    /// Mean over deputies of initial burn + re-burns [m/s].
    pub total_delta_v_per_deputy_mean_m_s: f64,
    /// Largest initial burn + re-burns of a deputy [m/s].
    pub total_delta_v_per_deputy_max_m_s: f64,
    /// `total_delta_v_per_deputy_mean_m_s` with `|dx'| + |dy'| + |dz'|`.
    pub total_delta_v_per_deputy_mean_sum_abs_m_s: f64,
    /// `total_delta_v_per_deputy_mean_m_s` with `|dv|`.
    pub total_delta_v_per_deputy_mean_euclidean_m_s: f64,
    /// Initial burns and re-burns of the whole swarm [m/s].
    pub total_delta_v_swarm_m_s: f64,
}

impl ManeuverSummary {
    fn new(
        r: &ReburnPlan,
        plan: &RunPlan,
        initial: &InitialSwarm,
        reburns: &BurnAccumulator,
    ) -> Self {
        let n = initial.states.len();
        let convention = plan.metrics.delta_v;
        let per_deputy = reburns.delta_v_m_s(convention);
        let total: Vec<f64> = initial
            .delta_v
            .iter()
            .zip(per_deputy)
            .map(|(d, r)| convention.of(d) + r)
            .collect();
        let burns = reburns.total_burns();
        ManeuverSummary {
            law: r.plan.law.name().to_string(),
            schedule: match r.schedule {
                ScheduleName::ArgumentOfLatitude => "argument_of_latitude".into(),
                ScheduleName::Interval => "interval".into(),
            },
            theta_deg: r.theta_deg.clone(),
            every_orbits: r.every_orbits,
            interval_orbits: r.interval_orbits,
            burn_epochs: reburns.epochs(),
            burns,
            burns_per_deputy_mean: burns as f64 / n.max(1) as f64,
            delta_v_per_burn_mean_m_s: per_deputy.iter().sum::<f64>() / (burns.max(1) as f64),
            reburn_delta_v_per_deputy_mean_m_s: mean(per_deputy.iter().copied()),
            reburn_delta_v_per_deputy_max_m_s: per_deputy.iter().copied().fold(0.0, f64::max),
            total_delta_v_per_deputy_mean_m_s: mean(total.iter().copied()),
            total_delta_v_per_deputy_max_m_s: total.iter().copied().fold(0.0, f64::max),
            total_delta_v_per_deputy_mean_sum_abs_m_s: mean(
                initial
                    .delta_v
                    .iter()
                    .zip(reburns.sum_abs_m_s())
                    .map(|(d, r)| d.sum_abs_m_s + r),
            ),
            total_delta_v_per_deputy_mean_euclidean_m_s: mean(
                initial
                    .delta_v
                    .iter()
                    .zip(reburns.euclidean_m_s())
                    .map(|(d, r)| d.euclidean_m_s + r),
            ),
            total_delta_v_swarm_m_s: total.iter().sum(),
        }
    }
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n.max(1) as f64
}

impl Summary {
    /// Assembles the summary of a finished run.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        plan: &RunPlan,
        initial: &InitialSwarm,
        drift: &DriftAccumulator,
        collisions: &CollisionAccumulator,
        reburns: &BurnAccumulator,
        (status, completed_orbits): (String, f64),
        wall_time_s: f64,
        metrics_time_s: f64,
    ) -> Summary {
        let shared = &plan.shared;
        let settings = &shared.settings;
        let metrics = &plan.metrics;
        let swarm = &plan.swarm;
        let orbits = shared.orbits;
        let convention = metrics.drift;
        let drifts = drift.drifts_m(convention);
        let mean_drift = mean(drifts.iter().copied());
        let check = metrics.collision_check;
        let firsts = collisions.first_collision_s(check);
        let first = firsts.iter().copied().fold(f64::INFINITY, f64::min);
        let closest = match check {
            CollisionCheck::Sampled => collisions.closest_sampled(),
            CollisionCheck::Continuous => collisions
                .closest_continuous()
                .or(collisions.closest_sampled()),
        };
        let period = shared.period_s;
        let dv = metrics.delta_v;
        Summary {
            n_deputies: initial.states.len(),
            orbits,
            samples_per_orbit: shared.samples_per_orbit,
            law: plan.law.name().to_string(),
            model: shared.model.name().to_string(),
            formulation: match shared.formulation {
                Formulation::Relative => "relative".into(),
                Formulation::Inertial => "inertial".into(),
            },
            method: settings.method.name().to_string(),
            rtol: settings.rtol,
            atol: settings.atol,
            dense_output: settings.dense_output.name().to_string(),
            block_size: settings.block_size,
            deputy_stepper: match settings.deputy_stepper {
                DeputyStepper::Method => "method".into(),
                DeputyStepper::AdamsPece { .. } => "adams_pece".into(),
            },
            adams_order: match settings.deputy_stepper {
                DeputyStepper::Method => None,
                DeputyStepper::AdamsPece { order, .. } => Some(order),
            },
            adams_steps_per_sample: match settings.deputy_stepper {
                DeputyStepper::Method => None,
                DeputyStepper::AdamsPece {
                    steps_per_sample, ..
                } => Some(steps_per_sample),
            },
            chief_tol: settings.chief_tol,
            h_max_s: settings.h_max_s.min(shared.t_end_s()),
            rk4_step_s: (settings.method == crate::integrate::Method::Rk4)
                .then_some(settings.fixed_step_s),
            window_samples: settings.window_samples,
            seed: swarm.seed,
            sigma_m: swarm.sigma_m,
            spacing: match swarm.spacing {
                crate::deploy::Spacing::Random => "random".into(),
                crate::deploy::Spacing::Eq42 => "eq42".into(),
            },
            redrawn_for_eq42: initial.redrawn,
            // The inputs as given: 60.0 stays 60.0.
            chief_altitude_km: shared.chief.altitude_as_given_km(),
            chief_eccentricity: shared.chief.eccentricity,
            chief_inclination_deg: shared.chief.inclination_deg,
            epoch: shared.epoch.map(|e| e.text()),
            gmst_at_epoch_deg: shared.epoch.map(|e| e.gmst_at_epoch_rad().to_degrees()),
            period_s: period,
            drift_convention: convention.name().into(),
            drift_rate_m_per_orbit: mean_drift / orbits,
            mean_drift_m: mean_drift,
            max_drift_m: drifts.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_drift_abs_y_m: drift.mean_drift_m(DriftConvention::AbsoluteY),
            mean_drift_signed_y_m: drift.mean_drift_m(DriftConvention::SignedY),
            collision_distance_m: metrics.collision_distance_m,
            collision_check: match check {
                CollisionCheck::Sampled => "sampled".into(),
                CollisionCheck::Continuous => "continuous".into(),
            },
            collision_fraction_final: collisions.final_fraction(check),
            collision_fraction_final_sampled: collisions.final_fraction(CollisionCheck::Sampled),
            collision_fraction_final_continuous: collisions
                .is_continuous()
                .then(|| collisions.final_fraction(CollisionCheck::Continuous)),
            collided_deputies: firsts.iter().filter(|t| t.is_finite()).count(),
            first_collision_orbit: first.is_finite().then_some(first / period),
            min_pair_distance_m: closest.map(|c| c.distance_m),
            min_pair_distance_sampled_m: collisions.closest_sampled().map(|c| c.distance_m),
            min_pair_distance_continuous_m: collisions.closest_continuous().map(|c| c.distance_m),
            min_pair_distance_orbit: closest.map(|c| c.t_s / period),
            delta_v_convention: dv.name().into(),
            mean_delta_v_m_s: mean(initial.delta_v.iter().map(|d| dv.of(d))),
            mean_delta_v_sum_abs_m_s: mean(initial.delta_v.iter().map(|d| d.sum_abs_m_s)),
            mean_delta_v_euclidean_m_s: mean(initial.delta_v.iter().map(|d| d.euclidean_m_s)),
            max_delta_v_m_s: initial.delta_v.iter().map(|d| dv.of(d)).fold(0.0, f64::max),
            chief_half_cd_a_over_m_m2_kg: shared
                .chief_dynamics
                .drag
                .map(|d| d.half_cd_a_over_m_m2_kg),
            maneuvers: plan
                .reburns
                .as_ref()
                .map(|r| ManeuverSummary::new(r, plan, initial, reburns)),
            status,
            completed_orbits,
            wall_time_s,
            metrics_time_s,
        }
    }

    /// The summary as pretty JSON (keys in declaration order).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
