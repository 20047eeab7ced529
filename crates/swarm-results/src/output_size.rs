//! The size of a command's output files, estimated from its plan before it runs, and the free
//! space of the disk they go to: a run whose files cannot fit is refused with the key that
//! makes them large, instead of failing with a full disk part-way (issue 16). The bytes per
//! row are measured on the shipped examples (`examples/nominal.toml` with
//! `--keep-trajectories`, `examples/propagate_nominal.toml`); the values of a row have up to
//! 17 significant digits, so a run's real size is within about 20 % of the estimate.

use crate::columnar::Format;
use crate::limits::show_bytes;
use crate::run_folder::RunFiles;
use std::path::Path;
use swarm_core::plan::{PropagatePlan, RunPlan, SweepPlan};
use swarm_core::scenario::ScenarioError;
use swarm_core::tracking::PreparedTracking;

/// A states.csv row (`t_s,deputy` and six values): measured 138 B (run) and 140 B (propagate).
pub const CSV_STATE_ROW_BYTES: u64 = 140;
/// A states.parquet row: measured 61 B (compressed).
pub const PARQUET_STATE_ROW_BYTES: u64 = 61;
/// A chief.csv row: measured 132 B; chief.parquet 86 B.
pub const CSV_CHIEF_ROW_BYTES: u64 = 132;
/// A chief.parquet row.
pub const PARQUET_CHIEF_ROW_BYTES: u64 = 86;
/// The metric series of one sample (collision_fraction and drift): measured 88 B as CSV,
/// 48 B as Parquet.
pub const CSV_METRICS_SAMPLE_BYTES: u64 = 88;
/// The same, as Parquet.
pub const PARQUET_METRICS_SAMPLE_BYTES: u64 = 48;
/// A deputy's rows of deputies.csv (182 B) and deployment.csv (60 B).
pub const DEPUTY_ROW_BYTES: u64 = 242;
/// A history.csv row of `track` (20 numbers): measured 356 B on examples/tracking.toml.
pub const CSV_HISTORY_ROW_BYTES: u64 = 400;
/// The `time_utc` column of a CSV row (`output.time_utc`): a comma and 30 characters, measured
/// 31 B per row of states.csv and chief.csv.
pub const CSV_TIME_UTC_BYTES: u64 = 31;
/// The same column in states.parquet, where a window's deputies share each label: measured
/// 0.21 B per row (200 deputies), rounded up.
pub const PARQUET_STATE_TIME_UTC_BYTES: u64 = 1;
/// The same column in chief.parquet: measured 41 B per row.
pub const PARQUET_CHIEF_TIME_UTC_BYTES: u64 = 41;

/// Above this size a command says how large its output will be before it starts.
pub const WARN_OUTPUT_BYTES: u64 = 1 << 30;

/// The estimated size of a command's output files.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OutputEstimate {
    /// All files [bytes].
    pub total_bytes: u64,
    /// Of which the per-sample states of every deputy (states.csv or states.parquet) [bytes].
    pub states_bytes: u64,
}

impl OutputEstimate {
    /// The sum of two estimates (the points of a sweep).
    pub fn plus(self, other: OutputEstimate) -> OutputEstimate {
        OutputEstimate {
            total_bytes: self.total_bytes.saturating_add(other.total_bytes),
            states_bytes: self.states_bytes.saturating_add(other.states_bytes),
        }
    }
}

/// The output of `run` (and of one sweep point) with `files`.
pub fn run_output(plan: &RunPlan, files: RunFiles) -> OutputEstimate {
    let samples = plan.shared.times.len() as u64;
    let kept = plan.shared.trajectory_stride().kept() as u64;
    let n = plan.swarm.deputies as u64;
    let parquet = files.format == Format::Parquet;
    let (state_row, chief_row, metrics) = if parquet {
        (
            PARQUET_STATE_ROW_BYTES,
            PARQUET_CHIEF_ROW_BYTES,
            PARQUET_METRICS_SAMPLE_BYTES,
        )
    } else {
        (
            CSV_STATE_ROW_BYTES,
            CSV_CHIEF_ROW_BYTES,
            CSV_METRICS_SAMPLE_BYTES,
        )
    };
    let (state_row, chief_row) = with_time_utc(plan.shared.time_utc, parquet, state_row, chief_row);
    let states_bytes = if files.keep_trajectories {
        kept.saturating_mul(n).saturating_mul(state_row)
    } else {
        0
    };
    let chief = if files.keep_trajectories {
        kept.saturating_mul(chief_row)
    } else {
        0
    };
    let total_bytes = states_bytes
        .saturating_add(chief)
        .saturating_add(samples.saturating_mul(metrics))
        .saturating_add(n.saturating_mul(DEPUTY_ROW_BYTES));
    OutputEstimate {
        total_bytes,
        states_bytes,
    }
}

