//! Command-line arguments.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Spacecraft-swarm propagation under J2 and drag (Morgan et al.; Vadali et al.).
#[derive(Debug, Parser)]
#[command(name = "swarm-cli", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Propagate the deputies of a scenario and write their LVLH states and the chief's hybrid
    /// elements at every sample (states.csv, chief.csv, report.json).
    Propagate(PropagateArgs),
    /// Deploy a swarm, apply the initial burn of a guidance law, propagate and measure drift
    /// and collisions (summary.json, collision_fraction.csv, deputies.csv).
    Run(RunArgs),
    /// Run a base scenario over the cartesian product of the values in its [sweep] table
    /// (sweep.csv, plus one run folder per point).
    Sweep(SweepArgs),
    /// Fly a PCO formation (Vadali et al.) on the inertial J2 truth model, free or with the
    /// fuel-balanced LQR (summary.json; cost.csv and controls.csv with a controller; states.csv
    /// on request).
    Formation(FormationArgs),
    /// Track a reference relative orbit (Morgan et al., Section V.C: the J2-invariant reference
    /// of Eqs. 43-44 or the HCW concentric PRO) with a feedback controller under J2 and drag,
    /// with navigation and actuator errors.
    Track(TrackArgs),
}

/// Arguments of `track`.
#[derive(Debug, Args)]
pub struct TrackArgs {
    /// Tracking scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `formation`.
#[derive(Debug, Args)]
pub struct FormationArgs {
    /// Formation scenario file (TOML) with [chief], [formation] and optional [control].
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `propagate`.
#[derive(Debug, Args)]
pub struct PropagateArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML) with [swarm], [guidance] and [metrics] tables.
    pub scenario: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Also write every sample (states.csv, in the format of `propagate`, with the rows at
    /// t = 0 holding the state just after the burn) and the deployment (deployment.csv).
    #[arg(long)]
    pub keep_trajectories: bool,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep file: a `run` scenario plus a [sweep] table of "dotted.key" = [values].
    pub sweep: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Print nothing on success.
    #[arg(long, short)]
    pub quiet: bool,
}
