//! The guidance laws over arrays of deputy positions.

use crate::arrays::{array, rows};
use crate::errors::{argument, swarm_error};
use crate::gil::quick;
use numpy::PyReadonlyArrayDyn;
use pyo3::prelude::*;
use swarm_core::dynamics::{ChiefDynamics, Gravity, GravityField};
use swarm_core::guidance::{
    burn_velocity, DeltaV, GuidanceLaw, GuidanceOptions, KeplerianEnergyFrame,
};

/// The laws: `[(name, equation alias or "")]`.
#[pyfunction]
pub fn law_names() -> Vec<(String, String)> {
    GuidanceLaw::ALL
        .iter()
        .map(|l| {
            (
                l.name().to_string(),
                l.equation_alias().unwrap_or("").to_string(),
            )
        })
        .collect()
}

/// The velocities right after the burn of `law` for deputies at LVLH `positions` `(n, 3)` [m]
/// with velocities `velocities_before` `(n, 3)` [m/s], for a chief with hybrid elements
/// `chief` `(6,)`: `(velocities (n, 3), delta_v_sum_abs (n,), delta_v_euclidean (n,))`.
#[pyfunction]
#[pyo3(signature = (law, chief, positions, velocities_before, model = "j2", keplerian_energy_frame = "paper", tan_theta0_limit = f64::INFINITY))]
#[allow(clippy::too_many_arguments)]
pub fn burn<'py>(
    py: Python<'py>,
    law: &str,
    chief: PyReadonlyArrayDyn<'py, f64>,
    positions: PyReadonlyArrayDyn<'py, f64>,
    velocities_before: PyReadonlyArrayDyn<'py, f64>,
    model: &str,
    keplerian_energy_frame: &str,
    tan_theta0_limit: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let law = GuidanceLaw::from_name(law).ok_or_else(|| {
        argument(
            "law",
            format!(
                "unknown guidance law '{law}' (allowed: {})",
                GuidanceLaw::ALLOWED_NAMES
            ),
        )
    })?;
    let field = match model {
        "kepler" | "hcw" => GravityField::earth(Gravity::Kepler),
        "j2" => GravityField::earth(Gravity::J2),
        other => {
            return Err(argument(
                "model",
                format!("'{other}' is not one of kepler, j2"),
            ))
        }
    };
    let frame_option = match keplerian_energy_frame {
        "paper" => KeplerianEnergyFrame::Paper,
        "actual" => KeplerianEnergyFrame::Actual,
        other => {
            return Err(argument(
                "keplerian_energy_frame",
                format!("'{other}' is not one of paper, actual"),
            ))
        }
    };
    if tan_theta0_limit.is_nan() || tan_theta0_limit <= 0.0 {
        return Err(argument("tan_theta0_limit", "must be > 0"));
    }
    let c = rows("chief", &chief, 6, true)?;
    if c.len() != 1 {
        return Err(argument(
            "chief",
            "expected the hybrid elements of one chief, shape (6,)",
        ));
    }
    let x = [c[0][0], c[0][1], c[0][2], c[0][3], c[0][4], c[0][5]];
    let p = rows("positions", &positions, 3, false)?;
    let v = rows("velocities_before", &velocities_before, 3, false)?;
    if v.len() != p.len() {
        return Err(argument(
            "velocities_before",
            format!("has {} rows, positions has {}", v.len(), p.len()),
        ));
    }
    let frame = ChiefDynamics { field, drag: None }
        .frame(&x)
        .map_err(|e| argument("chief", e))?;
    let opts = GuidanceOptions {
        keplerian_energy_frame: frame_option,
        tan_theta0_limit,
    };
    let n = p.len();
    let results: Vec<Option<([f64; 3], DeltaV)>> = quick(py, || {
        p.iter()
            .zip(&v)
            .map(|(pj, vj)| {
                let pos = [pj[0], pj[1], pj[2]];
                let before = [vj[0], vj[1], vj[2]];
                burn_velocity(law, &field, &frame, &pos, &before, &opts)
                    .map(|after| (after, DeltaV::between(&before, &after)))
            })
            .collect()
    })?;
    let mut vel = Vec::with_capacity(3 * n);
    let mut sum_abs = Vec::with_capacity(n);
    let mut euclid = Vec::with_capacity(n);
    for (j, r) in results.into_iter().enumerate() {
        let Some((after, dv)) = r else {
            return Err(swarm_error(
                py,
                "ScenarioError",
                format!("positions: {law} gives no finite burn for row {j}"),
            ));
        };
        vel.extend_from_slice(&after);
        sum_abs.push(dv.sum_abs_m_s);
        euclid.push(dv.euclidean_m_s);
    }
    Ok((
        array(py, vel, &[n, 3])?,
        array(py, sum_abs, &[n])?,
        array(py, euclid, &[n])?,
    ))
}
