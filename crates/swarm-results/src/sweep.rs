//! Sweeps into a result folder: points run side by side (`jobs`, each with its own thread
//! pool), each committed atomically as `point_NNNN` with its point.json; a failed point is
//! recorded and the grid goes on; a resumed sweep skips the points already in the folder; the
//! table (sweep.csv, sweep.parquet) is assembled from the point records at the end, so a
//! local, resumed or distributed sweep writes the same table.

use crate::folder::{self, point_index, staged_index, FolderError, OpenMode};
use crate::manifest::{Manifest, PointStatus, INPUT_COPY};
use crate::point::{commit_point, fresh_staging_dir, run_point, PointRecord};
use crate::run_folder::RunFiles;
use crate::table::write_table;
use std::collections::BTreeMap;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use swarm_core::plan::SweepPlan;

/// What a sweep is run from: the input as given and the command line, for the manifest.
#[derive(Clone, Debug)]
pub struct SweepInput {
    /// The input's bytes as given (copied to input.toml; a resume must give the same bytes).
    pub text: Vec<u8>,
    /// The input file's path as given, if it is a file.
    pub path: Option<String>,
    /// The command (`sweep`, `python.sweep`).
    pub command: String,
    /// The command line.
    pub argv: Vec<String>,
}

/// How a sweep runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepOptions {
    /// Points run side by side (at least 1).
    pub jobs: usize,
    /// Threads per point (`None`: the cores divided among the jobs, at least 1).
    pub threads: Option<usize>,
    /// What each point writes besides its metrics.
    pub files: RunFiles,
}

/// The key of the manifest's `resolved` object that records what every point writes.
const POINT_FILES_KEY: &str = "point_files";

/// What every point of a sweep writes besides its metrics, as recorded in the manifest.
fn point_files_json(files: RunFiles) -> serde_json::Value {
    serde_json::json!({
        "keep_trajectories": files.keep_trajectories,
        "format": files.format.name(),
        "frame": files.frame.name(),
    })
}

impl SweepOptions {
    /// The threads each point runs on.
    pub fn threads_per_point(&self) -> usize {
        self.threads.unwrap_or_else(|| {
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            (cores / self.jobs.max(1)).max(1)
        })
    }
}

