//! collision_fraction and drift (CSV or Parquet): the per-sample curves of a run, written
//! window by window as the run measures them, so a run's memory does not grow with its number
//! of samples (issue 16).

use crate::columnar::{batch, Column, Format, ParquetFile};
use crate::files::PendingFile;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use swarm_core::experiment::{
    header, CurveSink, COLLISION_FRACTION_COLUMNS, COLLISION_FRACTION_SAMPLED_COLUMN, DRIFT_COLUMNS,
};
use swarm_core::metrics::{CfPoint, CollisionCheck};
use swarm_core::propagation::SinkError;

/// The two curve files of a run, being written.
pub struct CurveFiles {
    period_s: f64,
    continuous: bool,
    files: Files,
}

enum Files {
    Csv {
        cf: PendingFile,
        drift: PendingFile,
    },
    Parquet {
        cf: Box<ParquetFile>,
        drift: Box<ParquetFile>,
        /// Points not yet written: batches are whole multiples of [`PARQUET_CHUNK_ROWS`].
        pending_cf: Vec<CfPoint>,
        pending_drift: Vec<f64>,
        /// Rows written so far.
        written: usize,
    },
}

/// The rows handed to the Parquet files at a time while streaming (the files write a row
/// group only when it is full or at the end, so a streamed file has the bytes of one written
/// at the end whatever this is; `columnar`'s tests).
const PARQUET_CHUNK_ROWS: usize = 1024;

/// The collision_fraction columns of `points`: orbit, t_s, CF under the run's check and, with
/// the continuous check, the sampled CF last.
fn cf_columns(points: &[CfPoint], period_s: f64, continuous: bool) -> Vec<(&'static str, Column)> {
    let [c_orbit, c_t, c_cf] = COLLISION_FRACTION_COLUMNS;
    let sampled = || Column::F64(points.iter().map(|p| p.sampled).collect());
    let mut columns = vec![
        (
            c_orbit,
            Column::F64(points.iter().map(|p| p.t_s / period_s).collect()),
        ),
        (c_t, Column::F64(points.iter().map(|p| p.t_s).collect())),
    ];
    if continuous {
        let cf = points.iter().map(|p| p.continuous.unwrap_or(p.sampled));
        columns.push((c_cf, Column::F64(cf.collect())));
        columns.push((COLLISION_FRACTION_SAMPLED_COLUMN, sampled()));
    } else {
        columns.push((c_cf, sampled()));
    }
    columns
}

