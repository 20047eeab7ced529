//! Opening a result folder: a fresh folder is empty, `--force` clears a swarmrs folder first,
//! `--resume` keeps a sweep's finished points. A folder never mixes the files of two runs.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// How a command may use an output folder that already holds files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpenMode {
    /// The folder must be missing or empty.
    Fresh,
    /// A swarmrs result folder is cleared first (a folder that is not one is refused).
    Force,
    /// A sweep's folder is continued: its finished points are kept (sweeps only).
    Resume,
}

/// Why a folder cannot be used: a refusal (nothing was touched) or an I/O failure.
#[derive(Debug)]
pub struct FolderError {
    /// The folder.
    pub dir: PathBuf,
    /// True when the folder is refused as given (bad input); false for an I/O failure.
    pub refused: bool,
    /// What is wrong, in one line.
    pub message: String,
}

impl fmt::Display for FolderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "--out {}: {}", self.dir.display(), self.message)
    }
}

impl std::error::Error for FolderError {}

/// The files and folders a swarmrs command writes (besides `NAME.partial` while writing, and
/// the `point_NNNN` folders of a sweep with their `.point_NNNN.tmp` staging folders).
pub const KNOWN_NAMES: [&str; 24] = [
    "manifest.json",
    "input.toml",
    "summary.json",
    "report.json",
    "point.json",
    "states.csv",
    "states.parquet",
    "chief.csv",
    "chief.parquet",
    "burns.csv",
    "deployment.csv",
    "deputies.csv",
    "collision_fraction.csv",
    "collision_fraction.parquet",
    "drift.csv",
    "drift.parquet",
    "sweep.csv",
    "sweep.parquet",
    "cases.csv",
    "history.csv",
    "cost.csv",
    "controls.csv",
    "chief.oem",
    "swarm.czml",
];

/// The lock file of a result folder: the command writing into the folder holds an exclusive
/// lock on it ([`FolderLock`]). It stays in the folder after the command (removing it would let
/// two commands lock two different files of the same name).
pub const LOCK_NAME: &str = ".swarmrs.lock";

/// True for a name in [`KNOWN_NAMES`], a `.partial` of one, a sweep point folder, or the lock.
pub fn is_known_name(name: &str) -> bool {
    if name == LOCK_NAME {
        return true;
    }
    let base = name.strip_suffix(".partial").unwrap_or(name);
    KNOWN_NAMES.contains(&base)
        || point_index(base).is_some()
        || staged_index(base).is_some()
        || deputy_oem_index(base).is_some()
}

/// The deputy of an OEM file name `deputy_J.oem` (crate::oem::file_name).
pub fn deputy_oem_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("deputy_")?.strip_suffix(".oem")?;
    if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}

/// The index of a point folder name `point_NNNN`.
pub fn point_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("point_")?;
    if digits.len() >= 4 && digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}

/// The index of a staging folder name `.point_NNNN.tmp`.
pub fn staged_index(name: &str) -> Option<usize> {
    point_index(name.strip_prefix('.')?.strip_suffix(".tmp")?)
}

/// The name of point `index`'s folder.
pub fn point_folder_name(index: usize) -> String {
    format!("point_{index:04}")
}

/// The entries of `dir` but the lock file, sorted.
fn entries(dir: &Path) -> io::Result<Vec<String>> {
    let mut names = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let name = e?.file_name().to_string_lossy().into_owned();
        if name != LOCK_NAME {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

/// The exclusive lock of a command on its result folder ([`LOCK_NAME`]), released when dropped
/// or when the process ends, however it ends (SIGKILL included: the kernel drops the lock, so a
/// killed run never leaves a folder locked).
#[derive(Debug)]
pub struct FolderLock {
    _file: std::fs::File,
}

/// Takes the lock of `dir` (which exists), or refuses at once if another command holds it.
///
/// # Errors
/// A refusal when the folder is locked or the lock file is a symlink, or the I/O error.
pub fn lock(dir: &Path) -> Result<FolderLock, FolderError> {
    let path = dir.join(LOCK_NAME);
    let fail = |refused: bool, message: String| FolderError {
        dir: dir.to_path_buf(),
        refused,
        message,
    };
    if std::fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) {
        return Err(fail(
            true,
            format!("{LOCK_NAME} is not a file (a symlink or a folder); remove it"),
        ));
    }
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| fail(false, format!("cannot create {LOCK_NAME}: {e}")))?;
    match file.try_lock() {
        Ok(()) => Ok(FolderLock { _file: file }),
        Err(std::fs::TryLockError::WouldBlock) => Err(fail(
            true,
            "another swarmrs command is writing into this folder (it holds .swarmrs.lock); \
             wait for it to end, or choose another folder"
                .into(),
        )),
        Err(std::fs::TryLockError::Error(e)) => {
            Err(fail(false, format!("cannot lock {LOCK_NAME}: {e}")))
        }
    }
}

/// Opens `dir` for a command's outputs under `mode`, creating it if missing.
///
/// - [`OpenMode::Fresh`]: a folder holding anything is refused.
/// - [`OpenMode::Force`]: a folder holding a manifest.json, or only files swarmrs writes, is
///   emptied; any other non-empty folder is refused (so a typo in `--out` cannot delete a
///   user's files).
/// - [`OpenMode::Resume`]: the folder is kept as it is (the sweep checks that it is the same
///   sweep).
///
/// The folder is locked ([`lock`]) before anything in it is looked at, and stays locked while
/// the returned guard lives: a second command into the same folder is refused at once.
///
/// # Errors
/// A refusal naming the folder and the way out, or the I/O error.
pub fn open(dir: &Path, mode: OpenMode) -> Result<FolderLock, FolderError> {
    if dir.exists() && !dir.is_dir() {
        return Err(FolderError {
            dir: dir.to_path_buf(),
            refused: true,
            message: "is a file, not a folder".into(),
        });
    }
    if !dir.exists() {
        std::fs::create_dir_all(dir).map_err(|e| FolderError {
            dir: dir.to_path_buf(),
            refused: false,
            message: e.to_string(),
        })?;
    }
    let guard = lock(dir)?;
    prepare(dir, mode)?;
    Ok(guard)
}

