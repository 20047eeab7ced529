//! The swarm experiment of Morgan et al. (Sections II-IV), end to end: deploy the swarm,
//! give every deputy its initial burn by a guidance law, propagate, and measure drift and
//! collisions while the samples stream.
//!
//! ```text
//! scenario -> deployment (seeded) -> burn (guidance law) -> propagation -> metrics -> Summary
//!                                      re-burns ([maneuvers], Section V.B) ^
//! ```

mod summary;

pub use summary::{ManeuverSummary, Summary};

use crate::deploy::{deploy, DeployError, Spacing};
use crate::guidance::{burn_velocity, DeltaV, GuidanceLaw};
use crate::metrics::{
    BurnAccumulator, CfPoint, CollisionAccumulator, CollisionCheck, DriftAccumulator,
    DriftConvention,
};
use crate::propagation::{
    propagate_inertial, propagate_swarm_with_impulses, Body, Failure, ImpulseHook,
    PropagationError, PropagationReport, SampleSink, SampleWindow, SinkError, SwarmProblem,
};
use crate::scenario::{
    CollisionCheckName, Common, DeltaVName, DriftName, Formulation, GuidanceConfig, MetricsConfig,
    Scenario, ScenarioError, SpacingName,
};
use std::time::Instant;

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is invalid.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// The deployment failed.
    #[error("swarm.spacing: {0}")]
    Deploy(#[from] DeployError),
    /// A guidance law has no solution for a deputy.
    #[error("guidance.law: {law} gives no finite burn for deputy {deputy} at {position_m:?} m (an energy law with no real matching speed, or theta0 at a pole for Eqs. 22/34/41: set guidance.tan_theta0_limit)")]
    Guidance {
        /// The law.
        law: GuidanceLaw,
        /// The deputy.
        deputy: usize,
        /// Its position [m].
        position_m: [f64; 3],
    },
    /// The propagation could not start.
    #[error("{0}")]
    Propagation(#[from] PropagationError),
    /// The propagation failed part-way; `partial` holds the metrics of every sample before the
    /// failure (its summary's `status` says what happened).
    #[error("{error}")]
    Incomplete {
        /// What failed.
        error: PropagationError,
        /// The results up to the failure.
        partial: Box<RunOutput>,
    },
    /// Cancelled by the progress callback.
    #[error("cancelled")]
    Cancelled,
}

/// The initial state of a deployed swarm: positions before the burn, states after it, and the
/// burns.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialSwarm {
    /// Positions before the burn [m].
    pub deployment_m: Vec<[f64; 3]>,
    /// LVLH states right after the burn [m, m/s].
    pub states: Vec<[f64; 6]>,
    /// The burns.
    pub delta_v: Vec<DeltaV>,
    /// Deputies redrawn for Eq. 42.
    pub redrawn: usize,
}

/// Everything a run produces besides the samples themselves.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The summary (the contents of summary.json).
    pub summary: Summary,
    /// CF(t), one point per sample.
    pub collision_fraction: Vec<CfPoint>,
    /// The initial swarm.
    pub initial: InitialSwarm,
    /// Drift of each deputy [m] in the scenario's convention.
    pub drift_m: Vec<f64>,
    /// The mean drift after each sample (same times as `collision_fraction`) [m]: the curves of
    /// the paper's Figs. 3-9, panel a.
    pub mean_drift_curve_m: Vec<f64>,
    /// First-collision time of each deputy [s] (infinity: never), under the scenario's check.
    pub first_collision_s: Vec<f64>,
    /// Per-deputy totals of the re-burns (all zero without `[maneuvers]`).
    pub reburns: BurnAccumulator,
    /// `1/2 C_d A/m` of each deputy [m^2/kg] (used only with drag).
    pub deputy_half_cd_a_over_m_m2_kg: Vec<f64>,
    /// Integrator work.
    pub report: PropagationReport,
}

