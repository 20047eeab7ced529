//! The plan of a sweep: one [`RunPlan`] per point, each point validated once, an error naming
//! the sweep key at fault and the point.

use super::RunPlan;
use crate::scenario::sweep::{blame, Sweep};
use crate::scenario::ScenarioError;

/// A sweep with the plan of every point.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// The expanded sweep.
    pub sweep: Sweep,
    /// The plan of each point, in point order.
    pub plans: Vec<RunPlan>,
}

impl SweepPlan {
    /// Plans every point of `sweep` (before anything runs).
    ///
    /// # Errors
    /// The first point whose scenario is invalid, naming the sweep key when the swept value is
    /// at fault.
    pub fn new(sweep: Sweep) -> Result<Self, ScenarioError> {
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
