//! The `flutter` analysis: a V-g-f sweep with mode tracking and every g = 0 crossing (§4.1.2,
//! Fig. 20).

use std::fmt::Write as _;

use dynsys::{eigenpairs, AeroelasticModel, Direction, FlutterAnalysis, SweepSettings};
use serde_json::{json, Value};

use super::{c, err, j, svg_file, Ctx, Produced, Res};
use crate::spec::{Analysis, FlutterSpec};
use figures::{vgf_svg, VgfFigure};

/// The V-g-f grid: `round((v_max − v_min)/step) + 1` speeds, the reproduction's rule
/// (reproduce::linear), so a preset scenario takes the same code path as Table 5.
pub fn flutter_sweep(f: &FlutterSpec) -> SweepSettings {
    let n = f.n_points.unwrap_or_else(|| {
        crate::validate::speed_grid_count(f.v_min_m_s, f.v_max_m_s, f.speed_step_m_s) as usize
    });
    SweepSettings::new(f.v_min_m_s, f.v_max_m_s, n.max(2))
}

/// A real eigenvalue of `A(V)` counts as positive (a static divergence root) above this
/// fraction of the spectral radius: far above the eigen-solver's round-off (`~ε‖A‖`), far
/// below any root that grows with the speed past divergence.
const DIVERGENCE_REL_TOL: f64 = 1e-9;

/// Whether `A(V)` has a real eigenvalue with `Re λ > 0` (a root is real when
/// `|Im λ| ≤ real_tol·max(|λ|, 1)`, the tracking's rule; Eq. 22's state matrix).
fn has_divergence_root(model: &AeroelasticModel, v: f64, real_tol: f64) -> Result<bool, String> {
    let a = model.dynamic_matrix(v).map_err(|e| e.to_string())?;
    let modes = eigenpairs(&a, v).map_err(|e| e.to_string())?;
    let radius = modes.iter().map(|m| m.lambda.norm()).fold(0.0, f64::max);
    Ok(modes.iter().any(|m| {
        m.lambda.im.abs() <= real_tol * m.lambda.norm().max(1.0)
            && m.lambda.re > DIVERGENCE_REL_TOL * radius
    }))
}

