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

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh empty directory under the system temp dir, unique per test.
    fn scratch_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "studies-atomic-{name}-{}-{}",
            std::process::id(),
            TMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&d);
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn creates_dirs_replaces_and_leaves_no_temp_files() {
        let dir = scratch_dir("replace");
        let path = dir.join("nested").join("out.txt");
        write_atomic(&path, b"first version, longer than the second\n").unwrap();
        write_atomic(&path, b"second\n").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second\n");
        assert_eq!(names(path.parent().unwrap()), vec!["out.txt".to_owned()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A write that fails — at the rename (the target is a directory) or before it (no file
    /// name) — leaves the target as it was and no partial or temporary file.
    #[test]
    fn a_failed_write_leaves_no_partial_file() {
        let dir = scratch_dir("fail");
        let target = dir.join("occupied");
        fs::create_dir_all(target.join("child")).unwrap();
        assert!(write_atomic(&target, b"x").is_err());
        assert!(target.join("child").is_dir());
        assert_eq!(names(&dir), vec!["occupied".to_owned()]);
        assert!(write_atomic(Path::new("/"), b"x").is_err());
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A staged file is complete under its temporary name, the target does not exist yet, and
    /// dropping it uncommitted removes it.
    #[test]
    fn a_dropped_stage_leaves_nothing() {
        let dir = scratch_dir("stage");
        let path = dir.join("a.json");
        let staged = Staged::new(&path, b"{}\n").unwrap();
        assert_eq!(fs::read(staged.temp_path()).unwrap(), b"{}\n");
        assert!(!path.exists());
        drop(staged);
        assert!(names(&dir).is_empty());
        let staged = Staged::new(&path, b"[]\n").unwrap();
        staged.commit().unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"[]\n");
        assert_eq!(names(&dir), vec!["a.json".to_owned()]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