/// Deploys the swarm of `scenario` and applies the initial burn of its guidance law.
///
/// # Errors
/// An invalid scenario, an impossible Eq. 42 spacing, or a law without solution.
pub fn initial_swarm(scenario: &Scenario, common: &Common) -> Result<InitialSwarm, RunError> {
    let swarm = scenario.swarm.clone().unwrap_or_default();
    let guidance = scenario.guidance.clone().unwrap_or_default();
    let law = guidance.law;
    let x = scenario
        .metrics
        .clone()
        .unwrap_or_default()
        .collision_distance_m;
    let spacing = match swarm.spacing {
        SpacingName::Random => Spacing::Random,
        SpacingName::Eq42 => Spacing::Eq42,
    };
    let d = deploy(swarm.deputies, swarm.sigma_m, swarm.seed, spacing, x)?;
    let frame = common
        .chief_dynamics
        .frame(&common.chief0)
        .map_err(|e| PropagationError::from(Failure::of_dynamics(e, 0.0, Body::Chief)))?;
    let mut states = Vec::with_capacity(d.positions_m.len());
    let mut delta_v = Vec::with_capacity(d.positions_m.len());
    for (j, p) in d.positions_m.iter().enumerate() {
        let before = [0.0; 3];
        let v = burn_velocity(law, &common.field, &frame, p, &before, &guidance.options()).ok_or(
            RunError::Guidance {
                law,
                deputy: j,
                position_m: *p,
            },
        )?;
        delta_v.push(DeltaV::between(&before, &v));
        states.push([p[0], p[1], p[2], v[0], v[1], v[2]]);
    }
    Ok(InitialSwarm {
        deployment_m: d.positions_m,
        states,
        delta_v,
        redrawn: d.redrawn,
    })
}

/// The propagation problem of a deployed swarm: the chief and dynamics of `common`, the
/// post-burn states of `initial`, every deputy with the `[drag]` table's properties.
pub fn swarm_problem(scenario: &Scenario, common: &Common, initial: &InitialSwarm) -> SwarmProblem {
    SwarmProblem {
        chief0: common.chief0,
        chief_dynamics: common.chief_dynamics,
        deputy_dynamics: common.deputy_dynamics,
        deputies0: initial.states.clone(),
        deputy_half_cd_a_over_m_m2_kg: scenario.swarm_deputy_half_b(),
    }
}

/// The sink that computes the metrics, forwards samples to an optional extra sink and reports
/// progress.
struct MetricsSink<'f, 'p> {
    drift: DriftAccumulator,
    collisions: CollisionAccumulator,
    forward: Option<&'f mut dyn SampleSink>,
    progress: &'p mut (dyn FnMut(f64) -> bool + Send),
    t_end: f64,
    metrics_s: f64,
    /// Time of the last sample received [s].
    last_t_s: f64,
    /// Mean drift after each sample [m].
    drift_curve: Vec<f64>,
    drift_convention: DriftConvention,
    reburns: BurnAccumulator,
}

impl SampleSink for MetricsSink<'_, '_> {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        let start = Instant::now();
        for k in 0..w.len() {
            let t = w.t_s[k];
            self.drift.add_sample_states(t, w.blocks_at(k));
            self.drift_curve
                .push(self.drift.mean_drift_m(self.drift_convention));
        }
        self.collisions.add_samples(w);
        self.reburns.add(w.burns());
        self.metrics_s += start.elapsed().as_secs_f64();
        if let Some(f) = self.forward.as_deref_mut() {
            f.on_window(w)?;
        }
        let Some(&last) = w.t_s.last() else {
            return Ok(());
        };
        self.last_t_s = last;
        let done = last / self.t_end;
        if (self.progress)(done) {
            Ok(())
        } else {
            Err(Box::new(CancelledError))
        }
    }
}

#[derive(Debug)]
struct CancelledError;
impl std::fmt::Display for CancelledError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("cancelled")
    }
}
impl std::error::Error for CancelledError {}

