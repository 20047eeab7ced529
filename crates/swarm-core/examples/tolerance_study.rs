//! Accuracy of a long run against the integration tolerance (a bench script for
//! docs/BENCHMARKS.md):
//!
//! ```text
//! cargo run --release -p swarm-core --example tolerance_study -- examples/nominal.toml [deputies] [orbits]
//! ```
//!
//! Propagates the scenario's swarm (its first `deputies` deputies, default 50) at rtol from
//! 1e-8 to 1e-12 (atol = 1e3 x rtol) and compares every sample with a reference run at
//! rtol 1e-13: the largest position difference over the run and the drift rate. Then the same
//! comparison for the scenario's own settings with each deputy stepper (DOP853 with error
//! control, fixed-step Adams PECE of several orders and steps per sample).

use std::time::Instant;
use swarm_core::experiment::{initial_swarm, swarm_problem};
use swarm_core::metrics::{DriftAccumulator, DriftConvention};
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{propagate_swarm, DeputyStepper, PropagationSettings, Trajectory};
use swarm_core::scenario::parse_scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "examples/nominal.toml".into());
    let mut scenario = parse_scenario(&std::fs::read_to_string(&path)?)?;
    let n: usize = args.next().map_or(Ok(50), |s| s.parse())?;
    if let Some(o) = args.next() {
        scenario.output.orbits = o.parse()?;
    }
    let plan = RunPlan::new(&scenario)?;
    let common = &plan.shared;
    let initial = initial_swarm(&plan)?;
    let mut problem = swarm_problem(&plan, &initial);
    problem.deputies0.truncate(n);
    problem.deputy_half_cd_a_over_m_m2_kg.truncate(n);
    let run_with =
        |s: &PropagationSettings| -> Result<(Trajectory, f64, f64), Box<dyn std::error::Error>> {
            let mut t = Trajectory::default();
            let start = Instant::now();
            let r = propagate_swarm(&problem, s, common.times, &mut t)?;
            let wall = start.elapsed().as_secs_f64();
            Ok((
                t,
                wall,
                r.deputies.accepted as f64 / (r.blocks as f64 * scenario.output.orbits),
            ))
        };
    let run = |rtol: f64| {
        let mut s = common.settings.clone();
        s.rtol = rtol;
        s.atol = rtol * 1e3;
        s.chief_tol = std::env::var("CHIEF_TOL").map_or(rtol, |v| v.parse().unwrap());
        s.deputy_stepper = DeputyStepper::Method;
        run_with(&s)
    };
    let drift_rate = |t: &Trajectory| {
        let mut d = DriftAccumulator::new(n, common.period_s);
        for k in 0..t.t_s.len() {
            for j in 0..n {
                d.add(t.t_s[k], j, t.deputy(k, j)[1]);
            }
        }
        d.mean_drift_m(DriftConvention::AbsoluteY) / scenario.output.orbits
    };
    let (reference, _, _) = run(1e-13)?;
    let reference_rate = drift_rate(&reference);
    println!("{n} deputies of {path}, {} orbits; reference rtol 1e-13: drift rate {reference_rate:.6} m/orbit", scenario.output.orbits);
    println!(
        "| rtol | block steps/orbit | wall [s] | max position error [m] | drift rate [m/orbit] |"
    );
    println!("|---|---|---|---|---|");
    let worst_error = |t: &Trajectory| {
        let mut worst: f64 = 0.0;
        for k in 0..t.t_s.len() {
            for j in 0..n {
                let (a, b) = (t.deputy(k, j), reference.deputy(k, j));
                worst = worst.max(
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt(),
                );
            }
        }
        worst
    };
    for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12] {
        let (t, wall, steps) = run(rtol)?;
        println!(
            "| {rtol:.0e} | {steps:.1} | {wall:.3} | {:.2e} | {:.6} |",
            worst_error(&t),
            drift_rate(&t)
        );
    }
    let s = &common.settings;
    println!(
        "\nThe scenario's settings (rtol {:.0e}, atol {:.0e}, chief {:.0e}) with each deputy stepper:",
        s.rtol, s.atol, s.chief_tol
    );
    println!("| deputy stepper | block steps/orbit | wall [s] | max position error [m] | drift rate [m/orbit] |");
    println!("|---|---|---|---|---|");
    let mut steppers = vec![("dop853".to_string(), DeputyStepper::Method)];
    for (order, steps_per_sample) in [(8, 1), (9, 1), (10, 1), (9, 2)] {
        steppers.push((
            format!("adams_pece order {order}, {steps_per_sample} step(s)/sample"),
            DeputyStepper::AdamsPece {
                order,
                steps_per_sample,
            },
        ));
    }
    for (label, stepper) in steppers {
        let mut settings = s.clone();
        settings.deputy_stepper = stepper;
        let (t, wall, steps) = run_with(&settings)?;
        println!(
            "| {label} | {steps:.1} | {wall:.3} | {:.2e} | {:.6} |",
            worst_error(&t),
            drift_rate(&t)
        );
    }
    Ok(())
}
