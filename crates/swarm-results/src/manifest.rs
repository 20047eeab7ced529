//! manifest.json: what produced a result folder (tool version and git commit, the command
//! line, the input as given and as resolved, host, threads, start and end times) and the
//! status of every output. Written when a command starts (`status: "running"`) and again
//! when it ends, each time atomically.

use crate::files::write_whole;
use crate::folder::{point_index, staged_index};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io;
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

/// The file name.
pub const MANIFEST: &str = "manifest.json";
/// The copy of the input file, byte for byte.
pub const INPUT_COPY: &str = "input.toml";
/// The version of the manifest's layout.
pub const MANIFEST_SCHEMA: u32 = 1;

/// The points of a sweep, as far as they have run.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PointStatus {
    /// Points in the sweep.
    pub total: usize,
    /// Points that completed (their folder holds point.json).
    pub completed: Vec<usize>,
    /// Points that failed (their folder holds point.json with the error).
    pub failed: Vec<usize>,
}

/// manifest.json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Layout version ([`MANIFEST_SCHEMA`]).
    pub schema: u32,
    /// "swarmrs".
    pub tool: String,
    /// The crate version.
    pub version: String,
    /// The git commit the tool was built from ("unknown" outside a checkout).
    pub git_commit: String,
    /// The command: run, sweep, propagate, track, formation, or python.sweep and the like.
    pub command: String,
    /// The command line as given.
    pub argv: Vec<String>,
    /// The input file's path as given (`None` for an input that was no file).
    pub input_path: Option<String>,
    /// The copy of the input beside the manifest ([`INPUT_COPY`]).
    pub input_copy: String,
    /// The scenario with every default filled in, as the engine read it.
    pub resolved: serde_json::Value,
    /// The host name.
    pub host: String,
    /// Threads per run (rayon).
    pub threads: usize,
    /// Points run side by side (sweeps; 1 otherwise).
    pub jobs: usize,
    /// Start, UTC, ISO 8601.
    pub started_utc: String,
    /// End, UTC, ISO 8601 (`None` while running).
    pub finished_utc: Option<String>,
    /// `running`, `completed`, `completed_with_failures`, or `failed: <kind>`.
    pub status: String,
    /// The error of a failed command.
    pub error: Option<String>,
    /// Every output in the folder: `complete`, or `partial` (left as NAME.partial).
    pub outputs: BTreeMap<String, String>,
    /// A sweep's points.
    pub points: Option<PointStatus>,
}

impl Manifest {
    /// The manifest of a command starting now.
    pub fn start(
        command: &str,
        argv: Vec<String>,
        input_path: Option<String>,
        resolved: serde_json::Value,
        threads: usize,
        jobs: usize,
    ) -> Self {
        Manifest {
            schema: MANIFEST_SCHEMA,
            tool: "swarmrs".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            git_commit: env!("SWARMRS_GIT_COMMIT").into(),
            command: command.into(),
            argv,
            input_path,
            input_copy: INPUT_COPY.into(),
            resolved,
            host: host_name(),
            threads,
            jobs,
            started_utc: utc_now(),
            finished_utc: None,
            status: "running".into(),
            error: None,
            outputs: BTreeMap::new(),
            points: None,
        }
    }

    /// Writes this manifest and then the input copy into `dir` (at the start of a command):
    /// in that order, so that a command killed between the two leaves a manifest saying it is
    /// running beside whatever it wrote, never a file without a manifest.
    ///
    /// # Errors
    /// The I/O error.
    pub fn begin(&self, dir: &Path, input: &[u8]) -> io::Result<()> {
        self.write(dir)?;
        write_whole(dir, INPUT_COPY, input).map(|_| ())
    }

    /// Records the end: `status`, the error if any, the end time and the status of every
    /// output found in `dir`; writes the manifest.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(&mut self, dir: &Path, status: &str, error: Option<String>) -> io::Result<()> {
        self.status = status.into();
        self.error = error;
        self.finished_utc = Some(utc_now());
        self.outputs = outputs_in(dir)?;
        self.write(dir)
    }

    /// Writes the manifest into `dir` atomically.
    ///
    /// # Errors
    /// The I/O error.
    pub fn write(&self, dir: &Path) -> io::Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(io::Error::other)? + "\n";
        write_whole(dir, MANIFEST, text.as_bytes()).map(|_| ())
    }

    /// Reads `dir`'s manifest.
    ///
    /// # Errors
    /// A missing or unreadable manifest.
    pub fn read(dir: &Path) -> io::Result<Self> {
        let text = std::fs::read_to_string(dir.join(MANIFEST))?;
        serde_json::from_str(&text).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
    }
}

/// The status of every output in `dir` (not the manifest, the input copy, nor point folders).
fn outputs_in(dir: &Path) -> io::Result<BTreeMap<String, String>> {
    let mut out = BTreeMap::new();
    for e in std::fs::read_dir(dir)? {
        let name = e?.file_name().to_string_lossy().into_owned();
        if name == MANIFEST
            || name == INPUT_COPY
            || name == crate::folder::LOCK_NAME
            || point_index(&name).is_some()
            || staged_index(&name).is_some()
        {
            continue;
        }
        match name.strip_suffix(".partial") {
            Some(base) if base == MANIFEST => {}
            Some(base) => {
                out.insert(base.to_string(), "partial".into());
            }
            None => {
                out.insert(name, "complete".into());
            }
        }
    }
    Ok(out)
}

/// The threads of the default rayon pool (what a run uses unless told otherwise).
pub fn default_threads() -> usize {
    rayon::current_num_threads()
}

/// The host's name (`/proc/sys/kernel/hostname`, `$HOSTNAME`, else "unknown").
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// Now, UTC, as `YYYY-MM-DDTHH:MM:SS.mmmZ`.
pub fn utc_now() -> String {
    let d = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    utc_text(d.as_secs() as i64, d.subsec_millis())
}

/// `secs` since 1970-01-01T00:00:00Z as ISO 8601 (proleptic Gregorian; days to civil date by
/// Hinnant's algorithm).
pub fn utc_text(secs: i64, millis: u32) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}.{millis:03}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_text_of_known_instants() {
        assert_eq!(utc_text(0, 0), "1970-01-01T00:00:00.000Z");
        // 2000-02-29T12:34:56Z, a leap day (date -u -d @951827696).
        assert_eq!(utc_text(951_827_696, 7), "2000-02-29T12:34:56.007Z");
        // 2026-12-20T00:00:00Z.
        assert_eq!(utc_text(1_797_724_800, 0), "2026-12-20T00:00:00.000Z");
    }

    #[test]
    fn begin_and_finish_record_the_outputs() {
        let d = tempfile::tempdir().unwrap();
        let mut m = Manifest::start(
            "run",
            vec!["swarm-cli".into()],
            None,
            "{}".parse().unwrap(),
            2,
            1,
        );
        m.begin(d.path(), b"[chief]\n").unwrap();
        std::fs::write(d.path().join("summary.json"), "{}").unwrap();
        std::fs::write(d.path().join("states.csv.partial"), "").unwrap();
        m.finish(d.path(), "completed", None).unwrap();
        let back = Manifest::read(d.path()).unwrap();
        assert_eq!(back, m);
        assert_eq!(back.outputs["summary.json"], "complete");
        assert_eq!(back.outputs["states.csv"], "partial");
        assert!(!back.outputs.contains_key("input.toml"));
        assert_eq!(
            std::fs::read(d.path().join("input.toml")).unwrap(),
            b"[chief]\n"
        );
    }
}
