//! `swarm-cli track`: follow a reference relative orbit with a feedback controller.

use crate::args::TrackArgs;
use crate::error::CliError;

/// Runs the command.
pub fn run(args: &TrackArgs) -> Result<(), CliError> {
    Err(CliError::Input(format!(
        "{}: `track` is not implemented yet",
        args.scenario.display()
    )))
}
