//! The `flutter` analysis: a V-g-f sweep with mode tracking and every g = 0 crossing (§4.1.2,
//! Fig. 20).

use std::fmt::Write as _;

use dynsys::{Direction, SweepSettings};
use serde_json::{json, Value};

use super::{c, err, j, svg_file, Ctx, Produced, Res};
use crate::spec::{Analysis, FlutterSpec};
use studies::plot::{vgf_svg, VgfFigure};

/// The V-g-f grid: `round((v_max − v_min)/step) + 1` speeds, the reproduction's rule
/// (reproduce::linear), so a preset scenario takes the same code path as Table 5.
pub fn flutter_sweep(f: &FlutterSpec) -> SweepSettings {
    let n = f.n_points.unwrap_or_else(|| {
        crate::validate::speed_grid_count(f.v_min_m_s, f.v_max_m_s, f.speed_step_m_s) as usize
    });
    SweepSettings::new(f.v_min_m_s, f.v_max_m_s, n.max(2))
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
    let crossings: Vec<Value> = fa
        .crossings
        .iter()
        .map(|c| {
            json!({
                "speed_m_s": j(c.speed),
                "frequency_hz": j(c.freq_hz),
                "direction": direction_name(c.direction),
                "mode": c.branch + 1,
            })
        })
        .collect();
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
    if !ctx.scenario.nonlinearities.is_empty() && f.zero_stiffness_dofs.is_empty() {
        warnings.push("the flutter analysis is linear: it uses the nominal stiffnesses (outside every freeplay) and ignores friction".into());
    }
    if onset.is_none() {
        warnings.push(format!(
            "no destabilising crossing in {}–{} m/s",
            f.v_min_m_s, f.v_max_m_s
        ));
    }
    let mut files = vec![
        (format!("{}.vgf.csv", a.name), csv.into_bytes()),
        (format!("{}.crossings.csv", a.name), ccsv.into_bytes()),
    ];
    let title = format!("{}: V-g-f", ctx.title(a));
    svg_file(
        &format!("{}.vgf.svg", a.name),
        vgf_svg(&VgfFigure::from_analysis(&title, &fa)),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "flutter_speed_m_s": onset.map(|c| j(c.speed)),
            "flutter_frequency_hz": onset.map(|c| j(c.freq_hz)),
            "crossings": crossings,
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
