//! `swarm-cli formation`: a PCO formation after Vadali et al., free or controlled by the LQR
//! with feed-forward, on the inertial J2 truth model. Writes summary.json, cost.csv and
//! controls.csv (with a controller) and states.csv (with `[output] states = true`).

use crate::args::FormationArgs;
use crate::error::CliError;
use crate::input::{load, resolved, scenario_error, write_error};
use crate::interrupt;
use crate::progress::OrbitBar;
use crate::session::{Invocation, Session};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use swarm_core::control::columns::{
    cost_per_year_m2_s3, CONTROLS_COLUMNS, COST_COLUMNS, FORMATION_STATE_COLUMNS,
};
use swarm_core::control::scenario::{parse_formation_scenario, FormationScenario};
use swarm_core::control::simulation::{
    ControlRecord, FormationSimulation, FormationSink, Sample, SimulationError,
};
use swarm_core::control::summary::FormationSummary;
use swarm_core::propagation::SinkError;
use swarm_results::files::{write_whole, PendingFile};

/// Runs the command.
pub fn run(args: &FormationArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (scenario, text) = load(&args.scenario, parse_formation_scenario)?;
    let sim = scenario
        .prepare()
        .map_err(|e| scenario_error(&args.scenario, &e))?;
    let session = Session::start(
        "formation",
        &args.out,
        invocation,
        &args.scenario,
        &text,
        resolved(&scenario),
    )?;
    session.end(execute(args, &scenario, &sim))
}

fn execute(
    args: &FormationArgs,
    scenario: &FormationScenario,
    sim: &FormationSimulation,
) -> Result<(), CliError> {
    let out = args.out.dir.as_path();
    let io_err = write_error(out);
    let period = scenario.period_s();
    // The samples go to their files as they are made: the memory does not grow with the run.
    let mut files = FormationFiles::create(
        out,
        scenario.control.is_some(),
        scenario.output.states == Some(true),
        period,
    )
    .map_err(&io_err)?;
    let bar = OrbitBar::new(args.quiet, sim.duration_s / period);
    let result = sim.run_streaming(
        &mut |fraction| {
            bar.update(fraction);
            !interrupt::requested()
        },
        &mut files,
    );
    bar.finish();
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            let kept = files.abandon();
            let mut message = match &e {
                SimulationError::Cancelled { t_s } => format!(
                    "stopped by a signal after {:.3} orbits",
                    t_s / scenario.period_s()
                ),
                e => format!("formation run failed: {e}"),
            };
            if kept.is_empty() {
                message.push_str(&format!(
                    "; nothing but the manifest is in {}",
                    out.display()
                ));
            } else {
                let names: Vec<String> = kept.iter().map(|k| k.display().to_string()).collect();
                message.push_str(&format!(
                    "; samples written so far are in {}",
                    names.join(", ")
                ));
            }
            return Err(CliError::new(e.kind(), message));
        }
    };
    files.finish().map_err(&io_err)?;
    let summary = FormationSummary::new(scenario, &result);
    write_whole(out, "summary.json", (summary.to_json() + "\n").as_bytes()).map_err(&io_err)?;
    if !args.quiet && scenario.control.is_none() {
        let worst = summary
            .deputies
            .iter()
            .map(|d| d.max_yz_circle_error_m)
            .fold(0.0, f64::max);
        eprintln!(
            "{} deputies, {} orbits of free flight at i = {} deg: largest |rho_yz - rho| {worst:.3} m -> {}",
            summary.n_deputies,
            summary.orbits,
            summary.chief_inclination_deg,
            out.join("summary.json").display()
        );
    } else if !args.quiet {
        eprintln!(
            "{} deputies, {} orbits at i = {} deg ({}): formation cost {:.4e} m^2/s^3/yr \
             (Eq. 66: {:.4e}), {:.2} s -> {}",
            summary.n_deputies,
            summary.orbits,
            summary.chief_inclination_deg,
            summary.mode,
            summary.formation_cost_per_year_m2_s3,
            summary.predicted_formation_cost_per_year_m2_s3,
            summary.wall_time_s,
            out.join("summary.json").display()
        );
    }
    Ok(())
}

/// The files of a formation run, written row by row as the samples are made: cost.csv and
/// controls.csv with a controller, states.csv with `[output] states = true`.
struct FormationFiles {
    cost: Option<PendingFile>,
    controls: Option<PendingFile>,
    states: Option<PendingFile>,
    period_s: f64,
}

impl FormationFiles {
    fn create(dir: &Path, controlled: bool, states: bool, period_s: f64) -> io::Result<Self> {
        let with_header = |name: &str, columns: &[&str]| -> io::Result<PendingFile> {
            let mut f = PendingFile::create(dir, name)?;
            writeln!(f.w(), "{}", columns.join(","))?;
            Ok(f)
        };
        Ok(FormationFiles {
            cost: controlled
                .then(|| with_header("cost.csv", &COST_COLUMNS))
                .transpose()?,
            controls: controlled
                .then(|| with_header("controls.csv", &CONTROLS_COLUMNS))
                .transpose()?,
            states: states
                .then(|| with_header("states.csv", &FORMATION_STATE_COLUMNS))
                .transpose()?,
            period_s,
        })
    }

    /// Renames every file into place.
    fn finish(self) -> io::Result<()> {
        for f in [self.cost, self.controls, self.states]
            .into_iter()
            .flatten()
        {
            f.finish()?;
        }
        Ok(())
    }

    /// Leaves every file under its `.partial` name; returns the paths.
    fn abandon(self) -> Vec<PathBuf> {
        [self.cost, self.controls, self.states]
            .into_iter()
            .flatten()
            .map(PendingFile::abandon)
            .collect()
    }
}

impl FormationSink for FormationFiles {
    fn on_sample(&mut self, s: &Sample) -> Result<(), SinkError> {
        let period = self.period_s;
        if let Some(f) = &mut self.cost {
            for (j, c) in s.cost_m2_s3.iter().enumerate() {
                let yearly = cost_per_year_m2_s3(*c, s.t_s);
                writeln!(f.w(), "{},{},{j},{c},{yearly}", s.t_s / period, s.t_s)?;
            }
        }
        if let Some(f) = &mut self.states {
            for j in 0..s.relative.len() {
                write!(f.w(), "{},{},{j}", s.t_s / period, s.t_s)?;
                for v in s.relative[j]
                    .iter()
                    .chain(&s.filtered[j][..3])
                    .chain(&s.reference[j][..3])
                {
                    write!(f.w(), ",{v}")?;
                }
                f.w().write_all(b"\n")?;
            }
        }
        Ok(())
    }

    fn on_controls(&mut self, records: &[ControlRecord]) -> Result<(), SinkError> {
        let Some(f) = &mut self.controls else {
            return Ok(());
        };
        for h in records {
            let (u, ff) = (h.total_m_s2, h.feedforward_m_s2);
            writeln!(
                f.w(),
                "{},{},{},{},{},{},{},{},{}",
                h.t_s / self.period_s,
                h.t_s,
                h.deputy,
                u[0],
                u[1],
                u[2],
                ff[0],
                ff[1],
                ff[2]
            )?;
        }
        Ok(())
    }
}
