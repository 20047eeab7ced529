//! `swarm-cli propagate`: every sample of every deputy to states.csv, the chief to chief.csv,
//! the integrators' work to report.json.

use crate::args::PropagateArgs;
use crate::error::CliError;
use crate::input::{
    check_fits, check_output_fits, export_plan, load, resolved, scenario_error, write_error,
};
use crate::progress::{Interrupted, OrbitBar, ProgressSink};
use crate::session::{Invocation, Session};
use std::time::Instant;
use swarm_core::error::ErrorKind;
use swarm_core::plan::PropagatePlan;
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, Formulation, FrameConversion, PropagationError,
    SampleSink, SampleWindow, SinkError,
};
use swarm_core::scenario::deserialize_toml;
use swarm_results::czml::CzmlSink;
use swarm_results::files::write_whole;
use swarm_results::oem::OemSink;
use swarm_results::output_size::{propagate_output, OutputEstimate};
use swarm_results::run_folder::{CsvSink, Exports};

/// Runs the command.
pub fn run(args: &PropagateArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (scenario, text) = load(&args.scenario, deserialize_toml)?;
    let plan = PropagatePlan::new(&scenario).map_err(|e| scenario_error(&args.scenario, &e))?;
    let exports = export_plan(
        &args.scenario,
        args.oem.as_deref(),
        args.czml,
        plan.problem.deputies0.len(),
        &plan.shared,
    )?;
    check_fits(
        &args.scenario,
        &exports.add_memory(plan.memory_estimate()),
        &args.limits,
        ("deputy", plan.problem.deputies0.len()),
        plan.shared.step_key(),
    )?;
    check_output_fits(
        &args.scenario,
        &propagate_output(&plan).plus(OutputEstimate {
            total_bytes: exports.output_bytes,
            states_bytes: 0,
        }),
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
    session.end(execute(args, &plan, &exports.exports))
}

/// states.csv and chief.csv, and the OEM files and CZML document if asked.
struct Files {
    csv: CsvSink,
    oem: Option<OemSink>,
    czml: Option<CzmlSink>,
}

impl SampleSink for Files {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.csv.on_window(w)?;
        if let Some(o) = &mut self.oem {
            o.on_window(w)?;
        }
        if let Some(c) = &mut self.czml {
            c.on_window(w)?;
        }
        Ok(())
    }
}

fn execute(args: &PropagateArgs, plan: &PropagatePlan, exports: &Exports) -> Result<(), CliError> {
    let out = &args.out.dir;
    let io_err = write_error(out);
    let csv = CsvSink::create(
        out,
        plan.shared.trajectory_stride(),
        FrameConversion::new(args.frame.frame(), plan.shared.chief_dynamics),
        plan.shared.time_labels(),
    )
    .map_err(&io_err)?;
    let oem = OemSink::for_plan(out, exports.oem.as_ref(), &plan.shared).map_err(&io_err)?;
    let czml = CzmlSink::for_plan(exports.czml, plan.problem.deputies0.len(), &plan.shared);
    let mut sink = Files { csv, oem, czml };

    let start = Instant::now();
    let p = plan;
    let t_end_s = p.times().end_s();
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
            let mut kept = sink.csv.abandon().to_vec();
            if let Some(o) = sink.oem {
                kept.extend(o.abandon());
            }
            let stopped = matches!(&e, PropagationError::Sink(s) if s.is::<Interrupted>());
            let kind = if stopped {
                ErrorKind::Cancelled
            } else {
                e.kind()
            };
            return Err(CliError::new(
                kind,
                format!(
                    "{}; samples written so far are in {}",
                    if stopped {
                        "stopped by a signal".to_string()
                    } else {
                        format!("propagation failed: {e}")
                    },
                    kept.iter()
                        .map(|k| k.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    };
    let states = sink.csv.finish().map_err(&io_err)?;
    if let Some(o) = sink.oem {
        o.finish().map_err(&io_err)?;
    }
    if let (Some(c), Some(epoch)) = (sink.czml, &plan.shared.epoch) {
        c.finish(out, epoch, None).map_err(&io_err)?;
    }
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
