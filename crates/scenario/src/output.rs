//! Writing a run's output directory all at once: every file goes into a fresh temporary
//! directory next to the target, which replaces the target by rename only when everything is
//! written. An interrupted or failed write leaves the previous results as they were.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::run::RunOutput;

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn sibling(target: &Path, what: &str) -> io::Result<PathBuf> {
    let name = target.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("`{}` has no directory name", target.display()),
        )
    })?;
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(parent.join(format!(
        ".{}.{what}.{}.{}",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )))
}

/// Writes `files` (relative path → contents) as the directory `target`, replacing a previous
/// one only once every file is on disk.
///
/// # Errors
/// Any I/O error; `target` existing as something other than a directory is refused
/// (`AlreadyExists`) rather than deleted.
pub fn write_dir(target: &Path, files: &[(String, Vec<u8>)]) -> io::Result<()> {
    if target.exists() && !target.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            format!("`{}` exists and is not a directory", target.display()),
        ));
    }
    let tmp = sibling(target, "tmp")?;
    if let Some(p) = tmp.parent() {
        fs::create_dir_all(p)?;
    }
    let written = (|| {
        fs::create_dir(&tmp)?;
        for (rel, bytes) in files {
            let rel = Path::new(rel);
            // Names come from validated analysis names; refuse anything leaving the directory.
            if rel.is_absolute()
                || rel
                    .components()
                    .any(|c| !matches!(c, std::path::Component::Normal(_)))
            {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidInput,
                    format!("bad output name {}", rel.display()),
                ));
            }
            let p = tmp.join(rel);
            if let Some(d) = p.parent() {
                fs::create_dir_all(d)?;
            }
            let mut f = fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&p)?;
            f.write_all(bytes)?;
            f.sync_all()?;
        }
        Ok(())
    })();
    if let Err(e) = written {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let old = if target.exists() {
        let old = sibling(target, "old")?;
        if let Err(e) = fs::rename(target, &old) {
            let _ = fs::remove_dir_all(&tmp);
            return Err(e);
        }
        Some(old)
    } else {
        None
    };
    if let Err(e) = fs::rename(&tmp, target) {
        // Put the previous results back.
        if let Some(old) = &old {
            let _ = fs::rename(old, target);
        }
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if let Some(old) = old {
        let _ = fs::remove_dir_all(old);
    }
    Ok(())
}

/// The files of a run: `results.json` (pretty-printed) and every analysis file.
pub fn files(out: &RunOutput) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::with_capacity(out.files.len() + 1);
    v.push(("results.json".to_string(), results_json(out).into_bytes()));
    v.extend(out.files.iter().cloned());
    v
}

/// The results as pretty-printed JSON with a final newline.
pub fn results_json(out: &RunOutput) -> String {
    // Serialising plain data with string keys cannot fail.
    let mut s = serde_json::to_string_pretty(&out.results)
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// Writes a run under `target` ([`write_dir`]).
///
/// # Errors
/// Any I/O error.
pub fn write(target: &Path, out: &RunOutput) -> io::Result<()> {
    write_dir(target, &files(out))
}
