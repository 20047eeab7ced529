//! `swarm-cli propagate`: every sample of every deputy to states.csv, the chief to chief.csv,
//! the integrators' work to report.json.

use crate::args::PropagateArgs;
use crate::error::CliError;
use crate::input::{load, prepare_out_dir, scenario_error, write_error};
use crate::output::{write_row, write_whole, PendingFile};
use std::io::Write;
use std::path::Path;
use std::time::Instant;
use swarm_core::plan::PropagatePlan;
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, Formulation, SampleSink, SampleWindow, SinkError,
    CHIEF_COLUMNS, STATE_COLUMNS,
};
use swarm_core::scenario::{deserialize_toml, Scenario};

/// Reads a scenario file (its values are checked once, by the plan built from it).
pub fn load_scenario(path: &Path) -> Result<Scenario, CliError> {
    load(path, deserialize_toml)
}

/// Streams samples to states.csv and chief.csv.
pub struct CsvSink {
    /// states.csv.
    pub states: PendingFile,
    /// chief.csv.
    pub chief: PendingFile,
}

impl CsvSink {
    /// Creates both files in `dir` with their headers.
    pub fn create(dir: &Path) -> std::io::Result<Self> {
        let mut s = CsvSink {
            states: PendingFile::create(dir, "states.csv")?,
            chief: PendingFile::create(dir, "chief.csv")?,
        };
        writeln!(s.states.w(), "{}", STATE_COLUMNS.join(","))?;
        writeln!(s.chief.w(), "{}", CHIEF_COLUMNS.join(","))?;
        Ok(s)
    }
}

impl SampleSink for CsvSink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        for k in 0..w.len() {
            let t = w.t_s[k];
            write_row(self.chief.w(), t, None, &w.chief[k])?;
            let out = self.states.w();
            for j in 0..w.n_deputies() {
                write_row(out, t, Some(j), w.deputy(k, j))?;
            }
        }
        Ok(())
    }
}

/// Runs the command.
pub fn run(args: &PropagateArgs) -> Result<(), CliError> {
    let scenario = load_scenario(&args.scenario)?;
    let plan = PropagatePlan::new(&scenario).map_err(|e| scenario_error(&args.scenario, &e))?;
    prepare_out_dir(&args.out)?;
    let io_err = write_error(&args.out);
    let mut sink = CsvSink::create(&args.out).map_err(&io_err)?;

    let start = Instant::now();
    let p = &plan;
    let result = match p.formulation() {
        Formulation::Relative => propagate_swarm(&p.problem, p.settings(), p.times(), &mut sink),
        Formulation::Inertial => propagate_inertial(&p.problem, p.settings(), p.times(), &mut sink),
    };
    let wall = start.elapsed().as_secs_f64();
    let report = match result {
        Ok(r) => r,
        Err(e) => {
            let kept = [sink.states.abandon(), sink.chief.abandon()];
            return Err(CliError::new(
                e.kind(),
                format!(
                    "propagation failed: {e}; samples written so far are in {} and {}",
                    kept[0].display(),
                    kept[1].display()
                ),
            ));
        }
    };
    let states = sink.states.finish().map_err(&io_err)?;
    sink.chief.finish().map_err(&io_err)?;
    let json = plan.report(wall, &report).to_json() + "\n";
    write_whole(&args.out, "report.json", json.as_bytes()).map_err(&io_err)?;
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
