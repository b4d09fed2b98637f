//! Sharding a scenario's `map` cases over independent runs (a Slurm job array), and merging
//! the shards' results into what one run of the whole scenario writes.
//!
//! **Layout of a shard directory** (a contract; docs/scenario-reference.md):
//! `DIR/shard-K.json` (K = 0 … N−1), each a valid scenario holding the `map` analyses with
//! the global indices of its cases (`cases`, strided: case unit u goes to shard u mod N, the
//! units being every map's cases in scenario order); `DIR/manifest.json` (the scenario, its
//! hash, the case count, shard → cases, how to find `freeplay`); `DIR/submit.sbatch`, a bash
//! script whose `#SBATCH` lines are comments, so `cd DIR && SLURM_ARRAY_TASK_ID=K bash
//! submit.sbatch` runs task K without Slurm; task K writes `DIR/shard-K/` (a `freeplay run`
//! output directory).
//!
//! **Merging** ([`collect`]) checks that every shard's `results.json` is there, was computed
//! from its shard file (same hash), and that every case arrives exactly once; then the whole
//! scenario is run with those cases supplied ([`crate::run::RunOptions::supplied`]): the
//! envelope, figures and files come from the same code as a single run, so the merged output
//! is that run's, byte for byte, whatever the shard count. Other analyses of the scenario
//! (not maps) are not sharded: the merge runs them.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::analysis::AnalysisSpec;
use crate::analysis::Scenario;
use crate::problem::Problem;
use crate::run::map::{hash_text, CaseRecord, CaseRecords};

/// The manifest of a shard directory.
pub const MANIFEST: &str = "manifest.json";
/// The batch script of a shard directory.
pub const SBATCH: &str = "submit.sbatch";
/// Version of the manifest format.
pub const FORMAT: u32 = 1;

/// Why sharding or merging did not happen.
#[derive(Debug, thiserror::Error)]
pub enum ShardError {
    /// The request does not fit the scenario (no map, another scenario's shard directory, …):
    /// bad input.
    #[error("{0}")]
    Invalid(String),
    /// A number of the request ([`ShardRequest`]'s field `parameter`) is out of its range: bad
    /// input. The library names its own parameter; a front end maps it to its flag.
    #[error("{parameter}: value {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// The parameter: `n_shards` or `cpus_per_task`.
        parameter: &'static str,
        /// The value given.
        value: usize,
        /// The allowed range, with why where it depends on the scenario.
        allowed: String,
    },
    /// The shard directory exists and is not empty, and the request is not `only_missing`
    /// (which re-creates the missing shards of an earlier [`write()`] there): bad input.
    #[error("{} exists and is not empty: choose a new directory, or ask for only the missing shards (only_missing) of an earlier shard run there", .dir.display())]
    NotEmpty {
        /// The directory.
        dir: PathBuf,
    },
    /// The shard directory cannot be merged (shards missing, failed, mixed up); every problem,
    /// each naming its shard.
    #[error("{}", .0.join("\n"))]
    Incomplete(Vec<String>),
    /// An operating-system error.
    #[error("{what} `{path}`: {source}")]
    Io {
        /// What was being done.
        what: &'static str,
        /// The path.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
}

fn io<'a>(what: &'static str, p: &'a Path) -> impl FnOnce(std::io::Error) -> ShardError + 'a {
    move |source| ShardError::Io {
        what,
        path: p.to_path_buf(),
        source,
    }
}

/// The hash of a scenario as run (its canonical serialisation) and of the program.
pub fn scenario_hash(s: &Scenario) -> String {
    hash_text(&format!(
        "freeplay {}\n{}",
        env!("CARGO_PKG_VERSION"),
        serde_json::to_string(s).unwrap_or_default()
    ))
}

/// One shard: its index, its scenario, and the cases it holds per map.
#[derive(Debug, Clone)]
pub struct ShardPlan {
    /// K.
    pub index: usize,
    /// The shard's scenario (`shard-K.json`).
    pub scenario: Scenario,
    /// `(map name, global case indices)`.
    pub cases: Vec<(String, Vec<usize>)>,
}

