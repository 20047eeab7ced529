//! CCSDS Orbit Ephemeris Messages (OEM 2.0, CCSDS 502.0-B-2, KVN form) of the chief and chosen
//! deputies: one file per object (`chief.oem`, `deputy_7.oem`), one segment each, state lines
//! without covariance. What `swarm-cli run --oem` and `propagate --oem` stream and what Python's
//! `swarmrs.write_oem` writes, in one place.
//!
//! States are ECI (docs/MODELS.md, "Trajectories in ECI") in km and km/s, each number in the
//! shortest form that reads back to the same f64 after the m-to-km division; epochs are
//! ISO 8601 in the scale of `[chief] epoch` (`TIME_SYSTEM`), to the nanosecond. The frame is
//! the equations' pseudo-inertial frame, labelled `EME2000` (the label GMAT, Orekit and STK
//! all read); a COMMENT line says what that label stands for.

use crate::files::PendingFile;
use crate::manifest::utc_now;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use swarm_core::dynamics::ChiefDynamics;
use swarm_core::epoch::RunEpoch;
use swarm_core::plan::SharedPlan;
use swarm_core::propagation::{
    FrameConversion, SampleSink, SampleStride, SampleWindow, SinkError, TrajectoryFrame,
};

/// `REF_FRAME` of every file.
pub const REF_FRAME: &str = "EME2000";

/// Most deputies one run exports (each is an open file while the run goes on).
pub const MAX_OEM_DEPUTIES: usize = 256;

/// Longest object name [characters].
pub const MAX_OBJECT_NAME: usize = 64;

/// The COMMENT lines of the header: what wrote the file and what its frame is.
const FRAME_COMMENT: [&str; 3] = [
    "Pseudo-inertial Earth-centred frame of the swarmrs equations of motion: z along the",
    "Earth's rotation axis, no precession, nutation or polar motion (docs/MODELS.md,",
    "Trajectories in ECI); labelled EME2000. Units: km, km/s.",
];

/// The name of an object: `CHIEF`, or `DEPUTY_j`.
pub fn object_name(deputy: Option<usize>) -> String {
    deputy.map_or_else(|| "CHIEF".to_string(), |j| format!("DEPUTY_{j}"))
}

/// The file of an object: `chief.oem`, or `deputy_j.oem`.
pub fn file_name(deputy: Option<usize>) -> String {
    deputy.map_or_else(|| "chief.oem".to_string(), |j| format!("deputy_{j}.oem"))
}

/// Checks an object name: 1 to 64 printable ASCII characters.
///
/// # Errors
/// What is wrong with it.
pub fn check_object_name(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.len() <= MAX_OBJECT_NAME
        && name.bytes().all(|b| b.is_ascii_graphic() || b == b' ')
        && name.trim() == name;
    if ok {
        Ok(())
    } else {
        Err(format!(
            "the object name must be 1 to {MAX_OBJECT_NAME} printable ASCII characters, \
             without leading or trailing spaces"
        ))
    }
}

/// Writes the header and the metadata of one object's segment, from `t_start_s` to
/// `t_stop_s` after `epoch`.
///
/// # Errors
/// The I/O error.
pub fn write_header(
    w: &mut impl Write,
    object: &str,
    epoch: &RunEpoch,
    t_start_s: f64,
    t_stop_s: f64,
) -> io::Result<()> {
    writeln!(w, "CCSDS_OEM_VERS = 2.0")?;
    writeln!(
        w,
        "COMMENT Written by swarmrs {}.",
        env!("CARGO_PKG_VERSION")
    )?;
    for line in FRAME_COMMENT {
        writeln!(w, "COMMENT {line}")?;
    }
    let created = utc_now();
    writeln!(w, "CREATION_DATE = {}", created.trim_end_matches('Z'))?;
    writeln!(w, "ORIGINATOR = SWARMRS")?;
    writeln!(w)?;
    writeln!(w, "META_START")?;
    writeln!(w, "OBJECT_NAME = {object}")?;
    writeln!(w, "OBJECT_ID = {object}")?;
    writeln!(w, "CENTER_NAME = EARTH")?;
    writeln!(w, "REF_FRAME = {REF_FRAME}")?;
    writeln!(w, "TIME_SYSTEM = {}", epoch.time_system())?;
    writeln!(w, "START_TIME = {}", epoch.iso(t_start_s))?;
    writeln!(w, "STOP_TIME = {}", epoch.iso(t_stop_s))?;
    writeln!(w, "META_STOP")?;
    writeln!(w)
}

