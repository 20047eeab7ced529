//! The plan of a sweep: one [`RunPlan`] per point, each point validated once, an error naming
//! the sweep key at fault and the point.

use super::RunPlan;
use crate::scenario::sweep::{blame, Sweep};
use crate::scenario::{Scenario, ScenarioError};

/// A sweep with the plan of every point.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// The expanded sweep.
    pub sweep: Sweep,
    /// The plan of each point, in point order.
    pub plans: Vec<RunPlan>,
}

/// The most memory the plans of a sweep's points may hold together [bytes]. Every point is
/// planned before the first runs, and each plan keeps its deputies' drag (8 bytes a deputy,
/// `swarm.deputies`); its sample times are computed when asked for, not kept. 4 GiB holds
/// about 500 points of 10^6 deputies.
pub const MAX_SWEEP_PLAN_BYTES: u64 = 4 << 30;

/// What the plan of a valid `scenario` keeps in memory [bytes] (see [`MAX_SWEEP_PLAN_BYTES`]):
/// the plan itself and one drag value per deputy. Values out of their range count nothing
/// (planning refuses them, naming the key).
fn planned_bytes(scenario: &Scenario) -> (u64, u64) {
    let deputies = scenario
        .swarm
        .as_ref()
        .map_or(0, |s| s.deputies)
        .min(10_000_000) as u64;
    let bytes = (std::mem::size_of::<RunPlan>() as u64) + 8 * deputies;
    (bytes, deputies)
}

/// The error of a sweep whose plans would hold more than [`MAX_SWEEP_PLAN_BYTES`], if so.
fn check_plan_memory(sweep: &Sweep) -> Result<(), ScenarioError> {
    let mut total = 0u64;
    let mut largest = (0, (0, 0));
    for p in &sweep.points {
        let b = planned_bytes(&p.scenario);
        total = total.saturating_add(b.0);
        if b.0 > largest.1 .0 {
            largest = (p.index, b);
        }
    }
    if total <= MAX_SWEEP_PLAN_BYTES {
        return Ok(());
    }
    let (index, (_, deputies)) = largest;
    Err(ScenarioError::new(
        "sweep",
        format!(
            "has {} points whose plans would hold {:.2} GiB before the first runs, more than \
             the {} GiB allowed (each keeps the drag of its swarm.deputies; the largest, point \
             {index}, {deputies} deputies): sweep fewer points, or fewer deputies per point",
            sweep.points.len(),
            total as f64 / f64::from(1u32 << 30),
            MAX_SWEEP_PLAN_BYTES >> 30,
        ),
    ))
}

impl SweepPlan {
    /// Plans every point of `sweep` (before anything runs).
    ///
    /// # Errors
    /// Plans that would together hold more than [`MAX_SWEEP_PLAN_BYTES`] (refused before any is
    /// made), or the first point whose scenario is invalid, naming the sweep key when the swept
    /// value is at fault.
    pub fn new(sweep: Sweep) -> Result<Self, ScenarioError> {
        check_plan_memory(&sweep)?;
        let plans = sweep
            .points
            .iter()
            .map(|p| {
                RunPlan::new(&p.scenario).map_err(|e| blame(&sweep.keys, &p.values, p.index, e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SweepPlan { sweep, plans })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::parse_sweep;

    const BASE: &str =
        "[chief]\naltitude_km = 500.0\n[swarm]\ndeputies = 10\n[guidance]\nlaw = \"eq41\"\n";

    #[test]
    fn a_point_out_of_range_names_the_sweep_key_and_the_point() {
        let text = format!("{BASE}[sweep]\n\"chief.inclination_deg\" = [0, 200]\n");
        let e = SweepPlan::new(parse_sweep(&text).unwrap()).unwrap_err();
        assert_eq!(e.key, "sweep.\"chief.inclination_deg\"");
        assert!(
            e.message.contains("200") && e.message.contains("point 1"),
            "{e}"
        );
        let ok = format!("{BASE}[sweep]\n\"chief.inclination_deg\" = [0, 90]\n");
        assert_eq!(
            SweepPlan::new(parse_sweep(&ok).unwrap())
                .unwrap()
                .plans
                .len(),
            2
        );
    }
}
