//! `swarm-cli propagate`: every sample of every deputy to states.csv, the chief to chief.csv,
//! the integrators' work to report.json.

use crate::args::PropagateArgs;
use crate::error::CliError;
use crate::input::{check_fits, check_output_fits, load, resolved, scenario_error, write_error};
use crate::progress::{Interrupted, OrbitBar, ProgressSink};
use crate::session::{Invocation, Session};
use std::time::Instant;
use swarm_core::error::ErrorKind;
use swarm_core::plan::PropagatePlan;
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, Formulation, FrameConversion, PropagationError,
};
use swarm_core::scenario::deserialize_toml;
use swarm_results::files::write_whole;
use swarm_results::output_size::propagate_output;
use swarm_results::run_folder::CsvSink;

/// Runs the command.
pub fn run(args: &PropagateArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (scenario, text) = load(&args.scenario, deserialize_toml)?;
    let plan = PropagatePlan::new(&scenario).map_err(|e| scenario_error(&args.scenario, &e))?;
    check_fits(
        &args.scenario,
        &plan.memory_estimate(),
        &args.limits,
        ("deputy", plan.problem.deputies0.len()),
        plan.shared.step_key(),
    )?;
    check_output_fits(
        &args.scenario,
        &propagate_output(&plan),
        &args.limits,
        &args.out.dir,
        "output.samples_per_orbit",
        args.quiet,
    )?;
    let session = Session::start(
        "propagate",
        &args.out,
        invocation,
        &args.scenario,
        &text,
        resolved(&scenario),
    )?;
    session.end(execute(args, &plan))
}

fn execute(args: &PropagateArgs, plan: &PropagatePlan) -> Result<(), CliError> {
    let out = &args.out.dir;
    let io_err = write_error(out);
    let mut sink = CsvSink::create(
        out,
        plan.shared.trajectory_stride(),
        FrameConversion::new(args.frame.frame(), plan.shared.chief_dynamics),
    )
    .map_err(&io_err)?;

    let start = Instant::now();
    let p = plan;
    let t_end_s = p.times().last().copied().unwrap_or(0.0);
    let bar = OrbitBar::new(args.quiet, t_end_s / p.period_s());
    let mut shown = ProgressSink {
        inner: &mut sink,
        bar: &bar,
        t_end_s,
    };
    let result = match p.formulation() {
        Formulation::Relative => propagate_swarm(&p.problem, p.settings(), p.times(), &mut shown),
        Formulation::Inertial => {
            propagate_inertial(&p.problem, p.settings(), p.times(), &mut shown)
        }
    };
    bar.finish();
    let wall = start.elapsed().as_secs_f64();
    let report = match result {
        Ok(r) => r,
        Err(e) => {
            let kept = sink.abandon();
            let stopped = matches!(&e, PropagationError::Sink(s) if s.is::<Interrupted>());
            let kind = if stopped {
                ErrorKind::Cancelled
            } else {
                e.kind()
            };
            return Err(CliError::new(
                kind,
                format!(
                    "{}; samples written so far are in {} and {}",
                    if stopped {
                        "stopped by a signal".to_string()
                    } else {
                        format!("propagation failed: {e}")
                    },
                    kept[0].display(),
                    kept[1].display()
                ),
            ));
        }
    };
    let states = sink.finish().map_err(&io_err)?;
    let json = plan.report(wall, &report).to_json() + "\n";
    write_whole(out, "report.json", json.as_bytes()).map_err(&io_err)?;
    if !args.quiet {
        eprintln!(
            "propagated {} deputies over {} orbits ({} samples, {} model, {}) in {wall:.3} s -> {}",
            p.problem.deputies0.len(),
            p.shared.orbits,
            p.times().len(),
            p.shared.model.name(),
            p.settings().method,
            states.display()
        );
    }
    Ok(())
}
