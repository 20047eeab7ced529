//! The files of one `run` in a folder: summary.json, collision_fraction, drift, deputies.csv,
//! burns.csv (with `[maneuvers]`) and, on request, states, chief and deployment.csv. What the
//! CLI's `run` writes and what every sweep point writes, in one place.

use crate::columnar::{Format, ParquetSink};
use crate::curve_files::CurveFiles;
use crate::czml::CzmlSink;
use crate::files::{write_labelled_row, write_row, write_whole, PendingFile};
use crate::oem::{OemRequest, OemSink};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use swarm_core::epoch::RunEpoch;
use swarm_core::experiment::{
    header, run_streaming, BurnColumns, RunError, RunOutput, BURN_COLUMNS, DEPLOYMENT_COLUMNS,
    DEPUTY_COLUMNS,
};
use swarm_core::plan::RunPlan;
use swarm_core::propagation::{
    FrameConversion, SampleSink, SampleStride, SampleWindow, SinkError, TrajectoryFrame,
};

/// What a run writes besides its metrics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunFiles {
    /// Also every sample (states, chief) and the deployment.
    pub keep_trajectories: bool,
    /// The format of the per-sample series (collision_fraction, drift, states, chief).
    pub format: Format,
    /// The frame of states and chief (`--frame`).
    pub frame: TrajectoryFrame,
}

/// Streams samples to states.csv and chief.csv.
pub struct CsvSink {
    /// states.csv.
    pub states: PendingFile,
    /// chief.csv.
    pub chief: PendingFile,
    /// The samples written.
    stride: SampleStride,
    /// The frame they are written in.
    frame: FrameConversion,
    /// The epoch of a `time_utc` column (`output.time_utc`).
    time_utc: Option<RunEpoch>,
}

/// `columns` with `time_utc` after the first (`t_s`) if `labelled`.
pub fn with_time_column(columns: &[&'static str], labelled: bool) -> Vec<&'static str> {
    let mut c = columns.to_vec();
    if labelled {
        c.insert(1.min(c.len()), "time_utc");
    }
    c
}

impl CsvSink {
    /// Creates both files in `dir` with their headers; they will hold the samples of `stride`,
    /// in the frame of `frame`, with a `time_utc` column after `t_s` if `time_utc` gives the
    /// epoch.
    ///
    /// # Errors
    /// The I/O error.
    pub fn create(
        dir: &Path,
        stride: SampleStride,
        frame: FrameConversion,
        time_utc: Option<RunEpoch>,
    ) -> io::Result<Self> {
        let mut s = CsvSink {
            states: PendingFile::create(dir, "states.csv")?,
            chief: PendingFile::create(dir, "chief.csv")?,
            stride,
            frame,
            time_utc,
        };
        let labelled = time_utc.is_some();
        let states = with_time_column(frame.state_columns(), labelled);
        writeln!(s.states.w(), "{}", states.join(","))?;
        let chief = with_time_column(frame.chief_columns(), labelled);
        writeln!(s.chief.w(), "{}", chief.join(","))?;
        Ok(s)
    }

    /// Leaves both files under their `.partial` names; returns the paths.
    pub fn abandon(self) -> [PathBuf; 2] {
        [self.states.abandon(), self.chief.abandon()]
    }

    /// Finishes both files; returns the path of states.csv.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(self) -> io::Result<PathBuf> {
        let states = self.states.finish()?;
        self.chief.finish()?;
        Ok(states)
    }
}

impl SampleSink for CsvSink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        for k in 0..w.len() {
            if !self.stride.keeps(w.first_sample + k) {
                continue;
            }
            let t = w.t_s[k];
            let frame = self.frame.at(w.t_s[k], &w.chief[k])?;
            let label = self.time_utc.map(|e| e.iso_utc(t));
            let label = label.as_deref();
            let chief = frame.chief_row(&w.chief[k]);
            write_labelled_row(self.chief.w(), t, label, None, &chief)?;
            let out = self.states.w();
            for j in 0..w.n_deputies() {
                write_labelled_row(out, t, label, Some(j), &frame.deputy_row(w.deputy(k, j)))?;
            }
        }
        Ok(())
    }
}

/// The sample streams of states and chief, in either format.
pub enum TrajectorySink {
    /// states.csv and chief.csv (boxed, as the Parquet writers).
    Csv(Box<CsvSink>),
    /// states.parquet and chief.parquet (boxed: the writers are large).
    Parquet(Box<ParquetSink>),
}

