//! The `bifurcation` analysis: continuation sweeps in airspeed, freeplay size, asymmetry,
//! friction torque or freeplay ratio (§3.3), optionally from modal initial conditions
//! (§5.3.2).

use std::fmt::Write as _;

use serde_json::{json, Value};

use super::{
    c, class_name, err, j, point_json, point_notes, run_settings, svg_file, Ctx, Produced, Res,
};
use crate::spec::{Analysis, BifurcationSpec, Nonlinearity, ParameterSpec, SweepDirection};

use figures::{Mark, Plot, Series};
use studies::sweep::{independent_runs, sweep, sweep_both, Parameter, Point};

/// Scenario unit → library unit of a swept value.
pub(super) type Conversion = Box<dyn Fn(f64) -> f64 + Sync>;

/// The library parameter and the value mapping (scenario unit → library unit).
pub(super) fn parameter(
    ctx: &Ctx,
    b: &BifurcationSpec,
) -> Res<(Parameter, Conversion, &'static str)> {
    let idx = |i: Option<usize>| -> Res<(usize, usize)> {
        let i = i.ok_or("missing nonlinearity index")?;
        let (_, k) = *ctx.built.index.get(i).ok_or("bad nonlinearity index")?;
        let dof = match &ctx.scenario.nonlinearities[i] {
            Nonlinearity::Freeplay(f) => f.dof,
            Nonlinearity::Friction(f) => f.dof,
        };
        Ok((k, dof))
    };
    Ok(match b.parameter {
        ParameterSpec::Airspeed => (Parameter::Airspeed, Box::new(|v| v), "m/s"),
        ParameterSpec::FreeplaySize => {
            let (k, dof) = idx(b.nonlinearity)?;
            (
                Parameter::FreeplaySize { index: k },
                {
                    let r = ctx.rot(dof);
                    Box::new(move |v| super::to_internal(r, v))
                },
                ctx.unit(dof),
            )
        }
        ParameterSpec::AsymmetryRatio => {
            let (k, dof) = idx(b.nonlinearity)?;
            let total = ctx.to_internal(dof, b.total_deg.or(b.total_m).unwrap_or(0.0));
            (
                Parameter::AsymmetryRatio { index: k, total },
                Box::new(|v| v),
                "-",
            )
        }
        ParameterSpec::FrictionTorque => {
            let (k, dof) = idx(b.nonlinearity)?;
            (
                Parameter::FrictionTorque { index: k },
                Box::new(|v| v),
                if ctx.rot(dof) { "N m/m" } else { "N/m" },
            )
        }
        ParameterSpec::FreeplayRatio => {
            let (v, _) = idx(b.nonlinearity)?;
            let (r, _) = idx(b.reference)?;
            (
                Parameter::FreeplayRatio {
                    varied: v,
                    reference: r,
                },
                Box::new(|v| v),
                "-",
            )
        }
    })
}

/// Every case the sweep integrates (its grid applied to the scenario's case), with its value
/// in the scenario's unit: what the step-limit check of [`super::step_problems`] scans.
pub(super) fn step_cases(ctx: &Ctx, b: &BifurcationSpec) -> Res<Vec<(f64, studies::sweep::Case)>> {
    let (param, conv, _) = parameter(ctx, b)?;
    let values = sweep_values(b);
    let Some(&first) = values.first() else {
        return Ok(Vec::new());
    };
    let case = ctx.case(b.speed_m_s.unwrap_or(first), ctx.observe(&b.observe));
    values
        .iter()
        .map(|&v| case.with(param, conv(v)).map(|c| (v, c)).map_err(err))
        .collect()
}