/// Runs the experiment of `scenario`. Samples go to `forward` as well, if given (e.g. the CLI's
/// `--keep-trajectories` writer); `progress(fraction_done)` is called after every window and
/// cancels the run by returning false.
///
/// # Errors
/// See [`RunError`].
pub fn run_experiment(
    scenario: &Scenario,
    forward: Option<&mut dyn SampleSink>,
    progress: &mut (dyn FnMut(f64) -> bool + Send),
) -> Result<RunOutput, RunError> {
    let start = Instant::now();
    let common = prepare_run(scenario)?;
    let initial = initial_swarm(scenario, &common)?;
    let metrics_cfg = scenario.metrics.clone().unwrap_or_default();
    let n = initial.states.len();
    let problem = swarm_problem(scenario, &common, &initial);
    let continuous = metrics_cfg.collision_check == CollisionCheckName::Continuous;
    let t_end = *common.times.last().unwrap_or(&1.0);
    let mut sink = MetricsSink {
        drift: DriftAccumulator::new(n, common.period_s),
        collisions: CollisionAccumulator::new(metrics_cfg.collision_distance_m, n, continuous),
        forward,
        progress,
        t_end,
        metrics_s: 0.0,
        last_t_s: 0.0,
        drift_curve: Vec::with_capacity(common.times.len()),
        drift_convention: drift_convention(&metrics_cfg),
        reburns: BurnAccumulator::new(n),
    };
    let mut reburns = scenario
        .maneuver_plan(&common)
        .map(|p| crate::guidance::Reburns::new(&p, common.chief0[5]));
    let result = match common.formulation {
        Formulation::Relative => propagate_swarm_with_impulses(
            &problem,
            reburns.as_mut().map(|r| r as &mut dyn ImpulseHook),
            &common.settings,
            &common.times,
            &mut sink,
        ),
        Formulation::Inertial => {
            propagate_inertial(&problem, &common.settings, &common.times, &mut sink)
        }
    };
    let (report, failure) = match result {
        Ok(r) => (r, None),
        Err(PropagationError::Sink(e)) if e.is::<CancelledError>() => {
            return Err(RunError::Cancelled)
        }
        Err(e) => (PropagationReport::default(), Some(e)),
    };
    let wall_time_s = start.elapsed().as_secs_f64();
    let completed_orbits = sink.last_t_s / common.period_s;
    let status = match &failure {
        None => "completed".to_string(),
        Some(e) => format!("failed after {completed_orbits:.3} orbits: {e}"),
    };
    let summary = Summary::new(
        scenario,
        &common,
        &initial,
        &sink.drift,
        &sink.collisions,
        &metrics_cfg,
        &sink.reburns,
        (status, completed_orbits),
        wall_time_s,
        sink.metrics_s,
    );
    let drift_m = sink.drift.drifts_m(drift_convention(&metrics_cfg));
    let check = collision_check(&metrics_cfg);
    let output = RunOutput {
        summary,
        collision_fraction: sink.collisions.curve().to_vec(),
        first_collision_s: sink.collisions.first_collision_s(check).to_vec(),
        drift_m,
        mean_drift_curve_m: sink.drift_curve,
        initial,
        report,
        reburns: sink.reburns,
        deputy_half_cd_a_over_m_m2_kg: problem.deputy_half_cd_a_over_m_m2_kg,
    };
    match failure {
        None => Ok(output),
        Some(error) => Err(RunError::Incomplete {
            error,
            partial: Box::new(output),
        }),
    }
}

/// The shared preparation of a `run` scenario.
///
/// # Errors
/// `[[deputy]]` tables (which belong to `propagate`), no `[swarm]` table, or a value out of
/// range.
pub fn prepare_run(scenario: &Scenario) -> Result<Common, RunError> {
    if !scenario.deputies.is_empty() {
        return Err(ScenarioError::new(
            "deputy",
            "`run` deploys the swarm of [swarm]; [[deputy]] tables belong to `propagate`",
        )
        .into());
    }
    let Some(swarm) = &scenario.swarm else {
        return Err(ScenarioError::new(
            "swarm",
            "the scenario has no [swarm] table (deputies, sigma_m, seed)",
        )
        .into());
    };
    Ok(scenario.prepare_common(swarm.deputies, scenario.chief_half_b())?)
}

/// The drift convention of a metrics table.
pub fn drift_convention(m: &MetricsConfig) -> DriftConvention {
    match m.drift {
        DriftName::AbsY => DriftConvention::AbsoluteY,
        DriftName::SignedY => DriftConvention::SignedY,
    }
}

/// The collision check of a metrics table.
pub fn collision_check(m: &MetricsConfig) -> CollisionCheck {
    match m.collision_check {
        CollisionCheckName::Sampled => CollisionCheck::Sampled,
        CollisionCheckName::Continuous => CollisionCheck::Continuous,
    }
}

/// The delta-V of one burn in a metrics table's convention [m/s].
pub fn delta_v_value(m: &MetricsConfig, dv: &DeltaV) -> f64 {
    match m.delta_v {
        DeltaVName::SumAbs => dv.sum_abs_m_s,
        DeltaVName::Euclidean => dv.euclidean_m_s,
    }
}

/// The law of a guidance table (default when absent).
pub fn law_of(g: &Option<GuidanceConfig>) -> GuidanceLaw {
    g.clone().unwrap_or_default().law
}