/// Writes one state line: the epoch `t_s` after `epoch` and the ECI state `[m, m/s]` in km and
/// km/s.
///
/// # Errors
/// The I/O error.
#[inline]
pub fn write_state(
    w: &mut impl Write,
    epoch: &RunEpoch,
    t_s: f64,
    state: &[f64; 6],
) -> io::Result<()> {
    write!(w, "{}", epoch.iso(t_s))?;
    for v in state {
        write!(w, " {}", v / 1000.0)?;
    }
    w.write_all(b"\n")
}

/// Why an export (OEM, CZML) cannot be made.
#[derive(Debug)]
pub enum ExportError {
    /// Bad input: the argument or key it names, and why.
    Input(String, String),
    /// Writing failed.
    Io(io::Error),
}

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExportError::Input(key, why) => write!(f, "{key}: {why}"),
            ExportError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl From<io::Error> for ExportError {
    fn from(e: io::Error) -> Self {
        ExportError::Io(e)
    }
}

/// Writes one object's OEM to `path` (through `path.partial`): `t_s` strictly increasing and
/// finite, one finite ECI state `[m, m/s]` per time.
///
/// # Errors
/// An empty, unordered or non-finite series, a bad name (`ExportError::Input` naming the
/// argument), or the I/O error.
pub fn write_file(
    path: &Path,
    object: &str,
    epoch: &RunEpoch,
    t_s: &[f64],
    states: &[[f64; 6]],
) -> Result<PathBuf, ExportError> {
    let input = |key: &str, why: String| ExportError::Input(key.to_string(), why);
    check_object_name(object).map_err(|e| input("object_name", e))?;
    if t_s.is_empty() || t_s.len() != states.len() {
        return Err(input(
            "states",
            format!(
                "{} states for {} times: give one state per time, at least one",
                states.len(),
                t_s.len()
            ),
        ));
    }
    if let Some(k) = (0..t_s.len()).find(|&k| !t_s[k].is_finite()) {
        return Err(input("t_s", format!("t_s[{k}] = {} is not finite", t_s[k])));
    }
    if let Some(k) = (1..t_s.len()).find(|&k| t_s[k] <= t_s[k - 1]) {
        return Err(input(
            "t_s",
            format!(
                "t_s[{k}] = {} is not after t_s[{}]: times must increase",
                t_s[k],
                k - 1
            ),
        ));
    }
    if let Some(k) = states.iter().position(|s| s.iter().any(|v| !v.is_finite())) {
        return Err(input("states", format!("states[{k}] is not finite")));
    }
    let mut f = pending_at(path)?;
    write_header(f.w(), object, epoch, t_s[0], t_s[t_s.len() - 1])?;
    for (t, s) in t_s.iter().zip(states) {
        write_state(f.w(), epoch, *t, s)?;
    }
    Ok(f.finish()?)
}

/// A [`PendingFile`] at `path` (its folder, `.` if none, and its name).
///
/// # Errors
/// A path without a file name (`path` named), or the I/O error.
pub fn pending_at(path: &Path) -> Result<PendingFile, ExportError> {
    let (Some(dir), Some(name)) = (path.parent(), path.file_name().and_then(|n| n.to_str())) else {
        return Err(ExportError::Input(
            "path".into(),
            format!("{} is not a file path", path.display()),
        ));
    };
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    Ok(PendingFile::create(dir, name)?)
}

/// The deputies a run exports besides the chief.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OemRequest {
    /// Deputy indices, increasing, without repeats.
    pub deputies: Vec<usize>,
}

