//! A command's result folder from start to end: the folder opened under the `--out` rules,
//! manifest.json written when the command starts and completed when it ends, whatever the
//! outcome.

use crate::args::OutArgs;
use crate::error::CliError;
use std::path::{Path, PathBuf};
use swarm_results::folder::{self, FolderError, OpenMode};
use swarm_results::manifest::Manifest;

/// The command line, for the manifest.
#[derive(Clone, Debug, Default)]
pub struct Invocation {
    /// The arguments as given, the program first.
    pub argv: Vec<String>,
}

/// A folder error as a CLI error: a refusal is bad input (exit 2).
pub fn folder_error(e: &FolderError) -> CliError {
    if e.refused {
        CliError::input(e.to_string())
    } else {
        CliError::input(format!("cannot create output directory: {e}"))
    }
}

/// The open mode of `--out` and `--force`.
pub fn mode_of(out: &OutArgs) -> OpenMode {
    if out.force {
        OpenMode::Force
    } else {
        OpenMode::Fresh
    }
}

/// A command's open result folder and its manifest.
pub struct Session {
    dir: PathBuf,
    manifest: Manifest,
    /// The folder's lock, held until the session ends.
    _lock: folder::FolderLock,
}

impl Session {
    /// Opens `out` and writes the manifest (status `running`) and the input copy.
    ///
    /// # Errors
    /// A refused folder (input) or an I/O error (output).
    pub fn start(
        command: &str,
        out: &OutArgs,
        invocation: &Invocation,
        input: &Path,
        input_text: &str,
        resolved: serde_json::Value,
    ) -> Result<Session, CliError> {
        let lock = folder::open(&out.dir, mode_of(out)).map_err(|e| folder_error(&e))?;
        let manifest = Manifest::start(
            command,
            invocation.argv.clone(),
            Some(input.display().to_string()),
            resolved,
            rayon_threads(),
            1,
        );
        manifest
            .begin(&out.dir, input_text.as_bytes())
            .map_err(|e| CliError::output(format!("writing {}: {e}", out.dir.display())))?;
        Ok(Session {
            dir: out.dir.clone(),
            manifest,
            _lock: lock,
        })
    }

    /// Ends the manifest with the command's outcome and passes the outcome on.
    pub fn end(mut self, outcome: Result<(), CliError>) -> Result<(), CliError> {
        let (status, error) = match &outcome {
            Ok(()) => ("completed".to_string(), None),
            Err(e) => (
                format!("failed: {}", e.kind.name()),
                Some(e.message.clone()),
            ),
        };
        let written = self.manifest.finish(&self.dir, &status, error);
        match (outcome, written) {
            (Err(e), _) => Err(e),
            (Ok(()), Err(e)) => Err(CliError::output(format!(
                "writing {}: {e}",
                self.dir.join("manifest.json").display()
            ))),
            (Ok(()), Ok(())) => Ok(()),
        }
    }
}

/// The threads of the engine's default pool.
pub fn rayon_threads() -> usize {
    swarm_results::manifest::default_threads()
}
