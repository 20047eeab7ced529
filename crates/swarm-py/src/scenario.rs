//! Scenarios: parsed and validated by swarm-core; a Python dict goes straight into the schema
//! types (serde, through pythonize), TOML text through the file parser, and back out as TOML
//! text or a dict.

use crate::errors;
use pyo3::prelude::*;
use pythonize::Depythonizer;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::sync::Arc;
use swarm_core::plan::{PropagatePlan, RunPlan};
use swarm_core::scenario::{deserialize_from, deserialize_toml, Scenario, ScenarioError};

/// What the engine makes of a scenario, built once when it is loaded.
#[derive(Clone)]
pub(crate) enum Plan {
    /// A deployed swarm (`[swarm]`).
    Run(Arc<RunPlan>),
    /// Given deputies (`[[deputy]]`).
    Propagate(Arc<PropagatePlan>),
    /// Neither: valid tables, nothing to run yet.
    Tables,
}

/// A validated scenario and its plan (the `swarmrs.Scenario` Python class wraps one).
#[pyclass(module = "swarmrs._swarmrs", name = "NativeScenario", frozen)]
#[derive(Clone)]
pub struct NativeScenario {
    pub(crate) inner: Scenario,
    pub(crate) plan: Plan,
}

impl NativeScenario {
    /// Validates `inner` once, planning it if it is a `run` or a `propagate` scenario.
    pub(crate) fn new(inner: Scenario) -> Result<Self, ScenarioError> {
        let plan = if !inner.deputies.is_empty() {
            Plan::Propagate(Arc::new(PropagatePlan::new(&inner)?))
        } else if inner.swarm.is_some() {
            Plan::Run(Arc::new(RunPlan::new(&inner)?))
        } else {
            inner.validate()?;
            Plan::Tables
        };
        Ok(NativeScenario { inner, plan })
    }

    /// The run plan, or the error a run of these tables gives.
    pub(crate) fn run_plan(&self) -> Result<Arc<RunPlan>, ScenarioError> {
        match &self.plan {
            Plan::Run(p) => Ok(p.clone()),
            _ => RunPlan::new(&self.inner).map(Arc::new),
        }
    }

    /// The propagation plan, or the error a propagation of these tables gives.
    pub(crate) fn propagate_plan(&self) -> Result<Arc<PropagatePlan>, ScenarioError> {
        match &self.plan {
            Plan::Propagate(p) => Ok(p.clone()),
            _ => PropagatePlan::new(&self.inner).map(Arc::new),
        }
    }
}

#[pymethods]
impl NativeScenario {
    /// Parses and validates TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        deserialize_toml(text)
            .and_then(NativeScenario::new)
            .map_err(|e| errors::scenario(py, &e))
    }

    /// Validates a dict of tables (read straight into the schema).
    #[staticmethod]
    fn from_dict(py: Python<'_>, tables: &Bound<'_, PyAny>) -> PyResult<Self> {
        tables_of(tables)
            .and_then(NativeScenario::new)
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

    /// `"run"` for a deployed swarm (`[swarm]`), `"propagate"` for given `[[deputy]]` tables.
    fn kind(&self) -> &'static str {
        match self.plan {
            Plan::Propagate(_) => "propagate",
            Plan::Run(_) | Plan::Tables => "run",
        }
    }

    /// Period of the initial osculating chief orbit [s].
    fn period_s(&self) -> f64 {
        self.inner.period_s()
    }
}

/// One sweep point for Python: the values as text, the values as JSON, the scenario as TOML.
/// A dict of tables read straight into the schema type `T` (no range checks: the plan, or the
/// kind's validation, does those); errors name the key as a file's would.
pub fn tables_of<T: DeserializeOwned>(tables: &Bound<'_, PyAny>) -> Result<T, ScenarioError> {
    deserialize_from(&mut Depythonizer::from_object(tables))
}

/// A scenario (any serialisable table set) as TOML text.
pub fn toml_text_of<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<String> {
    toml::to_string(value).map_err(|e| errors::swarm_error(py, "SwarmError", e.to_string()))
}

/// A scenario as JSON text (absent optional keys are `null`; Python drops them).
pub fn json_text_of<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| errors::swarm_error(py, "SwarmError", e.to_string()))
}
