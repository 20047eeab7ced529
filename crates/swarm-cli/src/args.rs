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
