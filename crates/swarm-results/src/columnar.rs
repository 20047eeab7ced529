//! Columnar outputs: Parquet files of the per-sample series (`--format parquet`) and of the
//! sweep table, written with the `arrow`/`parquet` crates (uncompressed: the files are read
//! back by pyarrow, pandas and polars; the float columns hold the same f64 as the CSVs).

use crate::run_folder::with_time_column;
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use swarm_core::epoch::RunEpoch;
use swarm_core::propagation::{FrameConversion, SampleSink, SampleStride, SampleWindow, SinkError};

/// The format of the per-sample series.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// CSV (the default).
    #[default]
    Csv,
    /// Apache Parquet.
    Parquet,
}

impl Format {
    /// The format called `name` (`csv`, `parquet`).
    pub fn of_name(name: &str) -> Option<Format> {
        match name {
            "csv" => Some(Format::Csv),
            "parquet" => Some(Format::Parquet),
            _ => None,
        }
    }

    /// The format's name (`csv`, `parquet`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }
}

/// One column of a table.
#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    /// 64-bit floats; NaN where a value is missing.
    F64(Vec<f64>),
    /// Optional 64-bit floats (null where missing).
    OptF64(Vec<Option<f64>>),
    /// Signed integers.
    I64(Vec<i64>),
    /// Unsigned integers.
    U64(Vec<u64>),
    /// Optional unsigned integers.
    OptU64(Vec<Option<u64>>),
    /// Text (null where missing).
    Text(Vec<Option<String>>),
}

impl Column {
    fn array(&self) -> (DataType, ArrayRef) {
        match self {
            Column::F64(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
            Column::OptF64(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
            Column::I64(v) => (DataType::Int64, Arc::new(Int64Array::from(v.clone()))),
            Column::U64(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v.clone()))),
            Column::OptU64(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v.clone()))),
            Column::Text(v) => (DataType::Utf8, Arc::new(StringArray::from(v.clone()))),
        }
    }

    fn nullable(&self) -> bool {
        matches!(
            self,
            Column::OptF64(_) | Column::OptU64(_) | Column::Text(_)
        )
    }
}

/// The record batch of `columns`.
pub(crate) fn batch(columns: &[(&str, Column)]) -> io::Result<RecordBatch> {
    let mut fields = Vec::with_capacity(columns.len());
    let mut arrays = Vec::with_capacity(columns.len());
    for (name, c) in columns {
        let (t, a) = c.array();
        fields.push(Field::new(*name, t, c.nullable()));
        arrays.push(a);
    }
    RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).map_err(io::Error::other)
}

/// Writes `columns` as the Parquet file `dir/name` (through `name.partial`).
///
/// # Errors
/// The I/O or encoding error.
pub fn write_parquet(dir: &Path, name: &str, columns: &[(&str, Column)]) -> io::Result<()> {
    let b = batch(columns)?;
    let mut w = ParquetFile::create(dir, name, b.schema())?;
    w.write(&b)?;
    w.finish().map(|_| ())
}

/// A Parquet file written batch by batch, renamed to its name when closed.
pub(crate) struct ParquetFile {
    writer: ArrowWriter<File>,
    schema: Arc<Schema>,
    partial: PathBuf,
    target: PathBuf,
}

impl ParquetFile {
    /// Creates `dir/name.partial` for batches of `schema`.
    pub(crate) fn create(dir: &Path, name: &str, schema: Arc<Schema>) -> io::Result<Self> {
        let target = dir.join(name);
        let partial = dir.join(format!("{name}.partial"));
        let file = crate::files::create_partial(&partial)?;
        let writer = ArrowWriter::try_new(file, schema.clone(), None).map_err(io::Error::other)?;
        Ok(ParquetFile {
            writer,
            schema,
            partial,
            target,
        })
    }

    /// Adds the rows of `b` (to the row group in progress).
    pub(crate) fn write(&mut self, b: &RecordBatch) -> io::Result<()> {
        self.writer.write(b).map_err(io::Error::other)
    }

    /// Ends the current row group.
    fn flush(&mut self) -> io::Result<()> {
        self.writer.flush().map_err(io::Error::other)
    }

    /// Closes the file and renames it to its name.
    pub(crate) fn finish(self) -> io::Result<PathBuf> {
        let file = self.writer.into_inner().map_err(io::Error::other)?;
        file.sync_all()?;
        std::fs::rename(&self.partial, &self.target)?;
        Ok(self.target)
    }

    /// Closes the file under its `.partial` name; returns that path.
    pub(crate) fn abandon(self) -> PathBuf {
        // Close what can be closed: the row groups written so far stay readable.
        let _ = self.writer.close();
        self.partial
    }
}

