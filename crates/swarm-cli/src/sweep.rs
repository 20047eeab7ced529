//! `swarm-cli sweep`: a base scenario run over the points of its `[sweep]` table (product,
//! zip, replicates) into one result folder (swarm_results::sweep: points side by side, each
//! committed atomically, failures recorded, `--resume` after a crash).

use crate::args::SweepArgs;
use crate::error::CliError;
use crate::input::{check_fits, check_output_fits, load, scenario_error};
use crate::interrupt;
use crate::session::{folder_error, Invocation};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use swarm_core::error::ErrorKind;
use swarm_core::plan::SweepPlan;
use swarm_core::scenario::parse_sweep;
use swarm_results::folder::OpenMode;
use swarm_results::output_size::sweep_output;
use swarm_results::point::PointRecord;
use swarm_results::sweep::{
    run_local, Progress, SweepEnd, SweepError, SweepFolder, SweepInput, SweepOptions,
};

/// The open mode of `--force` / `--resume`.
fn mode_of(args: &SweepArgs) -> OpenMode {
    if args.resume {
        OpenMode::Resume
    } else if args.out.force {
        OpenMode::Force
    } else {
        OpenMode::Fresh
    }
}

fn sweep_error(e: &SweepError) -> CliError {
    match e {
        SweepError::Folder(f) => folder_error(f),
        SweepError::NotTheSameSweep(m) => CliError::input(m.clone()),
        SweepError::Io(io) => CliError::output(format!("writing the sweep folder: {io}")),
    }
}

/// The progress bar of the grid on a terminal (points done and failed, ETA), or `None`.
fn progress_bar(args: &SweepArgs, start: Progress) -> Option<ProgressBar> {
    if args.quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let b = ProgressBar::new(start.total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} points ({msg}), {elapsed} elapsed, ~{eta} left",
    ) {
        b.set_style(style);
    }
    b.set_position(start.done as u64);
    // The ETA counts only the points run now, not those found finished.
    b.reset_eta();
    b.set_message(format!("{} failed", start.failed));
    Some(b)
}

/// One line for a finished point (when there is no bar).
fn point_line(r: &PointRecord, keys: &[String], p: Progress) -> String {
    let label: Vec<String> = keys
        .iter()
        .zip(&r.values)
        .map(|(k, v)| format!("{k}={v}"))
        .collect();
    let m = |name: &str| r.metrics.get(name).copied().flatten();
    let show = |v: Option<f64>, digits: usize| v.map_or("-".into(), |x| format!("{x:.digits$}"));
    format!(
        "point {} ({}/{} done, {} failed) {}: {}; drift {} m/orbit, CF {}, total dV {} m/s",
        r.point,
        p.done,
        p.total,
        p.failed,
        label.join(" "),
        r.status,
        show(m("drift_rate_m_per_orbit"), 5),
        show(m("collision_fraction_final"), 3),
        show(m("total_delta_v_m_s"), 3),
    )
}

/// Runs the command.
pub fn run(args: &SweepArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (sweep, text) = load(&args.sweep, parse_sweep)?;
    // Every point is planned (and so checked) before anything runs or is written.
    let plan = SweepPlan::new(sweep).map_err(|e| scenario_error(&args.sweep, &e))?;
    // The largest point, times the points run side by side.
    if let Some((estimate, p)) = plan.memory_estimate(args.jobs as usize) {
        check_fits(
            &args.sweep,
            &estimate,
            &args.limits,
            ("swarm.deputies", p.swarm.deputies),
            p.shared.step_key(),
        )?;
    }
    // Every point's files (an upper bound when resuming).
    let files = args.files();
    check_output_fits(
        &args.sweep,
        &sweep_output(&plan, files),
        &args.limits,
        &args.out.dir,
        "output.samples_per_orbit",
        args.quiet,
    )?;
    let input = SweepInput {
        text: text.into_bytes(),
        path: Some(args.sweep.display().to_string()),
        command: "sweep".into(),
        argv: invocation.argv.clone(),
    };
    let options = SweepOptions {
        jobs: args.jobs as usize,
        threads: args.threads.map(|t| t as usize),
        files,
    };
    let folder = SweepFolder::open(&args.out.dir, &plan, &input, &options, mode_of(args))
        .map_err(|e| sweep_error(&e))?;
    let start = folder.progress();
    if !args.quiet && start.resumed > 0 {
        eprintln!(
            "resuming: {} of {} points already finished in {}",
            start.resumed,
            start.total,
            args.out.dir.display()
        );
    }
    let bar = progress_bar(args, start);
    let keys = &plan.sweep.keys;
    let on_point = |r: &PointRecord, p: Progress| match &bar {
        Some(b) => {
            b.set_position(p.done as u64);
            b.set_message(format!("{} failed", p.failed));
            if !r.completed() {
                b.println(point_line(r, keys, p));
            }
        }
        None if !args.quiet => eprintln!("{}", point_line(r, keys, p)),
        None => {}
    };
    // A signal stops the points at their next window; the finished ones stay (--resume).
    let end = run_local(&folder, &plan, &options, interrupt::flag(), &on_point)
        .map_err(|e| CliError::output(format!("writing {}: {e}", args.out.dir.display())));
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let records = match end? {
        SweepEnd::Finished(records) => records,
        SweepEnd::Stopped(p) => {
            return Err(CliError::new(
                ErrorKind::Cancelled,
                format!(
                "stopped by a signal: {} of {} points are finished in {}; continue with --resume",
                p.done,
                p.total,
                args.out.dir.display()
            ),
            ))
        }
    };
    let failed: Vec<&PointRecord> = records.iter().filter(|r| !r.completed()).collect();
    if !args.quiet {
        eprintln!(
            "{} points ({} failed) -> {}",
            records.len(),
            failed.len(),
            args.out.dir.join("sweep.csv").display()
        );
    }
    if failed.is_empty() {
        return Ok(());
    }
    let which: Vec<String> = failed
        .iter()
        .take(5)
        .map(|r| format!("{} ({})", r.point, r.status))
        .collect();
    Err(CliError::failed_points(format!(
        "{} of {} sweep points failed: {}{}; their rows in {} hold the errors",
        failed.len(),
        records.len(),
        which.join(", "),
        if failed.len() > 5 { ", ..." } else { "" },
        args.out.dir.join("sweep.csv").display()
    )))
}
