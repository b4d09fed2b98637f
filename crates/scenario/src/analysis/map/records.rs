//! The records of a `map`'s cases: each finished case's entry (its index, its axis values and
//! the inner analysis' entry, as JSON) and its files; computed by running the case scenario,
//! read back from the case store (a resumed run), or supplied by a merge of shards.

use std::path::Path;

use rayon::prelude::*;
use serde_json::{json, Value};

use super::cases::{axis_label, axis_unit, case_name, case_scenario};
use super::spec::{CaseDetail, MapSpec};
use crate::analysis::context::{j, Ctx, Res};
use crate::analysis::error::AnalysisError;
use crate::analysis::{Analysis, Scenario};
use crate::problem::Problem;
use crate::progress::NoProgress;

/// Version of the per-case record format (the case store and shard results).
pub const RECORD_FORMAT: u32 = 1;

/// One finished case: its entry in the map's `cases` list and its own files.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRecord {
    /// The entry: `case`, `values` and the inner analysis' result fields.
    pub entry: Value,
    /// The case's files (relative path → contents); empty unless `case_files`.
    pub files: Vec<(String, Vec<u8>)>,
}

/// FNV-1a, 64 bits, as 16 hex digits: the identity of a case or scenario text (a guard
/// against mixing results of different inputs, not a cryptographic hash).
pub fn hash_text(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The program identity that results depend on.
fn program() -> String {
    format!("freeplay {}", env!("CARGO_PKG_VERSION"))
}

/// The identity of a case's result: the program, the case scenario as run and whether its
/// files are kept. A stored record with another hash is stale and recomputed.
fn case_hash(case: &Scenario, case_files: bool, detail: CaseDetail) -> String {
    let text = serde_json::to_string(case).unwrap_or_default();
    // The default detail adds nothing, so that records stored before it existed stay valid.
    let detail = match detail {
        CaseDetail::Full => String::new(),
        d => format!("{d:?}\n"),
    };
    hash_text(&format!("{}\n{case_files}\n{detail}{text}", program()))
}

/// An inner `lco-continuation`'s entry without its orbits ([`CaseDetail::Envelope`]).
fn without_orbits(mut entry: Value) -> Value {
    let r = &mut entry["result"];
    if let Some(branches) = r.get_mut("branches").and_then(Value::as_array_mut) {
        for b in branches {
            if let Some(p) = b.get_mut("points") {
                *p = json!([]);
            }
        }
    }
    if let Some(rep) = r.get_mut("reported") {
        *rep = json!([]);
    }
    entry
}

/// Runs case `index` from scratch: its scenario built and run as a scenario of its own
/// (`parallel_cases`: one of several cases run in parallel, `Ctx::map_case`).
fn compute(
    base: &Scenario,
    validate: Option<fn(&Scenario) -> Vec<Problem>>,
    a: &Analysis,
    m: &MapSpec,
    index: usize,
    parallel_cases: bool,
) -> CaseRecord {
    let values = m.case_values(index);
    let name = case_name(&a.name, index, m.n_cases());
    let failed = |e: String| -> Value {
        json!({"name": name, "kind": m.inner.kind(), "status": "failed", "error": e,
               "warnings": [], "files": []})
    };
    let (result, files) = match case_scenario(base, &name, m, &values) {
        Err(e) => (failed(e.to_string()), Vec::new()),
        Ok(cs) => match crate::build::build(&cs) {
            Err(p) => (failed(format!("this case's model: {p}")), Vec::new()),
            Ok(b) => {
                let unstable = crate::analysis::step_problems(&cs, &b);
                if unstable.is_empty() {
                    // As `crate::run::run` runs a scenario: validated again, then its analyses.
                    let case_ctx = Ctx {
                        validate,
                        map_case: parallel_cases,
                        ..Ctx::plain(&b, &cs, &NoProgress)
                    };
                    let (mut analyses, files) = crate::analysis::run_all(&case_ctx);
                    let r = analyses
                        .pop()
                        .and_then(|r| serde_json::to_value(r).ok())
                        .unwrap_or(Value::Null);
                    (r, files)
                } else {
                    let list: Vec<String> = unstable.iter().map(ToString::to_string).collect();
                    (failed(list.join("; ")), Vec::new())
                }
            }
        },
    };
    let result = match m.case_detail {
        CaseDetail::Envelope if result["status"] == "ok" => without_orbits(result),
        _ => result,
    };
    let mut entry = serde_json::Map::new();
    entry.insert("case".into(), json!(index));
    entry.insert(
        "values".into(),
        Value::Array(values.iter().map(|&v| j(v)).collect()),
    );
    if let Value::Object(r) = result {
        entry.extend(r);
    }
    let (entry, files) = if m.case_files {
        (Value::Object(entry), files)
    } else {
        entry.insert("files".into(), json!([]));
        (Value::Object(entry), Vec::new())
    };
    // Through text, as a stored or merged record is: every record is the same JSON value
    // whichever way it arrived (float_roundtrip makes the text exact).
    let text = serde_json::to_string(&entry).unwrap_or_default();
    CaseRecord {
        entry: serde_json::from_str(&text).unwrap_or(Value::Null),
        files,
    }
}

/// The stored record of a case, written atomically ([`studies::atomic::write_atomic`]).
fn store_record(dir: &Path, index: usize, hash: &str, r: &CaseRecord) -> std::io::Result<()> {
    // In order: the case's files are listed in the order its analysis wrote them.
    let mut files = Vec::with_capacity(r.files.len());
    for (n, b) in &r.files {
        let Ok(t) = String::from_utf8(b.clone()) else {
            // Only text files are stored; such a case is recomputed on resume.
            return Ok(());
        };
        files.push(json!([n, t]));
    }
    let v = json!({"format": RECORD_FORMAT, "hash": hash, "entry": r.entry, "files": files});
    let path = dir.join(format!("case-{index}.json"));
    studies::atomic::write_atomic(
        &path,
        serde_json::to_string(&v).unwrap_or_default().as_bytes(),
    )
}

/// A stored record of case `index` with `hash`, if there is a valid one.
fn load_record(dir: &Path, index: usize, hash: &str) -> Option<CaseRecord> {
    let text = std::fs::read_to_string(dir.join(format!("case-{index}.json"))).ok()?;
    let v: Value = serde_json::from_str(&text).ok()?;
    if v["format"] != json!(RECORD_FORMAT) || v["hash"] != json!(hash) {
        return None;
    }
    if v["entry"]["case"] != json!(index) {
        return None;
    }
    let files = v["files"]
        .as_array()?
        .iter()
        .map(|f| {
            Some((
                f.get(0)?.as_str()?.to_string(),
                f.get(1)?.as_str()?.as_bytes().to_vec(),
            ))
        })
        .collect::<Option<Vec<_>>>()?;
    Some(CaseRecord {
        entry: v["entry"].clone(),
        files,
    })
}

/// A one-line description of a case's axis values, for progress lines.
fn values_label(ctx: &Ctx, m: &MapSpec, values: &[f64]) -> String {
    m.axes
        .iter()
        .zip(values)
        .map(|(a, v)| {
            format!(
                "{} {} {}",
                axis_label(ctx, a),
                studies::report::format_sig(*v, 6),
                axis_unit(ctx.scenario, a)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The records of every selected case: supplied (merge), stored (resume) or computed, in
/// index order.
pub(super) fn records(ctx: &Ctx, a: &Analysis, m: &MapSpec) -> Res<Vec<CaseRecord>> {
    let selected = m.selected();
    let n = m.n_cases();
    let total = selected.len();
    // The count and its line are one step under a lock, so that the lines come out in the
    // order of their counts (1/N, 2/N, …) however the parallel cases finish.
    let done = std::sync::Mutex::new(0_usize);
    let store = ctx.options.case_store.map(|d| d.join(&a.name));
    ctx.progress.start(&a.name, total as u64);
    let one = |&index: &usize| -> Res<CaseRecord> {
        let t0 = std::time::Instant::now();
        let (record, how) = if let Some(sup) = ctx.options.supplied {
            let r = sup
                .get(&a.name, index)
                .cloned()
                .ok_or_else(|| format!("case {index} of {} was not supplied", a.name))?;
            (r, "merged")
        } else {
            let values = m.case_values(index);
            let cs = case_scenario(ctx.scenario, &case_name(&a.name, index, n), m, &values);
            let hash = cs
                .as_ref()
                .map(|c| case_hash(c, m.case_files, m.case_detail))
                .ok();
            let stored = match (&store, &hash) {
                (Some(d), Some(h)) => load_record(d, index, h),
                _ => None,
            };
            match stored {
                Some(r) => (r, "reused"),
                None => {
                    // More than one case: they run in parallel and fill the cores.
                    let r = compute(ctx.scenario, ctx.validate, a, m, index, total > 1);
                    if let (Some(d), Some(h)) = (&store, &hash) {
                        store_record(d, index, h, &r)
                            .map_err(|source| AnalysisError::Store { index, source })?;
                    }
                    (r, "done")
                }
            }
        };
        let status = record.entry["status"].as_str().unwrap_or("?");
        let line = |k: usize| {
            format!(
                "{}: case {index} ({k}/{total}) {how} in {:.2} s, {status}: {}",
                a.name,
                t0.elapsed().as_secs_f64(),
                values_label(ctx, m, &m.case_values(index))
            )
        };
        let mut k = done
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *k += 1;
        ctx.progress.inc(1);
        ctx.progress.note(&line(*k));
        Ok(record)
    };
    if ctx.options.supplied.is_some() {
        // A merge only looks the cases up: in index order, one line each.
        selected.iter().map(one).collect()
    } else {
        selected.par_iter().map(one).collect()
    }
}

/// Supplied case records (a merge), by map name and case index.
#[derive(Debug, Clone, Default)]
pub struct CaseRecords {
    map: std::collections::HashMap<(String, usize), CaseRecord>,
}

impl CaseRecords {
    /// No records.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the record of case `index` of map `name`; false if it was there already.
    pub fn insert(&mut self, name: &str, index: usize, r: CaseRecord) -> bool {
        self.map.insert((name.to_string(), index), r).is_none()
    }

    /// The record of case `index` of map `name`.
    pub fn get(&self, name: &str, index: usize) -> Option<&CaseRecord> {
        self.map.get(&(name.to_string(), index))
    }

    /// Whether there is one.
    pub fn contains(&self, name: &str, index: usize) -> bool {
        self.map.contains_key(&(name.to_string(), index))
    }
}
