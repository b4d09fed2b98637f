//! Helpers shared by the `freeplay` program's tests: running the built binary, the example
//! scenarios, fresh temporary directories.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Mutex, OnceLock};

/// The repository's `examples/` directory.
pub fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Every example scenario, sorted by name.
pub fn examples() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    v
}

/// A fresh, empty directory under Cargo's test scratch space.
pub fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("freeplay-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Output of one run of the program.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// The program with `args`, as a command to adjust before it runs.
fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_freeplay"));
    c.args(args);
    c
}

fn out(o: std::process::Output) -> Out {
    Out {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// Runs `freeplay args…`.
pub fn freeplay(args: &[&str]) -> Out {
    out(command(args).output().expect("freeplay runs"))
}

/// Runs `freeplay run SCENARIO --out OUT --quiet EXTRA…` and asserts that it succeeds.
pub fn run_ok(scenario: &Path, out: &Path, extra: &[&str]) -> Out {
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = freeplay(&args);
    assert_eq!(o.code, 0, "run {}: {}", scenario.display(), o.stderr);
    o
}

/// Runs `freeplay args…` in the working directory `cwd`.
pub fn freeplay_in(cwd: &Path, args: &[&str]) -> Out {
    out(command(args)
        .current_dir(cwd)
        .output()
        .expect("freeplay runs"))
}

/// Runs `freeplay args…` with its stdout closed before it writes (a reader that went away,
/// as `freeplay … | head -0`). `code` is -1 when a signal ended it.
pub fn freeplay_closed_stdout(args: &[&str]) -> Out {
    let mut child = command(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("freeplay runs");
    drop(child.stdout.take());
    out(child.wait_with_output().expect("freeplay ends"))
}

/// Runs `freeplay args…` with stdout on a full disk (`/dev/full`: every write fails).
#[cfg(target_os = "linux")]
pub fn freeplay_full_stdout(args: &[&str]) -> Out {
    out(command(args)
        .stdout(std::fs::File::create("/dev/full").expect("/dev/full"))
        .output()
        .expect("freeplay runs"))
}

/// Every file and directory in `dir`, sorted (hidden temporaries included).
pub fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Writes `text` as a scenario file named `name` in `dir`.
pub fn scenario_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `freeplay run examples/NAME.json --out DIR/out --quiet --json` (asserted to succeed), run
/// once per test process: `cli_examples`' checks of each example and `cli_render`'s render
/// check of every figure read the same run (one binary since issue 25, docs/testing.md)
/// instead of running every example twice. `--json` changes only stdout: the files are
/// written before the results are printed (`freeplay run`). Returns the run's output and its
/// output directory, which no test may change.
pub fn example_run(name: &str) -> &'static (Out, PathBuf) {
    type Cell = &'static OnceLock<(Out, PathBuf)>;
    static RUNS: OnceLock<Mutex<BTreeMap<String, Cell>>> = OnceLock::new();
    let cell: Cell = *RUNS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .entry(name.to_string())
        .or_insert_with(|| Box::leak(Box::new(OnceLock::new())));
    // Outside the map's lock: runs of different examples go on in parallel, a second caller
    // of the same example waits for the first.
    cell.get_or_init(|| {
        let path = examples_dir().join(format!("{name}.json"));
        let out_dir = tmp(&format!("ex-{name}")).join("out");
        let o = run_ok(&path, &out_dir, &["--json"]);
        (o, out_dir)
    })
}
