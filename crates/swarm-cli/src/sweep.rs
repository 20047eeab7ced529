//! `swarm-cli sweep`: a base scenario run over the cartesian product of the `[sweep]` values,
//! one run folder per point and one row per point in sweep.csv.

use crate::args::SweepArgs;
use crate::error::CliError;
use crate::input::{load, prepare_out_dir, write_error};
use crate::output::PendingFile;
use crate::run::{cli_error, write_outputs};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use swarm_core::experiment::{header, run as run_plan, SWEEP_METRICS};
use swarm_core::plan::RunPlan;
use swarm_core::scenario::parse_sweep;
use swarm_core::scenario::sweep::value_text;

/// Runs the command.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let sweep = load(&args.sweep, parse_sweep)?;
    // Every point is planned (and so checked) before anything runs or is written.
    let mut plans = Vec::with_capacity(sweep.points.len());
    for p in &sweep.points {
        plans.push(RunPlan::new(&p.scenario).map_err(|e| {
            CliError::input(format!(
                "{}: {e} (sweep point {})",
                args.sweep.display(),
                p.index
            ))
        })?);
    }
    prepare_out_dir(&args.out)?;
    let io_err = write_error(&args.out);
    let mut table = PendingFile::create(&args.out, "sweep.csv").map_err(&io_err)?;
    writeln!(
        table.w(),
        "{},{}",
        sweep.keys.join(","),
        header(&SWEEP_METRICS)
    )
    .map_err(&io_err)?;

    let total = sweep.points.len() as u64;
    let bar = if std::io::stderr().is_terminal() && !args.quiet {
        let b = ProgressBar::new(total);
        if let Ok(style) = ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points, {elapsed} elapsed, ~{eta} left  {msg}",
        ) {
            b.set_style(style);
        }
        Some(b)
    } else {
        None
    };
    for (p, plan) in sweep.points.iter().zip(&plans) {
        let label: Vec<String> = sweep
            .keys
            .iter()
            .zip(&p.values)
            .map(|(k, v)| format!("{k}={}", value_text(v)))
            .collect();
        if let Some(b) = &bar {
            b.set_message(label.join(" "));
        }
        let dir = args.out.join(format!("point_{:04}", p.index));
        prepare_out_dir(&dir)?;
        let output = match run_plan(plan, None, &mut |_| true) {
            Ok(o) => o,
            Err(e) => {
                let _ = table.w().flush();
                let kept = table.abandon();
                let inner = cli_error(&args.sweep, &e);
                return Err(CliError::new(
                    inner.kind,
                    format!(
                        "sweep point {} ({}): {}; rows of the finished points are in {}",
                        p.index,
                        label.join(" "),
                        inner.message,
                        kept.display()
                    ),
                ));
            }
        };
        write_outputs(&dir, &output).map_err(&io_err)?;
        let s = &output.summary;
        let values: Vec<String> = p.values.iter().map(value_text).collect();
        let metrics: Vec<String> = s
            .sweep_metrics()
            .iter()
            .map(|m| m.map_or(String::new(), |v| v.to_string()))
            .collect();
        writeln!(table.w(), "{},{}", values.join(","), metrics.join(",")).map_err(&io_err)?;
        table.w().flush().map_err(&io_err)?;
        match &bar {
            Some(b) => b.inc(1),
            None if !args.quiet => eprintln!(
                "point {}/{total} {}: drift {:.5} m/orbit, CF {:.3}, dV {:.3} m/s ({:.2} s)",
                p.index + 1,
                label.join(" "),
                s.drift_rate_m_per_orbit,
                s.collision_fraction_final,
                s.mean_delta_v_m_s,
                s.wall_time_s
            ),
            None => {}
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let path = table.finish().map_err(&io_err)?;
    if !args.quiet {
        eprintln!("{} points -> {}", sweep.points.len(), path.display());
    }
    Ok(())
}