/// The drift columns: orbit, t_s and the mean drift of each point.
fn drift_columns(
    points: &[CfPoint],
    drift_m: &[f64],
    period_s: f64,
) -> [(&'static str, Column); 3] {
    let [d_orbit, d_t, d_drift] = DRIFT_COLUMNS;
    [
        (
            d_orbit,
            Column::F64(points.iter().map(|p| p.t_s / period_s).collect()),
        ),
        (d_t, Column::F64(points.iter().map(|p| p.t_s).collect())),
        (d_drift, Column::F64(drift_m.to_vec())),
    ]
}

impl CurveFiles {
    /// Creates both files in `dir` (as `.partial`) with their headers, for a run of initial
    /// chief period `period_s` [s] under `check`.
    ///
    /// # Errors
    /// The I/O error.
    pub fn create(
        dir: &Path,
        format: Format,
        period_s: f64,
        check: CollisionCheck,
    ) -> io::Result<Self> {
        let continuous = check == CollisionCheck::Continuous;
        let files = match format {
            Format::Csv => {
                let mut cf = PendingFile::create(dir, "collision_fraction.csv")?;
                if continuous {
                    let cols = header(&COLLISION_FRACTION_COLUMNS);
                    writeln!(cf.w(), "{cols},{COLLISION_FRACTION_SAMPLED_COLUMN}")?;
                } else {
                    writeln!(cf.w(), "{}", header(&COLLISION_FRACTION_COLUMNS))?;
                }
                let mut drift = PendingFile::create(dir, "drift.csv")?;
                writeln!(drift.w(), "{}", header(&DRIFT_COLUMNS))?;
                Files::Csv { cf, drift }
            }
            Format::Parquet => {
                let cf = batch(&cf_columns(&[], period_s, continuous))?;
                let drift = batch(&drift_columns(&[], &[], period_s))?;
                Files::Parquet {
                    cf: Box::new(ParquetFile::create(
                        dir,
                        "collision_fraction.parquet",
                        cf.schema(),
                    )?),
                    drift: Box::new(ParquetFile::create(dir, "drift.parquet", drift.schema())?),
                    pending_cf: Vec::new(),
                    pending_drift: Vec::new(),
                    written: 0,
                }
            }
        };
        Ok(CurveFiles {
            period_s,
            continuous,
            files,
        })
    }

    /// Adds the points of a window.
    ///
    /// # Errors
    /// The I/O or encoding error.
    pub fn write(&mut self, cf: &[CfPoint], drift_m: &[f64]) -> io::Result<()> {
        let period = self.period_s;
        match &mut self.files {
            Files::Csv { cf: f, drift } => {
                for (p, d) in cf.iter().zip(drift_m) {
                    let (orbit, t) = (p.t_s / period, p.t_s);
                    if self.continuous {
                        let c = p.continuous.unwrap_or(p.sampled);
                        writeln!(f.w(), "{orbit},{t},{c},{}", p.sampled)?;
                    } else {
                        writeln!(f.w(), "{orbit},{t},{}", p.sampled)?;
                    }
                    writeln!(drift.w(), "{orbit},{t},{d}")?;
                }
                Ok(())
            }
            Files::Parquet {
                pending_cf,
                pending_drift,
                ..
            } => {
                pending_cf.extend_from_slice(cf);
                pending_drift.extend_from_slice(drift_m);
                let whole = pending_cf.len() / PARQUET_CHUNK_ROWS * PARQUET_CHUNK_ROWS;
                self.write_parquet_rows(whole)
            }
        }
    }

    /// Writes the first `rows` pending points to the Parquet files.
    fn write_parquet_rows(&mut self, rows: usize) -> io::Result<()> {
        let (period, continuous) = (self.period_s, self.continuous);
        let Files::Parquet {
            cf,
            drift,
            pending_cf,
            pending_drift,
            written,
        } = &mut self.files
        else {
            return Ok(());
        };
        if rows == 0 {
            return Ok(());
        }
        let points = &pending_cf[..rows];
        cf.write(&batch(&cf_columns(points, period, continuous))?)?;
        drift.write(&batch(&drift_columns(
            points,
            &pending_drift[..rows],
            period,
        ))?)?;
        pending_cf.drain(..rows);
        pending_drift.drain(..rows);
        *written += rows;
        Ok(())
    }

    /// Closes both files under their names.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(mut self) -> io::Result<()> {
        if let Files::Parquet {
            pending_cf,
            written,
            ..
        } = &self.files
        {
            // The rest, or an empty batch for a run without points (as one batch at the end).
            let (rest, none) = (pending_cf.len(), *written == 0 && pending_cf.is_empty());
            let (period, continuous) = (self.period_s, self.continuous);
            if none {
                if let Files::Parquet { cf, drift, .. } = &mut self.files {
                    cf.write(&batch(&cf_columns(&[], period, continuous))?)?;
                    drift.write(&batch(&drift_columns(&[], &[], period))?)?;
                }
            } else if rest > 0 {
                self.write_parquet_rows(rest)?;
            }
        }
        match self.files {
            Files::Csv { cf, drift } => {
                cf.finish()?;
                drift.finish()?;
            }
            Files::Parquet { cf, drift, .. } => {
                cf.finish()?;
                drift.finish()?;
            }
        }
        Ok(())
    }

    /// Removes both files: a run that measured nothing writes no curves.
    pub fn discard(self) {
        let partials: [PathBuf; 2] = match self.files {
            Files::Csv { cf, drift } => [cf.abandon(), drift.abandon()],
            Files::Parquet { cf, drift, .. } => [cf.abandon(), drift.abandon()],
        };
        for p in partials {
            let _ = std::fs::remove_file(p);
        }
    }
}

impl CurveSink for CurveFiles {
    fn on_curve_points(&mut self, cf: &[CfPoint], mean_drift_m: &[f64]) -> Result<(), SinkError> {
        self.write(cf, mean_drift_m)
            .map_err(|e| Box::new(e) as SinkError)
    }
}
