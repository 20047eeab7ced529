//! Output files: files that appear under their final name only when complete (`NAME.partial`
//! while being written), and CSV rows of numbers.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file written as `NAME.partial` and renamed to `NAME` by [`PendingFile::finish`].
pub struct PendingFile {
    writer: BufWriter<File>,
    partial: PathBuf,
    target: PathBuf,
}

impl PendingFile {
    /// Creates `dir/name.partial` ([`create_partial`]).
    pub fn create(dir: &Path, name: &str) -> io::Result<Self> {
        let target = dir.join(name);
        let partial = dir.join(format!("{name}.partial"));
        let file = create_partial(&partial)?;
        Ok(PendingFile {
            writer: BufWriter::with_capacity(1 << 20, file),
            partial,
            target,
        })
    }

    /// The writer.
    pub fn w(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes, syncs and renames to the final name.
    pub fn finish(mut self) -> io::Result<PathBuf> {
        self.writer.flush()?;
        self.writer.get_ref().sync_all()?;
        std::fs::rename(&self.partial, &self.target)?;
        Ok(self.target)
    }

    /// Flushes what was written so far and leaves it under the `.partial` name.
    pub fn abandon(mut self) -> PathBuf {
        let _ = self.writer.flush();
        self.partial
    }
}

/// Creates `partial` as a new file, never through a symlink: a file or symlink already there
/// (left by a killed run, or planted) is removed first, without following it, and the file is
/// then created exclusively (`O_CREAT | O_EXCL`, which fails on any name that exists again,
/// a symlink included, rather than open what it points to). The rename to the final name
/// replaces a symlink there, not its target.
///
/// # Errors
/// A folder in the way, or the I/O error.
pub fn create_partial(partial: &Path) -> io::Result<File> {
    match std::fs::symlink_metadata(partial) {
        Ok(m) if m.is_dir() => {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!("{} is a folder", partial.display()),
            ))
        }
        Ok(_) => std::fs::remove_file(partial)?,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(e),
    }
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(partial)
}

/// Writes `contents` to `dir/name` through a `.partial` file.
pub fn write_whole(dir: &Path, name: &str, contents: &[u8]) -> io::Result<PathBuf> {
    let mut f = PendingFile::create(dir, name)?;
    f.w().write_all(contents)?;
    f.finish()
}

/// Writes one CSV row of numbers after a leading time and optional index, using the shortest
/// representation that reads back to the same f64.
#[inline]
pub fn write_row(
    w: &mut impl Write,
    t: f64,
    index: Option<usize>,
    values: &[f64],
) -> io::Result<()> {
    write_labelled_row(w, t, None, index, values)
}

/// [`write_row`] with `label` (the sample's UTC time) after `t`, if given.
///
/// # Errors
/// The I/O error.
pub fn write_labelled_row(
    w: &mut impl Write,
    t: f64,
    label: Option<&str>,
    index: Option<usize>,
    values: &[f64],
) -> io::Result<()> {
    write!(w, "{t}")?;
    if let Some(l) = label {
        write!(w, ",{l}")?;
    }
    if let Some(i) = index {
        write!(w, ",{i}")?;
    }
    for v in values {
        write!(w, ",{v}")?;
    }
    w.write_all(b"\n")
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn a_symlink_at_the_partial_or_the_final_name_is_replaced_not_followed() {
        let d = tempfile::tempdir().unwrap();
        let victim = d.path().join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        let out = d.path().join("out");
        std::fs::create_dir(&out).unwrap();
        std::os::unix::fs::symlink(&victim, out.join("summary.json.partial")).unwrap();
        std::os::unix::fs::symlink(&victim, out.join("deputies.csv")).unwrap();
        write_whole(&out, "summary.json", b"{}").unwrap();
        write_whole(&out, "deputies.csv", b"a,b").unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "{}"
        );
        let m = std::fs::symlink_metadata(out.join("deputies.csv")).unwrap();
        assert!(m.is_file(), "the symlink is replaced by the file");
        // A dangling symlink is not created through either.
        let elsewhere = d.path().join("created_elsewhere");
        std::os::unix::fs::symlink(&elsewhere, out.join("drift.csv.partial")).unwrap();
        write_whole(&out, "drift.csv", b"x").unwrap();
        assert!(!elsewhere.exists());
    }
}
