//! Propagate a scenario file from Rust (the README's library example).
//!
//! ```text
//! cargo run --release -p swarm-core --example propagate_scenario -- examples/propagate_nominal.toml
//! ```

use swarm_core::plan::PropagatePlan;
use swarm_core::propagation::{propagate_swarm, Trajectory};
use swarm_core::scenario::deserialize_toml;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "examples/propagate_nominal.toml".into());
    let text = std::fs::read_to_string(&path)?;
    // The plan validates the file once and resolves every default.
    let plan = PropagatePlan::new(&deserialize_toml(&text)?)?;
    let mut trajectory = Trajectory::default(); // or any SampleSink that streams
    let report = propagate_swarm(
        &plan.problem,
        plan.settings(),
        plan.times(),
        &mut trajectory,
    )?;
    let last = trajectory.t_s.len() - 1;
    println!(
        "t = {} s, deputy 0: {:?}",
        trajectory.t_s[last],
        trajectory.deputy(last, 0)
    );
    println!(
        "chief steps {}, deputy-block steps {}",
        report.chief.accepted, report.deputies.accepted
    );
    Ok(())
}