/// The `N` shards of a scenario: case unit `u` (every map's selected cases, in scenario
/// order) goes to shard `u mod N`, so neighbouring cases — of similar cost — are spread.
///
/// # Errors
/// [`ShardError::Invalid`] without a `map` analysis; [`ShardError::OutOfRange`] with `N` = 0 or
/// more than the cases.
pub fn plan(s: &Scenario, n: usize) -> Result<Vec<ShardPlan>, ShardError> {
    let maps: Vec<(usize, Vec<usize>)> = s
        .analyses
        .iter()
        .enumerate()
        .filter_map(|(i, a)| match &a.spec {
            AnalysisSpec::Map(m) => Some((i, m.selected())),
            _ => None,
        })
        .collect();
    if maps.is_empty() {
        return Err(ShardError::Invalid(
            "the scenario has no map analysis: only the cases of maps are sharded".into(),
        ));
    }
    let units: Vec<(usize, usize)> = maps
        .iter()
        .flat_map(|(i, cs)| cs.iter().map(move |&c| (*i, c)))
        .collect();
    if n == 0 || n > units.len() {
        return Err(ShardError::OutOfRange {
            parameter: "n_shards",
            value: n,
            allowed: format!(
                "1 <= n_shards <= {} (the cases of the scenario's maps)",
                units.len()
            ),
        });
    }
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let mut sc = s.clone();
        let mut cases = Vec::new();
        sc.analyses = Vec::new();
        for (i, _) in &maps {
            let mine: Vec<usize> = units
                .iter()
                .enumerate()
                .filter(|(u, (a, _))| u % n == k && a == i)
                .map(|(_, (_, c))| *c)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let mut a = s.analyses[*i].clone();
            if let AnalysisSpec::Map(m) = &mut a.spec {
                m.cases = Some(mine.clone());
            }
            cases.push((a.name.clone(), mine));
            sc.analyses.push(a);
        }
        out.push(ShardPlan {
            index: k,
            scenario: sc,
            cases,
        });
    }
    Ok(out)
}

/// A string as one bash word (single-quoted).
fn bash_word(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The Slurm batch script of `n` shards (`#SBATCH --array=0-(n-1)`), `cpus` cores per task,
/// `freeplay` the program as recorded (an absolute path, or a name looked up on PATH).
pub fn sbatch_script(n: usize, cpus: usize, freeplay: &str, job_name: &str) -> String {
    let last = n.saturating_sub(1);
    format!(
        r#"#!/bin/bash
#SBATCH --job-name={job_name}
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task={cpus}
#SBATCH --output=shard-%a.log
#
# Written by `freeplay shard`: one array task per shard. Task K runs
#     freeplay run shard-K.json --out shard-K
# in the directory it starts in, so submit it from this directory (sbatch starts a job in the
# directory it was submitted from):  cd DIR && sbatch submit.sbatch
# Partition, time limit, account: add --partition=NAME --time=HH:MM:SS … to the sbatch command
# line (or as #SBATCH lines here). --cpus-per-task is the number of threads each task uses.
# Without Slurm, `SLURM_ARRAY_TASK_ID=K bash submit.sbatch` runs task K. Re-running a task
# resumes it: its finished cases are kept in .shard-K.cases/ until its output is written.
set -euo pipefail
n_shards={n}
task="${{SLURM_ARRAY_TASK_ID:-}}"
case "$task" in
    '') echo "submit.sbatch: SLURM_ARRAY_TASK_ID is not set: set it to the shard index, 0 to {last}" >&2; exit 2 ;;
    *[!0-9]*) echo "submit.sbatch: SLURM_ARRAY_TASK_ID=$task is not a shard index (0 to {last})" >&2; exit 2 ;;
esac
# The shard files are named after the plain decimal index (shard-1.json): leading zeros
# (SLURM_ARRAY_TASK_ID=01) are dropped, so that the index checked is the file run.
given="$task"
task="${{task#"${{task%%[!0]*}}"}}"
task="${{task:-0}}"
if [ "${{#task}}" -gt 18 ] || [ "$task" -ge "$n_shards" ]; then
    echo "submit.sbatch: SLURM_ARRAY_TASK_ID=$given is out of range: allowed 0 to {last}" >&2
    exit 2
fi
# rayon (the parallel cases) uses the cores Slurm granted this task.
if [ -n "${{SLURM_CPUS_PER_TASK:-}}" ]; then
    export RAYON_NUM_THREADS="$SLURM_CPUS_PER_TASK"
fi
# The freeplay program as `freeplay shard` recorded it (an absolute path, or a name found on
# PATH, e.g. after `module load`); FREEPLAY=… overrides it.
recorded={exe}
freeplay="${{FREEPLAY:-$recorded}}"
exec "$freeplay" run "shard-$task.json" --out "shard-$task"
"#,
        exe = bash_word(freeplay),
    )
}

