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
    /// Creates `dir/name.partial`.
    pub fn create(dir: &Path, name: &str) -> io::Result<Self> {
        let target = dir.join(name);
        let partial = dir.join(format!("{name}.partial"));
        let file = File::create(&partial)?;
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
    write!(w, "{t}")?;
    if let Some(i) = index {
        write!(w, ",{i}")?;
    }
    for v in values {
        write!(w, ",{v}")?;
    }
    w.write_all(b"\n")
}
