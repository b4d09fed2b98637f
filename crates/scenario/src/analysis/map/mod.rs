//! The `map` analysis: an outer grid of independent cases (freeplay size, asymmetry,
//! friction torque, freeplay ratio, hinge stiffness, structural damping, air density, an
//! inner simulate's airspeed) and, in
//! each case, an inner analysis — an airspeed bifurcation sweep (§3.3, §5.3.2), a `simulate`,
//! or a describing-function/HB3 branch (§4.1.2, §4.2.1) — run by the same code as that kind
//! on its own: every case is a scenario of its own ([`case_scenario`]), built and run by
//! [`crate::run::run`].
//!
//! Cases run in parallel (rayon) and are collected in index order, so nothing depends on the
//! thread count. Each finished case is a *record* (its JSON entry and its files); with a case
//! store ([`crate::analysis::context::RunOptions::case_store`]) every record is written atomically as it
//! finishes and a valid one (same case scenario, same program) is read back instead of being
//! recomputed: an interrupted run resumes. Merging shards ([`crate::shard`]) supplies the
//! records instead. The envelope table and its figures are computed from the records alone,
//! so a merged map is the single run's, bit for bit.
//!
//! The module's parts: the scenario file's part and its validation ([`spec`]), the case
//! scenarios ([`cases`]), the records of finished cases and where they come from
//! ([`records`]), the result and each case's envelope ([`result`]), and the envelope figures
//! (`figures`); here the kind itself and its run.

use std::fmt::Write as _;

use serde_json::Value;

use super::context::{c, Ctx, Produced, Res};
use super::point::fin;
use super::{Earlier, Kind};
use crate::analysis::{Analysis, AnalysisSpec};
use crate::checker::Checker;
use crate::cost::Estimate;
use crate::problem::Problem;
use crate::spec::Nonlinearity;

pub mod cases;
mod figures;
pub mod records;
pub mod result;
pub mod spec;

pub use cases::{axis_unit, case_name, case_scenario, parameter_name};
pub use records::{hash_text, CaseRecord, CaseRecords, RECORD_FORMAT};
pub use result::{EnvelopeRow, MapAxisResult, MapResult, MaxAmplitude};
pub use spec::{
    CaseDetail, MapAxis, MapFields, MapParameter, MapSpec, MAP_INNER_KINDS, MAX_MAP_AXES,
    MAX_MAP_CASES,
};

use cases::axis_label;
use figures::figures;
use records::records;
use result::{envelope, Envelope};
use spec::{map_spec, validate_map};

/// The `map` kind.
pub(crate) struct Map;

impl Kind for Map {
    type Spec = MapSpec;
    type Output = MapResult;

    fn parse(prefix: &str, rest: Value) -> Result<MapSpec, Problem> {
        map_spec(prefix, rest)
    }

    fn validate(c: &mut Checker, pre: &str, m: &MapSpec, nl: &[Nonlinearity], n: usize) {
        validate_map(c, pre, m, nl, n)
    }

    /// The inner analysis' estimate, once per selected case.
    fn estimate(name: &str, m: &MapSpec, n: usize, n_modes: usize) -> Estimate {
        let inner = m.inner.estimate(name, n, n_modes);
        let cases = m.selected().len() as u64;
        let runs = cases.saturating_mul(inner.runs);
        Estimate {
            runs,
            count: inner.count * cases as f64,
            work: inner.work * cases as f64,
            seconds: inner.seconds * cases as f64,
            what: format!("{cases} cases × ({})", inner.what),
            over_threshold: inner.seconds * cases as f64 > crate::cost::WARN_SECONDS,
            ..inner
        }
    }

    fn run(ctx: &Ctx, a: &Analysis, m: &MapSpec, _: &Earlier) -> Res<Produced<MapResult>> {
        map(ctx, a, m)
    }
}

/// What a map's envelope speed is, by its inner kind: a time run's LCO converged within its
/// `t_max_s` is not an onset (issue 28).
pub(super) fn speed_quantity(m: &MapSpec) -> &'static str {
    match m.inner.kind() {
        "bifurcation" | "simulate" => "first LCO converged within t_max_s",
        "lco-continuation" => "lowest Floquet-stable LCO",
        _ => "lowest observable describing-function LCO",
    }
}

