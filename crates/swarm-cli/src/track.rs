//! `swarm-cli track`: deputies following a reference relative orbit under the impulsive LQR on
//! the J2 (+ drag) truth model (Morgan et al., Section V.C: the J2-invariant reference of
//! Eqs. 43-44 against the HCW concentric PRO of Eq. 14). Writes summary.json (the
//! [`TrackingSummary`]), cases.csv (one row per case, means over the deputies) and, with
//! `[output] history = true`, history.csv (one row per control instant of every flight).

use crate::args::TrackArgs;
use crate::error::CliError;
use crate::input::{check_fits, check_output_fits, load, resolved, scenario_error, write_error};
use crate::interrupt;
use crate::progress::FlightBar;
use crate::session::{Invocation, Session};
use std::io::Write;
use std::path::Path;
use swarm_core::error::ErrorKind;
use swarm_core::tracking::columns::{CASES_COLUMNS, HISTORY_COLUMNS};
use swarm_core::tracking::{
    parse_tracking_scenario, run_tracking_with_progress, PreparedTracking, ReferenceKind,
    TrackingError, TrackingOutput, TrackingScenario, TrackingSummary,
};
use swarm_results::files::{write_whole, PendingFile};
use swarm_results::output_size::tracking_output;

/// Runs the command.
pub fn run(args: &TrackArgs, invocation: &Invocation) -> Result<(), CliError> {
    let (scenario, text) = load(&args.scenario, parse_tracking_scenario)?;
    let prepared = scenario
        .prepare()
        .map_err(|e| scenario_error(&args.scenario, &e))?;
    // What cannot fit is refused before anything is written.
    check_fits(
        &args.scenario,
        &prepared.memory_estimate(),
        &args.limits,
        ("reference.positions_m", prepared.positions_m.len()),
        "output.orbits",
    )?;
    check_output_fits(
        &args.scenario,
        &tracking_output(&prepared),
        &args.limits,
        &args.out.dir,
        "output.orbits",
        args.quiet,
    )?;
    let session = Session::start(
        "track",
        &args.out,
        invocation,
        &args.scenario,
        &text,
        resolved(&scenario),
    )?;
    session.end(execute(args, &scenario, &prepared))
}

fn execute(
    args: &TrackArgs,
    scenario: &TrackingScenario,
    prepared: &PreparedTracking,
) -> Result<(), CliError> {
    let out = args.out.dir.as_path();
    let io_err = write_error(out);
    let bar = FlightBar::new(
        args.quiet,
        prepared.cases.len() * prepared.positions_m.len(),
    );
    let result =
        run_tracking_with_progress(prepared, &|done, _| bar.update(done), interrupt::flag());
    bar.finish();
    let output = match result {
        Ok(o) => o,
        Err(TrackingError::Incomplete { partial }) => *partial,
        Err(TrackingError::Cancelled) => {
            return Err(CliError::new(
                ErrorKind::Cancelled,
                format!(
                    "stopped by a signal before every flight landed; nothing but the \
                     manifest is in {}",
                    out.display()
                ),
            ))
        }
        Err(e) if !e.kind().is_runtime() => {
            return Err(CliError::input(format!("{}: {e}", args.scenario.display())))
        }
        Err(e) => return Err(CliError::new(e.kind(), format!("track run failed: {e}"))),
    };
    let status = output.status();
    let summary = TrackingSummary::new(scenario, prepared, &output, status);
    write_cases(out, &summary).map_err(&io_err)?;
    if prepared.flight.keep_history {
        write_history(out, &output, prepared.flight.period_s).map_err(&io_err)?;
    }
    write_whole(out, "summary.json", (summary.to_json() + "\n").as_bytes()).map_err(&io_err)?;
    if let Some(first) = output.failures.first() {
        return Err(CliError::new(
            first.error.kind(),
            format!(
                "track run: {}; the flights that succeeded are in {}",
                summary.status,
                out.join("summary.json").display()
            ),
        ));
    }
    if !args.quiet {
        eprintln!("{}", console_line(&summary, out));
    }
    Ok(())
}

/// The one-line summary: delta-V per orbit to follow each reference (first drag setting,
/// without errors where flown) and the closure of the J2 reference.
fn console_line(s: &TrackingSummary, out: &Path) -> String {
    let first_drag = s.truth.drag_cases.first().copied().unwrap_or(false);
    let mut parts = Vec::new();
    for kind in ReferenceKind::ALL {
        let mut rows = s
            .tracking
            .iter()
            .filter(|t| t.reference == kind && t.drag == first_drag);
        let row = rows.clone().find(|t| !t.errors).or_else(|| rows.next());
        if let Some(t) = row {
            parts.push(format!(
                "{} {:.4e} m/s/orbit",
                kind.name(),
                t.delta_v_per_orbit_m_s
            ));
        }
    }
    let tracked = if parts.is_empty() {
        "no controlled flights".to_string()
    } else {
        format!(
            "dV ({}{}): {}",
            if first_drag { "J2+drag" } else { "J2" },
            if s.tracking.iter().all(|t| t.errors) {
                ", with errors"
            } else {
                ""
            },
            parts.join(", ")
        )
    };
    format!(
        "{} deputies, {} orbits, {} cases: {tracked}; J2 reference closure {:.3} m, centre \
         drift {:.3e} m/orbit; {:.2} s -> {}",
        s.n_deputies,
        s.orbits,
        s.cases.len(),
        s.reference.mean_closure_position_error_m,
        s.reference.mean_centre_drift_m_per_orbit,
        s.wall_time_s,
        out.join("summary.json").display()
    )
}

fn write_cases(dir: &Path, s: &TrackingSummary) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "cases.csv")?;
    writeln!(f.w(), "{}", CASES_COLUMNS.join(","))?;
    for c in &s.cases {
        let (free_dev, free_eq1) = s
            .free_drift_of(c)
            .map_or((String::new(), String::new()), |d| {
                (
                    d.deviation_rate_m_per_orbit.to_string(),
                    d.eq1_drift_m_per_orbit.to_string(),
                )
            });
        let m = &c.mean;
        writeln!(
            f.w(),
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{free_dev},{free_eq1}",
            c.case,
            c.reference.name(),
            c.drag,
            c.controlled,
            c.errors,
            c.flights_ok,
            m.delta_v_per_orbit_m_s,
            m.delta_v_sum_abs_per_orbit_m_s,
            m.delta_v_total_m_s,
            m.impulses_fired,
            m.rms_position_error_m,
            m.max_position_error_m,
            m.final_position_error_m,
            m.deviation_rate_m_per_orbit,
            m.eq1_drift_m_per_orbit,
        )?;
    }
    f.finish().map(|_| ())
}

fn write_history(dir: &Path, out: &TrackingOutput, period_s: f64) -> std::io::Result<()> {
    let mut f = PendingFile::create(dir, "history.csv")?;
    writeln!(f.w(), "{}", HISTORY_COLUMNS.join(","))?;
    for (c, j, h) in out.history_rows() {
        write!(
            f.w(),
            "{c},{j},{},{},{}",
            h.t_s,
            h.t_s / period_s,
            h.argl_rad
        )?;
        for v in h
            .reference
            .iter()
            .chain(&h.deputy)
            .chain(&h.delta_v_m_s)
            .chain(std::iter::once(&h.cumulative_delta_v_m_s))
        {
            write!(f.w(), ",{v}")?;
        }
        f.w().write_all(b"\n")?;
    }
    f.finish().map(|_| ())
}