impl TrajectorySink {
    /// Creates the files in `dir`, for the samples of `stride` in the frame of `frame`.
    ///
    /// # Errors
    /// The I/O error.
    pub fn create(
        dir: &Path,
        format: Format,
        stride: SampleStride,
        frame: FrameConversion,
        time_utc: Option<RunEpoch>,
    ) -> io::Result<Self> {
        Ok(match format {
            Format::Csv => {
                TrajectorySink::Csv(Box::new(CsvSink::create(dir, stride, frame, time_utc)?))
            }
            Format::Parquet => TrajectorySink::Parquet(Box::new(ParquetSink::create(
                dir, stride, frame, time_utc,
            )?)),
        })
    }

    /// Leaves the files under their `.partial` names; returns the paths.
    pub fn abandon(self) -> Vec<PathBuf> {
        match self {
            TrajectorySink::Csv(c) => (*c).abandon().to_vec(),
            TrajectorySink::Parquet(p) => p.abandon(),
        }
    }

    /// Finishes the files; returns the path of the states file.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(self) -> io::Result<PathBuf> {
        match self {
            TrajectorySink::Csv(c) => (*c).finish(),
            TrajectorySink::Parquet(p) => p.finish(),
        }
    }
}

impl SampleSink for TrajectorySink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        match self {
            TrajectorySink::Csv(c) => c.on_window(w),
            TrajectorySink::Parquet(p) => p.on_window(w),
        }
    }
}

/// The files a run streams while it integrates: trajectories (on request) and burns (with
/// `[maneuvers]`).
struct StreamedFiles {
    trajectories: Option<TrajectorySink>,
    burns: Option<PendingFile>,
    oem: Option<OemSink>,
    czml: Option<CzmlSink>,
}

/// The standard exports a run writes besides its own files (`run --oem`, `--czml`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Exports {
    /// OEM files of the chief and these deputies.
    pub oem: Option<OemRequest>,
    /// swarm.czml, every deputy.
    pub czml: bool,
}

impl StreamedFiles {
    fn abandon(self) -> Vec<PathBuf> {
        let mut kept = self
            .trajectories
            .map_or_else(Vec::new, TrajectorySink::abandon);
        if let Some(b) = self.burns {
            kept.push(b.abandon());
        }
        if let Some(o) = self.oem {
            kept.extend(o.abandon());
        }
        kept
    }

    fn finish(
        self,
        dir: &Path,
        epoch: Option<&RunEpoch>,
        first_collision_s: &[f64],
    ) -> io::Result<()> {
        if let (Some(c), Some(epoch)) = (self.czml, epoch) {
            c.finish(dir, epoch, Some(first_collision_s))?;
        }
        if let Some(c) = self.trajectories {
            c.finish()?;
        }
        if let Some(b) = self.burns {
            b.finish()?;
        }
        if let Some(o) = self.oem {
            o.finish()?;
        }
        Ok(())
    }
}

impl SampleSink for StreamedFiles {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        if let Some(b) = &mut self.burns {
            let c = BurnColumns::of(w.burns());
            for k in 0..c.t_s.len() {
                let d = c.delta_v_m_s[k];
                let row = [c.chief_theta_deg[k], d[0], d[1], d[2]];
                write_row(b.w(), c.t_s[k], Some(c.deputy[k]), &row)?;
            }
        }
        if let Some(c) = &mut self.trajectories {
            c.on_window(w)?;
        }
        if let Some(o) = &mut self.oem {
            o.on_window(w)?;
        }
        if let Some(c) = &mut self.czml {
            c.on_window(w)?;
        }
        Ok(())
    }
}

/// Why a run into a folder failed.
#[derive(Debug)]
pub enum RunFolderError {
    /// The run failed. With [`RunError::Incomplete`] or [`RunError::Cancelled`] the metrics up
    /// to the failure are in
    /// summary.json (and the other metric files); `kept` lists the streamed files left under
    /// their `.partial` names.
    Run {
        /// The run's error.
        error: Box<RunError>,
        /// Streamed files left as `NAME.partial`.
        kept: Vec<PathBuf>,
    },
    /// Writing failed.
    Io(io::Error),
}

impl From<io::Error> for RunFolderError {
    fn from(e: io::Error) -> Self {
        RunFolderError::Io(e)
    }
}

