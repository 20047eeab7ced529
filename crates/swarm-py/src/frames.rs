//! Frame and element conversions over arrays of states.

use crate::arrays::{array, rows};
use crate::errors::argument;
use crate::gil::quick;
use nalgebra::Vector3;
use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use swarm_core::constants::MU_EARTH_M3_S2;
use swarm_core::dynamics::{ChiefDynamics, Gravity, GravityField};
use swarm_core::frames::{
    eci_to_elements, eci_to_hybrid as to_hybrid, eci_to_lvlh as to_lvlh, elements_to_eci,
    hybrid_to_eci as from_hybrid, lvlh_to_eci as from_lvlh, lvlh_to_eci_rotation, CartesianState,
    ClassicalElements,
};

fn gravity(model: &str) -> PyResult<GravityField> {
    match model {
        "kepler" | "hcw" => Ok(GravityField::earth(Gravity::Kepler)),
        "j2" => Ok(GravityField::earth(Gravity::J2)),
        other => Err(argument(
            "model",
            format!("'{other}' is not one of kepler, j2 (the force model of the frame rates)"),
        )),
    }
}

fn flat6(v: impl IntoIterator<Item = [f64; 6]>) -> Vec<f64> {
    v.into_iter().flatten().collect()
}

/// `out` (rows of six values) if every value is finite; else a `ScenarioError` naming the first
/// row of `name` without a finite conversion and `why` such rows have none. No NaN leaves.
fn finite(name: &str, out: Vec<f64>, why: &str) -> PyResult<Vec<f64>> {
    match out
        .chunks_exact(6)
        .position(|row| row.iter().any(|v| !v.is_finite()))
    {
        None => Ok(out),
        Some(k) => Err(argument(
            name,
            format!("row {k} has no finite conversion ({why})"),
        )),
    }
}

/// Why an ECI state has no elements.
const DEGENERATE_STATE: &str =
    "a degenerate state: zero position, or a velocity parallel to the position (r x v = 0)";
/// Why elements have no finite state.
const EXTREME_ELEMENTS: &str = "values too large or too small to represent";

/// Classical elements `(n, 6)` `[a_m, e, inc_rad, raan_rad, argp_rad, nu_rad]` to ECI states
/// `(n, 6)` `[x_m, y_m, z_m, vx_m_s, vy_m_s, vz_m_s]`.
#[pyfunction]
pub fn classical_to_eci<'py>(
    py: Python<'py>,
    elements: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = rows("elements", &elements, 6, false)?;
    for (k, e) in r.iter().enumerate() {
        if !(e[0] > 0.0 && (0.0..1.0).contains(&e[1])) {
            return Err(argument(
                "elements",
                format!(
                    "row {k}: need a_m > 0 and 0 <= e < 1, got a_m = {}, e = {}",
                    e[0], e[1]
                ),
            ));
        }
    }
    let out = quick(py, || {
        flat6(r.iter().map(|e| {
            let el = ClassicalElements {
                a_m: e[0],
                e: e[1],
                inc_rad: e[2],
                raan_rad: e[3],
                argp_rad: e[4],
                nu_rad: e[5],
            };
            elements_to_eci(&el, MU_EARTH_M3_S2).to_array()
        }))
    })?;
    array(
        py,
        finite("elements", out, EXTREME_ELEMENTS)?,
        &[r.len(), 6],
    )
}

/// ECI states `(n, 6)` to classical elements `(n, 6)` (see [`classical_to_eci`]).
#[pyfunction]
pub fn eci_to_classical<'py>(
    py: Python<'py>,
    states: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = rows("states", &states, 6, false)?;
    let out = quick(py, || {
        flat6(r.iter().map(|s| {
            let e = eci_to_elements(&state(s), MU_EARTH_M3_S2);
            [e.a_m, e.e, e.inc_rad, e.raan_rad, e.argp_rad, e.nu_rad]
        }))
    })?;
    array(py, finite("states", out, DEGENERATE_STATE)?, &[r.len(), 6])
}

/// ECI states `(n, 6)` to hybrid elements `(n, 6)` `[r_m, vx_m_s, h_m2_s, raan_rad, inc_rad,
/// argl_rad]`.
#[pyfunction]
pub fn eci_to_hybrid<'py>(
    py: Python<'py>,
    states: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = rows("states", &states, 6, false)?;
    let out = quick(py, || flat6(r.iter().map(|s| to_hybrid(&state(s)))))?;
    array(py, finite("states", out, DEGENERATE_STATE)?, &[r.len(), 6])
}