impl OemRequest {
    /// The request for `deputies` (any order, repeats dropped) of a run of `n_deputies`, whose
    /// chief has the epoch `epoch`.
    ///
    /// # Errors
    /// No epoch (`chief.epoch` named), an index out of range or too many deputies (`--oem`).
    pub fn new(
        deputies: &[usize],
        n_deputies: usize,
        epoch: Option<&RunEpoch>,
    ) -> Result<Self, ExportError> {
        if epoch.is_none() {
            return Err(ExportError::Input(
                "chief.epoch".into(),
                "an OEM export needs the epoch of t = 0: give [chief] epoch, ISO 8601 with a \
                 time scale, e.g. epoch = \"2025-03-01T12:00:00 UTC\""
                    .into(),
            ));
        }
        let mut d = deputies.to_vec();
        d.sort_unstable();
        d.dedup();
        if let Some(&j) = d.iter().find(|&&j| j >= n_deputies) {
            return Err(ExportError::Input(
                "--oem".into(),
                format!(
                    "deputy {j} does not exist: the run has {n_deputies} deputies, 0 to {}",
                    n_deputies.saturating_sub(1)
                ),
            ));
        }
        if d.len() > MAX_OEM_DEPUTIES {
            return Err(ExportError::Input(
                "--oem".into(),
                format!(
                    "{} deputies asked; at most {MAX_OEM_DEPUTIES} per run (one open file each)",
                    d.len()
                ),
            ));
        }
        Ok(OemRequest { deputies: d })
    }

    /// The size of the files for `samples` written samples [bytes, an upper estimate]: about
    /// 165 bytes per state line, plus the header.
    pub fn estimated_bytes(&self, samples: usize) -> u64 {
        (self.deputies.len() as u64 + 1) * (samples as u64 * 165 + 1024)
    }
}

/// Streams the chief and the requested deputies to their OEM files as the samples come.
pub struct OemSink {
    files: Vec<(Option<usize>, PendingFile)>,
    epoch: RunEpoch,
    stride: SampleStride,
    frame: FrameConversion,
}

impl OemSink {
    /// Creates the files in `dir`, with headers for the samples `t_start_s` to `t_stop_s`
    /// (those of `stride`) after `epoch`; ECI through the frame of `chief_dynamics`.
    ///
    /// # Errors
    /// The I/O error.
    pub fn create(
        dir: &Path,
        request: &OemRequest,
        epoch: RunEpoch,
        (t_start_s, t_stop_s): (f64, f64),
        stride: SampleStride,
        chief_dynamics: ChiefDynamics,
    ) -> io::Result<Self> {
        let objects = std::iter::once(None).chain(request.deputies.iter().map(|&j| Some(j)));
        let mut files = Vec::with_capacity(request.deputies.len() + 1);
        for object in objects {
            let mut f = PendingFile::create(dir, &file_name(object))?;
            write_header(f.w(), &object_name(object), &epoch, t_start_s, t_stop_s)?;
            files.push((object, f));
        }
        Ok(OemSink {
            files,
            epoch,
            stride,
            frame: FrameConversion::new(TrajectoryFrame::Eci, chief_dynamics),
        })
    }

    /// The sink of `request` for a run of `shared` (every kept sample from 0 to the end), or
    /// `None` without a request or an epoch.
    ///
    /// # Errors
    /// The I/O error.
    pub fn for_plan(
        dir: &Path,
        request: Option<&OemRequest>,
        shared: &SharedPlan,
    ) -> io::Result<Option<Self>> {
        match (request, shared.epoch) {
            (Some(request), Some(epoch)) => Ok(Some(OemSink::create(
                dir,
                request,
                epoch,
                (0.0, shared.t_end_s()),
                shared.trajectory_stride(),
                shared.chief_dynamics,
            )?)),
            _ => Ok(None),
        }
    }

    /// Leaves the files under their `.partial` names; returns the paths.
    pub fn abandon(self) -> Vec<PathBuf> {
        self.files.into_iter().map(|(_, f)| f.abandon()).collect()
    }

