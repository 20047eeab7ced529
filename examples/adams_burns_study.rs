//! Accuracy and cost of the Adams deputy stepper in multi-burn runs (a bench script for
//! docs/BENCHMARKS.md, section 6):
//!
//! ```text
//! cargo run --release -p swarm-tests --example adams_burns_study -- examples/multiburn.toml [deputies] [orbits]
//! ```
//!
//! Runs the scenario's re-burns (its `[maneuvers]`) on its first `deputies` deputies (default
//! 50) for `orbits` orbits (default: the file's) with each deputy stepper at the scenario's
//! tolerances, and compares every sample with a reference run (DOP853, rtol 1e-13, atol
//! 1e-10, chief 1e-13): the largest position difference, the largest difference of a re-burn's
//! delta-V, the deputies' right-hand-side evaluations per orbit and the wall time (one run on
//! the machine's threads, indicative only).

use std::time::Instant;
use swarm_core::propagation::{DeputyStepper, PropagationSettings, Trajectory};
use swarm_tests::{max_position_gap_m, run_with_reburns};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "examples/multiburn.toml".into());
    let mut text = std::fs::read_to_string(&path)?;
    let n: usize = args.next().map_or(Ok(50), |s| s.parse())?;
    if let Some(o) = args.next() {
        // The file's `orbits = ...` line (of [output], the only table with that key).
        let orbits: f64 = o.parse()?;
        text = text
            .lines()
            .map(|l| {
                if l.trim_start().starts_with("orbits") {
                    format!("orbits = {orbits:?}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
    }
    let orbits = swarm_core::scenario::parse_scenario(&text)?.output.orbits;
    let run = |adjust: &dyn Fn(&mut PropagationSettings)| {
        let start = Instant::now();
        let (t, report) = run_with_reburns(&text, n, adjust);
        (t, report, start.elapsed().as_secs_f64())
    };
    let (reference, _, _) = run(&|s| {
        s.deputy_stepper = DeputyStepper::Method;
        (s.rtol, s.atol, s.chief_tol) = (1e-13, 1e-10, 1e-13);
    });
    let burn_gap = |t: &Trajectory| {
        assert_eq!(t.burns.len(), reference.burns.len(), "burn counts differ");
        t.burns
            .iter()
            .zip(&reference.burns)
            .map(|(a, b)| {
                assert_eq!(a.t_s, b.t_s, "burn times differ");
                (0..3)
                    .map(|k| (a.delta_v_m_s[k] - b.delta_v_m_s[k]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    println!(
        "{n} deputies of {path}, {orbits} orbits, {} re-burns; reference DOP853 rtol 1e-13",
        reference.burns.len()
    );
    println!("| deputy stepper | RHS evaluations/orbit | wall [s] | max position error [m] | max re-burn delta-V error [m/s] |");
    println!("|---|---|---|---|---|");
    let mut steppers = vec![("dop853 (error control)".to_string(), DeputyStepper::Method)];
    for (order, steps_per_sample) in [(10, 1), (9, 2)] {
        steppers.push((
            format!("adams_pece order {order}, {steps_per_sample} step(s)/sample"),
            DeputyStepper::AdamsPece {
                order,
                steps_per_sample,
            },
        ));
    }
    for (label, stepper) in steppers {
        let (t, report, wall) = run(&|s| s.deputy_stepper = stepper);
        let rhs = report.deputies.rhs_evaluations as f64 / (report.blocks as f64 * orbits);
        println!(
            "| {label} | {rhs:.0} | {wall:.3} | {:.2e} | {:.2e} |",
            max_position_gap_m(&t, &reference),
            burn_gap(&t)
        );
    }
    Ok(())
}
