//! Running scenarios: the experiment (`run`) and plain propagations, without the GIL and
//! interruptible by Ctrl-C.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached;
use crate::scenario::NativeScenario;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use swarm_core::experiment::{run as run_plan, RunError, RunOutput};
use swarm_core::guidance::Burn;
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, SampleSink, SampleWindow, SinkError, Trajectory,
};
use swarm_core::metrics::DeltaVConvention;
use swarm_core::propagation::Formulation;

/// What a run streams besides its metrics: the re-burns (always) and every sample (on request).
struct Streamed {
    burns: Vec<Burn>,
    trajectory: Option<Trajectory>,
}

impl SampleSink for Streamed {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.burns.extend_from_slice(w.burns());
        match &mut self.trajectory {
            Some(t) => t.on_window(w),
            None => Ok(()),
        }
    }
}

fn output_dict<'py>(
    py: Python<'py>,
    o: RunOutput,
    streamed: Streamed,
    convention: DeltaVConvention,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = o.initial.states.len();
    // The deputies.csv columns: the initial burn and the re-burns in the `[metrics] delta_v`
    // convention, their sum, the re-burn count and the drag parameter.
    let initial: Vec<f64> = o.initial.delta_v.iter().map(|dv| convention.of(dv)).collect();
    let reburn = o.reburns.delta_v_m_s(convention).to_vec();
    let total = initial.iter().zip(&reburn).map(|(a, b)| a + b).collect();
    d.set_item("initial_delta_v_m_s", array(py, initial, &[n])?)?;
    d.set_item("reburn_delta_v_m_s", array(py, reburn, &[n])?)?;
    d.set_item("total_delta_v_m_s", array(py, total, &[n])?)?;
    d.set_item(
        "reburns",
        array(
            py,
            o.reburns.count().iter().map(|&c| i64::from(c)).collect(),
            &[n],
        )?,
    )?;
    d.set_item(
        "half_cd_a_over_m_m2_kg",
        array(py, o.deputy_half_cd_a_over_m_m2_kg.clone(), &[n])?,
    )?;
    // burns.csv: one row per re-burn, by time then deputy.
    let burns = &streamed.burns;
    let nb = burns.len();
    d.set_item(
        "burn_t_s",
        array(py, burns.iter().map(|b| b.t_s).collect(), &[nb])?,
    )?;
    d.set_item(
        "burn_deputy",
        array(
            py,
            burns
                .iter()
                .map(|b| i64::try_from(b.deputy).unwrap_or(i64::MAX))
                .collect(),
            &[nb],
        )?,
    )?;
    d.set_item(
        "burn_chief_theta_deg",
        array(
            py,
            burns
                .iter()
                .map(|b| b.chief_theta_rad.to_degrees())
                .collect(),
            &[nb],
        )?,
    )?;
    d.set_item(
        "burn_delta_v_m_s",
        array(
            py,
            burns.iter().flat_map(|b| b.delta_v_m_s).collect(),
            &[nb, 3],
        )?,
    )?;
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

/// Runs the experiment of a scenario; with `keep_trajectories` every sample is returned too.
/// Returns a dict of numpy arrays and the summary as JSON text.
#[pyfunction]
#[pyo3(signature = (scenario, keep_trajectories = false))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &NativeScenario,
    keep_trajectories: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let plan = scenario.run_plan().map_err(|e| errors::scenario(py, &e))?;
    let convention = plan.metrics.delta_v;
    let result = detached(py, move |cancel| {
        let mut streamed = Streamed {
            burns: Vec::new(),
            trajectory: keep_trajectories.then(Trajectory::default),
        };
        let mut progress = |_: f64| !cancel.load(Ordering::SeqCst);
        let r = run_plan(&plan, Some(&mut streamed), &mut progress);
        (r, streamed)
    })?;
    match result {
        (Ok(o), streamed) => output_dict(py, o, streamed, convention),
        (Err(RunError::Incomplete { error, partial }), streamed) => {
            // The metrics up to the failure travel with the exception as `.partial`.
            let err = errors::swarm_error(py, "IntegrationError", error.to_string());
            let partial = output_dict(py, *partial, streamed, convention)?;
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
        .propagate_plan()
        .map_err(|e| errors::scenario(py, &e))?;
    let result = detached(py, move |cancel| {
        struct Cancellable<'c> {
            t: Trajectory,
            cancel: &'c std::sync::atomic::AtomicBool,
        }
        impl SampleSink for Cancellable<'_> {
            fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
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
        let r = match p.formulation() {
            Formulation::Relative => propagate_swarm(&p.problem, p.settings(), p.times(), &mut sink),
            Formulation::Inertial => {
                propagate_inertial(&p.problem, p.settings(), p.times(), &mut sink)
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
