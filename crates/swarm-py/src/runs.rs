//! Running scenarios: the experiment (`run`) and plain propagations, without the GIL and
//! interruptible by Ctrl-C. The arrays are the core's output columns
//! (`swarm_core::experiment::columns`), converted.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached_reporting;
use crate::progress::OrbitProgress;
use crate::scenario::NativeScenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use swarm_core::experiment::{run as run_plan, BurnColumns, RunError, RunOutput};
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, Formulation, FrameConversion, SampleSink, SampleWindow,
    SinkError, Trajectory, TrajectoryFrame,
};

/// The frame called `name` (`"lvlh"` or `"eci"`) for written or returned trajectories.
///
/// # Errors
/// Another name (`ScenarioError` naming `frame`).
pub fn frame_of(name: &str) -> PyResult<TrajectoryFrame> {
    TrajectoryFrame::of_name(name)
        .ok_or_else(|| errors::argument("frame", format!("{name:?}; allowed: \"lvlh\", \"eci\"")))
}

/// What a run streams besides its metrics: the re-burns (always) and every sample (on request).
struct Streamed {
    burns: BurnColumns,
    trajectory: Option<Trajectory>,
}

impl SampleSink for Streamed {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.burns.extend(w.burns());
        match &mut self.trajectory {
            Some(t) => t.on_window(w),
            None => Ok(()),
        }
    }
}

fn flat3(v: &[[f64; 3]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

fn output_dict<'py>(
    py: Python<'py>,
    o: RunOutput,
    streamed: Streamed,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = o.initial.states.len();
    // deputies.csv.
    let c = o.deputy_columns();
    d.set_item(
        "initial_delta_v_m_s",
        array(py, c.initial_delta_v_m_s, &[n])?,
    )?;
    d.set_item("reburn_delta_v_m_s", array(py, c.reburn_delta_v_m_s, &[n])?)?;
    d.set_item("total_delta_v_m_s", array(py, c.total_delta_v_m_s, &[n])?)?;
    d.set_item(
        "reburns",
        array(py, c.reburns.iter().map(|&k| i64::from(k)).collect(), &[n])?,
    )?;
    d.set_item(
        "delta_v_m_s",
        array(py, flat3(&c.delta_v_vector_m_s), &[n, 3])?,
    )?;
    d.set_item(
        "half_cd_a_over_m_m2_kg",
        array(py, o.deputy_half_cd_a_over_m_m2_kg.clone(), &[n])?,
    )?;
    // burns.csv.
    let b = streamed.burns;
    let nb = b.t_s.len();
    d.set_item(
        "burn_orbits",
        array(py, b.orbits(o.summary.period_s), &[nb])?,
    )?;
    d.set_item("burn_t_s", array(py, b.t_s, &[nb])?)?;
    d.set_item(
        "burn_deputy",
        array(
            py,
            b.deputy
                .iter()
                .map(|&j| i64::try_from(j).unwrap_or(i64::MAX))
                .collect(),
            &[nb],
        )?,
    )?;
    d.set_item("burn_chief_theta_deg", array(py, b.chief_theta_deg, &[nb])?)?;
    d.set_item(
        "burn_delta_v_m_s",
        array(py, flat3(&b.delta_v_m_s), &[nb, 3])?,
    )?;
    // summary.json and sweep.csv's metrics.
    d.set_item("summary_json", o.summary.to_json())?;
    d.set_item("sweep_metrics", o.summary.sweep_metrics().to_vec())?;
    // collision_fraction.csv and drift.csv.
    let curves = o.curves();
    let nt = curves.t_s.len();
    d.set_item("cf_t_s", array(py, curves.t_s, &[nt])?)?;
    d.set_item("orbits", array(py, curves.orbit, &[nt])?)?;
    d.set_item(
        "collision_fraction",
        array(py, curves.collision_fraction, &[nt])?,
    )?;
    d.set_item(
        "collision_fraction_sampled",
        array(py, curves.collision_fraction_sampled, &[nt])?,
    )?;
    match curves.collision_fraction_continuous {
        Some(c) if nt > 0 => d.set_item("collision_fraction_continuous", array(py, c, &[nt])?)?,
        _ => d.set_item("collision_fraction_continuous", py.None())?,
    }
    let nd = curves.mean_drift_m.len();
    d.set_item("mean_drift_curve_m", array(py, curves.mean_drift_m, &[nd])?)?;
    // The deployment and the states after the initial burn.
    d.set_item(
        "deployment_m",
        array(py, flat3(&o.initial.deployment_m), &[n, 3])?,
    )?;
    d.set_item(
        "initial_states",
        array(
            py,
            o.initial.states.iter().flatten().copied().collect(),
            &[n, 6],
        )?,
    )?;
    d.set_item("drift_m", array(py, o.drift_m, &[n])?)?;
    d.set_item("first_collision_s", array(py, o.first_collision_s, &[n])?)?;
    trajectory_items(py, &d, streamed.trajectory)?;
    Ok(d)
}

fn trajectory_items(py: Python<'_>, d: &Bound<'_, PyDict>, t: Option<Trajectory>) -> PyResult<()> {
    match t {
        Some(t) => {
            let (nt, n) = (t.t_s.len(), t.n_deputies);
            d.set_item("t_s", array(py, t.t_s, &[nt])?)?;
            d.set_item("states", array(py, t.deputies, &[nt, n, 6])?)?;
            d.set_item(
                "chief",
                array(py, t.chief.iter().flatten().copied().collect(), &[nt, 6])?,
            )?;
        }
        None => {
            d.set_item("t_s", py.None())?;
            d.set_item("states", py.None())?;
            d.set_item("chief", py.None())?;
        }
    }
    Ok(())
}

/// A run error as its exception, by kind.
fn run_error(py: Python<'_>, e: &RunError) -> PyErr {
    errors::of_kind(py, e.kind(), e.to_string(), e.failure())
}

/// Runs the experiment of a scenario (its plan, built when it was loaded); with
/// `keep_trajectories` the samples of `output.trajectory_every` are returned too. Returns a dict of numpy arrays and the
/// summary as JSON text.
///
/// `progress(orbits_done, orbits_total)`, if given, is called from the calling thread with the
/// GIL, about every 20 ms while the run goes on and once at its end, while the run itself holds
/// no GIL; an exception from it cancels the run and is raised.
#[pyfunction]
#[pyo3(signature = (scenario, keep_trajectories = false, progress = None, frame = "lvlh"))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &NativeScenario,
    keep_trajectories: bool,
    progress: Option<Py<PyAny>>,
    frame: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let frame = frame_of(frame)?;
    let plan = scenario.run_plan().map_err(|e| errors::scenario(py, &e))?;
    let n = plan.swarm.deputies;
    let mut estimate = plan.memory_estimate().keeping_curves(&plan.shared);
    if keep_trajectories {
        estimate = estimate.keeping_samples(&plan.shared, n);
    }
    errors::check_fits(&estimate, ("swarm.deputies", n), plan.shared.step_key())?;
    let orbits = plan.shared.times.end_s() / plan.shared.period_s;
    let shown = OrbitProgress::new(orbits, progress);
    let result = detached_reporting(
        py,
        |cancel| {
            let mut streamed = Streamed {
                burns: BurnColumns::default(),
                trajectory: keep_trajectories.then(|| {
                    Trajectory::keeping(plan.shared.trajectory_stride())
                        .in_frame(FrameConversion::new(frame, plan.shared.chief_dynamics))
                }),
            };
            let mut progress = |f: f64| {
                shown.store(f);
                !cancel.load(Ordering::SeqCst)
            };
            let r = run_plan(&plan, Some(&mut streamed), &mut progress);
            (r, streamed)
        },
        &mut |py| shown.tick(py),
    )?;
    match result {
        (Ok(o), streamed) => output_dict(py, o, streamed),
        (Err(e @ (RunError::Incomplete { .. } | RunError::Cancelled { .. })), streamed) => {
            // The metrics up to the failure (or the interrupt) travel with the exception as
            // `.partial`.
            let err = match &e {
                RunError::Incomplete { error, .. } => {
                    errors::of_kind(py, error.kind(), error.to_string(), error.failure())
                }
                _ => run_error(py, &e),
            };
            if let Some(partial) = e.into_partial() {
                let partial = output_dict(py, partial, streamed)?;
                err.value(py).setattr("partial", partial)?;
            }
            Err(err)
        }
        (Err(e), _) => Err(run_error(py, &e)),
    }
}

