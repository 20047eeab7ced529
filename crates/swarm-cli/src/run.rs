//! `swarm-cli run`: the swarm experiment (deploy, burn, propagate, measure).

use crate::args::RunArgs;
use crate::error::CliError;
use crate::output::{write_row, write_whole, PendingFile};
use crate::propagate::{load_scenario, prepare_out_dir, CsvSink};
use std::io::Write;
use std::path::{Path, PathBuf};
use swarm_core::experiment::{run as run_plan, RunError, RunOutput};
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{SampleSink, SampleWindow, SinkError};

/// Header of collision_fraction.csv (part of the external contract): CF under the scenario's
/// check; with the continuous check a last column adds the sampled CF (the paper's definition).
pub const CF_HEADER: &str = "orbit,t_s,collision_fraction";
/// Header of drift.csv: the mean drift after each sample.
pub const DRIFT_HEADER: &str = "orbit,t_s,mean_drift_m";
/// Header of deployment.csv (part of the external contract).
pub const DEPLOYMENT_HEADER: &str = "deputy,x_m,y_m,z_m";
/// Header of deputies.csv: deployment, initial burn, drift, first collision, then the re-burns
/// (count and delta-V sum), the total delta-V and the drag parameter `1/2 C_d A/m`.
pub const DEPUTIES_HEADER: &str =
    "deputy,x0_m,y0_m,z0_m,dvx_m_s,dvy_m_s,dvz_m_s,delta_v_m_s,drift_m,first_collision_s,\
reburns,reburn_delta_v_m_s,total_delta_v_m_s,half_cd_a_over_m_m2_kg";
/// Header of burns.csv: every re-burn of a multi-burn run (`[maneuvers]`).
pub const BURNS_HEADER: &str = "t_s,deputy,chief_theta_deg,dvx_m_s,dvy_m_s,dvz_m_s";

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
            for burn in w.burns() {
                let d = burn.delta_v_m_s;
                let row = [burn.chief_theta_rad.to_degrees(), d[0], d[1], d[2]];
                write_row(b.w(), burn.t_s, Some(burn.deputy), &row)?;
            }
        }
        if let Some(c) = &mut self.trajectories {
            c.on_window(w)?;
        }
        Ok(())
    }
}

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
    // Validate everything that can be validated before writing anything: once.
    let plan = RunPlan::new(&scenario).map_err(|e| cli_error(&args.scenario, e.into()))?;
    prepare_out_dir(&args.out)?;
    let io_err =
        |e: std::io::Error| CliError::Runtime(format!("writing {}: {e}", args.out.display()));
    let mut files = StreamedFiles {
        trajectories: if args.keep_trajectories {
            Some(CsvSink::create(&args.out).map_err(io_err)?)
        } else {
            None
        },
        burns: match plan.reburns {
            Some(_) => {
                let mut f = PendingFile::create(&args.out, "burns.csv").map_err(io_err)?;
                writeln!(f.w(), "{BURNS_HEADER}").map_err(io_err)?;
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
            write_outputs(&args.out, &plan, &partial).map_err(io_err)?;
            return Err(CliError::Runtime(format!(
                "run failed after {:.3} orbits: {error}; the metrics up to then are in {}",
                partial.summary.completed_orbits,
                args.out.join("summary.json").display()
            )));
        }
        Err(e) => {
            let kept = files.abandon();
            let mut err = cli_error(&args.scenario, e);
            if let (CliError::Runtime(m), false) = (&mut err, kept.is_empty()) {
                let names: Vec<String> = kept.iter().map(|k| k.display().to_string()).collect();
                m.push_str(&format!(
                    "; samples written so far are in {}",
                    names.join(", ")
                ));
            }
            return Err(err);
        }
    };
    if args.keep_trajectories {
        write_deployment(&args.out, &output).map_err(io_err)?;
    }
    files.finish().map_err(io_err)?;
    write_outputs(&args.out, &plan, &output).map_err(io_err)?;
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
pub fn write_outputs(dir: &Path, plan: &RunPlan, o: &RunOutput) -> std::io::Result<()> {
    write_collision_fraction(dir, o)?;
    write_drift(dir, o)?;
    write_deputies(dir, plan, o)?;
    write_whole(dir, "summary.json", (o.summary.to_json() + "\n").as_bytes()).map(|_| ())
}

fn write_collision_fraction(dir: &Path, o: &RunOutput) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "collision_fraction.csv")?;
    let period = o.summary.period_s;
    let continuous = o.summary.collision_check == "continuous";
    if continuous {
        writeln!(f.w(), "{CF_HEADER},collision_fraction_sampled")?;
    } else {
        writeln!(f.w(), "{CF_HEADER}")?;
    }
    for p in &o.collision_fraction {
        let orbit = p.t_s / period;
        if continuous {
            let cf = p.continuous.unwrap_or(p.sampled);
            writeln!(f.w(), "{orbit},{},{cf},{}", p.t_s, p.sampled)?;
        } else {
            writeln!(f.w(), "{orbit},{},{}", p.t_s, p.sampled)?;
        }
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

fn write_deputies(dir: &Path, plan: &RunPlan, o: &RunOutput) -> std::io::Result<()> {
    let convention = plan.metrics.delta_v;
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
        let initial = convention.of(dv);
        let reburn = o.reburns.delta_v_m_s(convention)[j];
        writeln!(
            f.w(),
            "{j},{},{},{},{},{},{},{initial},{},{first},{},{reburn},{},{}",
            p[0],
            p[1],
            p[2],
            dv.vector_m_s[0],
            dv.vector_m_s[1],
            dv.vector_m_s[2],
            o.drift_m[j],
            o.reburns.count()[j],
            initial + reburn,
            o.deputy_half_cd_a_over_m_m2_kg[j],
        )?;
    }
    f.finish().map(|_| ())
}