/// Writes `bytes` to `path` atomically ([`studies::atomic::write_atomic`]).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ShardError> {
    studies::atomic::write_atomic(path, bytes).map_err(io("writing", path))
}

fn pretty(v: &impl serde::Serialize) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_default();
    s.push('\n');
    s.into_bytes()
}

/// What [`write()`] did.
#[derive(Debug, Clone)]
pub struct Written {
    /// Shards whose files were written (all, or the missing ones).
    pub shards: Vec<usize>,
    /// Total shards.
    pub n_shards: usize,
    /// Cases of every map.
    pub n_cases: usize,
}

/// How to shard.
#[derive(Debug, Clone)]
pub struct ShardRequest<'a> {
    /// The scenario (validated).
    pub scenario: &'a Scenario,
    /// Number of shards.
    pub n_shards: usize,
    /// Cores per Slurm task.
    pub cpus_per_task: usize,
    /// The freeplay program as the tasks find it (absolute path, or a name on PATH).
    pub freeplay: String,
    /// Only re-create the shards without a complete result in an existing `DIR`.
    pub only_missing: bool,
}

/// Writes the shard files, the manifest and `submit.sbatch` into `dir` (new or empty); with
/// `only_missing`, into the existing shard directory of the same scenario and shard count,
/// only the shard files of the shards [`status`] finds incomplete.
///
/// # Errors
/// [`ShardError::Invalid`] or [`ShardError::OutOfRange`] for a request that does not fit (see
/// [`plan`]; `cpus_per_task` outside 1–4096), or a `dir` of another scenario with
/// `only_missing`; [`ShardError::NotEmpty`] for a non-empty `dir` without it; [`ShardError::Io`].
pub fn write(dir: &Path, req: &ShardRequest) -> Result<Written, ShardError> {
    let plans = plan(req.scenario, req.n_shards)?;
    if req.cpus_per_task == 0 || req.cpus_per_task > 4096 {
        return Err(ShardError::OutOfRange {
            parameter: "cpus_per_task",
            value: req.cpus_per_task,
            allowed: "1 to 4096".into(),
        });
    }
    let hash = scenario_hash(req.scenario);
    let n_cases: usize = plans
        .iter()
        .flat_map(|p| p.cases.iter().map(|c| c.1.len()))
        .sum();
    let todo: Vec<usize> = if req.only_missing {
        let (m, states) = status(dir)?;
        if m["scenario_hash"] != json!(hash) || m["n_shards"] != json!(req.n_shards) {
            return Err(ShardError::Invalid(format!(
                "{} holds shards of another scenario or shard count (hash {}, {} shards; this is {hash}, {} shards): choose a new directory",
                dir.display(),
                m["scenario_hash"],
                m["n_shards"],
                req.n_shards
            )));
        }
        states
            .iter()
            .filter(|s| !s.problems.is_empty())
            .map(|s| s.index)
            .collect()
    } else {
        if let Ok(mut rd) = std::fs::read_dir(dir) {
            if rd.next().is_some() {
                return Err(ShardError::NotEmpty {
                    dir: dir.to_path_buf(),
                });
            }
        }
        (0..req.n_shards).collect()
    };
    std::fs::create_dir_all(dir).map_err(io("creating", dir))?;
    let shards: Vec<Value> = plans
        .iter()
        .map(|p| {
            json!({
                "shard": p.index,
                "file": format!("shard-{}.json", p.index),
                "output": format!("shard-{}", p.index),
                "hash": scenario_hash(&p.scenario),
                "cases": p.cases.iter().map(|(n, c)| json!({"analysis": n, "cases": c})).collect::<Vec<_>>(),
            })
        })
        .collect();
    for p in plans.iter().filter(|p| todo.contains(&p.index)) {
        write_atomic(
            &dir.join(format!("shard-{}.json", p.index)),
            &pretty(&p.scenario),
        )?;
    }
    if !req.only_missing {
        let manifest = json!({
            "format": FORMAT,
            "program": format!("freeplay {}", env!("CARGO_PKG_VERSION")),
            "scenario_hash": hash,
            "n_shards": req.n_shards,
            "n_cases": n_cases,
            "cpus_per_task": req.cpus_per_task,
            "freeplay": req.freeplay,
            "scenario": req.scenario,
            "shards": shards,
        });
        write_atomic(&dir.join(MANIFEST), &pretty(&manifest))?;
        let job = req
            .scenario
            .name
            .as_deref()
            .map(|n| {
                n.chars()
                    .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
                    .take(32)
                    .collect::<String>()
            })
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| "freeplay-map".into());
        write_atomic(
            &dir.join(SBATCH),
            sbatch_script(req.n_shards, req.cpus_per_task, &req.freeplay, &job).as_bytes(),
        )?;
    }
    Ok(Written {
        shards: todo,
        n_shards: req.n_shards,
        n_cases,
    })
}

