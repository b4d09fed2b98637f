//! `cargo xtask` — repository tasks.
//!
//! - `cargo xtask reproduce <target…|all> [--json]`: builds the optimised `reproduce` binary
//!   (`cargo build --release --workspace --bins`, the same package selection as the test
//!   command, so artifacts are shared) and runs it, writing under `target/reproduction/`.
//!
//! - `cargo xtask bench-run [SCENARIO.json] [--runs N]`: the whole-process benchmark of
//!   `freeplay run` (load, model build, integration, CSV, SVG, HTML, the output directory):
//!   builds the optimised binaries as above, runs `freeplay check` and `freeplay run` on the
//!   scenario N times each (default 10; default scenario: A1 with a 0.5° freeplay, `simulate`
//!   for 20 s at 30 m/s, `xtask/bench/a1-simulate-20s.json`) and prints the fastest and the
//!   median wall time of each, and their mean CPU time (user + system, Linux).
//!
//! - `cargo xtask golden [--save]`: runs `freeplay run` on every example and thesis scenario
//!   and compares each output file with the SHA-256 saved in `tests/golden/outputs.sha256`
//!   (not in the test command: the hashes hold on the machine that saved them); `--save`
//!   writes the hashes instead ([`golden::golden`]).
//!
//! xtask itself is built in debug by the cargo alias; numerics never run in it.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::{Duration, Instant};

mod golden;

fn usage() -> ExitCode {
    eprintln!(
        "usage: cargo xtask reproduce <linear|integration|ch3|ch4|ch5|continuation|wings|all> [--json]\n\
         \x20      cargo xtask bench-run [SCENARIO.json] [--runs N]\n\
         \x20      cargo xtask golden [--save]\n\n\
         reproduce: reproduces thesis results; prints one JSON record a line with --json and\n\
         writes target/reproduction/<target>.jsonl, figures/ and data/.\n\
         bench-run: times the whole `freeplay check` and `freeplay run` processes on a scenario\n\
         (default xtask/bench/a1-simulate-20s.json), N times each (default 10).\n\
         golden: every output file of every example and thesis scenario against the hashes\n\
         saved in tests/golden/outputs.sha256 (--save: write them)."
    );
    ExitCode::from(2)
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("reproduce") if args.len() > 1 => reproduce(&args[1..]),
        Some("bench-run") => bench_run(&args[1..]),
        Some("golden") => golden(&args[1..]),
        _ => usage(),
    }
}

/// Builds the optimised workspace binaries; the target directory, or the exit code of a failed
/// build.
fn build_release(root: &Path) -> Result<PathBuf, ExitCode> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("xtask: building the optimised workspace binaries…");
    let status = Command::new(&cargo)
        .current_dir(root)
        .args(["build", "--release", "--workspace", "--bins", "--quiet"])
        .status();
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => {
            eprintln!("xtask: cargo build failed ({s})");
            return Err(ExitCode::FAILURE);
        }
        Err(e) => {
            eprintln!("xtask: cannot run {cargo}: {e}");
            return Err(ExitCode::FAILURE);
        }
    }
    Ok(std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_absolute() { p } else { root.join(p) })
        .unwrap_or_else(|| root.join("target")))
}

/// `cargo xtask golden [--save]` ([`golden::golden`]).
fn golden(args: &[String]) -> ExitCode {
    let save = match args {
        [] => false,
        [a] if a == "--save" => true,
        _ => return usage(),
    };
    let root = workspace_root();
    let target_dir = match build_release(&root) {
        Ok(t) => t,
        Err(code) => return code,
    };
    golden::golden(
        &root,
        &target_dir.join("release").join("freeplay"),
        &target_dir.join("golden"),
        save,
    )
}

fn reproduce(args: &[String]) -> ExitCode {
    let root = workspace_root();
    let target_dir = match build_release(&root) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let bin = target_dir.join("release").join("reproduce");
    let out = target_dir.join("reproduction");
    let status = Command::new(&bin)
        .current_dir(&root)
        .args(args)
        .arg("--out")
        .arg(&out)
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => ExitCode::from(s.code().unwrap_or(1).clamp(1, 255) as u8),
        Err(e) => {
            eprintln!("xtask: cannot run {}: {e}", bin.display());
            ExitCode::FAILURE
        }
    }
}

/// CPU time (user + system) of this process' waited-for children so far, from the `cutime`
/// and `cstime` fields of `/proc/self/stat` (clock ticks of 1/100 s); `None` off Linux.
fn children_cpu() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (u, s): (u64, u64) = (f.get(13)?.parse().ok()?, f.get(14)?.parse().ok()?);
    Some(Duration::from_millis(10 * (u + s)))
}

fn bench_run(args: &[String]) -> ExitCode {
    let root = workspace_root();
    let mut scenario = root.join("xtask/bench/a1-simulate-20s.json");
    let mut runs = 10usize;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--runs" => match it.next().and_then(|n| n.parse().ok()) {
                Some(n) if n > 0 => runs = n,
                _ => {
                    eprintln!("xtask: --runs takes a positive integer");
                    return ExitCode::from(2);
                }
            },
            path => scenario = PathBuf::from(path),
        }
    }
    let target_dir = match build_release(&root) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let bin = target_dir.join("release").join("freeplay");
    let out = target_dir.join("bench-run");
    eprintln!(
        "xtask: {} × `freeplay check` and `freeplay run` of {}",
        runs,
        scenario.display()
    );
    let mut report = Vec::new();
    for sub in ["check", "run"] {
        let mut walls = Vec::with_capacity(runs);
        let cpu0 = children_cpu();
        for _ in 0..runs {
            let mut cmd = Command::new(&bin);
            cmd.current_dir(&root).arg(sub).arg(&scenario);
            if sub == "run" {
                // A fresh directory each time: `run` refuses to overwrite a non-output one.
                let _ = std::fs::remove_dir_all(&out);
                cmd.arg("--out").arg(&out).arg("--quiet");
            }
            cmd.stdout(std::process::Stdio::null());
            let t = Instant::now();
            match cmd.status() {
                Ok(s) if s.success() => walls.push(t.elapsed()),
                Ok(s) => {
                    eprintln!("xtask: freeplay {sub} failed ({s})");
                    return ExitCode::FAILURE;
                }
                Err(e) => {
                    eprintln!("xtask: cannot run {}: {e}", bin.display());
                    return ExitCode::FAILURE;
                }
            }
        }
        let cpu = cpu0.zip(children_cpu()).map(|(a, b)| (b - a) / runs as u32);
        walls.sort();
        report.push((sub, walls[0], walls[walls.len() / 2], cpu));
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!("| process | fastest wall | median wall | mean CPU (user + system) |");
    println!("|---|---|---|---|");
    for (sub, fastest, median, cpu) in &report {
        println!(
            "| `freeplay {sub}` | {:.1} ms | {:.1} ms | {} |",
            ms(*fastest),
            ms(*median),
            cpu.map_or("–".into(), |c| format!("{:.0} ms", ms(c)))
        );
    }
    if let Ok(rd) = std::fs::read_dir(&out) {
        let mut files: Vec<(String, u64)> = rd
            .flatten()
            .filter_map(|e| Some((e.file_name().into_string().ok()?, e.metadata().ok()?.len())))
            .collect();
        files.sort();
        let list: Vec<String> = files.iter().map(|(n, l)| format!("{n} {l} B")).collect();
        println!("\noutput ({}): {}", out.display(), list.join(", "));
    }
    ExitCode::SUCCESS
}