/// The `map` analysis (records, envelope table, figures).
fn map(ctx: &Ctx, a: &Analysis, m: &MapSpec) -> Res<Produced<MapResult>> {
    let records = records(ctx, a, m)?;
    let envs: Vec<Envelope> = records.iter().map(|r| envelope(ctx, a, m, r)).collect();
    let grids: Vec<Vec<f64>> = m.axes.iter().map(MapAxis::grid).collect();
    let mut warnings = Vec::new();
    let n_failed = records.iter().filter(|r| r.entry["status"] != "ok").count();
    if n_failed > 0 {
        let first: Vec<String> = records
            .iter()
            .filter(|r| r.entry["status"] != "ok")
            .take(5)
            .map(|r| r.entry["case"].to_string())
            .collect();
        warnings.push(format!(
            "{n_failed} of {} cases failed (cases {}{}): see their error",
            records.len(),
            first.join(", "),
            if n_failed > 5 { ", …" } else { "" }
        ));
    }
    if crate::steady::any(ctx.scenario) && envs.iter().any(|e| e.per_freeplay.is_some()) {
        warnings.push("amplitude_per_freeplay (U1/delta) is not scale-free here: with a preload, band offset or steady angle of attack the system is not homogeneous in the gap (the load does not scale with delta), so U1/delta depends on delta and the amplitude map shows U1 (docs/theory/preload.md)".to_string());
    }
    let time_run = matches!(m.inner.kind(), "bifurcation" | "simulate");
    let speed_quantity = speed_quantity(m);
    if time_run {
        let cases: Vec<&Envelope> = envs.iter().filter(|e| e.unconverged_below > 0).collect();
        if !cases.is_empty() {
            let n: usize = cases.iter().map(|e| e.unconverged_below).sum();
            warnings.push(format!(
                "the envelope's speed is the {speed_quantity}, not an LCO onset: {n} bounded point(s) in {} of {} cases did not converge to an LCO within t_max_s (quasi-periodic-or-chaotic) below it (or in a case with no converged LCO), so LCOs may exist at lower speeds; an inner lco-continuation gives the onset of the stable LCO branch",
                cases.len(),
                envs.len()
            ));
        }
    }
    // The amplitude's unit: the DOF of the first LCO found (the inner analysis' first
    // observed DOF, or the describing function's freeplay DOF).
    let amp_dof = envs.iter().find_map(|e| e.dof).unwrap_or(1);
    let au = ctx.unit(amp_dof);
    // Envelope table.
    let axis_cols: Vec<String> = m
        .axes
        .iter()
        .enumerate()
        .map(|(k, ax)| {
            let target = ax
                .nonlinearity
                .or(ax.dof)
                .map_or(String::new(), |t| format!("_{t}"));
            format!(
                "axis{k}_{}{target}",
                parameter_name(ax.parameter).replace('-', "_")
            )
        })
        .collect();
    let continuation = m.inner.kind() == "lco-continuation";
    let report_at: Vec<f64> = match m.inner.as_ref() {
        AnalysisSpec::LcoContinuation(k) => k.report_at.clone(),
        _ => Vec::new(),
    };
    let speed_col = if time_run {
        "first_converged_lco_speed_m_s"
    } else if continuation {
        "onset_speed_m_s,onset_kind"
    } else {
        "onset_speed_m_s"
    };
    let speed_cols: String = report_at
        .iter()
        .map(|v| {
            let v = c(*v);
            format!(",amplitude_per_gap_at_{v},trigger_at_{v},trigger_per_gap_at_{v}")
        })
        .collect();
    let mut csv = format!(
        "case,{},status,n_lco,{speed_col},max_amplitude_{au},amplitude_speed_m_s,f1_hz,amplitude_per_freeplay{speed_cols}\n",
        axis_cols.join(",")
    );
    let mut table = Vec::new();
    for (r, e) in records.iter().zip(&envs) {
        let index = r.entry["case"].as_u64().unwrap_or(0);
        let values = m.case_values(index as usize);
        let status = r.entry["status"].as_str().unwrap_or("failed");
        let kind_col = if continuation {
            format!(",{}", e.onset_kind.as_deref().unwrap_or(""))
        } else {
            String::new()
        };
        let at_cols: String = report_at
            .iter()
            .map(|&v| {
                let x = e.speeds.iter().find(|x| x["speed_m_s"].as_f64() == Some(v));
                let num = |k: &str| x.and_then(|x| x[k].as_f64()).map_or(String::new(), c);
                format!(
                    ",{},{},{}",
                    num("amplitude_per_gap"),
                    x.and_then(|x| x["trigger"].as_str()).unwrap_or(""),
                    num("trigger_per_gap")
                )
            })
            .collect();
        let _ = writeln!(
            csv,
            "{index},{},{status},{},{}{kind_col},{},{},{},{}{at_cols}",
            values.iter().map(|&v| c(v)).collect::<Vec<_>>().join(","),
            e.n_lco,
            e.onset.map_or(String::new(), c),
            e.amplitude.map_or(String::new(), c),
            e.at_speed.map_or(String::new(), c),
            e.f1.map_or(String::new(), c),
            e.per_freeplay.map_or(String::new(), c),
        );
        table.push(EnvelopeRow {
            case: index,
            values: values.iter().map(|&v| fin(v)).collect(),
            status: status.to_string(),
            n_lco: e.n_lco,
            onset_speed_m_s: e.onset.filter(|_| !time_run).and_then(fin),
            onset_kind: e.onset_kind.clone(),
            first_converged_lco_speed_m_s: e.onset.filter(|_| time_run).and_then(fin),
            max_amplitude: MaxAmplitude::new(ctx.rot(amp_dof), e.amplitude.and_then(fin)),
            amplitude_speed_m_s: e.at_speed.and_then(fin),
            f1_hz: e.f1.and_then(fin),
            amplitude_per_freeplay: e.per_freeplay.and_then(fin),
            speeds: e.speeds.clone(),
        });
    }
    let mut files = vec![(format!("{}.envelope.csv", a.name), csv.into_bytes())];
    figures(ctx, a, m, &records, &envs, au, &mut warnings, &mut files);
    let mut case_entries = Vec::with_capacity(records.len());
    for r in records {
        case_entries.push(r.entry);
        files.extend(r.files);
    }
    let axes: Vec<MapAxisResult> = m
        .axes
        .iter()
        .zip(&grids)
        .map(|(ax, g)| MapAxisResult {
            parameter: parameter_name(ax.parameter),
            label: axis_label(ctx, ax),
            unit: axis_unit(ctx.scenario, ax),
            values: g.iter().map(|&v| fin(v)).collect(),
        })
        .collect();
    Ok(Produced {
        result: MapResult {
            inner_kind: m.inner.kind(),
            axes,
            n_cases: m.n_cases(),
            n_run: case_entries.len(),
            n_failed,
            speed_limit_m_s: m.speed_limit_m_s.and_then(fin),
            amplitude_dof: amp_dof,
            speed_quantity,
            envelope: table,
            cases: case_entries,
        },
        warnings,
        files,
    })
}
