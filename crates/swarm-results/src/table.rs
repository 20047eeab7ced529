//! The sweep table: one row per point, written as sweep.csv (the `csv` crate, so list values
//! and error messages are quoted) and sweep.parquet with the same columns: `point`, `status`,
//! the swept keys in file order, `replicate` and `seed` (with `replicates`), the metrics
//! ([`SWEEP_METRICS`]) and `error`.

use crate::columnar::{write_parquet, Column};
use crate::files::PendingFile;
use crate::point::PointRecord;
use std::io;
use std::path::Path;
use swarm_core::experiment::SWEEP_METRICS;
use swarm_core::scenario::sweep::{value_text, Sweep};
use toml::Value;

/// The sweep table of `records` (one per point, in point order), column by column: what
/// sweep.csv and sweep.parquet hold and what the Python `sweep()` returns.
pub fn table(sweep: &Sweep, records: &[PointRecord]) -> Vec<(String, Column)> {
    let mut cols: Vec<(String, Column)> = vec![
        (
            "point".into(),
            Column::U64(records.iter().map(|r| r.point as u64).collect()),
        ),
        (
            "status".into(),
            Column::Text(records.iter().map(|r| Some(r.status.clone())).collect()),
        ),
    ];
    for (k, key) in sweep.keys.iter().enumerate() {
        let values: Vec<&Value> = records
            .iter()
            .map(|r| &sweep.points[r.point].values[k])
            .collect();
        cols.push((key.clone(), value_column(&values)));
    }
    if sweep.replicates.is_some() {
        cols.push((
            "replicate".into(),
            Column::OptU64(records.iter().map(|r| r.replicate.map(u64::from)).collect()),
        ));
        cols.push((
            "seed".into(),
            Column::OptU64(records.iter().map(|r| r.seed).collect()),
        ));
    }
    let metrics: Vec<Vec<Option<f64>>> = records.iter().map(PointRecord::metric_values).collect();
    for (m, name) in SWEEP_METRICS.iter().enumerate() {
        cols.push((
            name.to_string(),
            Column::OptF64(metrics.iter().map(|v| v[m]).collect()),
        ));
    }
    cols.push((
        "error".into(),
        Column::Text(records.iter().map(|r| r.error.clone()).collect()),
    ));
    cols
}

/// Cell `i` of `c` as CSV text: integers as integers; floats as the shortest decimal that
/// reads back as the same f64, always with a decimal point or exponent (so readers type the
/// column as float); empty where absent.
fn cell_text(c: &Column, i: usize) -> String {
    match c {
        Column::F64(v) => format!("{:?}", v[i]),
        Column::OptF64(v) => v[i].map_or(String::new(), |x| format!("{x:?}")),
        Column::I64(v) => v[i].to_string(),
        Column::U64(v) => v[i].to_string(),
        Column::OptU64(v) => v[i].map_or(String::new(), |x| x.to_string()),
        Column::Text(v) => v[i].clone().unwrap_or_default(),
    }
}

/// Writes sweep.csv and sweep.parquet of `records` (one per point, in point order) into `dir`.
///
/// # Errors
/// The I/O error.
pub fn write_table(dir: &Path, sweep: &Sweep, records: &[PointRecord]) -> io::Result<()> {
    let cols = table(sweep, records);
    let mut f = PendingFile::create(dir, "sweep.csv")?;
    {
        let mut w = csv::Writer::from_writer(f.w());
        w.write_record(cols.iter().map(|(n, _)| n.as_str()))?;
        for i in 0..records.len() {
            w.write_record(cols.iter().map(|(_, c)| cell_text(c, i)))?;
        }
        w.flush()?;
    }
    f.finish()?;
    let named: Vec<(&str, Column)> = cols.iter().map(|(n, c)| (n.as_str(), c.clone())).collect();
    write_parquet(dir, "sweep.parquet", &named)
}

/// A swept key's column: integers if every value is one, numbers if every value is a number,
/// else text (as in sweep.csv).
fn value_column(values: &[&Value]) -> Column {
    if values.iter().all(|v| v.is_integer()) {
        Column::I64(values.iter().filter_map(|v| v.as_integer()).collect())
    } else if values.iter().all(|v| v.is_integer() || v.is_float()) {
        Column::F64(
            values
                .iter()
                .map(|v| {
                    v.as_float()
                        .or(v.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        )
    } else {
        Column::Text(values.iter().map(|v| Some(value_text(v))).collect())
    }
}
