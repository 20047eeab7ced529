//! The swarm experiment of Morgan et al. (Sections II-IV), end to end: deploy the swarm,
//! give every deputy its initial burn by a guidance law, propagate, and measure drift and
//! collisions while the samples stream.
//!
//! ```text
//! scenario -> deployment (seeded) -> burn (guidance law) -> propagation -> metrics -> Summary
//!                                      re-burns ([maneuvers], Section V.B) ^
//! ```

mod columns;
mod summary;

pub use columns::{
    header, BurnColumns, Curves, DeputyColumns, BURN_COLUMNS, COLLISION_FRACTION_COLUMNS,
    COLLISION_FRACTION_SAMPLED_COLUMN, DEPLOYMENT_COLUMNS, DEPUTY_COLUMNS, DRIFT_COLUMNS,
    SWEEP_METRICS,
};
pub use summary::{ManeuverSummary, Summary};

use crate::deploy::{deploy, DeployError};
use crate::error::ErrorKind;
use crate::guidance::{BurnLaw, DeltaV, GuidanceLaw};
use crate::metrics::{
    BurnAccumulator, CfPoint, CollisionAccumulator, CollisionCheck, DeltaVConvention,
    DriftAccumulator, DriftConvention,
};
use crate::plan::RunPlan;
use crate::propagation::{
    propagate_inertial, propagate_swarm_with_impulses, Body, Failure, Formulation, ImpulseHook,
    PropagationError, PropagationReport, SampleSink, SampleWindow, SinkError, SwarmProblem,
};
use crate::scenario::{Scenario, ScenarioError};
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
    /// Cancelled by the progress callback; `partial` holds the metrics of every sample before
    /// the cancellation (its summary's `status` says when).
    #[error("cancelled")]
    Cancelled {
        /// The results up to the cancellation.
        partial: Box<RunOutput>,
    },
}

impl RunError {
    /// The class of the error: input errors (the scenario, the deployment, the initial burn)
    /// or the failure of the run.
    pub fn kind(&self) -> ErrorKind {
        match self {
            RunError::Scenario(_) | RunError::Deploy(_) | RunError::Guidance { .. } => {
                ErrorKind::Input
            }
            RunError::Propagation(e) | RunError::Incomplete { error: e, .. } => e.kind(),
            RunError::Cancelled { .. } => ErrorKind::Cancelled,
        }
    }

    /// The metrics up to the failure or cancellation, if the run got that far.
    pub fn partial(&self) -> Option<&RunOutput> {
        match self {
            RunError::Incomplete { partial, .. } | RunError::Cancelled { partial } => Some(partial),
            _ => None,
        }
    }

    /// The same, taken out of the error.
    pub fn into_partial(self) -> Option<RunOutput> {
        match self {
            RunError::Incomplete { partial, .. } | RunError::Cancelled { partial } => {
                Some(*partial)
            }
            _ => None,
        }
    }

    /// The integration failure (what, when, which spacecraft), if the run failed in one.
    pub fn failure(&self) -> Option<&Failure> {
        match self {
            RunError::Propagation(e) | RunError::Incomplete { error: e, .. } => e.failure(),
            _ => None,
        }
    }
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
    /// CF(t), one point per sample (empty when the curves were streamed, [`run_streaming`]).
    pub collision_fraction: Vec<CfPoint>,
    /// The initial swarm.
    pub initial: InitialSwarm,
    /// Drift of each deputy [m] in the scenario's convention.
    pub drift_m: Vec<f64>,
    /// The mean drift after each sample (same times as `collision_fraction`) [m]: the curves of
    /// the paper's Figs. 3-9, panel a (empty when streamed).
    pub mean_drift_curve_m: Vec<f64>,
    /// First-collision time of each deputy [s] (infinity: never), under the scenario's check.
    pub first_collision_s: Vec<f64>,
    /// Per-deputy totals of the re-burns (all zero without `[maneuvers]`).
    pub reburns: BurnAccumulator,
    /// `1/2 C_d A/m` of each deputy [m^2/kg] (used only with drag).
    pub deputy_half_cd_a_over_m_m2_kg: Vec<f64>,
    /// Integrator work.
    pub report: PropagationReport,
    /// The collision check of the run (`[metrics] collision_check`).
    pub collision_check: CollisionCheck,
    /// The delta-V convention of the run (`[metrics] delta_v`).
    pub delta_v_convention: DeltaVConvention,
}

