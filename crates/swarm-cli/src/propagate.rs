//! `swarm-cli propagate`: every sample of every deputy to states.csv, the chief to chief.csv,
//! the integrators' work to report.json.

use crate::args::PropagateArgs;
use crate::error::CliError;
use crate::output::{write_row, write_whole, PendingFile};
use std::io::Write;
use std::path::Path;
use std::time::Instant;
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, PropagationReport, SampleSink, SampleWindow, SinkError,
};
use swarm_core::plan::PropagatePlan;
use swarm_core::propagation::Formulation;
use swarm_core::scenario::{deserialize_toml, Scenario};

/// Header of states.csv (part of the external contract).
pub const STATES_HEADER: &str = "t_s,deputy,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s";
/// Header of chief.csv (part of the external contract).
pub const CHIEF_HEADER: &str = "t_s,r_m,vx_m_s,h_m2_s,raan_rad,inc_rad,argl_rad";

/// Reads a scenario file (its values are checked once, by the plan built from it).
pub fn load_scenario(path: &Path) -> Result<Scenario, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))?;
    deserialize_toml(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// Creates the output directory.
pub fn prepare_out_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::Input(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })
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
        writeln!(s.states.w(), "{STATES_HEADER}")?;
        writeln!(s.chief.w(), "{CHIEF_HEADER}")?;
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
    let plan = PropagatePlan::new(&scenario)
        .map_err(|e| CliError::Input(format!("{}: {e}", args.scenario.display())))?;
    prepare_out_dir(&args.out)?;
    let io_err =
        |e: std::io::Error| CliError::Runtime(format!("writing {}: {e}", args.out.display()));
    let mut sink = CsvSink::create(&args.out).map_err(io_err)?;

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
            return Err(CliError::Runtime(format!(
                "propagation failed: {e}; samples written so far are in {} and {}",
                kept[0].display(),
                kept[1].display()
            )));
        }
    };
    let states = sink.states.finish().map_err(io_err)?;
    sink.chief.finish().map_err(io_err)?;
    let json = report_json(&scenario, p.times().len(), p.period_s(), wall, &report);
    write_whole(&args.out, "report.json", json.as_bytes()).map_err(io_err)?;
    if !args.quiet {
        eprintln!(
            "propagated {} deputies over {} orbits ({} samples, {} model, {}) in {wall:.3} s -> {}",
            scenario.deputies.len(),
            scenario.output.orbits,
            p.times().len(),
            scenario.dynamics.model.name(),
            scenario.integrator.method,
            states.display()
        );
    }
    Ok(())
}

fn stats_json(s: &swarm_core::integrate::Stats) -> String {
    format!(
        "{{\"steps\": {}, \"accepted\": {}, \"rejected\": {}, \"rhs_evaluations\": {}, \"dense_evaluations\": {}}}",
        s.steps, s.accepted, s.rejected, s.rhs_evaluations, s.dense_evaluations
    )
}

fn report_json(
    s: &Scenario,
    samples: usize,
    period_s: f64,
    wall_s: f64,
    r: &PropagationReport,
) -> String {
    format!(
        "{{\n  \"n_deputies\": {},\n  \"orbits\": {},\n  \"samples\": {samples},\n  \"period_s\": {period_s},\n  \
         \"model\": \"{}\",\n  \"method\": \"{}\",\n  \"wall_time_s\": {wall_s},\n  \"blocks\": {},\n  \
         \"chief_stats\": {},\n  \"deputy_stats\": {}\n}}\n",
        s.deputies.len(),
        s.output.orbits,
        s.dynamics.model.name(),
        s.integrator.method,
        r.blocks,
        stats_json(&r.chief),
        stats_json(&r.deputies)
    )
}
