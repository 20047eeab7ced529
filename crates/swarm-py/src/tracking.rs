//! Morgan et al.'s Section V.C tracking campaign (`swarm-cli track`) without the GIL: the
//! scenario, its run, and the numbers of summary.json, cases.csv and history.csv as arrays.
//! Nothing is recomputed here: the cases table is read from the core's [`TrackingSummary`] and
//! the history from the flights' [`HistoryRow`]s, as the CLI writes them.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached;
use crate::scenario::{json_text_of, tables_of, toml_text_of};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use swarm_core::error::ErrorKind;
use swarm_core::tracking::summary::CaseSummary;
use swarm_core::tracking::{
    parse_tracking_scenario, run_tracking_with_progress, HistoryRow, PreparedTracking,
    TrackingError, TrackingOutput, TrackingScenario, TrackingSummary,
};

/// A validated tracking scenario (the `swarmrs.TrackingScenario` Python class wraps one).
#[pyclass(module = "swarmrs._swarmrs", name = "NativeTrackingScenario", frozen)]
#[derive(Clone)]
pub struct NativeTrackingScenario {
    pub(crate) inner: TrackingScenario,
}

impl NativeTrackingScenario {
    fn prepared(&self, py: Python<'_>) -> PyResult<PreparedTracking> {
        self.inner.prepare().map_err(|e| errors::scenario(py, &e))
    }
}

#[pymethods]
impl NativeTrackingScenario {
    /// Parses and validates TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        parse_tracking_scenario(text)
            .map(|inner| NativeTrackingScenario { inner })
            .map_err(|e| errors::scenario(py, &e))
    }

    /// Parses and validates JSON text (the form of a Python dict).
    #[staticmethod]
    fn from_dict(py: Python<'_>, tables: &Bound<'_, PyAny>) -> PyResult<Self> {
        tables_of::<TrackingScenario>(tables)
            .and_then(|inner| inner.validate().map(|()| NativeTrackingScenario { inner }))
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

    /// Period of the initial osculating chief orbit [s] (the unit of `output.orbits`).
    fn period_s(&self, py: Python<'_>) -> PyResult<f64> {
        Ok(self.prepared(py)?.flight.period_s)
    }

    /// The deputies' LVLH positions at t = 0 [m] (given, or drawn by `reference.swarm`).
    fn positions_m(&self) -> Vec<[f64; 3]> {
        self.inner.positions_m()
    }

    /// The cases in run order: `(reference, drag, controlled, errors)`.
    fn cases(&self, py: Python<'_>) -> PyResult<Vec<(&'static str, bool, bool, bool)>> {
        Ok(self
            .prepared(py)?
            .cases
            .iter()
            .map(|c| (c.reference.name(), c.drag, c.controlled, c.errors))
            .collect())
    }
}

/// The columns of cases.csv, one entry per case, from the summary (as the CLI writes them):
/// the means over the deputies whose flight succeeded and the free drift of the same reference
/// and drag setting (NaN where the free flight was not flown).
fn cases_dict<'py>(py: Python<'py>, s: &TrackingSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let nc = s.cases.len();
    let f64_col = |g: &dyn Fn(&CaseSummary) -> f64| {
        array(py, s.cases.iter().map(g).collect::<Vec<f64>>(), &[nc])
    };
    let i64_col = |g: &dyn Fn(&CaseSummary) -> usize| {
        array(
            py,
            s.cases.iter().map(|c| g(c) as i64).collect::<Vec<i64>>(),
            &[nc],
        )
    };
    let bool_col = |g: &dyn Fn(&CaseSummary) -> bool| {
        array(py, s.cases.iter().map(g).collect::<Vec<bool>>(), &[nc])
    };
    d.set_item("case", i64_col(&|c| c.case)?)?;
    d.set_item(
        "reference",
        s.cases
            .iter()
            .map(|c| c.reference.name())
            .collect::<Vec<_>>(),
    )?;
    d.set_item("drag", bool_col(&|c| c.drag)?)?;
    d.set_item("controlled", bool_col(&|c| c.controlled)?)?;
    d.set_item("errors", bool_col(&|c| c.errors)?)?;
    d.set_item("flights_ok", i64_col(&|c| c.flights_ok)?)?;
    d.set_item(
        "delta_v_per_orbit_m_s",
        f64_col(&|c| c.mean.delta_v_per_orbit_m_s)?,
    )?;
    d.set_item(
        "delta_v_sum_abs_per_orbit_m_s",
        f64_col(&|c| c.mean.delta_v_sum_abs_per_orbit_m_s)?,
    )?;
    d.set_item("delta_v_total_m_s", f64_col(&|c| c.mean.delta_v_total_m_s)?)?;
    d.set_item("impulses_fired", i64_col(&|c| c.mean.impulses_fired)?)?;
    d.set_item(
        "rms_position_error_m",
        f64_col(&|c| c.mean.rms_position_error_m)?,
    )?;
    d.set_item(
        "max_position_error_m",
        f64_col(&|c| c.mean.max_position_error_m)?,
    )?;
    d.set_item(
        "final_position_error_m",
        f64_col(&|c| c.mean.final_position_error_m)?,
    )?;
    d.set_item(
        "deviation_rate_m_per_orbit",
        f64_col(&|c| c.mean.deviation_rate_m_per_orbit)?,
    )?;
    d.set_item(
        "eq1_drift_m_per_orbit",
        f64_col(&|c| c.mean.eq1_drift_m_per_orbit)?,
    )?;
    let free = |c: &CaseSummary| s.free_drift_of(c);
    d.set_item(
        "free_deviation_rate_m_per_orbit",
        f64_col(&|c| free(c).map_or(f64::NAN, |d| d.deviation_rate_m_per_orbit))?,
    )?;
    d.set_item(
        "free_eq1_drift_m_per_orbit",
        f64_col(&|c| free(c).map_or(f64::NAN, |d| d.eq1_drift_m_per_orbit))?,
    )?;
    Ok(d)
}

