//! Reading scenario files and preparing output directories: every command's input errors,
//! worded once.

use crate::error::CliError;
use std::path::Path;
use swarm_core::scenario::ScenarioError;

/// The text of `path`.
///
/// # Errors
/// An input error naming the file.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", path.display())))
}

/// A scenario error of the file at `path`, as an input error.
pub fn scenario_error(path: &Path, e: &ScenarioError) -> CliError {
    CliError::input(format!("{}: {e}", path.display()))
}

/// Reads `path` and parses it with `parse`.
///
/// # Errors
/// An unreadable file or a scenario error, naming the file.
pub fn load<T>(
    path: &Path,
    parse: impl FnOnce(&str) -> Result<T, ScenarioError>,
) -> Result<T, CliError> {
    parse(&read_text(path)?).map_err(|e| scenario_error(path, &e))
}

/// Creates the output directory.
///
/// # Errors
/// An input error naming the directory.
pub fn prepare_out_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::input(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })
}

/// The output error of writing into `dir`.
pub fn write_error(dir: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::output(format!("writing {}: {e}", dir.display()))
}
