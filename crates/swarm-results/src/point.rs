//! One sweep point: its run folder (every file a `run` writes) and its row, point.json. A
//! point is staged in `.point_NNNN.tmp` and renamed to `point_NNNN` when complete, so a
//! folder `point_NNNN` always holds a finished point.

use crate::files::write_whole;
use crate::run_folder::{run_into, RunFiles, RunFolderError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use swarm_core::experiment::SWEEP_METRICS;
use swarm_core::plan::RunPlan;
use swarm_core::scenario::sweep::SweepPoint;

/// The row file of a point.
pub const POINT_FILE: &str = "point.json";

/// The record of a finished point: its row of the sweep table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// Index of the point.
    pub point: usize,
    /// `completed`, or `failed: <kind>` (the error kind's name).
    pub status: String,
    /// The swept values, as JSON.
    pub values: Vec<serde_json::Value>,
    /// The replicate number (with `replicates`).
    pub replicate: Option<u32>,
    /// The replicate's `swarm.seed` (with `replicates`).
    pub seed: Option<u64>,
    /// The sweep metrics ([`SWEEP_METRICS`]; `None` where not defined or not finite, and for
    /// a point that failed before it produced metrics).
    pub metrics: BTreeMap<String, Option<f64>>,
    /// The error of a failed point.
    pub error: Option<String>,
}

impl PointRecord {
    /// True if the point completed.
    pub fn completed(&self) -> bool {
        self.status == "completed"
    }

    /// The metrics in [`SWEEP_METRICS`] order.
    pub fn metric_values(&self) -> Vec<Option<f64>> {
        SWEEP_METRICS
            .iter()
            .map(|m| self.metrics.get(*m).copied().flatten())
            .collect()
    }

    /// Reads `dir/point.json`.
    ///
    /// # Errors
    /// A missing or unreadable file.
    pub fn read(dir: &Path) -> io::Result<Self> {
        let text = std::fs::read_to_string(dir.join(POINT_FILE))?;
        serde_json::from_str(&text).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
    }

    /// Writes `dir/point.json`.
    ///
    /// # Errors
    /// The I/O error.
    pub fn write(&self, dir: &Path) -> io::Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(io::Error::other)? + "\n";
        write_whole(dir, POINT_FILE, text.as_bytes()).map(|_| ())
    }
}

fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// Runs sweep point `point` with `plan` into `dir` (an empty folder) and writes its
/// point.json (`stop` cancels the run at its next progress check). A failing run is recorded (its kind in `status`, the metrics up to the failure
/// where the run got that far), not returned.
///
/// # Errors
/// Only an I/O error writing the folder.
pub fn run_point(
    dir: &Path,
    point: &SweepPoint,
    plan: &RunPlan,
    files: RunFiles,
    stop: &AtomicBool,
) -> io::Result<PointRecord> {
    let mut record = PointRecord {
        point: point.index,
        status: "completed".into(),
        values: point.values.iter().map(toml_to_json).collect(),
        replicate: point.replicate.map(|r| r.number),
        seed: point.replicate.map(|r| r.seed),
        metrics: SWEEP_METRICS
            .iter()
            .map(|m| (m.to_string(), None))
            .collect(),
        error: None,
    };
    let summary = match run_into(dir, plan, files, &Default::default(), &mut |_| {
        !stop.load(Ordering::Relaxed)
    }) {
        Ok(o) => Some(o.summary),
        Err(RunFolderError::Io(e)) => return Err(e),
        Err(RunFolderError::Run { error, .. }) => {
            record.status = format!("failed: {}", error.kind().name());
            record.error = Some(error.to_string());
            error.into_partial().map(|p| p.summary)
        }
    };
    if let Some(s) = summary {
        // A metric the run did not get far enough to define (a drift before the first orbit
        // of a failed run) is absent, not NaN.
        for (name, v) in SWEEP_METRICS.iter().zip(s.sweep_metrics()) {
            record
                .metrics
                .insert(name.to_string(), v.filter(|x| x.is_finite()));
        }
    }
    record.write(dir)?;
    Ok(record)
}

/// The staging folder of point `index` in `out`.
pub fn staging_dir(out: &Path, index: usize) -> PathBuf {
    out.join(format!(".{}.tmp", crate::folder::point_folder_name(index)))
}

/// An empty staging folder for point `index` (what a killed earlier attempt left is removed).
///
/// # Errors
/// The I/O error.
pub fn fresh_staging_dir(out: &Path, index: usize) -> io::Result<PathBuf> {
    let dir = staging_dir(out, index);
    remove_entry(&dir)?;
    std::fs::create_dir(&dir)?;
    Ok(dir)
}

/// Removes `path` if there is anything at it, never following a symlink: a folder with its
/// contents, a file or a symlink itself.
fn remove_entry(path: &Path) -> io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
        Ok(_) => std::fs::remove_file(path),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// True when `path` is a folder itself, not a symlink to one.
pub fn is_real_dir(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.is_dir())
}

/// Moves a staged point to `point_NNNN`, durably: the staged files are synced, then the folder
/// is renamed and the parent synced. After a crash a point is either wholly there or absent.
///
/// # Errors
/// The I/O error.
pub fn commit_point(out: &Path, staged: &Path, index: usize) -> io::Result<PathBuf> {
    let target = out.join(crate::folder::point_folder_name(index));
    if let Ok(d) = std::fs::File::open(staged) {
        let _ = d.sync_all();
    }
    if is_real_dir(&target) {
        // A point committed by an earlier attempt (a Dask task run twice): keep the first.
        std::fs::remove_dir_all(staged)?;
        return Ok(target);
    }
    // Anything else at the name (a file, a symlink) is not a point of this sweep: replaced,
    // never followed.
    if !is_real_dir(&target) && std::fs::symlink_metadata(&target).is_ok() {
        std::fs::remove_file(&target)?;
    }
    if let Err(e) = std::fs::rename(staged, &target) {
        // Another attempt committed the point in between: keep the first.
        if is_real_dir(&target) {
            std::fs::remove_dir_all(staged)?;
            return Ok(target);
        }
        return Err(e);
    }
    if let Ok(d) = std::fs::File::open(out) {
        let _ = d.sync_all();
    }
    Ok(target)
}

/// The files of a point folder, name and bytes (to ship a point from a remote worker).
///
/// # Errors
/// The I/O error.
pub fn folder_files(dir: &Path) -> io::Result<Vec<(String, Vec<u8>)>> {
    let mut files = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let e = e?;
        if e.file_type()?.is_file() {
            files.push((
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path())?,
            ));
        }
    }
    files.sort();
    Ok(files)
}

/// Writes shipped `files` into a staging folder of point `index` and commits it.
///
/// # Errors
/// A file name with a path separator, or the I/O error.
pub fn commit_point_files(
    out: &Path,
    index: usize,
    files: &[(String, Vec<u8>)],
) -> io::Result<PathBuf> {
    let staged = fresh_staging_dir(out, index)?;
    for (name, bytes) in files {
        if name.contains(['/', '\\']) || name.starts_with('.') {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("point file name {name:?}"),
            ));
        }
        write_whole(&staged, name, bytes)?;
    }
    commit_point(out, &staged, index)
}
