//! Sweeps into a result folder (swarm_results::sweep, the CLI's code): [`NativeSweep`] opens
//! the folder, runs the points here (`run_local`) or takes points run elsewhere
//! ([`sweep_point`] on a Dask worker, then [`NativeSweep::commit`]), and returns the table.

use crate::arrays::array;
use crate::errors;
use crate::gil::detached;
use crate::scenario::tables_of;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use swarm_core::plan::{RunPlan, SweepPlan};
use swarm_core::scenario::sweep::{parse_sweep, sweep_of_table, Sweep};
use swarm_core::scenario::ScenarioError;
use swarm_results::columnar::{Column, Format};
use swarm_results::folder::OpenMode;
use swarm_results::output_size::{available_space, check_output, sweep_output};
use swarm_results::point::{commit_point_files, folder_files, run_point, PointRecord};
use swarm_results::run_folder::RunFiles;
use swarm_results::sweep::{
    run_local, Progress, SweepEnd, SweepError, SweepFolder, SweepInput, SweepOptions,
};
use swarm_results::table::table;

/// The sweep of `spec` (TOML text, or a dict of tables) with `grid` (a dict: the `[sweep]`
/// table) added if given, and the input text recorded for it (the text as given, or the
/// tables written as TOML).
fn sweep_of(
    spec: &Bound<'_, PyAny>,
    grid: Option<&Bound<'_, PyAny>>,
) -> Result<(Sweep, String), ScenarioError> {
    let text = spec.extract::<String>().ok();
    if let (Some(text), None) = (&text, grid) {
        return Ok((parse_sweep(text)?, text.clone()));
    }
    let mut root: toml::Table = match &text {
        Some(t) => t.parse().map_err(|e: toml::de::Error| {
            ScenarioError::new(
                "",
                e.message().split_whitespace().collect::<Vec<_>>().join(" "),
            )
        })?,
        None => tables_of(spec)?,
    };
    if let Some(g) = grid {
        if root.contains_key("sweep") {
            return Err(ScenarioError::new(
                "sweep",
                "given twice: in the scenario and as the grid argument",
            ));
        }
        let g: toml::Table = tables_of(g)?;
        root.insert("sweep".into(), toml::Value::Table(g));
    }
    let written = toml::to_string(&root).map_err(|e| ScenarioError::new("", e.to_string()))?;
    Ok((sweep_of_table(root)?, written))
}

fn files_of(keep_trajectories: bool, format: &str, frame: &str) -> PyResult<RunFiles> {
    let format = Format::of_name(format).ok_or_else(|| {
        errors::argument(
            "format",
            format!("{format:?}; allowed: \"csv\", \"parquet\""),
        )
    })?;
    Ok(RunFiles {
        keep_trajectories,
        format,
        frame: crate::runs::frame_of(frame)?,
    })
}

fn mode_of(mode: &str) -> PyResult<OpenMode> {
    match mode {
        "fresh" => Ok(OpenMode::Fresh),
        "force" => Ok(OpenMode::Force),
        "resume" => Ok(OpenMode::Resume),
        _ => Err(errors::argument(
            "mode",
            format!("{mode:?}; allowed: \"fresh\", \"force\", \"resume\""),
        )),
    }
}

fn io_error(py: Python<'_>, e: &std::io::Error) -> PyErr {
    errors::of_kind(
        py,
        swarm_core::error::ErrorKind::Output,
        e.to_string(),
        None,
    )
}

fn progress_tuple(p: Progress) -> (usize, usize, usize, usize) {
    (p.done, p.total, p.failed, p.resumed)
}

/// Refuses, before the folder is opened, a sweep whose largest point run `jobs` at a time
/// needs more memory than the machine has free (`MemoryError`, as `run`), or whose files would
/// not fit on the disk of `out` (`ScenarioError` naming `output.samples_per_orbit`, as
/// `swarm-cli sweep`).
fn check_sweep_fits(
    py: Python<'_>,
    plan: &SweepPlan,
    options: &SweepOptions,
    out: &std::path::Path,
) -> PyResult<()> {
    if let Some((estimate, p)) = plan.memory_estimate(options.jobs) {
        errors::check_fits(
            &estimate,
            ("swarm.deputies", p.swarm.deputies),
            p.shared.step_key(),
        )?;
    }
    if let Some(free) = available_space(out) {
        check_output(
            &sweep_output(plan, options.files),
            free,
            &format!("free space on the disk of {}", out.display()),
            "output.samples_per_orbit",
            "a disk with more room",
        )
        .map_err(|e| errors::scenario(py, &e))?;
    }
    Ok(())
}

/// A sweep's open result folder.
#[pyclass(module = "swarmrs._swarmrs")]
pub struct NativeSweep {
    plan: SweepPlan,
    folder: SweepFolder,
    options: SweepOptions,
    input_text: String,
}