/// One shard's state in a shard directory.
#[derive(Debug, Clone)]
pub struct ShardState {
    /// K.
    pub index: usize,
    /// What is wrong with it (empty: complete).
    pub problems: Vec<String>,
    /// Its records: `(map name, case index, record)`.
    pub records: Vec<(String, usize, CaseRecord)>,
}

fn read_manifest(dir: &Path) -> Result<Value, ShardError> {
    let p = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&p).map_err(|e| {
        ShardError::Invalid(format!(
            "{}: no readable {MANIFEST} ({e}): not a directory written by `freeplay shard`",
            dir.display()
        ))
    })?;
    let m: Value = serde_json::from_str(&text)
        .map_err(|e| ShardError::Invalid(format!("{}: {e}", p.display())))?;
    if m["format"] != json!(FORMAT) {
        return Err(ShardError::Invalid(format!(
            "{}: manifest format {} is not {FORMAT}",
            p.display(),
            m["format"]
        )));
    }
    Ok(m)
}

/// A scenario from its JSON value (as a manifest or a results file holds it), validated:
/// the scenario, or its problems.
fn scenario_of(v: &Value) -> Result<Scenario, Vec<Problem>> {
    // A JSON value always has a text (its keys are strings): this cannot fail.
    let text = serde_json::to_string(v).map_err(|e| vec![Problem::from_error("$", e)])?;
    crate::load(&text)
}

/// The problems of a scenario as one line.
fn problems_text(p: &[Problem]) -> String {
    p.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

/// One shard's output, checked against the manifest's entry `m`.
fn shard_state(dir: &Path, m: &Value) -> ShardState {
    let index = m["shard"].as_u64().unwrap_or(0) as usize;
    let name = format!("shard-{index}");
    let out = dir.join(m["output"].as_str().unwrap_or(&name));
    let mut st = ShardState {
        index,
        problems: Vec::new(),
        records: Vec::new(),
    };
    let rpath = out.join("results.json");
    let text = match std::fs::read_to_string(&rpath) {
        Ok(t) => t,
        Err(_) => {
            st.problems.push(format!(
                "{name}: no {name}/results.json (the task has not run, is still running, was killed or failed; see {name}.log)"
            ));
            return st;
        }
    };
    let r: Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            st.problems
                .push(format!("{name}: {name}/results.json is unreadable: {e}"));
            return st;
        }
    };
    match scenario_of(&r["scenario"]) {
        Ok(s) => {
            let h = scenario_hash(&s);
            if json!(h) != m["hash"] {
                st.problems.push(format!(
                    "{name}: {name}/results.json was computed from another scenario (hash {h}; the manifest's {name}.json has {}): re-create and re-run it",
                    m["hash"]
                ));
                return st;
            }
        }
        Err(e) => {
            st.problems.push(format!(
                "{name}: the scenario in {name}/results.json is not valid: {}",
                problems_text(&e)
            ));
            return st;
        }
    }
    let expected: Vec<(String, Vec<u64>)> = m["cases"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|c| {
            (
                c["analysis"].as_str().unwrap_or_default().to_string(),
                c["cases"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(Value::as_u64)
                    .collect(),
            )
        })
        .collect();
    for (map_name, want) in &expected {
        let Some(a) = r["analyses"]
            .as_array()
            .into_iter()
            .flatten()
            .find(|a| a["name"] == json!(map_name))
        else {
            st.problems.push(format!(
                "{name}: {name}/results.json has no analysis {map_name}"
            ));
            continue;
        };
        if a["status"] != "ok" {
            st.problems.push(format!(
                "{name}: analysis {map_name} failed: {}",
                a["error"].as_str().unwrap_or("no error given")
            ));
            continue;
        }
        let mut got = Vec::new();
        for e in a["result"]["cases"].as_array().into_iter().flatten() {
            let Some(ci) = e["case"].as_u64() else {
                st.problems
                    .push(format!("{name}: a case of {map_name} has no index"));
                continue;
            };
            if !want.contains(&ci) {
                st.problems.push(format!(
                    "{name}: case {ci} of {map_name} does not belong to this shard"
                ));
                continue;
            }
            if got.contains(&ci) {
                st.problems
                    .push(format!("{name}: case {ci} of {map_name} appears twice"));
                continue;
            }
            got.push(ci);
            let mut files = Vec::new();
            for f in e["files"].as_array().into_iter().flatten() {
                let f = f.as_str().unwrap_or_default();
                match std::fs::read(out.join(f)) {
                    Ok(b) => files.push((f.to_string(), b)),
                    Err(_) => st.problems.push(format!(
                        "{name}: file {name}/{f} of case {ci} of {map_name} is missing"
                    )),
                }
            }
            st.records.push((
                map_name.clone(),
                ci as usize,
                CaseRecord {
                    entry: e.clone(),
                    files,
                },
            ));
        }
        let missing: Vec<String> = want
            .iter()
            .filter(|c| !got.contains(c))
            .map(ToString::to_string)
            .collect();
        if !missing.is_empty() {
            st.problems.push(format!(
                "{name}: cases {} of {map_name} are missing from its results",
                missing.join(", ")
            ));
        }
    }
    st
}

