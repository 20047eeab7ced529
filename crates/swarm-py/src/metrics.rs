//! The metrics over user arrays: drift and collisions of any sampled trajectory.

use crate::arrays::{array, flat};
use crate::errors::argument;
use crate::gil::{detached, quick};
use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::Ordering;
use swarm_core::metrics::{
    CollisionAccumulator, CollisionCheck, DriftAccumulator, DriftConvention,
};
use swarm_core::samples::Samples;

fn times(t: &PyReadonlyArrayDyn<'_, f64>, nt: usize) -> PyResult<Vec<f64>> {
    let (data, shape) = flat("t_s", t)?;
    if shape != [nt] {
        return Err(argument(
            "t_s",
            format!("expected shape ({nt},), got {shape:?}"),
        ));
    }
    if data.iter().any(|v| !v.is_finite()) || data.windows(2).any(|w| w[1] < w[0]) {
        return Err(argument("t_s", "must be finite and non-decreasing"));
    }
    Ok(data.to_vec())
}

/// Drift of each deputy (Morgan Eq. 1 / Fig. 2) from along-track positions `y` `(n_t, n)` [m]
/// at times `t_s` `(n_t,)`, first orbit `t <= period_s`.
#[pyfunction]
#[pyo3(signature = (y, t_s, period_s, convention = "abs_y"))]
pub fn drift<'py>(
    py: Python<'py>,
    y: PyReadonlyArrayDyn<'py, f64>,
    t_s: PyReadonlyArrayDyn<'py, f64>,
    period_s: f64,
    convention: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let (data, shape) = flat("y", &y)?;
    if shape.len() != 2 {
        return Err(argument(
            "y",
            format!("expected shape (n_t, n), got {shape:?}"),
        ));
    }
    let (nt, n) = (shape[0], shape[1]);
    let t = times(&t_s, nt)?;
    if !(period_s > 0.0 && period_s.is_finite()) {
        return Err(argument("period_s", "must be finite and > 0"));
    }
    let conv = match convention {
        "abs_y" => DriftConvention::AbsoluteY,
        "signed_y" => DriftConvention::SignedY,
        other => {
            return Err(argument(
                "convention",
                format!("'{other}' is not one of abs_y, signed_y"),
            ))
        }
    };
    // The drift is measured from the first orbit's maximum: without a sample there it would
    // be infinite.
    if t.first().is_none_or(|&t0| t0 > period_s) {
        let first = t.first().map_or_else(
            || "there are none".into(),
            |t0| format!("the first is at {t0} s"),
        );
        return Err(argument(
            "t_s",
            format!("needs a sample in the first orbit (t <= period_s = {period_s} s); {first}"),
        ));
    }
    let out = quick(py, || {
        let mut acc = DriftAccumulator::new(n, period_s);
        for k in 0..nt {
            for j in 0..n {
                acc.add(t[k], j, data[k * n + j]);
            }
        }
        acc.drifts_m(conv)
    })?;
    if let Some(j) = out.iter().position(|d| !d.is_finite()) {
        return Err(argument(
            "positions",
            format!(
                "the drift of deputy {j} overflows (the difference of its along-track positions \
                 exceeds the largest float64; |y| must stay below about 8.9e307 m)"
            ),
        ));
    }
    array(py, out, &[n])
}

/// The values (deputies x 6) of one chunk of [`collisions`].
const CHUNK_VALUES: usize = 1 << 20;

/// The largest position [m] or velocity [m/s] component [`collisions`] takes: squared
/// distances of larger ones overflow to infinity (and their differences lose every digit).
const MAX_COLLISION_INPUT: f64 = 1e100;

/// Refuses an array component of `name` beyond [`MAX_COLLISION_INPUT`], naming its index.
fn within_collision_range(name: &str, data: &[f64], unit: &str) -> PyResult<()> {
    match data.iter().position(|v| v.abs() > MAX_COLLISION_INPUT) {
        None => Ok(()),
        Some(i) => Err(argument(
            name,
            format!(
                "value {:e} at flat index {i}; allowed: components within +-1e100 {unit} (the \
                 squared distances of larger ones overflow)",
                data[i]
            ),
        )),
    }
}

