//! `swarm-cli`: propagate spacecraft swarms from TOML scenario files.
//!
//! Exit codes: 0 success, 1 a run that failed while integrating (the files written so far are
//! kept with a `.partial` suffix), 2 bad input (nothing is written).

mod args;
mod error;
mod formation;
mod output;
mod propagate;
mod run;
mod sweep;
mod track;

use clap::Parser;
use error::CliError;

fn main() {
    let cli = args::Cli::parse();
    let result = match &cli.command {
        args::Command::Propagate(a) => propagate::run(a),
        args::Command::Run(a) => run::run(a),
        args::Command::Sweep(a) => sweep::run(a),
        args::Command::Formation(a) => formation::run(a),
        args::Command::Track(a) => track::run(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(match e {
            CliError::Input(_) => 2,
            CliError::Runtime(_) => 1,
        });
    }
}
