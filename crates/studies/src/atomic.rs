//! The one atomic file write of the workspace: a reader sees either the old file or the
//! complete new one, never a part, and an interrupted or failed write leaves no temporary
//! behind.
//!
//! [`write_atomic`] writes a file; [`Staged`] is its first half for writers that replace
//! several files together (the program's `export-modal`): every file is staged (written and
//! fsynced under a temporary name next to its target) before any is renamed. The scenario
//! layer's output directory is replaced as a whole on top of this (scenario's `output`).

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writers within one process.
static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A file written completely and fsynced under a temporary name in its target's directory
/// (`.<name>.tmp.<pid>.<n>`), not yet renamed over the target. Dropped without
/// [`Staged::commit`], the temporary file is removed.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    dir: PathBuf,
    committed: bool,
}

impl Staged {
    /// Creates missing parent directories of `path` and writes `bytes` to a fresh temporary
    /// file next to it, fsynced. On failure the temporary file is removed.
    ///
    /// # Errors
    /// Any I/O error; `InvalidInput` if `path` has no file name.
    pub fn new(path: &Path, bytes: &[u8]) -> io::Result<Staged> {
        let name = path.file_name().ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{}` has no file name", path.display()),
            )
        })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        fs::create_dir_all(dir)?;
        let tmp = dir.join(format!(
            ".{}.tmp.{}.{}",
            name.to_string_lossy(),
            std::process::id(),
            TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        // From here on the guard removes the temporary file on every error.
        let staged = Staged {
            tmp,
            target: path.to_path_buf(),
            dir: dir.to_path_buf(),
            committed: false,
        };
        let mut f = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&staged.tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        Ok(staged)
    }

    /// The temporary file's path.
    pub fn temp_path(&self) -> &Path {
        &self.tmp
    }

    /// Renames the temporary file over the target (replacing an existing file) and, on Unix,
    /// fsyncs the directory so that the rename itself is durable. On failure the temporary
    /// file is removed and the target is untouched.
    ///
    /// # Errors
    /// The rename's I/O error.
    pub fn commit(mut self) -> io::Result<()> {
        fs::rename(&self.tmp, &self.target)?;
        self.committed = true;
        #[cfg(unix)]
        {
            // Make the rename durable; failure here does not undo a completed write.
            if let Ok(d) = fs::File::open(&self.dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `path` atomically: the file is either written completely or not at all.
///
/// Creates missing parent directories, writes into a fresh temporary file in the same
/// directory, fsyncs it, renames it over `path` (replacing an existing file) and, on Unix,
/// fsyncs the directory so the rename itself is durable ([`Staged`]). On failure the temporary
/// file is removed.
///
/// # Errors
/// Any I/O error; `InvalidInput` if `path` has no file name.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    Staged::new(path, bytes)?.commit()
}