#[pymethods]
impl NativeSweep {
    /// Plans every point of the sweep and opens `out` (`mode`: `fresh`, `force`, `resume`),
    /// writing manifest.json.
    #[new]
    #[pyo3(signature = (spec, grid, out, mode, jobs, threads, keep_trajectories, format, argv, frame = "lvlh"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        spec: &Bound<'_, PyAny>,
        grid: Option<&Bound<'_, PyAny>>,
        out: PathBuf,
        mode: &str,
        jobs: usize,
        threads: Option<usize>,
        keep_trajectories: bool,
        format: &str,
        argv: Vec<String>,
        frame: &str,
    ) -> PyResult<Self> {
        if jobs == 0 {
            return Err(errors::argument("jobs", "0; allowed: 1 or more"));
        }
        if threads == Some(0) {
            return Err(errors::argument(
                "threads",
                "0; allowed: 1 or more, or None",
            ));
        }
        let (sweep, input_text) = sweep_of(spec, grid).map_err(|e| errors::scenario(py, &e))?;
        let mode = mode_of(mode)?;
        let options = SweepOptions {
            jobs,
            threads,
            files: files_of(keep_trajectories, format, frame)?,
        };
        let plan = SweepPlan::new(sweep).map_err(|e| errors::scenario(py, &e))?;
        check_sweep_fits(py, &plan, &options, &out)?;
        let input = SweepInput {
            text: input_text.clone().into_bytes(),
            path: None,
            command: "python.sweep".into(),
            argv,
        };
        let folder =
            SweepFolder::open(&out, &plan, &input, &options, mode).map_err(|e| match e {
                SweepError::Io(io) => io_error(py, &io),
                other => errors::of_kind(
                    py,
                    swarm_core::error::ErrorKind::Input,
                    other.to_string(),
                    None,
                ),
            })?;
        Ok(NativeSweep {
            plan,
            folder,
            options,
            input_text,
        })
    }

    /// The sweep input as recorded in input.toml (what a worker plans its point from).
    #[getter]
    fn input_text(&self) -> String {
        self.input_text.clone()
    }

    /// The points not yet in the folder.
    fn pending(&self) -> Vec<usize> {
        self.folder.pending()
    }

    /// `(done, total, failed, resumed)`.
    fn progress(&self) -> (usize, usize, usize, usize) {
        progress_tuple(self.folder.progress())
    }

    /// Runs the pending points here, `jobs` at a time; `progress(done, total, failed)` is
    /// called after each point. Returns False if interrupted (the finished points stay).
    #[pyo3(signature = (progress = None))]
    fn run_local(&self, py: Python<'_>, progress: Option<Py<PyAny>>) -> PyResult<bool> {
        let callback_error: std::sync::Mutex<Option<PyErr>> = std::sync::Mutex::new(None);
        let end = detached(py, |cancel| {
            let on_point = |_: &PointRecord, p: Progress| {
                if let Some(cb) = &progress {
                    Python::attach(|py| {
                        if let Err(e) = cb.call1(py, (p.done, p.total, p.failed)) {
                            cancel.store(true, Ordering::SeqCst);
                            if let Ok(mut slot) = callback_error.lock() {
                                slot.get_or_insert(e);
                            }
                        }
                    });
                }
            };
            run_local(&self.folder, &self.plan, &self.options, cancel, &on_point)
        })?;
        if let Some(e) = callback_error.lock().ok().and_then(|mut s| s.take()) {
            return Err(e);
        }
        match end {
            Ok(SweepEnd::Finished(_)) => Ok(true),
            Ok(SweepEnd::Stopped(_)) => Ok(false),
            Err(e) => Err(io_error(py, &e)),
        }
    }

    /// Commits a point run elsewhere ([`sweep_point`]'s record and files); returns
    /// `(done, total, failed, resumed)`.
    fn commit(
        &self,
        py: Python<'_>,
        index: usize,
        record_json: &str,
        files: Vec<(String, Vec<u8>)>,
    ) -> PyResult<(usize, usize, usize, usize)> {
        let record: PointRecord =
            serde_json::from_str(record_json).map_err(|e| errors::argument("record_json", e))?;
        if record.point != index || index >= self.plan.plans.len() {
            return Err(errors::argument(
                "index",
                format!(
                    "{index} does not match the record of point {}",
                    record.point
                ),
            ));
        }
        // The GIL is released while the files are written and synced: on a Dask LocalCluster
        // the scheduler and the client's event loop share this process.
        let folder = &self.folder;
        let p = py
            .detach(|| {
                commit_point_files(folder.dir(), index, &files)?;
                folder.record(record)
            })
            .map_err(|e| io_error(py, &e))?;
        Ok(progress_tuple(p))
    }

    /// Writes sweep.csv and sweep.parquet and ends the manifest; returns the table as
    /// `[(column, values)]` (numbers as numpy arrays, NaN where absent; text as lists).
    fn finish<'py>(&self, py: Python<'py>) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
        let (folder, plan) = (&self.folder, &self.plan);
        let records = py.detach(|| folder.finish(plan)).map_err(|e| {
            let _ = self.folder.abort("output", e.to_string());
            io_error(py, &e)
        })?;
        let n = records.len();
        table(&self.plan.sweep, &records)
            .into_iter()
            .map(|(name, c)| Ok((name, column_object(py, c, n)?)))
            .collect()
    }

    /// Ends the manifest of a sweep stopped before its table (`failed: <kind>`).
    fn abort(&self, py: Python<'_>, kind: &str, message: String) -> PyResult<()> {
        self.folder
            .abort(kind, message)
            .map_err(|e| io_error(py, &e))
    }
}

