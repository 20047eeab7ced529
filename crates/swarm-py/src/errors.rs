//! Rust errors as the Python exceptions of `swarmrs.errors` (`SwarmError` and its subclasses
//! `ScenarioError(ValueError)`, `IntegrationError(RuntimeError)`).

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use swarm_core::experiment::RunError;
use swarm_core::propagation::PropagationError;
use swarm_core::scenario::ScenarioError;

/// An instance of `swarmrs.errors.<class>` carrying `message`.
pub fn swarm_error(py: Python<'_>, class: &str, message: String) -> PyErr {
    let made = py
        .import("swarmrs.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|cls| cls.call1((message.clone(),)));
    match made {
        Ok(instance) => PyErr::from_value(instance),
        // The package is not importable (the native module used alone): plain built-ins.
        Err(_) if class == "ScenarioError" => PyValueError::new_err(message),
        Err(_) => PyRuntimeError::new_err(message),
    }
}

/// A scenario error as `ScenarioError` (a `ValueError`).
pub fn scenario(py: Python<'_>, e: &ScenarioError) -> PyErr {
    swarm_error(py, "ScenarioError", e.to_string())
}

/// A propagation error as `IntegrationError` (a `RuntimeError`).
pub fn propagation(py: Python<'_>, e: &PropagationError) -> PyErr {
    swarm_error(py, "IntegrationError", e.to_string())
}

/// A run error: bad input as `ScenarioError`, a failed integration as `IntegrationError`,
/// cancellation as `KeyboardInterrupt`.
pub fn run(py: Python<'_>, e: &RunError) -> PyErr {
    match e {
        RunError::Scenario(s) => scenario(py, s),
        RunError::Deploy(_) | RunError::Guidance { .. } => {
            swarm_error(py, "ScenarioError", e.to_string())
        }
        RunError::Propagation(p) => propagation(py, p),
        RunError::Incomplete { .. } => swarm_error(py, "IntegrationError", e.to_string()),
        RunError::Cancelled => PyKeyboardInterrupt::new_err("interrupted"),
    }
}

/// A `ValueError` naming the argument.
pub fn argument(name: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {message}"))
}