/// Propagates the `[[deputy]]` states of a scenario: `t_s`, `states` `(n_t, n, 6)` in LVLH,
/// `chief` `(n_t, 6)` hybrid elements. `progress(orbits_done, orbits_total)`, if given, is
/// called as in [`run`], after every window.
#[pyfunction]
#[pyo3(signature = (scenario, progress = None, frame = "lvlh"))]
pub fn propagate<'py>(
    py: Python<'py>,
    scenario: &NativeScenario,
    progress: Option<Py<PyAny>>,
    frame: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let frame = frame_of(frame)?;
    let prepared = scenario
        .propagate_plan()
        .map_err(|e| errors::scenario(py, &e))?;
    let n = prepared.problem.deputies0.len();
    let estimate = prepared
        .memory_estimate()
        .keeping_samples(&prepared.shared, n);
    errors::check_fits(&estimate, ("deputy", n), prepared.shared.step_key())?;
    let t_end_s = prepared.times().end_s();
    let shown = OrbitProgress::new(t_end_s / prepared.period_s(), progress);
    let result = detached_reporting(
        py,
        |cancel| {
            struct Cancellable<'c> {
                t: Trajectory,
                cancel: &'c std::sync::atomic::AtomicBool,
                shown: &'c OrbitProgress,
                t_end_s: f64,
            }
            impl SampleSink for Cancellable<'_> {
                fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
                    if self.cancel.load(Ordering::SeqCst) {
                        return Err("cancelled".into());
                    }
                    self.t.on_window(w)?;
                    if let Some(&t) = w.t_s.last() {
                        self.shown.store(if self.t_end_s > 0.0 {
                            t / self.t_end_s
                        } else {
                            1.0
                        });
                    }
                    Ok(())
                }
            }
            let mut sink = Cancellable {
                t: Trajectory::keeping(prepared.shared.trajectory_stride())
                    .in_frame(FrameConversion::new(frame, prepared.shared.chief_dynamics)),
                cancel,
                shown: &shown,
                t_end_s,
            };
            let p = &prepared;
            let r = match p.formulation() {
                Formulation::Relative => {
                    propagate_swarm(&p.problem, p.settings(), p.times(), &mut sink)
                }
                Formulation::Inertial => {
                    propagate_inertial(&p.problem, p.settings(), p.times(), &mut sink)
                }
            };
            (r, sink.t)
        },
        &mut |py| shown.tick(py),
    )?;
    match result {
        (Ok(report), t) => {
            let d = PyDict::new(py);
            trajectory_items(py, &d, Some(t))?;
            d.set_item("deputy_steps", report.deputies.accepted)?;
            d.set_item("chief_steps", report.chief.accepted)?;
            d.set_item("epoch", prepared.shared.epoch.map(|e| e.text()))?;
            Ok(d)
        }
        (Err(e), _) => Err(errors::of_kind(py, e.kind(), e.to_string(), e.failure())),
    }
}
