//! `swarm-cli run`: the swarm experiment (deploy, burn, propagate, measure).

use crate::args::RunArgs;
use crate::error::CliError;
use crate::input::{prepare_out_dir, scenario_error, write_error};
use crate::output::{write_row, write_whole, PendingFile};
use crate::propagate::{load_scenario, CsvSink};
use std::io::Write;
use std::path::{Path, PathBuf};
use swarm_core::experiment::{
    header, run as run_plan, BurnColumns, RunError, RunOutput, BURN_COLUMNS,
    COLLISION_FRACTION_COLUMNS, COLLISION_FRACTION_SAMPLED_COLUMN, DEPLOYMENT_COLUMNS,
    DEPUTY_COLUMNS, DRIFT_COLUMNS,
};
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{SampleSink, SampleWindow, SinkError};

/// The files a run streams while it integrates: trajectories (on request) and burns (with
/// `[maneuvers]`).
struct StreamedFiles {
    trajectories: Option<CsvSink>,
    burns: Option<PendingFile>,
}

impl StreamedFiles {
    /// Leaves every file under its `.partial` name; returns the paths.
    fn abandon(self) -> Vec<PathBuf> {
        let mut kept = Vec::new();
        if let Some(c) = self.trajectories {
            kept.push(c.states.abandon());
            kept.push(c.chief.abandon());
        }
        if let Some(b) = self.burns {
            kept.push(b.abandon());
        }
        kept
    }

    fn finish(self) -> std::io::Result<()> {
        if let Some(c) = self.trajectories {
            c.states.finish()?;
            c.chief.finish()?;
        }
        if let Some(b) = self.burns {
            b.finish()?;
        }
        Ok(())
    }
}

impl SampleSink for StreamedFiles {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        if let Some(b) = &mut self.burns {
            let c = BurnColumns::of(w.burns());
            for k in 0..c.t_s.len() {
                let d = c.delta_v_m_s[k];
                let row = [c.chief_theta_deg[k], d[0], d[1], d[2]];
                write_row(b.w(), c.t_s[k], Some(c.deputy[k]), &row)?;
            }
        }
        if let Some(c) = &mut self.trajectories {
            c.on_window(w)?;
        }
        Ok(())
    }
}

/// A run error as a CLI error: the kind is the error's own; input errors name the file.
pub fn cli_error(path: &Path, e: &RunError) -> CliError {
    if e.kind().is_runtime() {
        CliError::new(e.kind(), format!("run failed: {e}"))
    } else {
        CliError::input(format!("{}: {e}", path.display()))
    }
}

/// Runs the command.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scenario = load_scenario(&args.scenario)?;
    // Everything that can be checked is checked before anything is written: once.
    let plan = RunPlan::new(&scenario).map_err(|e| scenario_error(&args.scenario, &e))?;
    prepare_out_dir(&args.out)?;
    let io_err = write_error(&args.out);
    let mut files = StreamedFiles {
        trajectories: if args.keep_trajectories {
            Some(CsvSink::create(&args.out).map_err(&io_err)?)
        } else {
            None
        },
        burns: match plan.reburns {
            Some(_) => {
                let mut f = PendingFile::create(&args.out, "burns.csv").map_err(&io_err)?;
                writeln!(f.w(), "{}", header(&BURN_COLUMNS)).map_err(&io_err)?;
                Some(f)
            }
            None => None,
        },
    };
    let result = run_plan(&plan, Some(&mut files), &mut |_| true);
    let output = match result {
        Ok(o) => o,
        Err(RunError::Incomplete { error, partial }) => {
            // Keep every finished result: the metrics so far and the samples written so far.
            files.abandon();
            write_outputs(&args.out, &partial).map_err(&io_err)?;
            return Err(CliError::new(
                error.kind(),
                format!(
                    "run failed after {:.3} orbits: {error}; the metrics up to then are in {}",
                    partial.summary.completed_orbits,
                    args.out.join("summary.json").display()
                ),
            ));
        }
        Err(e) => {
            let kept = files.abandon();
            let mut err = cli_error(&args.scenario, &e);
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
    if args.keep_trajectories {
        write_deployment(&args.out, &output).map_err(&io_err)?;
    }
    files.finish().map_err(&io_err)?;
    write_outputs(&args.out, &output).map_err(&io_err)?;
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

/// Writes a run's collision_fraction.csv, drift.csv, deputies.csv and summary.json into `dir`.
pub fn write_outputs(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let curves = o.curves();
    let mut f = PendingFile::create(dir, "collision_fraction.csv")?;
    match &curves.collision_fraction_continuous {
        Some(continuous) => {
            writeln!(
                f.w(),
                "{},{COLLISION_FRACTION_SAMPLED_COLUMN}",
                header(&COLLISION_FRACTION_COLUMNS)
            )?;
            for k in 0..curves.t_s.len() {
                let (orbit, t) = (curves.orbit[k], curves.t_s[k]);
                let sampled = curves.collision_fraction_sampled[k];
                writeln!(f.w(), "{orbit},{t},{},{sampled}", continuous[k])?;
            }
        }
        None => {
            writeln!(f.w(), "{}", header(&COLLISION_FRACTION_COLUMNS))?;
            for k in 0..curves.t_s.len() {
                let (orbit, t) = (curves.orbit[k], curves.t_s[k]);
                writeln!(f.w(), "{orbit},{t},{}", curves.collision_fraction[k])?;
            }
        }
    }
    f.finish()?;

    let mut f = PendingFile::create(dir, "drift.csv")?;
    writeln!(f.w(), "{}", header(&DRIFT_COLUMNS))?;
    for ((orbit, t), d) in curves
        .orbit
        .iter()
        .zip(&curves.t_s)
        .zip(&curves.mean_drift_m)
    {
        writeln!(f.w(), "{orbit},{t},{d}")?;
    }
    f.finish()?;

    write_deputies(dir, o)?;
    write_whole(dir, "summary.json", (o.summary.to_json() + "\n").as_bytes()).map(|_| ())
}

fn write_deployment(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "deployment.csv")?;
    writeln!(f.w(), "{}", header(&DEPLOYMENT_COLUMNS))?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        writeln!(f.w(), "{j},{},{},{}", p[0], p[1], p[2])?;
    }
    f.finish().map(|_| ())
}

fn write_deputies(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let c = o.deputy_columns();
    let mut f = PendingFile::create(dir, "deputies.csv")?;
    writeln!(f.w(), "{}", header(&DEPUTY_COLUMNS))?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        let dv = c.delta_v_vector_m_s[j];
        let first = o.first_collision_s[j];
        let first = if first.is_finite() {
            first.to_string()
        } else {
            String::new()
        };
        writeln!(
            f.w(),
            "{j},{},{},{},{},{},{},{},{},{first},{},{},{},{}",
            p[0],
            p[1],
            p[2],
            dv[0],
            dv[1],
            dv[2],
            c.initial_delta_v_m_s[j],
            o.drift_m[j],
            c.reburns[j],
            c.reburn_delta_v_m_s[j],
            c.total_delta_v_m_s[j],
            o.deputy_half_cd_a_over_m_m2_kg[j],
        )?;
    }
    f.finish().map(|_| ())
}
