//! `swarm-cli run`: the swarm experiment (deploy, burn, propagate, measure) into a result
//! folder (swarm_results::run_folder writes the files).

use crate::args::RunArgs;
use crate::error::CliError;
use crate::input::{
    check_fits, check_output_fits, export_plan, load, resolved, scenario_error, write_error,
};
use crate::interrupt;
use crate::progress::OrbitBar;
use crate::session::{Invocation, Session};
use std::path::Path;
use swarm_core::error::ErrorKind;
use swarm_core::experiment::RunError;
use swarm_core::plan::RunPlan;
use swarm_core::scenario::deserialize_toml;
use swarm_results::output_size::{run_output, OutputEstimate};
use swarm_results::run_folder::{run_into, Exports, RunFolderError};

/// A run error as a CLI error: the kind is the error's own; input errors name the file.
pub fn cli_error(path: &Path, e: &RunError) -> CliError {
    if e.kind().is_runtime() {
        CliError::new(e.kind(), format!("run failed: {e}"))
    } else {
        CliError::input(format!("{}: {e}", path.display()))
    }
}

/// Runs the command.
pub fn run(args: &RunArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (scenario, text) = load(&args.scenario, deserialize_toml)?;
    // Everything that can be checked is checked before anything is written: once.
    let plan = RunPlan::new(&scenario).map_err(|e| scenario_error(&args.scenario, &e))?;
    let exports = export_plan(
        &args.scenario,
        args.oem.as_deref(),
        args.czml,
        plan.swarm.deputies,
        &plan.shared,
    )?;
    check_fits(
        &args.scenario,
        &exports.add_memory(plan.memory_estimate()),
        &args.limits,
        ("swarm.deputies", plan.swarm.deputies),
        plan.shared.step_key(),
    )?;
    check_output_fits(
        &args.scenario,
        &run_output(&plan, args.files()).plus(OutputEstimate {
            total_bytes: exports.output_bytes,
            states_bytes: 0,
        }),
        &args.limits,
        &args.out.dir,
        "output.samples_per_orbit",
        args.quiet,
    )?;
    let session = Session::start(
        "run",
        &args.out,
        invocation,
        &args.scenario,
        &text,
        resolved(&scenario),
    )?;
    session.end(execute(args, &plan, &exports.exports))
}

fn execute(args: &RunArgs, plan: &RunPlan, exports: &Exports) -> Result<(), CliError> {
    let out = &args.out.dir;
    let io_err = write_error(out);
    let files = args.files();
    let orbits = plan.shared.times.end_s() / plan.shared.period_s;
    let bar = OrbitBar::new(args.quiet, orbits);
    let result = run_into(out, plan, files, exports, &mut |fraction| {
        bar.update(fraction);
        !interrupt::requested()
    });
    bar.finish();
    let output = match result {
        Ok(o) => o,
        Err(RunFolderError::Io(e)) => return Err(io_err(e)),
        Err(RunFolderError::Run { error, kept }) => {
            if let RunError::Cancelled { partial } = *error {
                let mut message = format!(
                    "stopped by a signal after {:.3} orbits; the metrics up to then are in {}",
                    partial.summary.completed_orbits,
                    out.join("summary.json").display()
                );
                if !kept.is_empty() {
                    let names: Vec<String> = kept.iter().map(|k| k.display().to_string()).collect();
                    message.push_str(&format!(", the samples in {}", names.join(", ")));
                }
                return Err(CliError::new(ErrorKind::Cancelled, message));
            }
            if let RunError::Incomplete { error, partial } = *error {
                return Err(CliError::new(
                    error.kind(),
                    format!(
                        "run failed after {:.3} orbits: {error}; the metrics up to then are in {}",
                        partial.summary.completed_orbits,
                        out.join("summary.json").display()
                    ),
                ));
            }
            let mut err = cli_error(&args.scenario, &error);
            if err.kind.is_runtime() && !kept.is_empty() {
                let names: Vec<String> = kept.iter().map(|k| k.display().to_string()).collect();
                err.message.push_str(&format!(
                    "; samples written so far are in {}",
                    names.join(", ")
                ));
            }
            return Err(err);
        }
    };
    if !args.quiet {
        let s = &output.summary;
        eprintln!(
            "{} deputies, {} orbits, {} under {}: drift {:.4} m/orbit, CF {:.3}, mean dV {:.3} m/s, closest {} m, {:.2} s -> {}",
            s.n_deputies,
            s.orbits,
            s.law,
            s.model,
            s.drift_rate_m_per_orbit,
            s.collision_fraction_final,
            s.mean_delta_v_m_s,
            s.min_pair_distance_m.map_or("-".into(), |d| format!("{d:.3}")),
            s.wall_time_s,
            out.join("summary.json").display()
        );
    }
    Ok(())
}
