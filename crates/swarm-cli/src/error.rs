//! CLI errors: bad input (exit 2) or a failed run (exit 1).

use std::fmt;

/// A CLI failure.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: unreadable file, invalid scenario, unusable output directory.
    Input(String),
    /// The run started and failed.
    Runtime(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Input(m) | CliError::Runtime(m) => f.write_str(m),
        }
    }
}