/// Why a sweep could not run.
#[derive(Debug)]
pub enum SweepError {
    /// The output folder was refused or could not be opened.
    Folder(FolderError),
    /// `--resume` of a folder that holds another sweep (or no sweep).
    NotTheSameSweep(String),
    /// Writing failed.
    Io(io::Error),
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Folder(e) => e.fmt(f),
            SweepError::NotTheSameSweep(m) => f.write_str(m),
            SweepError::Io(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SweepError {}

impl From<io::Error> for SweepError {
    fn from(e: io::Error) -> Self {
        SweepError::Io(e)
    }
}

/// Points done so far, for progress reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Progress {
    /// Points in the sweep.
    pub total: usize,
    /// Points finished (completed or failed), including those of an earlier attempt.
    pub done: usize,
    /// Of those, points that failed.
    pub failed: usize,
    /// Points found finished when the sweep started (a resume).
    pub resumed: usize,
}

/// A sweep's result folder while points are added to it.
pub struct SweepFolder {
    dir: PathBuf,
    total: usize,
    manifest: Mutex<Manifest>,
    records: Mutex<BTreeMap<usize, PointRecord>>,
    resumed: usize,
    /// The folder's lock, held while the sweep runs.
    _lock: folder::FolderLock,
}

/// The finished points of `dir`: every `point_NNNN/point.json` with `NNNN < total`.
fn finished_points(dir: &Path, total: usize) -> io::Result<BTreeMap<usize, PointRecord>> {
    let mut done = BTreeMap::new();
    for e in std::fs::read_dir(dir)? {
        let name = e?.file_name().to_string_lossy().into_owned();
        if let Some(i) = point_index(&name) {
            // A symlink at a point's name is not a finished point: its files live outside the
            // folder (it is replaced when the point commits).
            if i < total && crate::point::is_real_dir(&dir.join(&name)) {
                let r = PointRecord::read(&dir.join(&name))?;
                done.insert(i, r);
            }
        }
    }
    Ok(done)
}

impl SweepFolder {
    /// Opens `dir` for `plan` under `mode` and writes the manifest (status `running`). With
    /// [`OpenMode::Resume`] the folder must hold the same sweep (its input.toml the same
    /// bytes) and its finished points are kept; staging folders of killed points are removed.
    ///
    /// # Errors
    /// A refused folder, another sweep, or an I/O error.
    pub fn open(
        dir: &Path,
        plan: &SweepPlan,
        input: &SweepInput,
        options: &SweepOptions,
        mode: OpenMode,
    ) -> Result<Self, SweepError> {
        let lock = folder::open(dir, mode).map_err(SweepError::Folder)?;
        let total = plan.plans.len();
        let mut records = BTreeMap::new();
        let point_files = point_files_json(options.files);
        if mode == OpenMode::Resume && dir.join("manifest.json").exists() {
            let before = Manifest::read(dir)?;
            // The finished points were written with these files; a resume with others would
            // mix, e.g., LVLH and ECI states or CSV and Parquet in one folder. (A folder from
            // before they were recorded cannot be checked.)
            if let Some(was) = before.resolved.get(POINT_FILES_KEY) {
                if *was != point_files {
                    return Err(SweepError::NotTheSameSweep(format!(
                        "--out {}: its points were written with {was}, not {point_files}; resume \
                         with the same --keep-trajectories, --format and --frame, or choose \
                         another folder",
                        dir.display()
                    )));
                }
            }
            let given = std::fs::read(dir.join(INPUT_COPY)).unwrap_or_default();
            if !before.command.ends_with("sweep") || given != input.text {
                return Err(SweepError::NotTheSameSweep(format!(
                    "--out {}: holds another {} (its {INPUT_COPY} differs from this input); resume it with the same file, or choose another folder",
                    dir.display(),
                    if before.command.ends_with("sweep") { "sweep" } else { "command's results" }
                )));
            }
            records = finished_points(dir, total)?;
            for e in std::fs::read_dir(dir)? {
                let name = e?.file_name().to_string_lossy().into_owned();
                if staged_index(&name).is_some() {
                    std::fs::remove_dir_all(dir.join(&name))?;
                }
            }
        } else if mode == OpenMode::Resume {
            // No manifest: killed before it was written (nothing finished), so start afresh;
            // a folder with files swarmrs did not write is refused.
            folder::prepare(dir, OpenMode::Force).map_err(|e| {
                SweepError::NotTheSameSweep(format!(
                    "--out {}: holds files but no manifest.json, so nothing to resume ({}); choose another folder",
                    dir.display(),
                    e.message
                ))
            })?;
        }
        let resolved = serde_json::json!({
            "base": plan.sweep.points.first().map(|p| serde_json::to_value(&p.scenario).unwrap_or_default()),
            "keys": plan.sweep.keys,
            "mode": plan.sweep.mode.name(),
            "replicates": plan.sweep.replicates,
            "master_seed": plan.sweep.master_seed,
            "points": total,
            POINT_FILES_KEY: point_files,
        });
        let mut manifest = Manifest::start(
            &input.command,
            input.argv.clone(),
            input.path.clone(),
            resolved,
            options.threads_per_point(),
            options.jobs.max(1),
        );
        manifest.points = Some(status_of(total, &records));
        manifest.begin(dir, &input.text)?;
        let resumed = records.len();
        Ok(SweepFolder {
            dir: dir.to_path_buf(),
            total,
            manifest: Mutex::new(manifest),
            records: Mutex::new(records),
            resumed,
            _lock: lock,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The points not yet in the folder, in order.
    pub fn pending(&self) -> Vec<usize> {
        let records = lock(&self.records);
        (0..self.total)
            .filter(|i| !records.contains_key(i))
            .collect()
    }

    /// The progress so far.
    pub fn progress(&self) -> Progress {
        let records = lock(&self.records);
        Progress {
            total: self.total,
            done: records.len(),
            failed: records.values().filter(|r| !r.completed()).count(),
            resumed: self.resumed,
        }
    }

    /// Adds a committed point's record and rewrites the manifest.
    ///
    /// # Errors
    /// The I/O error of the manifest.
    pub fn record(&self, r: PointRecord) -> io::Result<Progress> {
        let mut records = lock(&self.records);
        records.insert(r.point, r);
        let mut m = lock(&self.manifest);
        m.points = Some(status_of(self.total, &records));
        m.write(&self.dir)?;
        drop(m);
        drop(records);
        Ok(self.progress())
    }

    /// Writes the table (sweep.csv and sweep.parquet) of all points and ends the manifest:
    /// `completed`, or `completed_with_failures` when a point failed. Returns the records in
    /// point order.
    ///
    /// # Errors
    /// Points still missing, or the I/O error.
    pub fn finish(&self, plan: &SweepPlan) -> io::Result<Vec<PointRecord>> {
        let records: Vec<PointRecord> = lock(&self.records).values().cloned().collect();
        if records.len() != self.total {
            return Err(io::Error::other(format!(
                "{} of {} points are missing",
                self.total - records.len(),
                self.total
            )));
        }
        write_table(&self.dir, &plan.sweep, &records)?;
        let failed = records.iter().filter(|r| !r.completed()).count();
        let status = if failed == 0 {
            "completed"
        } else {
            "completed_with_failures"
        };
        lock(&self.manifest).finish(&self.dir, status, None)?;
        Ok(records)
    }

    /// Ends the manifest of a sweep that stopped with `error` before its table.
    ///
    /// # Errors
    /// The I/O error.
    pub fn abort(&self, kind: &str, error: String) -> io::Result<()> {
        lock(&self.manifest).finish(&self.dir, &format!("failed: {kind}"), Some(error))
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn status_of(total: usize, records: &BTreeMap<usize, PointRecord>) -> PointStatus {
    PointStatus {
        total,
        completed: records
            .values()
            .filter(|r| r.completed())
            .map(|r| r.point)
            .collect(),
        failed: records
            .values()
            .filter(|r| !r.completed())
            .map(|r| r.point)
            .collect(),
    }
}

/// Runs point `index` of `plan` in a staging folder of `out` and commits it, unless `stop` is
/// set before the run ends (a point interrupted part-way is not a finished point: its staging
/// folder is removed and `None` returned).
///
/// # Errors
/// The I/O error.
pub fn run_and_commit(
    out: &Path,
    plan: &SweepPlan,
    index: usize,
    files: RunFiles,
    stop: &AtomicBool,
) -> io::Result<Option<PointRecord>> {
    let staged = fresh_staging_dir(out, index)?;
    let record = run_point(
        &staged,
        &plan.sweep.points[index],
        &plan.plans[index],
        files,
        stop,
    )?;
    if stop.load(Ordering::SeqCst) {
        std::fs::remove_dir_all(&staged)?;
        return Ok(None);
    }
    commit_point(out, &staged, index)?;
    Ok(Some(record))
}

/// How a local sweep ended.
#[derive(Debug)]
pub enum SweepEnd {
    /// Every point is in the folder and the table is written: the records in point order.
    Finished(Vec<PointRecord>),
    /// `stop` was set: the points committed until then stay in the folder (resume it).
    Stopped(Progress),
}

/// Runs the pending points of `folder` on this machine, `options.jobs` at a time, each on its
/// own pool of `options.threads_per_point()` threads; `on_point` is called after each point is
/// committed (from the job's thread). Setting `stop` ends the sweep at the points' next
/// progress check, without committing the interrupted points. On completion the table is
/// written.
///
/// # Errors
/// An I/O error (the points committed until then stay in the folder).
pub fn run_local(
    folder: &SweepFolder,
    plan: &SweepPlan,
    options: &SweepOptions,
    stop: &AtomicBool,
    on_point: &(dyn Fn(&PointRecord, Progress) + Sync),
) -> io::Result<SweepEnd> {
    let pending = folder.pending();
    let next = AtomicUsize::new(0);
    let jobs = options.jobs.max(1).min(pending.len().max(1));
    let threads = options.threads_per_point();
    let first_error: Mutex<Option<io::Error>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            // A job whose thread cannot be started is an error of the sweep, not a panic.
            let spawned = std::thread::Builder::new().spawn_scoped(s, || {
                let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                    Ok(p) => p,
                    Err(e) => {
                        lock(&first_error).get_or_insert(io::Error::other(e));
                        return;
                    }
                };
                loop {
                    if lock(&first_error).is_some() || stop.load(Ordering::SeqCst) {
                        return;
                    }
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = pending.get(k) else {
                        return;
                    };
                    let done = pool
                        .install(|| run_and_commit(folder.dir(), plan, index, options.files, stop));
                    let recorded = match done {
                        Ok(Some(r)) => folder.record(r.clone()).map(|p| Some((r, p))),
                        Ok(None) => Ok(None),
                        Err(e) => Err(e),
                    };
                    match recorded {
                        Ok(Some((r, p))) => on_point(&r, p),
                        Ok(None) => return,
                        Err(e) => {
                            lock(&first_error).get_or_insert(e);
                            return;
                        }
                    }
                }
            });
            if let Err(e) = spawned {
                lock(&first_error).get_or_insert(e);
                break;
            }
        }
    });
    if let Some(e) = lock(&first_error).take() {
        let _ = folder.abort("output", e.to_string());
        return Err(e);
    }
    if stop.load(Ordering::SeqCst) && !folder.pending().is_empty() {
        let _ = folder.abort(
            "cancelled",
            "stopped before every point ran; resume it".into(),
        );
        return Ok(SweepEnd::Stopped(folder.progress()));
    }
    folder
        .finish(plan)
        .map(SweepEnd::Finished)
        .inspect_err(|e| {
            let _ = folder.abort("output", e.to_string());
        })
}