/// Hybrid elements `(n, 6)` to ECI states `(n, 6)`.
#[pyfunction]
pub fn hybrid_to_eci<'py>(
    py: Python<'py>,
    hybrid: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = rows("hybrid", &hybrid, 6, false)?;
    for (k, x) in r.iter().enumerate() {
        if !(x[0] > 0.0 && x[2] > 0.0) {
            return Err(argument(
                "hybrid",
                format!("row {k}: need r_m > 0 and h_m2_s > 0"),
            ));
        }
    }
    let out = quick(py, || {
        flat6(
            r.iter()
                .map(|x| from_hybrid(&[x[0], x[1], x[2], x[3], x[4], x[5]]).to_array()),
        )
    })?;
    array(py, finite("hybrid", out, EXTREME_ELEMENTS)?, &[r.len(), 6])
}

/// The chief's ECI state, LVLH-to-ECI rotation and frame angular velocity (Morgan Eqs. 51-53)
/// under `model`.
fn chief_frame(chief: &[f64], model: &str) -> PyResult<Frame> {
    let c = state(chief);
    let x = to_hybrid(&c);
    let f = ChiefDynamics {
        field: gravity(model)?,
        drag: None,
    }
    .frame(&x)
    .map_err(|e| argument("chief", e))?;
    let rot = lvlh_to_eci_rotation(x[3], x[4], x[5]);
    let omega = Vector3::new(f.omega_x_rad_s, 0.0, f.omega_z_rad_s);
    if !(x.iter().all(|v| v.is_finite())
        && rot.iter().all(|v| v.is_finite())
        && omega.iter().all(|v| v.is_finite()))
    {
        return Err(argument(
            "chief",
            format!("has no LVLH frame ({DEGENERATE_STATE})"),
        ));
    }
    Ok((c, rot, omega))
}

/// The deputies' rows and the chief's frame, for the LVLH conversions.
type Frame = (CartesianState, nalgebra::Matrix3<f64>, Vector3<f64>);
fn chief_and_deputies(
    chief: &PyReadonlyArrayDyn<'_, f64>,
    deputies: &PyReadonlyArrayDyn<'_, f64>,
    model: &str,
) -> PyResult<(Vec<Vec<f64>>, Frame)> {
    let c = rows("chief", chief, 6, true)?;
    if c.len() != 1 {
        return Err(argument("chief", "expected one state of shape (6,)"));
    }
    let d = rows("deputies", deputies, 6, false)?;
    Ok((d, chief_frame(&c[0], model)?))
}

/// Deputies' ECI states `(n, 6)` to their LVLH states relative to the chief's ECI state `(6,)`,
/// with the frame rotating as the chief's force model `model` dictates.
#[pyfunction]
#[pyo3(signature = (chief, deputies, model = "j2"))]
pub fn eci_to_lvlh<'py>(
    py: Python<'py>,
    chief: PyReadonlyArrayDyn<'py, f64>,
    deputies: PyReadonlyArrayDyn<'py, f64>,
    model: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let (d, (cs, rot, omega)) = chief_and_deputies(&chief, &deputies, model)?;
    let out = quick(py, || {
        flat6(d.iter().map(|s| to_lvlh(&cs, &rot, &omega, &state(s))))
    })?;
    array(
        py,
        finite("deputies", out, EXTREME_ELEMENTS)?,
        &[d.len(), 6],
    )
}

/// Deputies' LVLH states `(n, 6)` to ECI, the inverse of [`eci_to_lvlh`].
#[pyfunction]
#[pyo3(signature = (chief, deputies, model = "j2"))]
pub fn lvlh_to_eci<'py>(
    py: Python<'py>,
    chief: PyReadonlyArrayDyn<'py, f64>,
    deputies: PyReadonlyArrayDyn<'py, f64>,
    model: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let (d, (cs, rot, omega)) = chief_and_deputies(&chief, &deputies, model)?;
    let out = quick(py, || {
        flat6(d.iter().map(|s| {
            from_lvlh(&cs, &rot, &omega, &[s[0], s[1], s[2], s[3], s[4], s[5]]).to_array()
        }))
    })?;
    array(
        py,
        finite("deputies", out, EXTREME_ELEMENTS)?,
        &[d.len(), 6],
    )
}

/// An ECI state from a row of six values (rows are checked for their width).
fn state(row: &[f64]) -> CartesianState {
    CartesianState::from_array(&std::array::from_fn(|k| row[k]))
}
