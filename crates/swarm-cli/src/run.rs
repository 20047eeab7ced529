//! `swarm-cli run`: the swarm experiment (deploy, burn, propagate, measure).

use crate::args::RunArgs;
use crate::error::CliError;
use crate::output::{write_whole, PendingFile};
use crate::propagate::{load_scenario, prepare_out_dir, CsvSink};
use std::io::Write;
use std::path::Path;
use swarm_core::experiment::{delta_v_value, prepare_run, run_experiment, RunError, RunOutput};
use swarm_core::scenario::Scenario;

/// Header of collision_fraction.csv (part of the external contract).
pub const CF_HEADER: &str = "orbit,t_s,collision_fraction";
/// Header of drift.csv: the mean drift after each sample.
pub const DRIFT_HEADER: &str = "orbit,t_s,mean_drift_m";
/// Header of deployment.csv (part of the external contract).
pub const DEPLOYMENT_HEADER: &str = "deputy,x_m,y_m,z_m";
/// Header of deputies.csv.
pub const DEPUTIES_HEADER: &str =
    "deputy,x0_m,y0_m,z0_m,dvx_m_s,dvy_m_s,dvz_m_s,delta_v_m_s,drift_m,first_collision_s";

/// Maps a run error to the CLI's exit classes: scenario and guidance problems are input errors.
pub fn cli_error(path: &Path, e: RunError) -> CliError {
    match e {
        RunError::Scenario(_) | RunError::Deploy(_) | RunError::Guidance { .. } => {
            CliError::Input(format!("{}: {e}", path.display()))
        }
        RunError::Propagation(_) | RunError::Incomplete { .. } | RunError::Cancelled => {
            CliError::Runtime(format!("run failed: {e}"))
        }
    }
}

/// Runs the command.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scenario = load_scenario(&args.scenario)?;
    // Validate everything that can be validated before writing anything.
    prepare_run(&scenario).map_err(|e| cli_error(&args.scenario, e))?;
    prepare_out_dir(&args.out)?;
    let io_err =
        |e: std::io::Error| CliError::Runtime(format!("writing {}: {e}", args.out.display()));
    let mut csv = if args.keep_trajectories {
        Some(CsvSink::create(&args.out).map_err(io_err)?)
    } else {
        None
    };
    let forward = csv
        .as_mut()
        .map(|c| c as &mut dyn swarm_core::propagation::SampleSink);
    let result = run_experiment(&scenario, forward, &mut |_| true);
    let output = match result {
        Ok(o) => o,
        Err(RunError::Incomplete { error, partial }) => {
            // Keep every finished result: the metrics so far and the samples written so far.
            if let Some(c) = csv {
                let _ = (c.states.abandon(), c.chief.abandon());
            }
            write_outputs(&args.out, &scenario, &partial).map_err(io_err)?;
            return Err(CliError::Runtime(format!(
                "run failed after {:.3} orbits: {error}; the metrics up to then are in {}",
                partial.summary.completed_orbits,
                args.out.join("summary.json").display()
            )));
        }
        Err(e) => {
            let kept = csv.map(|c| [c.states.abandon(), c.chief.abandon()]);
            let mut err = cli_error(&args.scenario, e);
            if let (CliError::Runtime(m), Some(k)) = (&mut err, kept) {
                m.push_str(&format!(
                    "; samples written so far are in {} and {}",
                    k[0].display(),
                    k[1].display()
                ));
            }
            return Err(err);
        }
    };
    if let Some(c) = csv {
        c.states.finish().map_err(io_err)?;
        c.chief.finish().map_err(io_err)?;
        write_deployment(&args.out, &output).map_err(io_err)?;
    }
    write_collision_fraction(&args.out, &output).map_err(io_err)?;
    write_deputies(&args.out, &scenario, &output).map_err(io_err)?;
    write_whole(
        &args.out,
        "summary.json",
        (output.summary.to_json() + "\n").as_bytes(),
    )
    .map_err(io_err)?;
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
            args.out.join("summary.json").display()
        );
    }
    Ok(())
}

/// Writes a run's collision_fraction.csv, deputies.csv and summary.json into `dir`.
pub fn write_outputs(dir: &Path, scenario: &Scenario, o: &RunOutput) -> std::io::Result<()> {
    write_collision_fraction(dir, o)?;
    write_drift(dir, o)?;
    write_deputies(dir, scenario, o)?;
    write_whole(dir, "summary.json", (o.summary.to_json() + "\n").as_bytes()).map(|_| ())
}

fn write_collision_fraction(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "collision_fraction.csv")?;
    writeln!(f.w(), "{CF_HEADER}")?;
    let period = o.summary.period_s;
    let continuous = o.summary.collision_check == "continuous";
    for p in &o.collision_fraction {
        let cf = if continuous {
            p.continuous.unwrap_or(p.sampled)
        } else {
            p.sampled
        };
        writeln!(f.w(), "{},{},{}", p.t_s / period, p.t_s, cf)?;
    }
    f.finish().map(|_| ())
}

fn write_drift(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "drift.csv")?;
    writeln!(f.w(), "{DRIFT_HEADER}")?;
    let period = o.summary.period_s;
    for (p, d) in o.collision_fraction.iter().zip(&o.mean_drift_curve_m) {
        writeln!(f.w(), "{},{},{d}", p.t_s / period, p.t_s)?;
    }
    f.finish().map(|_| ())
}

fn write_deployment(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "deployment.csv")?;
    writeln!(f.w(), "{DEPLOYMENT_HEADER}")?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        writeln!(f.w(), "{j},{},{},{}", p[0], p[1], p[2])?;
    }
    f.finish().map(|_| ())
}

fn write_deputies(dir: &Path, scenario: &Scenario, o: &RunOutput) -> std::io::Result<()> {
    let metrics = scenario.metrics.clone().unwrap_or_default();
    let mut f = PendingFile::create(dir, "deputies.csv")?;
    writeln!(f.w(), "{DEPUTIES_HEADER}")?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        let dv = &o.initial.delta_v[j];
        let first = o.first_collision_s[j];
        let first = if first.is_finite() {
            first.to_string()
        } else {
            String::new()
        };
        writeln!(
            f.w(),
            "{j},{},{},{},{},{},{},{},{},{first}",
            p[0],
            p[1],
            p[2],
            dv.vector_m_s[0],
            dv.vector_m_s[1],
            dv.vector_m_s[2],
            delta_v_value(&metrics, dv),
            o.drift_m[j]
        )?;
    }
    f.finish().map(|_| ())
}