/// The grid of a sweep, ascending.
pub(crate) fn sweep_values(b: &BifurcationSpec) -> Vec<f64> {
    let mut v = match (&b.values, b.from, b.to, b.n_points) {
        (Some(v), ..) => v.clone(),
        (None, Some(f), Some(t), Some(n)) if n > 1 => (0..n)
            .map(|i| f + (t - f) * i as f64 / (n - 1) as f64)
            .collect(),
        (None, Some(f), ..) => vec![f],
        _ => Vec::new(),
    };
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// §3.3 bifurcation diagrams by continuation (`x⁰ᵢ₊₁ = xᵉⁿᵈᵢ`), up, down or both in
/// parallel, plus §5.3.2's independent runs from modal initial conditions.
/// Notes on single points listed in a sweep's warnings before they are counted instead.
const MAX_POINT_NOTES: usize = 20;

pub(super) fn bifurcation(ctx: &Ctx, a: &Analysis, b: &BifurcationSpec) -> Res<Produced> {
    let observe = ctx.observe(&b.observe);
    let (param, conv, param_unit) = parameter(ctx, b)?;
    let values = sweep_values(b);
    let lib: Vec<f64> = values.iter().map(|&v| conv(v)).collect();
    let speed = b.speed_m_s.unwrap_or(values[0]);
    let case = ctx.case(speed, observe.clone());
    let x0 = ctx.x0(&b.initial_conditions, observe[0])?;
    let rs = run_settings(&b.integration, &b.lco, b.t_max_s);
    let n_branches = if b.direction == SweepDirection::Both {
        2
    } else {
        1
    };
    let mut modal_jobs = Vec::new();
    let mut modal_meta = Vec::new();
    if b.modal_initial_conditions {
        let amp = ctx.to_internal(observe[0], b.modal_amplitude);
        for (&v, &lv) in values.iter().zip(&lib) {
            let cv = case.with(param, lv).map_err(err)?;
            for (mode, (f, x)) in
                studies::sweep::modal_initial_states(&cv.model, cv.speed, observe[0], amp)
                    .map_err(err)?
                    .into_iter()
                    .enumerate()
            {
                modal_jobs.push((lv, x));
                modal_meta.push((v, mode, f));
            }
        }
    }
    ctx.progress.start(
        &a.name,
        (n_branches * values.len() + modal_jobs.len()) as u64,
    );
    let tick = |_: usize, _: usize| ctx.progress.inc(1);
    let mut branches: Vec<(String, Vec<f64>, Vec<Point>)> = Vec::new();
    match b.direction {
        SweepDirection::Up => {
            let pts = sweep(&case, param, &lib, &x0, &rs, &tick).map_err(err)?;
            branches.push(("up".into(), values.clone(), pts));
        }
        SweepDirection::Down => {
            let down: Vec<f64> = lib.iter().rev().copied().collect();
            let pts = sweep(&case, param, &down, &x0, &rs, &tick).map_err(err)?;
            branches.push(("down".into(), values.iter().rev().copied().collect(), pts));
        }
        SweepDirection::Both => {
            let (up, down) = sweep_both(&case, param, &lib, &x0, &rs, &tick).map_err(err)?;
            branches.push(("up".into(), values.clone(), up));
            branches.push(("down".into(), values.iter().rev().copied().collect(), down));
        }
    }
    let modal = if modal_jobs.is_empty() {
        Vec::new()
    } else {
        independent_runs(&case, param, &modal_jobs, &rs).map_err(err)?
    };
    ctx.progress.inc(modal.len() as u64);
    let l0 = observe[0];
    let u0 = ctx.unit(l0);
    let mut csv = format!(
        "branch,mode,value,classification,f1_hz,lco_frequency_hz,{}",
        (1..=b.lco.n_harmonics)
            .map(|h| format!("U{h}_{u0}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    csv.push('\n');
    let mut inv = String::from("branch,mode,value,dof,extreme\n");
    let mut out_branches = Vec::new();
    let mut scatter: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let (mut notes, mut more_notes) = (Vec::<String>::new(), 0usize);
    let mut add = |label: &str,
                   mode: Option<(usize, f64)>,
                   v: f64,
                   p: &Point,
                   pts_json: &mut Vec<Value>,
                   sc: &mut Vec<(f64, f64)>| {
        let ms = mode.map_or(String::new(), |m| (m.0 + 1).to_string());
        let _ = write!(
            csv,
            "{label},{ms},{},{},{},{}",
            c(v),
            class_name(p.class),
            c(p.f1_hz),
            p.lco_frequency_hz.map_or(String::new(), c)
        );
        for h in &p.harmonics {
            let _ = write!(csv, ",{}", c(ctx.to_user(l0, *h)));
        }
        csv.push('\n');
        for (&l, e) in observe.iter().zip(&p.extremes) {
            for &x in e {
                let _ = writeln!(inv, "{label},{ms},{},{},{}", c(v), l, c(ctx.to_user(l, x)));
            }
        }
        if let Some(e) = p.extremes.first() {
            sc.extend(e.iter().map(|&x| (v, ctx.to_user(l0, x))));
        }
        for n in point_notes(p, rs.sample_dt) {
            let note = format!("{label} {}: {n}", c(v));
            if notes.len() < MAX_POINT_NOTES {
                notes.push(note);
            } else {
                more_notes += 1;
            }
        }
        let mut pj = point_json(ctx, &observe, p, v);
        if let (Some((m, f)), Value::Object(o)) = (mode, &mut pj) {
            o.insert("mode".into(), json!(m + 1));
            o.insert("mode_frequency_hz".into(), j(f));
        }
        pts_json.push(pj);
    };
    for (label, vals, pts) in &branches {
        let mut pj = Vec::new();
        let mut sc = Vec::new();
        for (v, p) in vals.iter().zip(pts) {
            add(label, None, *v, p, &mut pj, &mut sc);
        }
        out_branches.push(json!({"branch": label, "points": pj}));
        scatter.push((format!("{label} sweep"), sc));
    }
    if !modal.is_empty() {
        let mut pj = Vec::new();
        let mut sc = Vec::new();
        for (p, &(v, mode, f)) in modal.iter().zip(&modal_meta) {
            add("modal", Some((mode, f)), v, p, &mut pj, &mut sc);
        }
        out_branches.push(json!({"branch": "modal", "points": pj}));
        scatter.push(("modal initial conditions".into(), sc));
    }
    let mut warnings = notes;
    if more_notes > 0 {
        warnings.push(format!(
            "… and {more_notes} more notes on points like these"
        ));
    }
    let mut files = vec![
        (format!("{}.points.csv", a.name), csv.into_bytes()),
        (format!("{}.extremes.csv", a.name), inv.into_bytes()),
    ];
    let pname = serde_json::to_value(b.parameter)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let bif_subtitle = {
        let dir = match b.direction {
            SweepDirection::Up => "increasing",
            SweepDirection::Down => "decreasing",
            SweepDirection::Both => "increasing and decreasing",
        };
        let at = match (b.parameter, b.speed_m_s) {
            (ParameterSpec::Airspeed, _) | (_, None) => String::new(),
            (_, Some(v)) => format!(" at V = {v} m/s"),
        };
        format!("{} · {dir} sweep{at}", ctx.case_label())
    };
    svg_file(
        &format!("{}.bifurcation.svg", a.name),
        scatter
            .iter()
            .fold(
                Plot::new(
                    format!(
                        "{}: inversion points of {} vs {pname}",
                        ctx.title(a),
                        ctx.name(l0)
                    ),
                    format!("{pname} [{param_unit}]"),
                    format!("{} inversion points [{u0}]", ctx.name(l0)),
                )
                .subtitle(bif_subtitle),
                // Where the sweeps agree their points coincide: the decreasing sweep and the
                // modal runs are hollow so that the increasing sweep shows through.
                |p, (l, pts)| {
                    p.with(
                        Series::new(l.clone(), pts.clone())
                            .mark(Mark::Markers)
                            .hollow(!l.starts_with("up")),
                    )
                },
            )
            .svg(),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "parameter": pname,
            "unit": param_unit,
            "speed_m_s": b.speed_m_s.map(j),
            "observed_dofs": observe,
            "branches": out_branches,
        }),
        warnings,
        files,
    })
}