/// Runs `plan` and writes its files into `dir` (which exists), with the `exports` asked;
/// `progress` as in [`swarm_core::experiment::run`]. A run that fails part-way keeps every
/// finished result (the CZML document, written at the end, is then not written).
///
/// # Errors
/// The run's error (after writing what it produced), or the I/O error. Exports need the plan's
/// epoch ([`OemRequest::new`] checks it for OEM).
pub fn run_into(
    dir: &Path,
    plan: &RunPlan,
    files: RunFiles,
    exports: &Exports,
    progress: &mut (dyn FnMut(f64) -> bool + Send),
) -> Result<RunOutput, RunFolderError> {
    if (exports.oem.is_some() || exports.czml) && plan.shared.epoch.is_none() {
        return Err(RunFolderError::Io(io::Error::new(
            io::ErrorKind::InvalidInput,
            "OEM and CZML exports need chief.epoch",
        )));
    }
    let mut streamed = StreamedFiles {
        trajectories: if files.keep_trajectories {
            Some(TrajectorySink::create(
                dir,
                files.format,
                plan.shared.trajectory_stride(),
                FrameConversion::new(files.frame, plan.shared.chief_dynamics),
                plan.shared.time_labels(),
            )?)
        } else {
            None
        },
        burns: match plan.reburns {
            Some(_) => {
                let mut f = PendingFile::create(dir, "burns.csv")?;
                writeln!(f.w(), "{}", header(&BURN_COLUMNS))?;
                Some(f)
            }
            None => None,
        },
        oem: OemSink::for_plan(dir, exports.oem.as_ref(), &plan.shared)?,
        czml: CzmlSink::for_plan(exports.czml, plan.swarm.deputies, &plan.shared),
    };
    let mut curves = CurveFiles::create(
        dir,
        files.format,
        plan.shared.period_s,
        plan.metrics.collision_check,
    )?;
    let output = match run_streaming(plan, Some(&mut streamed), Some(&mut curves), progress) {
        Ok(o) => o,
        Err(error) => {
            let kept = streamed.abandon();
            // The metrics up to the failure are results: complete files, as summary.json.
            if let Some(partial) = error.partial() {
                curves.finish()?;
                write_outputs(dir, partial)?;
            } else {
                curves.discard();
            }
            return Err(RunFolderError::Run {
                error: Box::new(error),
                kept,
            });
        }
    };
    if files.keep_trajectories {
        write_deployment(dir, &output)?;
    }
    streamed.finish(dir, plan.shared.epoch.as_ref(), &output.first_collision_s)?;
    curves.finish()?;
    write_outputs(dir, &output)?;
    Ok(output)
}

/// Writes a run's deputies.csv and summary.json into `dir` (its curves were streamed).
///
/// # Errors
/// The I/O error.
fn write_outputs(dir: &Path, o: &RunOutput) -> io::Result<()> {
    write_deputies(dir, o)?;
    write_whole(dir, "summary.json", (o.summary.to_json() + "\n").as_bytes()).map(|_| ())
}

fn write_deployment(dir: &Path, o: &RunOutput) -> io::Result<()> {
    let mut f = PendingFile::create(dir, "deployment.csv")?;
    writeln!(f.w(), "{}", header(&DEPLOYMENT_COLUMNS))?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        writeln!(f.w(), "{j},{},{},{}", p[0], p[1], p[2])?;
    }
    f.finish().map(|_| ())
}

fn write_deputies(dir: &Path, o: &RunOutput) -> io::Result<()> {
    let c = o.deputy_columns();
    let mut f = PendingFile::create(dir, "deputies.csv")?;
    writeln!(f.w(), "{}", header(&DEPUTY_COLUMNS))?;
    for (j, p) in o.initial.deployment_m.iter().enumerate() {
        let dv = c.delta_v_vector_m_s[j];
        let first = o.first_collision_s[j];
        let first = if first.is_finite() {
            first.to_string()
        } else {
            String::new()
        };
        writeln!(
            f.w(),
            "{j},{},{},{},{},{},{},{},{},{first},{},{},{},{}",
            p[0],
            p[1],
            p[2],
            dv[0],
            dv[1],
            dv[2],
            c.initial_delta_v_m_s[j],
            o.drift_m[j],
            c.reburns[j],
            c.reburn_delta_v_m_s[j],
            c.total_delta_v_m_s[j],
            o.deputy_half_cd_a_over_m_m2_kg[j],
        )?;
    }
    f.finish().map(|_| ())
}
