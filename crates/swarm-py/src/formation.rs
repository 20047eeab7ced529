//! Vadali et al.'s formation scenarios and their closed-loop simulation (`swarm-cli
//! formation`), without the GIL and interruptible by Ctrl-C.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached_reporting;
use crate::progress::OrbitProgress;
use crate::scenario::{json_text_of, tables_of, toml_text_of};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use swarm_core::control::columns::cost_per_year_m2_s3;
use swarm_core::control::scenario::{parse_formation_scenario, FormationScenario};
use swarm_core::control::simulation::{Sample, SimulationResult};
use swarm_core::control::summary::FormationSummary;

/// A validated formation scenario (the `swarmrs.FormationScenario` Python class wraps one).
#[pyclass(module = "swarmrs._swarmrs", name = "NativeFormationScenario", frozen)]
#[derive(Clone)]
pub struct NativeFormationScenario {
    pub(crate) inner: FormationScenario,
}

#[pymethods]
impl NativeFormationScenario {
    /// Parses and validates TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        parse_formation_scenario(text)
            .map(|inner| NativeFormationScenario { inner })
            .map_err(|e| errors::scenario(py, &e))
    }

    /// Validates a dict of tables (read straight into the schema).
    #[staticmethod]
    fn from_dict(py: Python<'_>, tables: &Bound<'_, PyAny>) -> PyResult<Self> {
        tables_of::<FormationScenario>(tables)
            .and_then(|inner| inner.validate().map(|()| NativeFormationScenario { inner }))
            .map_err(|e| errors::scenario(py, &e))
    }

    /// The scenario as TOML text (every key, defaults included).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        toml_text_of(py, &self.inner)
    }

    /// The scenario as JSON text (every key, defaults included).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        json_text_of(py, &self.inner)
    }

    /// `"controlled"` with a `[control]` table, `"free"` without.
    fn mode(&self) -> &'static str {
        if self.inner.control.is_some() {
            "controlled"
        } else {
            "free"
        }
    }

    /// The chief's mean period `2 pi / n0` [s] (the unit of `output.orbits`).
    fn period_s(&self) -> f64 {
        self.inner.period_s()
    }
}

/// `(n_t, n, 6)` array of a per-sample, per-deputy state.
fn per_sample<'py>(
    py: Python<'py>,
    r: &SimulationResult,
    pick: impl Fn(&Sample) -> &[[f64; 6]],
) -> PyResult<Bound<'py, PyAny>> {
    let data = r
        .samples
        .iter()
        .flat_map(|s| pick(s).iter().flatten().copied())
        .collect();
    array(py, data, &[r.samples.len(), r.deputies.len(), 6])
}

/// The result as a dict: the summary as JSON text (the CLI's summary.json), the samples of
/// cost.csv as `(n_t,)` / `(n_t, n)` arrays, the control history of controls.csv as
/// `(n_h,)` / `(n_h, n, 3)` arrays, and the states of states.csv as `(n_t, n, 6)` arrays (true,
/// filtered and reference LVLH states).
fn result_dict<'py>(
    py: Python<'py>,
    s: &FormationScenario,
    r: &SimulationResult,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = r.deputies.len();
    let nt = r.samples.len();
    d.set_item("summary_json", FormationSummary::new(s, r).to_json())?;
    let t: Vec<f64> = r.samples.iter().map(|x| x.t_s).collect();
    let cost: Vec<f64> = r
        .samples
        .iter()
        .flat_map(|x| x.cost_m2_s3.iter().copied())
        .collect();
    // cost.csv's extrapolation to a year at t (0 at t = 0).
    let yearly: Vec<f64> = r
        .samples
        .iter()
        .flat_map(|x| {
            x.cost_m2_s3
                .iter()
                .map(move |c| cost_per_year_m2_s3(*c, x.t_s))
        })
        .collect();
    d.set_item("t_s", array(py, t, &[nt])?)?;
    d.set_item("cost_m2_s3", array(py, cost, &[nt, n])?)?;
    d.set_item("cost_per_year_m2_s3", array(py, yearly, &[nt, n])?)?;
    // The history holds every deputy at each update, in deputy order.
    let nh = r.history.len().checked_div(n).unwrap_or(0);
    d.set_item(
        "control_t_s",
        array(
            py,
            r.history.iter().step_by(n.max(1)).map(|h| h.t_s).collect(),
            &[nh],
        )?,
    )?;
    d.set_item(
        "control_m_s2",
        array(
            py,
            r.history.iter().flat_map(|h| h.total_m_s2).collect(),
            &[nh, n, 3],
        )?,
    )?;
    d.set_item(
        "feedforward_m_s2",
        array(
            py,
            r.history.iter().flat_map(|h| h.feedforward_m_s2).collect(),
            &[nh, n, 3],
        )?,
    )?;
    d.set_item("states", per_sample(py, r, |x| &x.relative)?)?;
    d.set_item("filtered_states", per_sample(py, r, |x| &x.filtered)?)?;
    d.set_item("reference_states", per_sample(py, r, |x| &x.reference)?)?;
    Ok(d)
}

/// Runs the closed-loop (or free) simulation of a formation scenario; returns a dict of numpy
/// arrays and the summary as JSON text.
///
/// `progress(orbits_done, orbits_total)`, if given, is called as in [`crate::runs::run`].
#[pyfunction]
#[pyo3(signature = (scenario, progress = None))]
pub fn run_formation<'py>(
    py: Python<'py>,
    scenario: &NativeFormationScenario,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario.inner.clone();
    let sim = s.prepare().map_err(|e| errors::scenario(py, &e))?;
    let shown = OrbitProgress::new(sim.duration_s / s.period_s(), progress);
    let result = detached_reporting(
        py,
        |cancel| {
            sim.run_with_progress(&mut |f| {
                shown.store(f);
                !cancel.load(Ordering::SeqCst)
            })
        },
        &mut |py| shown.tick(py),
    )?;
    match result {
        Ok(r) => result_dict(py, &s, &r),
        Err(e) => Err(errors::of_kind(py, e.kind(), e.to_string(), e.failure())),
    }
}
