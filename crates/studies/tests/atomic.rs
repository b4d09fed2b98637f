//! Atomic writes (`studies::atomic`): a replaced file leaves no temporary file, a failed write
//! leaves the target as it was, a dropped stage leaves nothing.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use studies::atomic::{write_atomic, Staged};

/// Numbers the scratch directories of this process' tests.
static SCRATCH_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh empty directory under the system temp dir, unique per test.
fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "studies-atomic-{name}-{}-{}",
        std::process::id(),
        SCRATCH_COUNTER.fetch_add(1, Ordering::Relaxed)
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