/// Collision metrics (Morgan Eqs. 2-3) of positions `(n_t, n, 3)` [m] at `t_s` within
/// `collision_distance_m`; with `velocities` `(n_t, n, 3)` [m/s] the continuous check too.
#[pyfunction]
#[pyo3(signature = (positions, t_s, collision_distance_m = 1.0, velocities = None))]
pub fn collisions<'py>(
    py: Python<'py>,
    positions: PyReadonlyArrayDyn<'py, f64>,
    t_s: PyReadonlyArrayDyn<'py, f64>,
    collision_distance_m: f64,
    velocities: Option<PyReadonlyArrayDyn<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (p, shape) = flat("positions", &positions)?;
    if shape.len() != 3 || shape[2] != 3 {
        return Err(argument(
            "positions",
            format!("expected shape (n_t, n, 3), got {shape:?}"),
        ));
    }
    let (nt, n) = (shape[0], shape[1]);
    within_collision_range("positions", p, "m")?;
    let t = times(&t_s, nt)?;
    if !(collision_distance_m > 0.0 && collision_distance_m.is_finite()) {
        return Err(argument("collision_distance_m", "must be finite and > 0"));
    }
    let v: Option<Vec<f64>> = match &velocities {
        Some(va) => {
            let (vd, vshape) = flat("velocities", va)?;
            if vshape != shape {
                return Err(argument(
                    "velocities",
                    format!("expected shape {shape:?}, got {vshape:?}"),
                ));
            }
            within_collision_range("velocities", vd, "m/s")?;
            Some(vd.to_vec())
        }
        None => None,
    };
    let p = p.to_vec();
    let continuous = v.is_some();
    // In chunks of about 2^20 values, so Ctrl-C stops it between two chunks and the copy in
    // the engine's layout stays small.
    let chunk = (CHUNK_VALUES / (n * 6).max(1)).max(1);
    let acc = detached(py, move |cancel| {
        let mut acc = CollisionAccumulator::new(collision_distance_m, n, continuous);
        let mut states = Vec::with_capacity(chunk.min(nt) * n * 6);
        for k0 in (0..nt).step_by(chunk) {
            if cancel.load(Ordering::Relaxed) {
                break;
            }
            let k1 = (k0 + chunk).min(nt);
            states.clear();
            for i in k0 * n..k1 * n {
                states.extend_from_slice(&p[3 * i..3 * i + 3]);
                match &v {
                    Some(vv) => states.extend_from_slice(&vv[3 * i..3 * i + 3]),
                    None => states.extend_from_slice(&[0.0; 3]),
                }
            }
            if n > 0 {
                acc.add_samples(&Samples::contiguous(&t[k0..k1], &states, n));
            }
        }
        acc
    })?;
    let d = PyDict::new(py);
    let curve = acc.curve();
    d.set_item(
        "collision_fraction_sampled",
        array(
            py,
            curve.iter().map(|c| c.sampled).collect(),
            &[curve.len()],
        )?,
    )?;
    if continuous {
        d.set_item(
            "collision_fraction_continuous",
            array(
                py,
                curve
                    .iter()
                    .map(|c| c.continuous.unwrap_or(c.sampled))
                    .collect(),
                &[curve.len()],
            )?,
        )?;
        d.set_item(
            "first_collision_continuous_s",
            array(
                py,
                acc.first_collision_s(CollisionCheck::Continuous).to_vec(),
                &[n],
            )?,
        )?;
    } else {
        d.set_item("collision_fraction_continuous", py.None())?;
        d.set_item("first_collision_continuous_s", py.None())?;
    }
    d.set_item(
        "first_collision_sampled_s",
        array(
            py,
            acc.first_collision_s(CollisionCheck::Sampled).to_vec(),
            &[n],
        )?,
    )?;
    let closest = |c: Option<swarm_core::metrics::Closest>| {
        c.map(|c| (c.distance_m, c.t_s, c.pair.0, c.pair.1))
    };
    d.set_item("closest_sampled", closest(acc.closest_sampled()))?;
    d.set_item("closest_continuous", closest(acc.closest_continuous()))?;
    Ok(d)
}
