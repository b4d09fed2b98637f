//! `reproduce <target|all> [--json] [--out DIR]`: runs thesis reproductions (optimised build;
//! normally started by `cargo xtask reproduce`).
//!
//! Prints one JSON record a line with `--json` (and nothing else on stdout), a table
//! otherwise; progress goes to stderr. Writes `<target>.jsonl`, figures and data under DIR
//! (default `target/reproduction`), each file atomically.

use std::path::PathBuf;
use std::process::ExitCode;

use studies::report::markdown_table;
use studies::reproduce::{run_target, write_output, ALL_TARGETS};

fn main() -> ExitCode {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut json = false;
    let mut out = PathBuf::from("target/reproduction");
    let mut targets = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--json" => json = true,
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => {
                    eprintln!("error: --out needs a directory");
                    return ExitCode::from(2);
                }
            },
            "all" => targets.extend(ALL_TARGETS.iter().map(|s| s.to_string())),
            "-h" | "--help" => {
                eprintln!(
                    "usage: reproduce <{}|all> [--json] [--out DIR]",
                    ALL_TARGETS.join("|")
                );
                return ExitCode::SUCCESS;
            }
            t => targets.push(t.to_string()),
        }
    }
    if targets.is_empty() {
        eprintln!(
            "usage: reproduce <{}|all> [--json] [--out DIR]",
            ALL_TARGETS.join("|")
        );
        return ExitCode::from(2);
    }
    let mut failed = false;
    for t in &targets {
        let start = std::time::Instant::now();
        let progress = |msg: &str| eprintln!("[{t} {:6.2} s] {msg}", start.elapsed().as_secs_f64());
        match run_target(t, &progress) {
            Ok(o) => {
                if let Err(e) = write_output(&out, t, &o) {
                    eprintln!("error: {e}");
                    failed = true;
                    continue;
                }
                if json {
                    for r in &o.records {
                        println!("{}", r.to_json_line());
                    }
                } else {
                    println!("## {t}\n\n{}", markdown_table(&o.records));
                }
                eprintln!(
                    "[{t} {:6.2} s] wrote {} records and {} files under {}",
                    start.elapsed().as_secs_f64(),
                    o.records.len(),
                    o.files.len(),
                    out.display()
                );
            }
            Err(e) => {
                eprintln!("error: {t}: {e}");
                failed = true;
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
