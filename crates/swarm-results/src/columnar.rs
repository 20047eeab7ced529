//! Columnar outputs: Parquet files of the per-sample series (`--format parquet`) and of the
//! sweep table, written with the `parquet` crate's own column writers (uncompressed: the files
//! are read back by pyarrow, pandas and polars; the float columns hold the same f64 as the
//! CSVs). Unsigned integers carry Parquet's unsigned 64-bit logical type and text its string
//! type, so readers restore `uint64` and `string` columns.

use crate::run_folder::with_time_column;
use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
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

/// The type of a column in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    F64,
    I64,
    U64,
    Text,
}

/// A column's name, type and whether it may hold nulls.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Field {
    name: String,
    kind: Kind,
    nullable: bool,
}

/// The columns of a file, in order.
pub(crate) type Schema = Vec<Field>;

impl Column {
    fn kind(&self) -> Kind {
        match self {
            Column::F64(_) | Column::OptF64(_) => Kind::F64,
            Column::I64(_) => Kind::I64,
            Column::U64(_) | Column::OptU64(_) => Kind::U64,
            Column::Text(_) => Kind::Text,
        }
    }

    fn nullable(&self) -> bool {
        matches!(
            self,
            Column::OptF64(_) | Column::OptU64(_) | Column::Text(_)
        )
    }

    fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::OptF64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::OptU64(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    /// The first `n` values, removed from `self`.
    fn take_front(&mut self, n: usize) -> Column {
        fn front<T>(v: &mut Vec<T>, n: usize) -> Vec<T> {
            let rest = v.split_off(n.min(v.len()));
            std::mem::replace(v, rest)
        }
        match self {
            Column::F64(v) => Column::F64(front(v, n)),
            Column::OptF64(v) => Column::OptF64(front(v, n)),
            Column::I64(v) => Column::I64(front(v, n)),
            Column::U64(v) => Column::U64(front(v, n)),
            Column::OptU64(v) => Column::OptU64(front(v, n)),
            Column::Text(v) => Column::Text(front(v, n)),
        }
    }

    /// Appends `other`'s values (a column of the same variant; another is an error).
    fn append(&mut self, other: &Column) -> io::Result<()> {
        match (self, other) {
            (Column::F64(a), Column::F64(b)) => a.extend_from_slice(b),
            (Column::OptF64(a), Column::OptF64(b)) => a.extend_from_slice(b),
            (Column::I64(a), Column::I64(b)) => a.extend_from_slice(b),
            (Column::U64(a), Column::U64(b)) => a.extend_from_slice(b),
            (Column::OptU64(a), Column::OptU64(b)) => a.extend_from_slice(b),
            (Column::Text(a), Column::Text(b)) => a.extend_from_slice(b),
            _ => return Err(io::Error::other("a batch column of another type")),
        }
        Ok(())
    }

    /// An empty column of the same variant.
    fn empty_like(&self) -> Column {
        match self {
            Column::F64(_) => Column::F64(Vec::new()),
            Column::OptF64(_) => Column::OptF64(Vec::new()),
            Column::I64(_) => Column::I64(Vec::new()),
            Column::U64(_) => Column::U64(Vec::new()),
            Column::OptU64(_) => Column::OptU64(Vec::new()),
            Column::Text(_) => Column::Text(Vec::new()),
        }
    }
}

/// Rows to add to a file: its columns, in the file's order.
pub(crate) struct Batch {
    schema: Arc<Schema>,
    columns: Vec<Column>,
}

impl Batch {
    /// The columns' names and types.
    pub(crate) fn schema(&self) -> Arc<Schema> {
        self.schema.clone()
    }
}

/// The batch of `columns`, each named, nullable as its variant is.
///
/// # Errors
/// Columns of different lengths.
pub(crate) fn batch(columns: &[(&str, Column)]) -> io::Result<Batch> {
    let schema = columns
        .iter()
        .map(|(name, c)| Field {
            name: (*name).to_string(),
            kind: c.kind(),
            nullable: c.nullable(),
        })
        .collect();
    let columns: Vec<Column> = columns.iter().map(|(_, c)| c.clone()).collect();
    checked(Arc::new(schema), columns)
}

/// A batch of `columns` for `schema`: as many as it has fields, of equal lengths.
fn checked(schema: Arc<Schema>, columns: Vec<Column>) -> io::Result<Batch> {
    let n = columns.first().map_or(0, Column::len);
    if columns.len() != schema.len() || columns.iter().any(|c| c.len() != n) {
        return Err(io::Error::other("a batch that does not fit its schema"));
    }
    Ok(Batch { schema, columns })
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

/// The rows of a row group, unless flushed earlier: the default of arrow's Parquet writer, so
/// that a file's row groups do not depend on how its rows were handed over.
const MAX_ROW_GROUP_ROWS: usize = 1024 * 1024;

/// The Parquet schema of `schema`.
fn parquet_schema(schema: &Schema) -> parquet::errors::Result<Type> {
    let fields = schema
        .iter()
        .map(|f| {
            let (physical, logical) = match f.kind {
                Kind::F64 => (PhysicalType::DOUBLE, None),
                Kind::I64 => (PhysicalType::INT64, None),
                Kind::U64 => (
                    PhysicalType::INT64,
                    Some(LogicalType::Integer {
                        bit_width: 64,
                        is_signed: false,
                    }),
                ),
                Kind::Text => (PhysicalType::BYTE_ARRAY, Some(LogicalType::String)),
            };
            let repetition = if f.nullable {
                Repetition::OPTIONAL
            } else {
                Repetition::REQUIRED
            };
            Type::primitive_type_builder(&f.name, physical)
                .with_repetition(repetition)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<parquet::errors::Result<Vec<_>>>()?;
    Type::group_type_builder("schema")
        .with_fields(fields)
        .build()
}

/// The definition levels of optional values (1 present, 0 null) and the values present.
fn levels<T: Clone>(v: &[Option<T>]) -> (Vec<i16>, Vec<T>) {
    let def = v.iter().map(|x| i16::from(x.is_some())).collect();
    (def, v.iter().flatten().cloned().collect())
}

/// A Parquet file written batch by batch, renamed to its name when closed.
pub(crate) struct ParquetFile {
    writer: SerializedFileWriter<File>,
    pub(crate) schema: Arc<Schema>,
    /// The rows of the row group in progress, one column per field.
    pending: Vec<Column>,
    partial: PathBuf,
    target: PathBuf,
}

impl ParquetFile {
    /// Creates `dir/name.partial` for batches of `schema`.
    pub(crate) fn create(dir: &Path, name: &str, schema: Arc<Schema>) -> io::Result<Self> {
        let target = dir.join(name);
        let partial = dir.join(format!("{name}.partial"));
        let file = crate::files::create_partial(&partial)?;
        let parquet = parquet_schema(&schema).map_err(io::Error::other)?;
        let props = Arc::new(WriterProperties::builder().build());
        let writer =
            SerializedFileWriter::new(file, Arc::new(parquet), props).map_err(io::Error::other)?;
        let pending = schema
            .iter()
            .map(|f| match (f.kind, f.nullable) {
                (Kind::F64, false) => Column::F64(Vec::new()),
                (Kind::F64, true) => Column::OptF64(Vec::new()),
                (Kind::I64, _) => Column::I64(Vec::new()),
                (Kind::U64, false) => Column::U64(Vec::new()),
                (Kind::U64, true) => Column::OptU64(Vec::new()),
                (Kind::Text, _) => Column::Text(Vec::new()),
            })
            .collect();
        Ok(ParquetFile {
            writer,
            schema,
            pending,
            partial,
            target,
        })
    }

    /// Adds the rows of `b` to the row group in progress (which is written when it reaches
    /// [`MAX_ROW_GROUP_ROWS`]).
    pub(crate) fn write(&mut self, b: &Batch) -> io::Result<()> {
        if b.columns.len() != self.pending.len() {
            return Err(io::Error::other("a batch of another schema"));
        }
        let mut b: Vec<Column> = b.columns.clone();
        loop {
            let room = MAX_ROW_GROUP_ROWS - self.pending_rows();
            let part: Vec<Column> = b.iter_mut().map(|c| c.take_front(room)).collect();
            for (p, c) in self.pending.iter_mut().zip(&part) {
                p.append(c)?;
            }
            if self.pending_rows() < MAX_ROW_GROUP_ROWS {
                return Ok(());
            }
            self.flush()?;
            if b.first().map_or(0, Column::len) == 0 {
                return Ok(());
            }
        }
    }

    fn pending_rows(&self) -> usize {
        self.pending.first().map_or(0, Column::len)
    }

    /// Writes the row group in progress, if it has rows.
    fn flush(&mut self) -> io::Result<()> {
        if self.pending_rows() == 0 {
            return Ok(());
        }
        let columns: Vec<Column> = self
            .pending
            .iter_mut()
            .map(|c| std::mem::replace(c, c.empty_like()))
            .collect();
        let mut rg = self.writer.next_row_group().map_err(io::Error::other)?;
        for (c, field) in columns.iter().zip(self.schema.iter()) {
            let mut w = rg
                .next_column()
                .map_err(io::Error::other)?
                .ok_or_else(|| io::Error::other("fewer columns in the file than fields"))?;
            let written = match c {
                Column::F64(v) => w.typed::<DoubleType>().write_batch(v, None, None),
                Column::OptF64(v) => {
                    let (def, x) = levels(v);
                    w.typed::<DoubleType>().write_batch(&x, Some(&def), None)
                }
                Column::I64(v) => w.typed::<Int64Type>().write_batch(v, None, None),
                Column::U64(v) => {
                    // Parquet stores unsigned 64-bit integers in INT64 (the logical type says
                    // unsigned): the same bits.
                    let x: Vec<i64> = v.iter().map(|&u| u as i64).collect();
                    w.typed::<Int64Type>().write_batch(&x, None, None)
                }
                Column::OptU64(v) => {
                    let (def, x) = levels(v);
                    let x: Vec<i64> = x.into_iter().map(|u| u as i64).collect();
                    w.typed::<Int64Type>().write_batch(&x, Some(&def), None)
                }
                Column::Text(v) => {
                    let (def, x) = levels(v);
                    let x: Vec<ByteArray> = x.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    let def = field.nullable.then_some(def.as_slice());
                    w.typed::<ByteArrayType>().write_batch(&x, def, None)
                }
            };
            written.map_err(io::Error::other)?;
            w.close().map_err(io::Error::other)?;
        }
        rg.close().map_err(io::Error::other)?;
        Ok(())
    }

    /// Writes what is pending, closes the file and renames it to its name.
    pub(crate) fn finish(mut self) -> io::Result<PathBuf> {
        self.flush()?;
        let file = self.writer.into_inner().map_err(io::Error::other)?;
        file.sync_all()?;
        std::fs::rename(&self.partial, &self.target)?;
        Ok(self.target)
    }

    /// Closes the file under its `.partial` name; returns that path.
    pub(crate) fn abandon(mut self) -> PathBuf {
        // Close what can be closed: the row groups written so far stay readable.
        let _ = self.flush();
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

/// The schema of `columns`: f64, but the unsigned integer at `index` and the text `time_utc`,
/// none nullable.
fn schema_of(columns: &[&str], index: Option<usize>) -> Arc<Schema> {
    let fields = columns
        .iter()
        .enumerate()
        .map(|(k, c)| Field {
            name: (*c).to_string(),
            kind: if Some(k) == index {
                Kind::U64
            } else if *c == "time_utc" {
                Kind::Text
            } else {
                Kind::F64
            },
            nullable: false,
        })
        .collect();
    Arc::new(fields)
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
        let mut columns = vec![Column::F64(t_s)];
        if labelled {
            columns.push(Column::Text(label.into_iter().map(Some).collect()));
        }
        columns.push(Column::U64(deputy));
        columns.extend(state.into_iter().map(Column::F64));
        let b = checked(self.states.schema.clone(), columns)?;
        self.states.write(&b)?;
        self.states.flush()?;
        let mut columns: Vec<Column> = chief.into_iter().map(Column::F64).collect();
        if labelled {
            columns.insert(1, Column::Text(chief_label.into_iter().map(Some).collect()));
        }
        let b = checked(self.chief.schema.clone(), columns)?;
        self.chief.write(&b)?;
        self.chief.flush()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn columns(rows: std::ops::Range<usize>) -> Vec<(&'static str, Column)> {
        let f = |k: usize| k as f64 * 0.25;
        vec![
            ("t_s", Column::F64(rows.clone().map(f).collect())),
            (
                "deputy",
                Column::U64(rows.clone().map(|k| k as u64).collect()),
            ),
            (
                "gap",
                Column::OptF64(rows.clone().map(|k| (k % 3 != 0).then(|| f(k))).collect()),
            ),
            (
                "status",
                Column::Text(
                    rows.map(|k| (k % 2 == 0).then(|| format!("p{k}")))
                        .collect(),
                ),
            ),
        ]
    }

    /// Rows handed over in uneven batches give the bytes of the same rows written at once:
    /// a file's row groups depend on its rows only.
    #[test]
    fn a_streamed_file_has_the_bytes_of_one_written_at_once() {
        let dir = tempfile::tempdir().unwrap();
        write_parquet(dir.path(), "whole.parquet", &columns(0..5000)).unwrap();
        let first = batch(&columns(0..0)).unwrap();
        let mut f = ParquetFile::create(dir.path(), "streamed.parquet", first.schema()).unwrap();
        for r in [0..7, 7..1030, 1030..1031, 1031..5000] {
            f.write(&batch(&columns(r)).unwrap()).unwrap();
        }
        f.finish().unwrap();
        let whole = std::fs::read(dir.path().join("whole.parquet")).unwrap();
        let streamed = std::fs::read(dir.path().join("streamed.parquet")).unwrap();
        assert!(whole.starts_with(b"PAR1") && whole.ends_with(b"PAR1"));
        assert_eq!(whole, streamed);
    }

    /// The parquet crate's own reader reads the values back, nulls included.
    #[test]
    fn values_read_back() {
        use parquet::file::reader::{FileReader, SerializedFileReader};
        let dir = tempfile::tempdir().unwrap();
        write_parquet(dir.path(), "t.parquet", &columns(0..10)).unwrap();
        let file = File::open(dir.path().join("t.parquet")).unwrap();
        let reader = SerializedFileReader::new(file).unwrap();
        assert_eq!(reader.metadata().file_metadata().num_rows(), 10);
        let rows: Vec<String> = reader
            .get_row_iter(None)
            .unwrap()
            .map(|r| r.unwrap().to_string())
            .collect();
        assert_eq!(rows[1], "{t_s: 0.25, deputy: 1, gap: 0.25, status: null}");
        assert_eq!(rows[3], "{t_s: 0.75, deputy: 3, gap: null, status: null}");
        assert_eq!(rows[4], "{t_s: 1.0, deputy: 4, gap: 1.0, status: \"p4\"}");
    }
}
