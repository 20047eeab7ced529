//! Running scenarios: the experiment (`run`) and plain propagations, without the GIL and
//! interruptible by Ctrl-C.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached;
use crate::scenario::NativeScenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use swarm_core::experiment::{run_experiment, RunError, RunOutput};
use swarm_core::propagation::{propagate_inertial, propagate_swarm, Trajectory};
use swarm_core::scenario::Formulation;

fn output_dict<'py>(
    py: Python<'py>,
    o: RunOutput,
    trajectory: Option<Trajectory>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = o.initial.states.len();
    d.set_item("summary_json", o.summary.to_json())?;
    let nt = o.collision_fraction.len();
    d.set_item(
        "cf_t_s",
        array(
            py,
            o.collision_fraction.iter().map(|p| p.t_s).collect(),
            &[nt],
        )?,
    )?;
    d.set_item(
        "collision_fraction_sampled",
        array(
            py,
            o.collision_fraction.iter().map(|p| p.sampled).collect(),
            &[nt],
        )?,
    )?;
    let continuous: Option<Vec<f64>> = o.collision_fraction.iter().map(|p| p.continuous).collect();
    match continuous {
        Some(c) if nt > 0 => d.set_item("collision_fraction_continuous", array(py, c, &[nt])?)?,
        _ => d.set_item("collision_fraction_continuous", py.None())?,
    }
    d.set_item(
        "deployment_m",
        array(
            py,
            o.initial.deployment_m.iter().flatten().copied().collect(),
            &[n, 3],
        )?,
    )?;
    d.set_item(
        "initial_states",
        array(
            py,
            o.initial.states.iter().flatten().copied().collect(),
            &[n, 6],
        )?,
    )?;
    d.set_item(
        "delta_v_m_s",
        array(
            py,
            o.initial
                .delta_v
                .iter()
                .flat_map(|v| v.vector_m_s)
                .collect(),
            &[n, 3],
        )?,
    )?;
    d.set_item("drift_m", array(py, o.drift_m, &[n])?)?;
    let nd = o.mean_drift_curve_m.len();
    d.set_item(
        "mean_drift_curve_m",
        array(py, o.mean_drift_curve_m, &[nd])?,
    )?;
    d.set_item("first_collision_s", array(py, o.first_collision_s, &[n])?)?;
    trajectory_items(py, &d, trajectory)?;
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

/// Runs the experiment of a scenario; with `keep_trajectories` every sample is returned too.
/// Returns a dict of numpy arrays and the summary as JSON text.
#[pyfunction]
#[pyo3(signature = (scenario, keep_trajectories = false))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &NativeScenario,
    keep_trajectories: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario.inner.clone();
    let result = detached(py, move |cancel| {
        let mut traj = keep_trajectories.then(Trajectory::default);
        let forward = traj
            .as_mut()
            .map(|t| t as &mut dyn swarm_core::propagation::SampleSink);
        let mut progress = |_: f64| !cancel.load(Ordering::SeqCst);
        let r = run_experiment(&s, forward, &mut progress);
        (r, traj)
    })?;
    match result {
        (Ok(o), traj) => output_dict(py, o, traj),
        (Err(RunError::Incomplete { error, partial }), traj) => {
            // The metrics up to the failure travel with the exception as `.partial`.
            let err = errors::swarm_error(py, "IntegrationError", error.to_string());
            let partial = output_dict(py, *partial, traj)?;
            err.value(py).setattr("partial", partial)?;
            Err(err)
        }
        (Err(e), _) => Err(errors::run(py, &e)),
    }
}

/// Propagates the `[[deputy]]` states of a scenario: `t_s`, `states` `(n_t, n, 6)` in LVLH,
/// `chief` `(n_t, 6)` hybrid elements.
#[pyfunction]
pub fn propagate<'py>(py: Python<'py>, scenario: &NativeScenario) -> PyResult<Bound<'py, PyDict>> {
    let prepared = scenario
        .inner
        .prepare()
        .map_err(|e| errors::scenario(py, &e))?;
    let result = detached(py, move |cancel| {
        struct Cancellable<'c> {
            t: Trajectory,
            cancel: &'c std::sync::atomic::AtomicBool,
        }
        impl swarm_core::propagation::SampleSink for Cancellable<'_> {
            fn on_window(
                &mut self,
                w: &swarm_core::propagation::SampleWindow<'_>,
            ) -> Result<(), swarm_core::propagation::SinkError> {
                if self.cancel.load(Ordering::SeqCst) {
                    return Err("cancelled".into());
                }
                self.t.on_window(w)
            }
        }
        let mut sink = Cancellable {
            t: Trajectory::default(),
            cancel,
        };
        let p = &prepared;
        let r = match p.formulation {
            Formulation::Relative => propagate_swarm(&p.problem, &p.settings, &p.times, &mut sink),
            Formulation::Inertial => {
                propagate_inertial(&p.problem, &p.settings, &p.times, &mut sink)
            }
        };
        (r, sink.t)
    })?;
    match result {
        (Ok(report), t) => {
            let d = PyDict::new(py);
            trajectory_items(py, &d, Some(t))?;
            d.set_item("deputy_steps", report.deputies.accepted)?;
            d.set_item("chief_steps", report.chief.accepted)?;
            Ok(d)
        }
        (Err(e), _) => Err(errors::propagation(py, &e)),
    }
}