/// Static divergence: the lowest grid speed where `A(V)` has a real root with `Re λ > 0`,
/// refined by bisection against the grid speed below to `tol` m/s; `None` if no grid speed
/// has one. `Some(v_min)` when the root is there from the start of the range.
pub(crate) fn divergence_speed(
    model: &AeroelasticModel,
    settings: &SweepSettings,
    tol: f64,
) -> Result<Option<f64>, String> {
    let speeds = settings.speeds();
    let Some(i) = (0..speeds.len()).try_fold(None, |found, i| match found {
        Some(_) => Ok(found),
        None => has_divergence_root(model, speeds[i], settings.real_tol).map(|d| {
            if d {
                Some(i)
            } else {
                None
            }
        }),
    })?
    else {
        return Ok(None);
    };
    if i == 0 {
        return Ok(Some(speeds[0]));
    }
    let (mut lo, mut hi) = (speeds[i - 1], speeds[i]);
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if has_divergence_root(model, mid, settings.real_tol)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// The largest reduced frequency the rational function fit was made on (`k_max`, or the largest
/// `k_values`).
pub(super) fn fitted_k_max(ctx: &Ctx) -> f64 {
    if let Some(m) = &ctx.built.modal {
        // A modal model is fitted over its own table.
        return m.model.k.last().copied().unwrap_or(0.0);
    }
    crate::build::aero_config(ctx.scenario)
        .rfa
        .grid()
        .into_iter()
        .fold(0.0, f64::max)
}

/// The fit behind the model: method, state size and the fit report (worst relative error per
/// entry, and the minimum-state iterations).
fn rfa_report(model: &AeroelasticModel) -> Value {
    let fit = model.fit_summary();
    let n = (fit.rel_max_error.len() as f64).sqrt().round() as usize;
    let per_entry: Vec<Vec<Value>> = (0..n)
        .map(|i| (0..n).map(|k| j(fit.rel_max_error[i * n + k])).collect())
        .collect();
    json!({
        "method": match fit.method {
            aeromodel::RfaMethod::Roger => "roger",
            aeromodel::RfaMethod::MinimumState => "minimum-state",
        },
        "n_states": model.n_states(),
        "n_aero_states": model.n_aero_states(),
        "worst_rel_error": fit.worst.map(j),
        "rel_max_error": per_entry,
        "iterations": fit.iterations,
        "converged": fit.converged,
    })
}

/// Reduced frequency `k = ω b / V = 2π f b / V` of a crossing (`∞` at rest).
fn reduced_frequency(freq_hz: f64, b: f64, v: f64) -> f64 {
    if v > 0.0 {
        2.0 * std::f64::consts::PI * freq_hz * b / v
    } else {
        f64::INFINITY
    }
}

/// Modes (counted from 1) already undamped (`Re λ > 0`, `g > 0`) at the first grid speed,
/// with their `g` and frequency there.
fn unstable_at_start(fa: &FlutterAnalysis) -> Vec<(usize, f64, f64)> {
    fa.sweep
        .branches
        .iter()
        .filter_map(|b| {
            let p = b.points.first()?;
            // At rest an undamped structural mode is neutral (g = 0 up to rounding, dynsys'
            // neutral_at_rest rule), not unstable.
            let neutral = p.speed <= 0.0 && p.lambda.re.abs() <= 1e-9 * p.lambda.norm();
            (p.speed <= fa.sweep.settings.v_min && p.lambda.re > 0.0 && p.g > 0.0 && !neutral)
                .then_some((b.id + 1, p.g, p.freq_hz))
        })
        .collect()
}

pub(super) fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Destabilising => "destabilising",
        Direction::Stabilising => "stabilising",
    }
}

