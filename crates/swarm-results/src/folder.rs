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
pub const KNOWN_NAMES: [&str; 22] = [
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
];

/// True for a name in [`KNOWN_NAMES`], a `.partial` of one, or a sweep point folder.
pub fn is_known_name(name: &str) -> bool {
    let base = name.strip_suffix(".partial").unwrap_or(name);
    KNOWN_NAMES.contains(&base) || point_index(base).is_some() || staged_index(base).is_some()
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

fn entries(dir: &Path) -> io::Result<Vec<String>> {
    let mut names = Vec::new();
    for e in std::fs::read_dir(dir)? {
        names.push(e?.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    Ok(names)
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
/// # Errors
/// A refusal naming the folder and the way out, or the I/O error.
pub fn open(dir: &Path, mode: OpenMode) -> Result<(), FolderError> {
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
    if dir.exists() && !dir.is_dir() {
        return Err(refuse("is a file, not a folder".into()));
    }
    if !dir.exists() {
        return std::fs::create_dir_all(dir).map_err(io_err);
    }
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
                if p.is_dir() {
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
        open(&out, OpenMode::Fresh).unwrap();
        assert!(out.is_dir());
        open(&out, OpenMode::Fresh).unwrap();
        std::fs::write(out.join("states.csv"), "old").unwrap();
        let e = open(&out, OpenMode::Fresh).unwrap_err();
        assert!(e.refused && e.message.contains("--force"), "{e}");
        open(&out, OpenMode::Force).unwrap();
        assert!(entries(&out).unwrap().is_empty());

        std::fs::write(out.join("thesis.tex"), "mine").unwrap();
        let e = open(&out, OpenMode::Force).unwrap_err();
        assert!(e.refused && e.message.contains("thesis.tex"), "{e}");
        assert!(out.join("thesis.tex").exists());
        std::fs::write(out.join("manifest.json"), "{}").unwrap();
        open(&out, OpenMode::Force).unwrap();
        assert!(entries(&out).unwrap().is_empty());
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
