//! Reading scenario files: every command's input errors, worded once.

use crate::args::LimitArgs;
use crate::error::CliError;
use std::path::Path;
use swarm_core::plan::MemoryEstimate;
use swarm_core::plan::SharedPlan;
use swarm_core::scenario::ScenarioError;
use swarm_results::czml::{CzmlSink, BYTES_PER_POSITION};
use swarm_results::limits::{check_memory, show_bytes, MemoryLimit};
use swarm_results::oem::OemRequest;
use swarm_results::output_size::{
    available_space, check_output, OutputEstimate, WARN_OUTPUT_BYTES,
};
use swarm_results::run_folder::Exports;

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

/// Reads `path` and parses it with `parse`: the parsed value and the text as given.
///
/// # Errors
/// An unreadable file or a scenario error, naming the file.
pub fn load<T>(
    path: &Path,
    parse: impl FnOnce(&str) -> Result<T, ScenarioError>,
) -> Result<(T, String), CliError> {
    let text = read_text(path)?;
    let value = parse(&text).map_err(|e| scenario_error(path, &e))?;
    Ok((value, text))
}

/// The output error of writing into `dir`.
pub fn write_error(dir: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::output(format!("writing {}: {e}", dir.display()))
}

/// A scenario as JSON with every default filled in (manifest.json's `resolved`).
pub fn resolved(value: &impl serde::Serialize) -> serde_json::Value {
    serde_json::to_value(value).unwrap_or(serde_json::Value::Null)
}

/// Refuses, as an input error naming the file and the key, a run of `path` whose memory
/// `estimate` exceeds `--max-memory` or, without it, what the machine has free
/// (`deputies`: the key that sets the swarm's size, `swarm.deputies` or `deputy`, and the
/// number of deputies).
///
/// # Errors
/// The estimate is over the limit.
pub fn check_fits(
    path: &Path,
    estimate: &MemoryEstimate,
    limits: &LimitArgs,
    deputies: (&'static str, usize),
    step_key: &'static str,
) -> Result<(), CliError> {
    let limit = match limits.max_memory {
        Some(bytes) => MemoryLimit::given(bytes, "--max-memory"),
        None => match MemoryLimit::of_machine() {
            Some(l) => l,
            None => return Ok(()),
        },
    };
    check_memory(estimate, &limit, deputies, step_key, "--max-memory")
        .map_err(|e| scenario_error(path, &e))
}

/// Refuses, as an input error naming the file and `key`, a run of `path` whose output
/// `estimate` exceeds `--max-output` or, without it, the free space of the disk that holds
/// `out`; and says how large the output will be when it is over 1 GB (unless `quiet`).
///
/// # Errors
/// The estimate is over the limit.
pub fn check_output_fits(
    path: &Path,
    estimate: &OutputEstimate,
    limits: &LimitArgs,
    out: &Path,
    key: &'static str,
    quiet: bool,
) -> Result<(), CliError> {
    let limit = match limits.max_output {
        Some(bytes) => Some((bytes, "--max-output".to_string())),
        None => available_space(out)
            .map(|b| (b, format!("free space on the disk of {}", out.display()))),
    };
    if let Some((bytes, source)) = limit {
        check_output(estimate, bytes, &source, key, "--max-output")
            .map_err(|e| scenario_error(path, &e))?;
    }
    if !quiet && estimate.total_bytes > WARN_OUTPUT_BYTES {
        eprintln!(
            "note: the output will be about {} (states of every sample {}) in {}",
            show_bytes(estimate.total_bytes),
            show_bytes(estimate.states_bytes),
            out.display()
        );
    }
    Ok(())
}

/// The exports asked with `--oem` and `--czml`, checked, and what they cost.
pub struct ExportPlan {
    /// What the run writes.
    pub exports: Exports,
    /// Their files [bytes, estimated].
    pub output_bytes: u64,
    /// The memory the CZML positions take until the end of the run [bytes].
    pub memory_bytes: u64,
}

impl ExportPlan {
    /// `estimate` with the memory the exports hold (counted as kept samples).
    pub fn add_memory(&self, estimate: MemoryEstimate) -> MemoryEstimate {
        MemoryEstimate {
            kept_samples_bytes: estimate
                .kept_samples_bytes
                .saturating_add(self.memory_bytes),
            ..estimate
        }
    }
}

/// Checks `--oem deputies` and `--czml` for a run of `n_deputies` under `shared`: both need
/// `chief.epoch`, and the deputies must exist.
///
/// # Errors
/// No epoch, or a bad deputy list, naming the key and the file.
pub fn export_plan(
    path: &Path,
    deputies: Option<&[usize]>,
    czml: bool,
    n_deputies: usize,
    shared: &SharedPlan,
) -> Result<ExportPlan, CliError> {
    let in_file = |e: String| CliError::input(format!("{}: {e}", path.display()));
    let oem = deputies
        .map(|d| OemRequest::new(d, n_deputies, shared.epoch.as_ref()))
        .transpose()
        .map_err(|e| in_file(e.to_string()))?;
    if czml && shared.epoch.is_none() {
        return Err(in_file(
            "chief.epoch: a CZML export needs the epoch of t = 0: give [chief] epoch, ISO 8601 \
             with a time scale, e.g. epoch = \"2025-03-01T12:00:00 UTC\""
                .into(),
        ));
    }
    let kept = shared.trajectory_stride().kept();
    let memory_bytes = if czml {
        CzmlSink::memory_bytes(kept, n_deputies)
    } else {
        0
    };
    // About 75 bytes per position in the document (a time and three numbers).
    let czml_bytes = memory_bytes / BYTES_PER_POSITION * 75;
    let oem_bytes = oem.as_ref().map_or(0, |r| r.estimated_bytes(kept));
    Ok(ExportPlan {
        exports: Exports { oem, czml },
        output_bytes: oem_bytes.saturating_add(czml_bytes),
        memory_bytes,
    })
}
