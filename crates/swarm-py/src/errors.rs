//! Rust errors as the Python exceptions of `swarmrs.errors`: the class of every error kind is
//! decided here, in [`class_of`], and nowhere else. Every exception carries `kind` (the
//! kind's name), and a failed integration `t_s` and `deputy` (`None` where not known).

use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use swarm_core::error::ErrorKind;
use swarm_core::propagation::Failure;
use swarm_core::scenario::ScenarioError;

/// The `swarmrs.errors` class of each kind (`None`: `KeyboardInterrupt`).
pub fn class_of(kind: ErrorKind) -> Option<&'static str> {
    Some(match kind {
        ErrorKind::Input => "ScenarioError",
        ErrorKind::BelowSurface => "ReentryError",
        ErrorKind::StepSizeUnderflow => "StepSizeUnderflowError",
        ErrorKind::NonFiniteState => "NonFiniteStateError",
        ErrorKind::ErrorEstimate => "ErrorEstimateError",
        ErrorKind::NoFiniteBurn => "NoFiniteBurnError",
        ErrorKind::StepLimit => "StepLimitError",
        ErrorKind::ModelDomain => "ModelDomainError",
        ErrorKind::Output | ErrorKind::Internal => "SwarmError",
        ErrorKind::Cancelled => return None,
    })
}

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

/// The exception of an error of `kind` with `message`, and the failure's time and deputy.
pub fn of_kind(
    py: Python<'_>,
    kind: ErrorKind,
    message: String,
    failure: Option<&Failure>,
) -> PyErr {
    let Some(class) = class_of(kind) else {
        return PyKeyboardInterrupt::new_err("interrupted");
    };
    let err = swarm_error(py, class, message);
    let value = err.value(py);
    // Attributes on a built-in fallback may be refused; the class is what matters then.
    let _ = value.setattr("kind", kind.name());
    if let Some(f) = failure {
        let _ = value.setattr("t_s", f.t_s);
        let _ = value.setattr("deputy", f.deputy());
    }
    err
}

/// A scenario error as `ScenarioError` (a `ValueError`).
pub fn scenario(py: Python<'_>, e: &ScenarioError) -> PyErr {
    of_kind(py, ErrorKind::Input, e.to_string(), None)
}

/// A `ValueError` naming the argument.
pub fn argument(name: &str, message: impl std::fmt::Display) -> PyErr {
    let message = format!("{name}: {message}");
    Python::attach(|py| of_kind(py, ErrorKind::Input, message, None))
}

/// Refuses, as a `MemoryError` naming the key and the estimate, a run whose memory `estimate`
/// exceeds what the machine has free (under any cgroup or ulimit limit), before it starts.
///
/// # Errors
/// The estimate is over the limit.
pub fn check_fits(
    estimate: &swarm_core::plan::MemoryEstimate,
    deputies: (&'static str, usize),
    step_key: &'static str,
) -> PyResult<()> {
    let Some(limit) = swarm_results::limits::MemoryLimit::of_machine() else {
        return Ok(());
    };
    swarm_results::limits::check_memory(
        estimate,
        &limit,
        deputies,
        step_key,
        "a smaller run (fewer deputies, samples or kept samples)",
    )
    .map_err(|e| PyMemoryError::new_err(e.to_string()))
}