    /// Finishes the files; returns their paths.
    ///
    /// # Errors
    /// The I/O error.
    pub fn finish(self) -> io::Result<Vec<PathBuf>> {
        self.files.into_iter().map(|(_, f)| f.finish()).collect()
    }
}

impl SampleSink for OemSink {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        for k in 0..w.len() {
            if !self.stride.keeps(w.first_sample + k) {
                continue;
            }
            let t = w.t_s[k];
            let frame = self.frame.at(w.t_s[k], &w.chief[k])?;
            for (object, f) in &mut self.files {
                let state = match object {
                    None => frame.chief_row(&w.chief[k]),
                    Some(j) => frame.deputy_row(w.deputy(k, *j)),
                };
                write_state(f.w(), &self.epoch, t, &state)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn epoch() -> RunEpoch {
        RunEpoch::parse("2025-03-01T12:00:00 UTC").unwrap()
    }

    #[test]
    fn a_file_has_the_header_metadata_and_one_line_per_state() {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("x.oem");
        let states = [
            [7e6, 1.5, -2.0, 0.25, 7.5e3, 1e-3],
            [7.1e6, 0.0, 0.0, 0.0, 7.4e3, 0.0],
        ];
        write_file(&path, "SAT A", &epoch(), &[0.0, 60.5], &states).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        for line in [
            "CCSDS_OEM_VERS = 2.0",
            "OBJECT_NAME = SAT A",
            "CENTER_NAME = EARTH",
            "REF_FRAME = EME2000",
            "TIME_SYSTEM = UTC",
            "START_TIME = 2025-03-01T12:00:00.000000000",
            "STOP_TIME = 2025-03-01T12:01:00.500000000",
            "2025-03-01T12:00:00.000000000 7000 0.0015 -0.002 0.00025 7.5 0.000001",
            "2025-03-01T12:01:00.500000000 7100 0 0 0 7.4 0",
        ] {
            assert!(text.lines().any(|l| l == line), "{line:?} not in\n{text}");
        }
        assert!(!d.path().join("x.oem.partial").exists());
    }

    #[test]
    fn bad_series_name_the_argument() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("x.oem");
        let s = [[7e6, 0.0, 0.0, 0.0, 7.5e3, 0.0]; 2];
        let e = epoch();
        let key = |r: Result<PathBuf, ExportError>| match r {
            Err(ExportError::Input(k, _)) => k,
            other => panic!("{other:?}"),
        };
        assert_eq!(key(write_file(&p, "A", &e, &[1.0, 1.0], &s)), "t_s");
        assert_eq!(key(write_file(&p, "A", &e, &[0.0, f64::NAN], &s)), "t_s");
        assert_eq!(key(write_file(&p, "A", &e, &[0.0], &s)), "states");
        assert_eq!(key(write_file(&p, "A", &e, &[], &[])), "states");
        let mut bad = s;
        bad[1][4] = f64::INFINITY;
        assert_eq!(key(write_file(&p, "A", &e, &[0.0, 1.0], &bad)), "states");
        assert_eq!(
            key(write_file(&p, "A\nB", &e, &[0.0, 1.0], &s)),
            "object_name"
        );
        assert_eq!(key(write_file(&p, "", &e, &[0.0, 1.0], &s)), "object_name");
        assert!(!p.exists());
    }

    #[test]
    fn requests_need_an_epoch_and_existing_deputies() {
        let e = epoch();
        let r = OemRequest::new(&[3, 1, 3], 5, Some(&e)).unwrap();
        assert_eq!(r.deputies, vec![1, 3]);
        let key = |r: Result<OemRequest, ExportError>| match r {
            Err(ExportError::Input(k, why)) => (k, why),
            other => panic!("{other:?}"),
        };
        assert_eq!(key(OemRequest::new(&[], 5, None)).0, "chief.epoch");
        let (k, why) = key(OemRequest::new(&[5], 5, Some(&e)));
        assert_eq!(k, "--oem");
        assert!(why.contains("0 to 4"), "{why}");
        let many: Vec<usize> = (0..300).collect();
        assert_eq!(key(OemRequest::new(&many, 1000, Some(&e))).0, "--oem");
    }
}