/// Deploys the swarm of `plan` and applies the initial burn of its guidance law.
///
/// # Errors
/// An impossible Eq. 42 spacing, or a law without solution.
pub fn initial_swarm(plan: &RunPlan) -> Result<InitialSwarm, RunError> {
    let swarm = &plan.swarm;
    let x = plan.metrics.collision_distance_m;
    let d = deploy(swarm.deputies, swarm.sigma_m, swarm.seed, swarm.spacing, x)?;
    let shared = &plan.shared;
    let frame = shared
        .chief_dynamics
        .frame(&shared.chief0)
        .map_err(|e| PropagationError::from(Failure::of_dynamics(e, 0.0, Body::Chief)))?;
    let burn = BurnLaw {
        law: plan.law,
        options: plan.guidance_options,
        field: shared.field,
    };
    let mut states = Vec::with_capacity(d.positions_m.len());
    let mut delta_v = Vec::with_capacity(d.positions_m.len());
    for (j, p) in d.positions_m.iter().enumerate() {
        let b = burn
            .burn(&frame, &[p[0], p[1], p[2], 0.0, 0.0, 0.0])
            .map_err(|_| RunError::Guidance {
                law: plan.law,
                deputy: j,
                position_m: *p,
            })?;
        let v = b.velocity_m_s;
        delta_v.push(b.delta_v);
        states.push([p[0], p[1], p[2], v[0], v[1], v[2]]);
    }
    Ok(InitialSwarm {
        deployment_m: d.positions_m,
        states,
        delta_v,
        redrawn: d.redrawn,
    })
}

/// The propagation problem of a deployed swarm: the chief and dynamics of `plan`, the
/// post-burn states of `initial`, every deputy with its planned drag.
pub fn swarm_problem(plan: &RunPlan, initial: &InitialSwarm) -> SwarmProblem {
    SwarmProblem {
        chief0: plan.shared.chief0,
        chief_dynamics: plan.shared.chief_dynamics,
        deputy_dynamics: plan.shared.deputy_dynamics,
        deputies0: initial.states.clone(),
        deputy_half_cd_a_over_m_m2_kg: plan.deputy_half_cd_a_over_m_m2_kg.clone(),
    }
}

/// The sink that computes the metrics, forwards samples to an optional extra sink and reports
/// progress.
struct MetricsSink<'f, 'c, 'p> {
    drift: DriftAccumulator,
    collisions: CollisionAccumulator,
    forward: Option<&'f mut dyn SampleSink>,
    /// Where the curves go as they are made (else they are kept).
    curves: Option<&'c mut dyn CurveSink>,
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

impl SampleSink for MetricsSink<'_, '_, '_> {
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
        if let Some(c) = self.curves.as_deref_mut() {
            c.on_curve_points(self.collisions.curve(), &self.drift_curve)?;
            self.collisions.clear_curve();
            self.drift_curve.clear();
        }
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

/// Runs the experiment of `scenario`: [`RunPlan::new`] (which validates it) and [`run`].
///
/// # Errors
/// See [`RunError`].
pub fn run_experiment(
    scenario: &Scenario,
    forward: Option<&mut dyn SampleSink>,
    progress: &mut (dyn FnMut(f64) -> bool + Send),
) -> Result<RunOutput, RunError> {
    run(&RunPlan::new(scenario)?, forward, progress)
}

/// Receives the per-sample curves of a run (CF and mean drift, the paper's Figs. 3-9) window
/// by window as they are made, so that a run need not hold them ([`run_streaming`]).
pub trait CurveSink: Send {
    /// The points of the samples just measured: CF and the mean drift [m] after each (the same
    /// samples, in time order).
    ///
    /// # Errors
    /// The sink's error, which stops the run.
    fn on_curve_points(&mut self, cf: &[CfPoint], mean_drift_m: &[f64]) -> Result<(), SinkError>;
}