/// The output of every point of a sweep with `files` (an upper bound when resuming).
pub fn sweep_output(plan: &SweepPlan, files: RunFiles) -> OutputEstimate {
    plan.plans.iter().fold(OutputEstimate::default(), |sum, p| {
        sum.plus(run_output(p, files))
    })
}

/// The output of `propagate` (states.csv and chief.csv).
pub fn propagate_output(plan: &PropagatePlan) -> OutputEstimate {
    let samples = plan.shared.trajectory_stride().kept() as u64;
    let n = plan.problem.deputies0.len() as u64;
    let (state_row, chief_row) = with_time_utc(
        plan.shared.time_utc,
        false,
        CSV_STATE_ROW_BYTES,
        CSV_CHIEF_ROW_BYTES,
    );
    let states_bytes = samples.saturating_mul(n).saturating_mul(state_row);
    OutputEstimate {
        total_bytes: states_bytes.saturating_add(samples.saturating_mul(chief_row)),
        states_bytes,
    }
}

/// The bytes of a states row and a chief row, with the `time_utc` column if `time_utc`.
fn with_time_utc(time_utc: bool, parquet: bool, state_row: u64, chief_row: u64) -> (u64, u64) {
    match (time_utc, parquet) {
        (false, _) => (state_row, chief_row),
        (true, false) => (
            state_row + CSV_TIME_UTC_BYTES,
            chief_row + CSV_TIME_UTC_BYTES,
        ),
        (true, true) => (
            state_row + PARQUET_STATE_TIME_UTC_BYTES,
            chief_row + PARQUET_CHIEF_TIME_UTC_BYTES,
        ),
    }
}

/// The output of `track`: history.csv (with `output.history`, a row per control instant of
/// every flight) and summary.json and cases.csv (a few kilobytes per case).
pub fn tracking_output(p: &PreparedTracking) -> OutputEstimate {
    let flights = (p.cases.len() as u64).saturating_mul(p.positions_m.len() as u64);
    let history = if p.flight.keep_history {
        flights
            .saturating_mul(p.flight.intervals() as u64 + 1)
            .saturating_mul(CSV_HISTORY_ROW_BYTES)
    } else {
        0
    };
    OutputEstimate {
        total_bytes: history.saturating_add((p.cases.len() as u64).saturating_mul(4_000)),
        states_bytes: 0,
    }
}

/// The free space [bytes] of the file system that holds `dir`, measured at its nearest
/// existing ancestor (a folder still to be created gets its parent's space); `None` where it
/// cannot be read.
pub fn available_space(dir: &Path) -> Option<u64> {
    let mut at = Some(dir);
    while let Some(p) = at {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        if p.exists() {
            return fs4::available_space(p).ok();
        }
        at = p.parent();
    }
    None
}

/// Refuses an `estimate` larger than `limit_bytes` (from `source`: `--max-output` or the
/// disk's free space), naming `key`, the key that makes the output large, and
/// `override_hint`, how to lift the limit.
///
/// # Errors
/// The estimate is over the limit.
pub fn check_output(
    estimate: &OutputEstimate,
    limit_bytes: u64,
    source: &str,
    key: &'static str,
    override_hint: &str,
) -> Result<(), ScenarioError> {
    if estimate.total_bytes <= limit_bytes {
        return Ok(());
    }
    Err(ScenarioError::new(
        key,
        format!(
            "makes the output about {} (of which the states of every sample {}), more than the {} \
             of {source} (allowed: output that fits; fewer samples or deputies, --format parquet, \
             or {override_hint} overrides)",
            show_bytes(estimate.total_bytes),
            show_bytes(estimate.states_bytes),
            show_bytes(limit_bytes),
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_estimate_over_the_limit_names_the_key_and_both_sizes() {
        let e = OutputEstimate {
            total_bytes: 3 << 30,
            states_bytes: 2 << 30,
        };
        assert!(check_output(&e, 4 << 30, "the disk", "output.samples_per_orbit", "x").is_ok());
        let err = check_output(
            &e,
            1 << 30,
            "--max-output",
            "output.samples_per_orbit",
            "--max-output",
        )
        .unwrap_err()
        .to_string();
        assert!(err.starts_with("output.samples_per_orbit: "), "{err}");
        assert!(
            err.contains("about 3.2 GB") && err.contains("2.1 GB"),
            "{err}"
        );
        assert!(err.contains("--max-output"), "{err}");
    }

    #[test]
    fn free_space_is_read_at_the_nearest_existing_folder() {
        let d = tempfile::tempdir().unwrap();
        let deep = d.path().join("a/b/c");
        assert!(available_space(&deep).is_some_and(|b| b > 0));
        assert_eq!(available_space(&deep), available_space(d.path()));
    }
}
