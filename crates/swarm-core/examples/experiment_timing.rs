//! Where the time of an experiment goes (a bench script for docs/BENCHMARKS.md):
//!
//! ```text
//! cargo run --release -p swarm-core --example experiment_timing -- examples/nominal.toml [orbits]
//! ```
//!
//! Runs the scenario three times end to end (best of 3), then its propagation alone with the
//! samples discarded, and prints wall times and the metrics' share.

use std::time::Instant;
use swarm_core::experiment::{initial_swarm, run, swarm_problem};
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{propagate_swarm, SampleSink, SampleWindow, SinkError};
use swarm_core::scenario::parse_scenario;

struct Discard;
impl SampleSink for Discard {
    fn on_window(&mut self, _w: &SampleWindow<'_>) -> Result<(), SinkError> {
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "examples/nominal.toml".into());
    let mut scenario = parse_scenario(&std::fs::read_to_string(&path)?)?;
    if let Some(o) = args.next() {
        scenario.output.orbits = o.parse()?;
    }
    let plan = RunPlan::new(&scenario)?;
    let threads = rayon::current_num_threads();
    let mut best = (f64::INFINITY, 0.0);
    for _ in 0..3 {
        let out = run(&plan, None, &mut |_| true)?;
        if out.summary.wall_time_s < best.0 {
            best = (out.summary.wall_time_s, out.summary.metrics_time_s);
        }
    }
    let common = &plan.shared;
    let initial = initial_swarm(&plan)?;
    let n = initial.states.len();
    let problem = swarm_problem(&plan, &initial);
    let mut prop = f64::INFINITY;
    let mut report = None;
    for _ in 0..3 {
        let start = Instant::now();
        let r = propagate_swarm(&problem, &common.settings, common.times, &mut Discard)?;
        prop = prop.min(start.elapsed().as_secs_f64());
        report = Some(r);
    }
    let r = report.expect("ran");
    println!(
        "scenario {path}: {n} deputies, {} orbits, {threads} threads",
        scenario.output.orbits
    );
    println!("| end to end [s] | metrics [s] | propagation alone [s] | deputy-block steps/orbit | chief steps/orbit |");
    println!("|---|---|---|---|---|");
    println!(
        "| {:.3} | {:.3} | {prop:.3} | {:.1} | {:.1} |",
        best.0,
        best.1,
        r.deputies.accepted as f64 / (r.blocks as f64 * scenario.output.orbits),
        r.chief.accepted as f64 / scenario.output.orbits
    );
    Ok(())
}