/// §4.1.2, Fig. 20 (and Table 4–5 with `zero_stiffness_dofs`): the MAC-tracked V-g-f sweep
/// of `A(V)` (Eq. 22) and every `g = 0` crossing refined to `speed_tol_m_s`.
pub(super) fn flutter(ctx: &Ctx, a: &Analysis, f: &FlutterSpec) -> Res<Produced> {
    let model = if f.zero_stiffness_dofs.is_empty() {
        ctx.model().clone()
    } else {
        ctx.model()
            .with_zero_stiffness(&f.zero_stiffness_dofs)
            .map_err(err)?
    };
    let settings = flutter_sweep(f);
    let fa = model
        .flutter_analysis(&settings, f.speed_tol_m_s)
        .map_err(err)?;
    let onset = fa.flutter();
    let k_fit = fitted_k_max(ctx);
    let b = model.b();
    let crossings: Vec<Value> = fa
        .crossings
        .iter()
        .map(|c| {
            let k = reduced_frequency(c.freq_hz, b, c.speed);
            json!({
                "speed_m_s": j(c.speed),
                "frequency_hz": j(c.freq_hz),
                "direction": direction_name(c.direction),
                "mode": c.branch + 1,
                "reduced_frequency": j(k),
                "extrapolated": k > k_fit,
            })
        })
        .collect();
    let divergence = divergence_speed(&model, &settings, f.speed_tol_m_s)?;
    let unstable = unstable_at_start(&fa);
    let mut csv = String::from("mode,speed_m_s,g,frequency_hz,re_lambda,im_lambda\n");
    for b in &fa.sweep.branches {
        for p in &b.points {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{}",
                b.id + 1,
                c(p.speed),
                c(p.g),
                c(p.freq_hz),
                c(p.lambda.re),
                c(p.lambda.im)
            );
        }
    }
    let mut ccsv = String::from("speed_m_s,frequency_hz,direction,mode\n");
    for x in &fa.crossings {
        let _ = writeln!(
            ccsv,
            "{},{},{},{}",
            c(x.speed),
            c(x.freq_hz),
            direction_name(x.direction),
            x.branch + 1
        );
    }
    let mut warnings = Vec::new();
    let fit = model.fit_summary();
    if !fit.converged {
        warnings.push(format!(
            "the minimum-state fit (aerodynamics.rfa) stopped after {} sweeps with its error still falling: its worst relative error {:.3e} may not be its best (other aerodynamics.lags may fit better)",
            fit.iterations.unwrap_or(0),
            fit.worst.unwrap_or(f64::NAN)
        ));
    }
    if !ctx.scenario.nonlinearities.is_empty() && f.zero_stiffness_dofs.is_empty() {
        warnings.push("the flutter analysis is linear: it uses the nominal stiffnesses (outside every freeplay) and ignores friction".into());
    }
    if onset.is_none() && unstable.is_empty() {
        warnings.push(format!(
            "no destabilising crossing in {}–{} m/s",
            f.v_min_m_s, f.v_max_m_s
        ));
    }
    for x in &fa.crossings {
        let k = reduced_frequency(x.freq_hz, b, x.speed);
        if k > k_fit {
            warnings.push(format!(
                "the {} crossing of mode {} at {:.4} m/s has reduced frequency k = 2 pi f b / V = {:.3}, beyond the rational function fit's range k = 0 to {k_fit} ({}): the aerodynamics are extrapolated there and the crossing may be spurious ({})",
                direction_name(x.direction),
                x.branch + 1,
                x.speed,
                k,
                if ctx.built.modal.is_some() { "the largest k of the GAF table, airfoil.modal.k" } else { "aerodynamics.k_max or the largest aerodynamics.k_values" },
                if ctx.built.modal.is_some() { "a table reaching higher k covers it" } else { "a larger k_max covers it" }
            ));
        }
    }
    for &(m, g, f_hz) in &unstable {
        let k = reduced_frequency(f_hz, b, settings.v_min);
        // At rest there are no aerodynamics to extrapolate (k is unbounded).
        let fit = if k.is_finite() && k > k_fit {
            format!(" (its reduced frequency there, k = {k:.3}, is beyond the fitted range k = 0 to {k_fit}: the aerodynamics are extrapolated)")
        } else {
            String::new()
        };
        warnings.push(format!(
            "mode {m} is already undamped at v_min = {} m/s (g = {g:.3e} > 0){fit}: the system is unstable from the start of the range, so its flutter onset lies at or below v_min (a lower v_min_m_s finds it)",
            settings.v_min
        ));
    }
    if let Some(v) = divergence {
        warnings.push(format!(
            "static divergence (a real root with Re λ > 0) from about V = {v:.4} m/s: A(V) has a real eigenvalue with positive real part there; a non-oscillatory instability the g = 0 crossings do not show"
        ));
    }
    let mut files = vec![
        (format!("{}.vgf.csv", a.name), csv.into_bytes()),
        (format!("{}.crossings.csv", a.name), ccsv.into_bytes()),
    ];
    let title = format!("{}: V-g-f", ctx.title(a));
    svg_file(
        &format!("{}.vgf.svg", a.name),
        vgf_svg(&VgfFigure {
            subtitle: ctx.case_label(),
            ..VgfFigure::from_analysis(&title, &fa)
        }),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "flutter_speed_m_s": onset.map(|c| j(c.speed)),
            "flutter_frequency_hz": onset.map(|c| j(c.freq_hz)),
            "crossings": crossings,
            "k_fit_max": j(k_fit),
            "rfa": rfa_report(&model),
            "unstable_at_v_min_modes": unstable.iter().map(|&(m, ..)| m).collect::<Vec<_>>(),
            "divergence_speed_m_s": divergence.map(j),
            "n_modes": fa.sweep.branches.len(),
            "v_min_m_s": settings.v_min,
            "v_max_m_s": settings.v_max,
            "n_points": settings.n_points,
            "speed_tol_m_s": f.speed_tol_m_s,
            "zero_stiffness_dofs": f.zero_stiffness_dofs,
        }),
        warnings,
        files,
    })
}

// ---------------------------------------------------------------- time domain