/// Streams samples to states.parquet and chief.parquet, one row group per window (the
/// columns of states.csv and chief.csv; `deputy` as an unsigned integer).
pub struct ParquetSink {
    states: ParquetFile,
    chief: ParquetFile,
    stride: SampleStride,
    frame: FrameConversion,
    /// The epoch of a `time_utc` column (`output.time_utc`).
    time_utc: Option<RunEpoch>,
}

/// The schema of `columns`: f64, but the unsigned integer at `index` and the text `time_utc`.
fn schema_of(columns: &[&str], index: Option<usize>) -> Arc<Schema> {
    let fields: Vec<Field> = columns
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let t = if Some(k) == index {
                DataType::UInt64
            } else if *c == "time_utc" {
                DataType::Utf8
            } else {
                DataType::Float64
            };
            Field::new(*c, t, false)
        })
        .collect();
    Arc::new(Schema::new(fields))
}

impl ParquetSink {
    /// Creates both files in `dir`, for the samples of `stride` in the frame of `frame`, with
    /// a `time_utc` text column after `t_s` if `time_utc` gives the epoch.
    ///
    /// # Errors
    /// The I/O error.
    pub fn create(
        dir: &Path,
        stride: SampleStride,
        frame: FrameConversion,
        time_utc: Option<RunEpoch>,
    ) -> io::Result<Self> {
        let labelled = time_utc.is_some();
        let states = with_time_column(frame.state_columns(), labelled);
        let chief = with_time_column(frame.chief_columns(), labelled);
        let deputy = states.iter().position(|c| *c == "deputy");
        Ok(ParquetSink {
            states: ParquetFile::create(dir, "states.parquet", schema_of(&states, deputy))?,
            chief: ParquetFile::create(dir, "chief.parquet", schema_of(&chief, None))?,
            stride,
            frame,
            time_utc,
        })
    }

    /// Leaves both files under their `.partial` names; returns the paths.
    pub fn abandon(self) -> Vec<PathBuf> {
        vec![self.states.abandon(), self.chief.abandon()]
    }

    /// Closes both files; returns the path of states.parquet.
    ///
    /// # Errors
    /// The I/O or encoding error.
    pub fn finish(self) -> io::Result<PathBuf> {
        let states = self.states.finish()?;
        self.chief.finish()?;
        Ok(states)
    }
}

impl SampleSink for ParquetSink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        let (n_t, n) = (w.len(), w.n_deputies());
        let mut chief: Vec<Vec<f64>> = (0..self.frame.chief_columns().len())
            .map(|_| Vec::with_capacity(n_t))
            .collect();
        let mut t_s = Vec::with_capacity(n_t * n);
        // The `time_utc` labels of the chief's rows and of the states' rows.
        let mut chief_label = Vec::new();
        let mut label = Vec::new();
        let mut deputy = Vec::with_capacity(n_t * n);
        let mut state: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(n_t * n)).collect();
        for k in 0..n_t {
            if !self.stride.keeps(w.first_sample + k) {
                continue;
            }
            let frame = self.frame.at(w.t_s[k], &w.chief[k])?;
            chief[0].push(w.t_s[k]);
            for (c, v) in chief[1..].iter_mut().zip(frame.chief_row(&w.chief[k])) {
                c.push(v);
            }
            let at = self.time_utc.map(|e| e.iso_utc(w.t_s[k]));
            if let Some(at) = &at {
                chief_label.push(at.clone());
                label.extend(std::iter::repeat_n(at.clone(), n));
            }
            for j in 0..n {
                t_s.push(w.t_s[k]);
                deputy.push(j as u64);
                for (c, v) in state.iter_mut().zip(frame.deputy_row(w.deputy(k, j))) {
                    c.push(v);
                }
            }
        }
        if chief[0].is_empty() {
            // No sample of this window is kept (output.trajectory_every).
            return Ok(());
        }
        let labelled = self.time_utc.is_some();
        let mut arrays: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(t_s))];
        if labelled {
            arrays.push(Arc::new(StringArray::from(label)));
        }
        arrays.push(Arc::new(UInt64Array::from(deputy)));
        arrays.extend(
            state
                .into_iter()
                .map(|c| Arc::new(Float64Array::from(c)) as ArrayRef),
        );
        let b =
            RecordBatch::try_new(self.states.schema.clone(), arrays).map_err(io::Error::other)?;
        self.states.write(&b)?;
        self.states.flush()?;
        let mut arrays: Vec<ArrayRef> = chief
            .into_iter()
            .map(|c| Arc::new(Float64Array::from(c)) as ArrayRef)
            .collect();
        if labelled {
            arrays.insert(1, Arc::new(StringArray::from(chief_label)));
        }
        let b =
            RecordBatch::try_new(self.chief.schema.clone(), arrays).map_err(io::Error::other)?;
        self.chief.write(&b)?;
        self.chief.flush()?;
        Ok(())
    }
}