/// The rows of history.csv as columns: per flight (case, deputy) that succeeded, in case then
/// deputy order, one row per control instant.
fn history_dict<'py>(py: Python<'py>, out: &TrackingOutput) -> PyResult<Bound<'py, PyDict>> {
    let mut case = Vec::new();
    let mut deputy = Vec::new();
    let mut rows: Vec<&HistoryRow> = Vec::new();
    for (c, j, h) in out.history_rows() {
        case.push(c as i64);
        deputy.push(j as i64);
        rows.push(h);
    }
    let n = rows.len();
    let d = PyDict::new(py);
    d.set_item("history_case", array(py, case, &[n])?)?;
    d.set_item("history_deputy", array(py, deputy, &[n])?)?;
    d.set_item(
        "history_t_s",
        array(py, rows.iter().map(|h| h.t_s).collect(), &[n])?,
    )?;
    d.set_item(
        "history_argl_rad",
        array(py, rows.iter().map(|h| h.argl_rad).collect(), &[n])?,
    )?;
    d.set_item(
        "history_reference_states",
        array(py, rows.iter().flat_map(|h| h.reference).collect(), &[n, 6])?,
    )?;
    d.set_item(
        "history_states",
        array(py, rows.iter().flat_map(|h| h.deputy).collect(), &[n, 6])?,
    )?;
    d.set_item(
        "history_delta_v_m_s",
        array(
            py,
            rows.iter().flat_map(|h| h.delta_v_m_s).collect(),
            &[n, 3],
        )?,
    )?;
    d.set_item(
        "history_cumulative_delta_v_m_s",
        array(
            py,
            rows.iter().map(|h| h.cumulative_delta_v_m_s).collect(),
            &[n],
        )?,
    )?;
    Ok(d)
}

/// The result as a dict: `summary_json` (the CLI's summary.json), `cases` (the columns of
/// cases.csv) and, when the scenario keeps the history, the `history_*` columns of history.csv
/// (`None` otherwise).
fn result_dict<'py>(
    py: Python<'py>,
    s: &TrackingScenario,
    p: &PreparedTracking,
    out: &TrackingOutput,
    status: String,
) -> PyResult<Bound<'py, PyDict>> {
    let summary = TrackingSummary::new(s, p, out, status);
    let d = PyDict::new(py);
    d.set_item("summary_json", summary.to_json())?;
    d.set_item("cases", cases_dict(py, &summary)?)?;
    if p.flight.keep_history {
        d.update(history_dict(py, out)?.as_mapping())?;
    }
    Ok(d)
}

/// Runs every case of a tracking scenario (the flights in parallel, the GIL released); returns
/// a dict of numpy arrays and the summary as JSON text. A reference or controller that cannot
/// be built raises `ScenarioError`, a chief that cannot be integrated `IntegrationError`; failed
/// flights raise `IntegrationError` with the others (the CLI's summary with its `failed: ...`
/// status) as the result dict in `.partial`.
///
/// Ctrl-C stops it once the flights in the air land (no new flight starts) and raises
/// `KeyboardInterrupt`.
#[pyfunction]
pub fn run_tracking<'py>(
    py: Python<'py>,
    scenario: &NativeTrackingScenario,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario.inner.clone();
    let prepared = scenario.prepared(py)?;
    errors::check_fits(
        &prepared.memory_estimate(),
        ("reference.positions_m", prepared.positions_m.len()),
        "output.orbits",
    )?;
    // `detached` gives the panic handling and the signal checks; its flag stops the flights.
    let result = detached(py, |cancel| {
        run_tracking_with_progress(&prepared, &|_, _| {}, cancel)
    })?;
    match result {
        Ok(out) => result_dict(py, &s, &prepared, &out, out.status()),
        Err(TrackingError::Incomplete { partial }) => {
            let status = partial.status();
            let kind = partial
                .failures
                .first()
                .map_or(ErrorKind::Internal, |f| f.error.kind());
            let failure = partial.failures.first().and_then(|f| f.error.failure());
            let err = errors::of_kind(py, kind, format!("track run: {status}"), failure);
            let d = result_dict(py, &s, &prepared, &partial, status)?;
            err.value(py).setattr("partial", d)?;
            Err(err)
        }
        // Bad input (a reference without an Eq. 41 solution, a controller that cannot be
        // designed) and failed runs alike by their kind.
        Err(e) if !e.kind().is_runtime() => Err(errors::of_kind(py, e.kind(), e.to_string(), None)),
        Err(e) => Err(errors::of_kind(
            py,
            e.kind(),
            format!("track run failed: {e}"),
            e.failure(),
        )),
    }
}
