//! `swarm-cli formation`: a PCO formation after Vadali et al., free or controlled by the LQR
//! with feed-forward, on the inertial J2 truth model. Writes summary.json, cost.csv and
//! controls.csv (with a controller) and states.csv (with `[output] states = true`).

use crate::args::FormationArgs;
use crate::error::CliError;
use crate::input::{load, resolved, scenario_error, write_error};
use crate::interrupt;
use crate::progress::OrbitBar;
use crate::session::{Invocation, Session};
use std::io::Write;
use std::path::Path;
use swarm_core::control::columns::{
    cost_per_year_m2_s3, CONTROLS_COLUMNS, COST_COLUMNS, FORMATION_STATE_COLUMNS,
};
use swarm_core::control::scenario::{parse_formation_scenario, FormationScenario};
use swarm_core::control::simulation::FormationSimulation;
use swarm_core::control::simulation::{SimulationError, SimulationResult};
use swarm_core::control::summary::FormationSummary;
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
    let bar = OrbitBar::new(args.quiet, sim.duration_s / scenario.period_s());
    let result = sim.run_with_progress(&mut |fraction| {
        bar.update(fraction);
        !interrupt::requested()
    });
    bar.finish();
    let result = result.map_err(|e| match e {
        SimulationError::Cancelled { t_s } => CliError::new(
            e.kind(),
            format!(
                "stopped by a signal after {:.3} orbits; nothing but the manifest is in {}",
                t_s / scenario.period_s(),
                out.display()
            ),
        ),
        e => CliError::new(e.kind(), format!("formation run failed: {e}")),
    })?;
    let io_err = write_error(out);
    let period = scenario.period_s();
    if scenario.control.is_some() {
        write_cost(out, &result, period).map_err(&io_err)?;
        write_controls(out, &result, period).map_err(&io_err)?;
    }
    if scenario.output.states == Some(true) {
        write_states(out, &result, period).map_err(&io_err)?;
    }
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

fn write_cost(dir: &Path, r: &SimulationResult, period: f64) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "cost.csv")?;
    writeln!(f.w(), "{}", COST_COLUMNS.join(","))?;
    for s in &r.samples {
        for (j, c) in s.cost_m2_s3.iter().enumerate() {
            let yearly = cost_per_year_m2_s3(*c, s.t_s);
            writeln!(f.w(), "{},{},{j},{c},{yearly}", s.t_s / period, s.t_s)?;
        }
    }
    f.finish().map(|_| ())
}

fn write_controls(dir: &Path, r: &SimulationResult, period: f64) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "controls.csv")?;
    writeln!(f.w(), "{}", CONTROLS_COLUMNS.join(","))?;
    for h in &r.history {
        let (u, ff) = (h.total_m_s2, h.feedforward_m_s2);
        writeln!(
            f.w(),
            "{},{},{},{},{},{},{},{},{}",
            h.t_s / period,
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
    f.finish().map(|_| ())
}

fn write_states(dir: &Path, r: &SimulationResult, period: f64) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "states.csv")?;
    writeln!(f.w(), "{}", FORMATION_STATE_COLUMNS.join(","))?;
    for s in &r.samples {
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
    f.finish().map(|_| ())
}
