//! Standard exports of returned trajectories: CCSDS OEM files and CZML documents
//! (swarm_results::oem and ::czml format them, as for `swarm-cli run --oem --czml`).

use crate::arrays::{flat, rows};
use crate::errors::{self, argument};
use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use std::path::PathBuf;
use swarm_core::epoch::RunEpoch;
use swarm_results::czml::{self, CzmlPositions};
use swarm_results::oem::{write_file, ExportError};

/// The epoch (`epoch` named if it cannot be read) and the times of a `(n,)` array `t_s`.
fn times(epoch: &str, t_s: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<(RunEpoch, Vec<f64>)> {
    let epoch = RunEpoch::parse(epoch).map_err(|e| argument("epoch", e))?;
    let (t, shape) = flat("t_s", t_s)?;
    if shape.len() != 1 {
        return Err(argument(
            "t_s",
            format!("expected shape (n,), got {shape:?}"),
        ));
    }
    Ok((epoch, t.to_vec()))
}

/// The UTC times `t_s` (n,) seconds after `epoch` (ISO 8601 with a time scale) as ISO 8601
/// with a `Z`, to the nanosecond: the `time_utc` column of `output.time_utc`
/// (`RunEpoch::iso_utc`, leap seconds as second 60).
#[pyfunction]
pub fn iso_utc(epoch: &str, t_s: PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<String>> {
    let (epoch, t) = times(epoch, &t_s)?;
    if let Some(bad) = t.iter().find(|t| !t.is_finite()) {
        return Err(argument(
            "t_s",
            format!("holds {bad}: times must be finite"),
        ));
    }
    Ok(t.iter().map(|&t| epoch.iso_utc(t)).collect())
}

/// An export error as a Python exception: `ScenarioError` naming the argument, or
/// `SwarmError` for a write that failed.
fn export_error(py: Python<'_>, path: &std::path::Path, e: ExportError) -> PyErr {
    match e {
        ExportError::Input(key, why) => argument(&key, why),
        ExportError::Io(e) => errors::of_kind(
            py,
            swarm_core::error::ErrorKind::Output,
            format!("{}: {e}", path.display()),
            None,
        ),
    }
}

/// Writes one object's CCSDS OEM 2.0 file at `path`: `t_s` (n,) seconds after `epoch`
/// (ISO 8601 with a time scale, as `[chief] epoch`), `states` (n, 6) ECI `[m, m/s]`. Returns
/// the path written.
#[pyfunction]
pub fn write_oem<'py>(
    py: Python<'py>,
    path: PathBuf,
    epoch: &str,
    object_name: &str,
    t_s: PyReadonlyArrayDyn<'py, f64>,
    states: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<PathBuf> {
    let (epoch, t) = times(epoch, &t_s)?;
    let s: Vec<[f64; 6]> = rows("states", &states, 6, false)?
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect();
    py.detach(|| write_file(&path, object_name, &epoch, &t, &s))
        .map_err(|e| export_error(py, &path, e))
}

/// Writes a CZML document at `path`: `t_s` (n_t,) seconds after `epoch`, `chief` (n_t, 6) and
/// `states` (n_t, n, 6) ECI `[m, m/s]` (positions are used), and `first_collision_s` (n,)
/// (`inf`: never) or `None`. Returns the path written.
#[pyfunction]
#[pyo3(signature = (path, epoch, t_s, chief, states, first_collision_s = None))]
pub fn write_czml<'py>(
    py: Python<'py>,
    path: PathBuf,
    epoch: &str,
    t_s: PyReadonlyArrayDyn<'py, f64>,
    chief: PyReadonlyArrayDyn<'py, f64>,
    states: PyReadonlyArrayDyn<'py, f64>,
    first_collision_s: Option<PyReadonlyArrayDyn<'py, f64>>,
) -> PyResult<PathBuf> {
    let (epoch, t) = times(epoch, &t_s)?;
    let nt = t.len();
    let chief_m: Vec<[f64; 3]> = rows("chief", &chief, 6, false)?
        .into_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect();
    let (s, shape) = flat("states", &states)?;
    if shape.len() != 3 || shape[0] != nt || shape[2] != 6 {
        return Err(argument(
            "states",
            format!("expected shape ({nt}, n, 6), got {shape:?}"),
        ));
    }
    let n = shape[1];
    let deputies_m: Vec<[f64; 3]> = s.chunks_exact(6).map(|r| [r[0], r[1], r[2]]).collect();
    let first = match &first_collision_s {
        Some(f) => Some(flat("first_collision_s", f)?.0.to_vec()),
        None => None,
    };
    let positions = CzmlPositions {
        t_s: t,
        chief_m,
        deputies_m,
        n_deputies: n,
    };
    py.detach(|| czml::write_file(&path, &epoch, &positions, first.as_deref()))
        .map_err(|e| export_error(py, &path, e))
}