/// Applies `mode` to the locked folder `dir` (see [`open`]).
///
/// # Errors
/// A refusal naming the folder and the way out, or the I/O error.
pub(crate) fn prepare(dir: &Path, mode: OpenMode) -> Result<(), FolderError> {
    let io_err = |e: io::Error| FolderError {
        dir: dir.to_path_buf(),
        refused: false,
        message: e.to_string(),
    };
    let refuse = |message: String| FolderError {
        dir: dir.to_path_buf(),
        refused: true,
        message,
    };
    let names = entries(dir).map_err(io_err)?;
    if names.is_empty() {
        return Ok(());
    }
    match mode {
        OpenMode::Resume => Ok(()),
        OpenMode::Fresh => Err(refuse(format!(
            "already holds {} entries ({}{}); pass --force to clear it first{}, or choose another folder",
            names.len(),
            names[0],
            if names.len() > 1 { ", ..." } else { "" },
            if names.iter().any(|n| n == "sweep.csv" || point_index(n).is_some()) {
                " or --resume to continue its sweep"
            } else {
                ""
            }
        ))),
        OpenMode::Force => {
            let ours = names.iter().any(|n| n == "manifest.json");
            if let Some(stranger) = names.iter().find(|n| !is_known_name(n)) {
                if !ours {
                    return Err(refuse(format!(
                        "is not a swarmrs result folder (no manifest.json, and '{stranger}' is not a swarmrs output); --force clears only result folders"
                    )));
                }
            }
            for n in &names {
                let p = dir.join(n);
                // A symlink is removed itself, never followed.
                if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir()) {
                    std::fs::remove_dir_all(&p).map_err(io_err)?;
                } else {
                    std::fs::remove_file(&p).map_err(io_err)?;
                }
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresh_refuses_files_force_clears_only_result_folders() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        drop(open(&out, OpenMode::Fresh).unwrap());
        assert!(out.is_dir());
        drop(open(&out, OpenMode::Fresh).unwrap());
        std::fs::write(out.join("states.csv"), "old").unwrap();
        let e = open(&out, OpenMode::Fresh).unwrap_err();
        assert!(e.refused && e.message.contains("--force"), "{e}");
        drop(open(&out, OpenMode::Force).unwrap());
        assert!(entries(&out).unwrap().is_empty());

        std::fs::write(out.join("thesis.tex"), "mine").unwrap();
        let e = open(&out, OpenMode::Force).unwrap_err();
        assert!(e.refused && e.message.contains("thesis.tex"), "{e}");
        assert!(out.join("thesis.tex").exists());
        std::fs::write(out.join("manifest.json"), "{}").unwrap();
        drop(open(&out, OpenMode::Force).unwrap());
        assert!(entries(&out).unwrap().is_empty());
    }

    #[test]
    fn a_second_command_into_a_locked_folder_is_refused_at_once() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        let first = open(&out, OpenMode::Fresh).unwrap();
        let e = open(&out, OpenMode::Force).unwrap_err();
        assert!(
            e.refused && e.message.contains("another swarmrs command"),
            "{e}"
        );
        drop(first);
        // Released: the folder (holding only the lock file) opens as fresh again.
        drop(open(&out, OpenMode::Fresh).unwrap());
        assert!(out.join(LOCK_NAME).exists());
    }

    #[cfg(unix)]
    #[test]
    fn force_removes_symlinks_without_following_them() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("out");
        let precious = d.path().join("precious");
        std::fs::create_dir(&precious).unwrap();
        std::fs::write(precious.join("data.txt"), "keep").unwrap();
        drop(open(&out, OpenMode::Fresh).unwrap());
        std::fs::write(out.join("manifest.json"), "{}").unwrap();
        std::os::unix::fs::symlink(&precious, out.join("point_0000")).unwrap();
        std::os::unix::fs::symlink(precious.join("data.txt"), out.join("states.csv")).unwrap();
        drop(open(&out, OpenMode::Force).unwrap());
        assert_eq!(
            std::fs::read_to_string(precious.join("data.txt")).unwrap(),
            "keep"
        );
        assert!(entries(&out).unwrap().is_empty());
        // A symlink at the lock's name is refused.
        std::fs::remove_file(out.join(LOCK_NAME)).unwrap();
        std::os::unix::fs::symlink(precious.join("data.txt"), out.join(LOCK_NAME)).unwrap();
        assert!(open(&out, OpenMode::Force).unwrap_err().refused);
    }

    #[test]
    fn point_names() {
        assert_eq!(point_index("point_0012"), Some(12));
        assert_eq!(point_index("point_12345"), Some(12345));
        assert_eq!(point_index("point_12"), None);
        assert_eq!(staged_index(".point_0003.tmp"), Some(3));
        assert!(is_known_name("sweep.csv.partial"));
        assert!(!is_known_name("notes.txt"));
        assert_eq!(point_folder_name(7), "point_0007");
    }
}
