//! `swarm-cli`: propagate spacecraft swarms from TOML scenario files. The binary is
//! [`run_cli`] on the process arguments; the exit codes are [`error::exit_code`]'s.

pub mod args;
pub mod error;
mod formation;
mod input;
mod interrupt;
mod progress;
mod propagate;
mod run;
mod session;
mod sweep;
mod track;

use clap::Parser;
use std::ffi::OsString;

/// Runs the command line `args` (the program name first) and returns the exit code: 0 on
/// success, else the code of the failure's kind, after printing `error: <message>`.
pub fn run_cli<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let invocation = session::Invocation {
        argv: args
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect(),
    };
    let cli = match args::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return e.exit_code();
        }
    };
    interrupt::install();
    if let Err(e) = start_threads() {
        eprintln!("error: {e}");
        return e.exit_code();
    }
    let result = match &cli.command {
        args::Command::Propagate(a) => propagate::run(a, &invocation),
        args::Command::Run(a) => run::run(a, &invocation),
        args::Command::Sweep(a) => sweep::run(a, &invocation),
        args::Command::Formation(a) => formation::run(a, &invocation),
        args::Command::Track(a) => track::run(a, &invocation),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// Starts the engine's thread pool (`RAYON_NUM_THREADS` threads, default one per core) before
/// anything is read or written, so that threads the system will not give (a process or memory
/// limit) are an error that says so, not a panic in the middle of a run. A pool that is
/// already running (a second command in one process) is used as it is.
///
/// # Errors
/// A thread could not be started (bad input: nothing is written).
fn start_threads() -> Result<(), error::CliError> {
    swarm_results::limits::check_thread_room().map_err(error::CliError::input)?;
    match rayon::ThreadPoolBuilder::new().build_global() {
        Err(e) if std::error::Error::source(&e).is_some() => Err(error::CliError::input(
            swarm_results::limits::threads_not_started(&e),
        )),
        _ => Ok(()),
    }
}