/// Runs the experiment of `plan`. Samples go to `forward` as well, if given (e.g. the CLI's
/// `--keep-trajectories` writer); `progress(fraction_done)` is called after every window and
/// cancels the run by returning false.
///
/// # Errors
/// See [`RunError`].
pub fn run(
    plan: &RunPlan,
    forward: Option<&mut dyn SampleSink>,
    progress: &mut (dyn FnMut(f64) -> bool + Send),
) -> Result<RunOutput, RunError> {
    run_streaming(plan, forward, None, progress)
}

/// [`run`], with the curves sent to `curves` as they are made instead of kept: the output's
/// `collision_fraction` and `mean_drift_curve_m` are then empty, and the run's memory does not
/// grow with its number of samples.
///
/// # Errors
/// See [`RunError`].
pub fn run_streaming(
    plan: &RunPlan,
    forward: Option<&mut dyn SampleSink>,
    curves: Option<&mut dyn CurveSink>,
    progress: &mut (dyn FnMut(f64) -> bool + Send),
) -> Result<RunOutput, RunError> {
    let start = Instant::now();
    let shared = &plan.shared;
    let initial = initial_swarm(plan)?;
    let n = initial.states.len();
    let problem = swarm_problem(plan, &initial);
    let metrics = &plan.metrics;
    let continuous = metrics.collision_check == CollisionCheck::Continuous;
    let t_end = shared.times.end_s();
    let mut sink = MetricsSink {
        drift: DriftAccumulator::new(n, shared.period_s),
        collisions: CollisionAccumulator::new(metrics.collision_distance_m, n, continuous),
        forward,
        progress,
        t_end,
        metrics_s: 0.0,
        last_t_s: 0.0,
        // Kept for the caller, or one window's worth for `curves`.
        drift_curve: Vec::with_capacity(if curves.is_some() {
            shared.settings.window_samples.min(shared.times.len())
        } else {
            shared.times.len()
        }),
        curves,
        drift_convention: metrics.drift,
        reburns: BurnAccumulator::new(n),
    };
    let mut reburns = plan.reburn_hook();
    let result = match shared.formulation {
        Formulation::Relative => propagate_swarm_with_impulses(
            &problem,
            reburns.as_mut().map(|r| r as &mut dyn ImpulseHook),
            &shared.settings,
            shared.times,
            &mut sink,
        ),
        Formulation::Inertial => {
            propagate_inertial(&problem, &shared.settings, shared.times, &mut sink)
        }
    };
    let (report, failure, cancelled) = match result {
        Ok(r) => (r, None, false),
        Err(PropagationError::Sink(e)) if e.is::<CancelledError>() => {
            (PropagationReport::default(), None, true)
        }
        Err(e) => (PropagationReport::default(), Some(e), false),
    };
    let wall_time_s = start.elapsed().as_secs_f64();
    let completed_orbits = sink.last_t_s / shared.period_s;
    let status = match &failure {
        None if cancelled => format!("cancelled after {completed_orbits:.3} orbits"),
        None => "completed".to_string(),
        Some(e) => format!("failed after {completed_orbits:.3} orbits: {e}"),
    };
    let summary = Summary::new(
        plan,
        &initial,
        &sink.drift,
        &sink.collisions,
        &sink.reburns,
        (status, completed_orbits),
        wall_time_s,
        sink.metrics_s,
    );
    let drift_m = sink.drift.drifts_m(metrics.drift);
    let output = RunOutput {
        summary,
        collision_fraction: sink.collisions.curve().to_vec(),
        first_collision_s: sink
            .collisions
            .first_collision_s(metrics.collision_check)
            .to_vec(),
        drift_m,
        mean_drift_curve_m: sink.drift_curve,
        initial,
        report,
        reburns: sink.reburns,
        deputy_half_cd_a_over_m_m2_kg: problem.deputy_half_cd_a_over_m_m2_kg,
        collision_check: metrics.collision_check,
        delta_v_convention: metrics.delta_v,
    };
    match failure {
        None if cancelled => Err(RunError::Cancelled {
            partial: Box::new(output),
        }),
        None => Ok(output),
        Some(error) => Err(RunError::Incomplete {
            error,
            partial: Box::new(output),
        }),
    }
}
