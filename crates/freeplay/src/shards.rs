//! `freeplay shard` and `freeplay merge`: a scenario's maps cut into one scenario file per
//! case range for a Slurm array, and the shards' case records merged into one run.

use super::*;

/// The flag of `freeplay shard` that sets a [`scenario::shard::ShardRequest`] field.
fn flag(parameter: &str) -> &str {
    match parameter {
        "n_shards" => "--shards",
        "cpus_per_task" => "--cpus-per-task",
        other => other,
    }
}

/// A bad-input refusal of the shard library in the program's words: its parameters named by
/// their flags.
fn refusal_message(e: &scenario::shard::ShardError) -> Option<String> {
    use scenario::shard::ShardError;
    match e {
        ShardError::Invalid(m) => Some(m.clone()),
        ShardError::OutOfRange {
            parameter,
            value,
            allowed,
        } => {
            let f = flag(parameter);
            Some(format!(
                "{f}: value {value} is out of range: allowed {}",
                allowed.replace(parameter, f.trim_start_matches('-'))
            ))
        }
        ShardError::NotEmpty { dir } => Some(format!(
            "{} exists and is not empty: choose a new directory, or give --only-missing to re-create the missing shards of an earlier `freeplay shard` there",
            dir.display()
        )),
        ShardError::Incomplete(_) | ShardError::Io { .. } => None,
    }
}

pub(crate) fn shard_error(e: &scenario::shard::ShardError) -> ExitCode {
    use scenario::shard::ShardError;
    match e {
        ShardError::Io { .. } => {
            note!("error: {e}");
            ExitCode::from(1)
        }
        ShardError::Incomplete(p) => {
            note!(
                "error: the shards cannot be merged ({} problem(s)):",
                p.len()
            );
            for line in p {
                note!("  {line}");
            }
            note!("re-create the missing shards with `freeplay shard SCENARIO --shards N --out DIR --only-missing` and run them (sbatch --array=LIST submit.sbatch)");
            ExitCode::from(2)
        }
        _ => {
            note!(
                "error: {}",
                refusal_message(e).unwrap_or_else(|| e.to_string())
            );
            ExitCode::from(2)
        }
    }
}

/// [`shard_error`], and with `--json` (`merge`) first a bad-input refusal (a shard directory
/// that cannot be merged, exit 2) as the `{"ok": false, "problems": …}` object on stdout, one
/// problem per line of the message at the directory's path (`$`). An I/O error (exit 1) has no
/// problems object, as for every subcommand.
pub(crate) fn shard_refusal(e: &scenario::shard::ShardError, json: bool) -> ExitCode {
    use scenario::shard::ShardError;
    let lines: Vec<String> = match (e, refusal_message(e)) {
        (_, Some(m)) => vec![m],
        (ShardError::Incomplete(p), None) => p.clone(),
        _ => Vec::new(),
    };
    if json && !lines.is_empty() {
        let problems: Vec<Problem> = lines.into_iter().map(|l| Problem::new("$", l)).collect();
        say!("{}", serde_json::json!({"ok": false, "problems": problems}));
    }
    shard_error(e)
}

/// `freeplay shard`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn shard(
    path: &Path,
    n: usize,
    out: &Path,
    cpus: usize,
    freeplay: Option<String>,
    only_missing: bool,
    quiet: bool,
) -> ExitCode {
    let text = match read(path) {
        Ok(t) => t,
        Err(c) => return c,
    };
    let s = match scenario::check_at(&text, Some(base_dir(path))) {
        Ok((s, _)) => s,
        Err(p) => return report_problems(path, &p),
    };
    let exe = match freeplay {
        Some(f) => f,
        None => match std::env::current_exe().and_then(std::fs::canonicalize) {
            Ok(p) => p.to_string_lossy().into_owned(),
            Err(e) => {
                note!("error: locating this program: {e} (give --freeplay)");
                return ExitCode::from(1);
            }
        },
    };
    let req = scenario::shard::ShardRequest {
        scenario: &s,
        n_shards: n,
        cpus_per_task: cpus,
        freeplay: exe,
        only_missing,
    };
    match scenario::shard::write(out, &req) {
        Ok(w) => {
            let list: Vec<String> = w.shards.iter().map(ToString::to_string).collect();
            if only_missing {
                if !quiet {
                    if list.is_empty() {
                        note!("every shard of {} is complete", out.display());
                    } else {
                        note!(
                            "re-created {} of {} shards: {}; run them with: cd {} && sbatch --array={} {}",
                            list.len(),
                            w.n_shards,
                            list.join(","),
                            out.display(),
                            list.join(","),
                            scenario::shard::SBATCH
                        );
                    }
                }
                say!("{}", list.join(","));
            } else if !quiet {
                note!(
                    "wrote {} shards of {} cases to {}; run them with: cd {} && sbatch {}",
                    w.n_shards,
                    w.n_cases,
                    out.display(),
                    out.display(),
                    scenario::shard::SBATCH
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => shard_error(&e),
    }
}

/// `freeplay merge`.
pub(crate) fn merge(dir: &Path, out: &Path, json: bool, quiet: bool) -> ExitCode {
    let (s, records) = match scenario::shard::collect(dir) {
        Ok(x) => x,
        Err(e) => return shard_refusal(&e, json),
    };
    let label = dir.join(scenario::shard::MANIFEST);
    execute(
        &s,
        Some(out),
        json,
        quiet,
        &label,
        None,
        false,
        Some(&records),
    )
}