/// A table column as a numpy array (numbers) or a list (text, `None` where absent).
fn column_object(py: Python<'_>, c: Column, n: usize) -> PyResult<Bound<'_, PyAny>> {
    let as_i64 = |v: u64| i64::try_from(v).unwrap_or(i64::MAX);
    Ok(match c {
        Column::F64(v) => array(py, v, &[n])?.into_any(),
        Column::OptF64(v) => array(
            py,
            v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
            &[n],
        )?
        .into_any(),
        Column::I64(v) => array(py, v, &[n])?.into_any(),
        Column::U64(v) => array(py, v.into_iter().map(as_i64).collect(), &[n])?.into_any(),
        Column::OptU64(v) if v.iter().all(Option::is_some) => array(
            py,
            v.into_iter().map(|x| as_i64(x.unwrap_or(0))).collect(),
            &[n],
        )?
        .into_any(),
        Column::OptU64(v) => PyList::new(py, v)?.into_any(),
        Column::Text(v) => PyList::new(py, v)?.into_any(),
    })
}

/// A point run elsewhere: its record as JSON and its files, name and bytes.
type ShippedPoint<'py> = (String, Vec<(String, Bound<'py, PyBytes>)>);

/// Runs point `index` of the sweep `input_text` (a [`NativeSweep`]'s `input_text`) in a
/// scratch folder of this machine and returns `(record_json, [(file, bytes)])` for
/// [`NativeSweep::commit`]: the task a Dask worker runs. Only this point is planned; the plan
/// is the one the CLI builds for it. With `threads` the point runs on a pool of that many
/// threads (a worker process that runs several tasks at once), else on the process's pool.
#[pyfunction]
#[pyo3(signature = (input_text, index, keep_trajectories = false, format = "csv", threads = None, frame = "lvlh"))]
pub fn sweep_point<'py>(
    py: Python<'py>,
    input_text: &str,
    index: usize,
    keep_trajectories: bool,
    format: &str,
    threads: Option<usize>,
    frame: &str,
) -> PyResult<ShippedPoint<'py>> {
    let files = files_of(keep_trajectories, format, frame)?;
    let own_pool = match threads {
        Some(0) => {
            return Err(errors::argument(
                "threads",
                "0; allowed: 1 or more, or None",
            ))
        }
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| errors::swarm_error(py, "SwarmError", e.to_string()))?,
        ),
        None => None,
    };
    let sweep = parse_sweep(input_text).map_err(|e| errors::scenario(py, &e))?;
    let Some(point) = sweep.points.get(index) else {
        return Err(errors::argument(
            "index",
            format!("{index}; allowed: 0..{}", sweep.points.len()),
        ));
    };
    let plan = RunPlan::new(&point.scenario).map_err(|e| errors::scenario(py, &e))?;
    let scratch = std::env::temp_dir().join(format!(
        "swarmrs-point-{}-{index}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    let outcome = detached(py, |cancel| {
        std::fs::create_dir_all(&scratch)?;
        let work = || run_point(&scratch, point, &plan, files, cancel);
        let r = match &own_pool {
            Some(p) => p.install(work),
            None => work(),
        }
        .and_then(|r| Ok((r, folder_files(&scratch)?)));
        let _ = std::fs::remove_dir_all(&scratch);
        r
    })?;
    let (record, files) = outcome.map_err(|e| io_error(py, &e))?;
    if record.status == "failed: cancelled" {
        return Err(errors::of_kind(
            py,
            swarm_core::error::ErrorKind::Cancelled,
            "cancelled".into(),
            None,
        ));
    }
    let json = serde_json::to_string(&record)
        .map_err(|e| errors::swarm_error(py, "SwarmError", e.to_string()))?;
    let files = files
        .into_iter()
        .map(|(name, bytes)| (name, PyBytes::new(py, &bytes)))
        .collect();
    Ok((json, files))
}