/// The manifest and the state of every shard of a shard directory.
///
/// # Errors
/// [`ShardError::Invalid`] when `dir` has no valid manifest.
pub fn status(dir: &Path) -> Result<(Value, Vec<ShardState>), ShardError> {
    let m = read_manifest(dir)?;
    let states = m["shards"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|s| shard_state(dir, s))
        .collect();
    Ok((m, states))
}

/// The scenario of a shard directory and every case record of its shards, checked: every
/// shard present and computed from its shard file, every case exactly once.
///
/// # Errors
/// [`ShardError::Incomplete`] naming every missing, failed or mixed-up shard and case;
/// [`ShardError::Invalid`] without a valid manifest or when its scenario does not match its
/// hash.
pub fn collect(dir: &Path) -> Result<(Scenario, CaseRecords), ShardError> {
    let (m, states) = status(dir)?;
    let scenario = scenario_of(&m["scenario"]).map_err(|e| {
        ShardError::Invalid(format!("the scenario of {MANIFEST}: {}", problems_text(&e)))
    })?;
    if json!(scenario_hash(&scenario)) != m["scenario_hash"] {
        return Err(ShardError::Invalid(format!(
            "the scenario of {MANIFEST} does not match its scenario_hash {}: the manifest was edited",
            m["scenario_hash"]
        )));
    }
    let mut problems: Vec<String> = Vec::new();
    let mut records = CaseRecords::new();
    let mut from: std::collections::HashMap<(String, usize), usize> = Default::default();
    for st in states {
        problems.extend(st.problems);
        for (name, ci, r) in st.records {
            if let Some(k) = from.get(&(name.clone(), ci)) {
                problems.push(format!(
                    "case {ci} of {name} is in shard-{k} and shard-{}: each case must come from one shard",
                    st.index
                ));
                continue;
            }
            from.insert((name.clone(), ci), st.index);
            records.insert(&name, ci, r);
        }
    }
    for a in &scenario.analyses {
        if let AnalysisSpec::Map(mp) = &a.spec {
            let missing: Vec<usize> = mp
                .selected()
                .into_iter()
                .filter(|&c| !records.contains(&a.name, c))
                .collect();
            if !missing.is_empty() && problems.is_empty() {
                problems.push(format!(
                    "cases {:?} of {} are in no shard's results",
                    missing, a.name
                ));
            }
        }
    }
    if problems.is_empty() {
        Ok((scenario, records))
    } else {
        Err(ShardError::Incomplete(problems))
    }
}
