//! The files of a `freeplay-allowable`: its CSV table and its figures (amplitude per unit gap
//! with the branches, onset and trigger; the allowable gap against speed; a bisection's steps).

use figures::{Mark, Plot, Series};

use super::*;
use crate::analysis::context::svg_file;

/// The table of a result: per `report_at` speed (homogeneity) or per gap tried (bisection);
/// the acceleration's columns only with an acceleration limit.
pub(super) fn csv(r: &AllowableResult) -> String {
    use std::fmt::Write as _;
    let o = |x: Option<f64>| x.map_or(String::new(), crate::analysis::context::c);
    let acc = r.acceleration_limit_m_s2.is_some();
    let mut t = String::new();
    if r.method == "homogeneity" {
        t.push_str("speed_m_s,amplitude_per_gap,trigger,trigger_per_gap,allowable_by_amplitude,allowable_by_trigger");
        t.push_str(if acc {
            ",acceleration_per_gap,allowable_by_acceleration\n"
        } else {
            "\n"
        });
        for x in &r.speeds {
            let _ = write!(
                t,
                "{},{},{},{},{},{}",
                o(x.speed_m_s),
                o(x.amplitude_per_gap),
                x.trigger,
                o(x.trigger_per_gap),
                o(x.allowable_by_amplitude),
                o(x.allowable_by_trigger)
            );
            if acc {
                let _ = write!(
                    t,
                    ",{},{}",
                    o(x.acceleration_per_gap),
                    o(x.allowable_by_acceleration)
                );
            }
            t.push('\n');
        }
    } else {
        t.push_str("gap,max_amplitude,at_speed_m_s,passes");
        t.push_str(if acc {
            ",max_acceleration_m_s2,acceleration_speed_m_s\n"
        } else {
            "\n"
        });
        for x in &r.steps {
            let _ = write!(
                t,
                "{},{},{},{}",
                o(x.gap),
                o(x.max_amplitude),
                o(x.at_speed_m_s),
                x.passes
            );
            if acc {
                let _ = write!(
                    t,
                    ",{},{}",
                    o(x.max_acceleration_m_s2),
                    o(x.acceleration_speed_m_s)
                );
            }
            t.push('\n');
        }
    }
    t
}
/// The figures of an exact (homogeneous) answer: amplitude per unit gap against speed, the
/// stable and unstable branches with the onset and the trigger amplitudes, and the allowable
/// gap against speed.
#[allow(clippy::too_many_arguments)]
pub(super) fn figures(
    ctx: &Ctx,
    a: &Analysis,
    s: &AllowableSpec,
    r: &ContinuationResult,
    g0: f64,
    crit: Criterion,
    out: &AllowableResult,
    warnings: &mut Vec<String>,
    files: &mut Vec<(String, Vec<u8>)>,
) {
    let title = ctx.title(a);
    let dof = out.dof;
    let gq = if s.asymmetry_ratio.is_some() {
        "(delta_L + delta_R)"
    } else {
        "delta"
    };
    let subtitle = format!(
        "{} · {} ({})",
        ctx.case_label(),
        limits_label(crit, ctx.unit(dof)),
        s.limit_source
    );
    let lines: Vec<Vec<(f64, f64, bool)>> = branch_orbits(r)
        .iter()
        .map(|b| {
            b.iter()
                .map(|o| (o.speed, o.amplitude / g0, o.stable))
                .collect()
        })
        .collect();
    let mut plot = Plot::new(
        format!("{title}: LCO amplitude per unit gap"),
        "airspeed [m/s]",
        format!("amplitude of {} / {gq} [-]", ctx.name(dof)),
    )
    .subtitle(subtitle.clone());
    for l in figures::lco_branch_series(&lines) {
        plot = plot.with(l);
    }
    let trig: Vec<(f64, f64)> = out
        .speeds
        .iter()
        .filter_map(|x| Some((x.speed_m_s?, x.trigger_per_gap?)))
        .collect();
    if !trig.is_empty() {
        plot = plot.with(
            Series::new("trigger amplitude (unstable LCO bounding the basin)", trig)
                .mark(Mark::LineMarkers),
        );
    }
    let any: Vec<(f64, f64)> = out
        .speeds
        .iter()
        .filter(|x| x.trigger == "any-disturbance")
        .filter_map(|x| Some((x.speed_m_s?, 0.0)))
        .collect();
    if !any.is_empty() {
        plot = plot.with(
            Series::new("trigger: any disturbance (equilibrium unstable)", any).mark(Mark::Markers),
        );
    }
    if let Some(o) = r.envelope.as_ref().and_then(|e| e.onset.as_ref()) {
        if let Some(v) = o.speed_m_s {
            let top = lines.iter().flatten().map(|p| p.1).fold(0.0_f64, f64::max);
            plot = plot.with(
                Series::new(
                    format!("onset {v:.4} m/s ({})", o.kind),
                    vec![(v, 0.0), (v, top)],
                )
                .mark(Mark::Line),
            );
        }
    }
    svg_file(
        &format!("{}.amplitude-per-gap.svg", a.name),
        plot.svg(),
        warnings,
        files,
    );
    // Per stable orbit of the branches: the gap at which it would just meet the limit.
    let by = |lines: &[Vec<(f64, f64, bool)>], limit: Option<f64>| -> Vec<(f64, f64)> {
        let Some(limit) = limit else {
            return Vec::new();
        };
        let mut pts: Vec<(f64, f64)> = lines
            .iter()
            .flatten()
            .filter(|p| p.2 && p.1 > 0.0)
            .map(|p| (p.0, limit / p.1))
            .collect();
        pts.sort_by(|x, y| x.0.total_cmp(&y.0));
        pts
    };
    let pts = by(&lines, crit.amplitude);
    let acc_lines: Vec<Vec<(f64, f64, bool)>> = orbits_of(r, acceleration)
        .iter()
        .take(r.branches.len())
        .map(|b| {
            b.iter()
                .map(|o| (o.speed, o.amplitude / g0, o.stable))
                .collect()
        })
        .collect();
    let acc_pts = by(&acc_lines, crit.acceleration);
    let mut plot = Plot::new(
        format!("{title}: allowable gap vs airspeed"),
        "airspeed [m/s]",
        format!("allowable {gq} [{}]", out.gap_unit),
    )
    .subtitle(subtitle);
    if !pts.is_empty() {
        plot =
            plot.with(Series::new("by the amplitude limit (stable LCOs)", pts).mark(Mark::Markers));
    }
    if !acc_pts.is_empty() {
        plot = plot.with(
            Series::new("by the acceleration limit (stable LCOs)", acc_pts)
                .mark(Mark::Markers)
                .hollow(true),
        );
    }
    let trig: Vec<(f64, f64)> = out
        .speeds
        .iter()
        .filter_map(|x| Some((x.speed_m_s?, x.allowable_by_trigger?)))
        .collect();
    if !trig.is_empty() {
        plot = plot.with(Series::new("by the disturbance (trigger)", trig).mark(Mark::LineMarkers));
    }
    if let Some(g) = out.allowable_gap {
        let (lo, hi) = (
            out.speed_range_m_s[0].unwrap_or(0.0),
            out.speed_range_m_s[1].unwrap_or(1.0),
        );
        plot = plot.with(
            Series::new(
                format!("allowable over the range: {g:.6} {}", out.gap_unit),
                vec![(lo, g), (hi, g)],
            )
            .mark(Mark::Line),
        );
    }
    svg_file(
        &format!("{}.allowable-vs-speed.svg", a.name),
        plot.svg(),
        warnings,
        files,
    );
}

/// The limits of a criterion, as a figure's subtitle says them.
fn limits_label(k: Criterion, unit: &str) -> String {
    match (k.amplitude, k.acceleration) {
        (Some(l), None) => format!("limit {l} {unit}"),
        (None, Some(a)) => format!("peak acceleration limit {a} m/s^2"),
        (Some(l), Some(a)) => format!("limits {l} {unit}, peak acceleration {a} m/s^2"),
        (None, None) => "no limit".into(),
    }
}

/// The figures of a bisection: per criterion, its largest stable value over the speed range
/// at every gap tried (passing and failing apart), the limit and the bracket; and the
/// allowable gap against speed as the steps bracket it at each `report_at` speed.
pub(super) fn bisection_figure(
    ctx: &Ctx,
    a: &Analysis,
    s: &AllowableSpec,
    crit: Criterion,
    out: &AllowableResult,
    warnings: &mut Vec<String>,
    files: &mut Vec<(String, Vec<u8>)>,
) {
    let unit = ctx.unit(out.dof);
    if let Some(limit) = crit.amplitude {
        let plot = bisection_plot(
            ctx,
            a,
            s,
            out,
            (limit, unit),
            format!(
                "largest stable LCO amplitude of {} [{unit}]",
                ctx.name(out.dof)
            ),
            |x| x.max_amplitude,
        );
        svg_file(
            &format!("{}.bisection.svg", a.name),
            plot.svg(),
            warnings,
            files,
        );
    }
    if let Some(limit) = crit.acceleration {
        let plot = bisection_plot(
            ctx,
            a,
            s,
            out,
            (limit, "m/s^2"),
            "largest stable peak acceleration at the point [m/s^2]".into(),
            |x| x.max_acceleration_m_s2,
        );
        svg_file(
            &format!("{}.bisection-acceleration.svg", a.name),
            plot.svg(),
            warnings,
            files,
        );
    }
    speed_bracket_figure(ctx, a, s, crit, out, warnings, files);
}

/// One criterion's bisection plot: `value` of every step against its gap.
#[allow(clippy::too_many_arguments)]
fn bisection_plot(
    ctx: &Ctx,
    a: &Analysis,
    s: &AllowableSpec,
    out: &AllowableResult,
    (limit, unit): (f64, &str),
    ylabel: String,
    value: fn(&BisectionStep) -> Option<f64>,
) -> Plot {
    let gq = if s.asymmetry_ratio.is_some() {
        "(delta_L + delta_R)"
    } else {
        "delta"
    };
    let mut plot = Plot::new(
        format!("{}: allowable gap by bisection", ctx.title(a)),
        format!("{gq} [{}]", out.gap_unit),
        ylabel,
    )
    .subtitle(format!(
        "{} · {}–{} m/s · limit {limit} {unit} ({})",
        ctx.case_label(),
        out.speed_range_m_s[0].unwrap_or(f64::NAN),
        out.speed_range_m_s[1].unwrap_or(f64::NAN),
        s.limit_source
    ));
    for (pass, label) in [(true, "gap passes"), (false, "gap fails")] {
        let pts: Vec<(f64, f64)> = out
            .steps
            .iter()
            .filter(|x| x.passes == pass)
            .filter_map(|x| Some((x.gap?, value(x).unwrap_or(0.0))))
            .collect();
        if !pts.is_empty() {
            plot = plot.with(Series::new(label, pts).mark(Mark::Markers));
        }
    }
    let gaps: Vec<f64> = out.steps.iter().filter_map(|x| x.gap).collect();
    let (g0, g1) = (
        gaps.iter().copied().fold(f64::INFINITY, f64::min),
        gaps.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    if g0.is_finite() && g1.is_finite() {
        plot = plot.with(
            Series::new(
                format!("limit {limit} {unit}"),
                vec![(g0, limit), (g1, limit)],
            )
            .mark(Mark::Line),
        );
    }
    if let Some([Some(lo), Some(hi)]) = out.bracket {
        plot = plot.with(
            Series::new(
                format!("bracket [{lo:.6}, {hi:.6}] {}", out.gap_unit),
                vec![
                    (lo, 0.0),
                    (lo, limit),
                    (f64::NAN, f64::NAN),
                    (hi, 0.0),
                    (hi, limit),
                ],
            )
            .mark(Mark::Line),
        );
    }
    plot
}

/// The allowable gap against speed of a bisection, as its own steps bracket it at each
/// `report_at` speed: the largest gap passing there (filled) and the smallest failing there
/// (hollow), joined; where every gap tried passes, only the first (the allowable gap there
/// is at least that). The bisection's bracket over the whole range is the horizontal band.
fn speed_bracket_figure(
    ctx: &Ctx,
    a: &Analysis,
    s: &AllowableSpec,
    crit: Criterion,
    out: &AllowableResult,
    warnings: &mut Vec<String>,
    files: &mut Vec<(String, Vec<u8>)>,
) {
    if out.speed_brackets.is_empty() {
        return;
    }
    let gq = if s.asymmetry_ratio.is_some() {
        "(delta_L + delta_R)"
    } else {
        "delta"
    };
    let mut plot = Plot::new(
        format!(
            "{}: allowable gap vs airspeed, from the bisection's own steps",
            ctx.title(a)
        ),
        "airspeed [m/s]",
        format!("allowable {gq} [{}]", out.gap_unit),
    )
    .subtitle(format!(
        "{} · {} ({})",
        ctx.case_label(),
        limits_label(crit, ctx.unit(out.dof)),
        s.limit_source
    ));
    let pass: Vec<(f64, f64)> = out
        .speed_brackets
        .iter()
        .filter_map(|b| Some((b.speed_m_s?, b.passes_up_to?)))
        .collect();
    let fail: Vec<(f64, f64)> = out
        .speed_brackets
        .iter()
        .filter_map(|b| Some((b.speed_m_s?, b.fails_from?)))
        .collect();
    let mut bars = Vec::new();
    for b in &out.speed_brackets {
        if let (Some(v), Some(lo), Some(hi)) = (b.speed_m_s, b.passes_up_to, b.fails_from) {
            bars.extend([(v, lo), (v, hi), (f64::NAN, f64::NAN)]);
        }
    }
    if !bars.is_empty() {
        plot = plot.with(Series::new("bracket at the speed", bars).mark(Mark::Line));
    }
    if !pass.is_empty() {
        plot = plot.with(Series::new("largest gap tried passing there", pass).mark(Mark::Markers));
    }
    if !fail.is_empty() {
        plot = plot.with(
            Series::new("smallest gap tried failing there", fail)
                .mark(Mark::Markers)
                .hollow(true),
        );
    }
    if let Some([lo, hi]) = out.bracket {
        let (v0, v1) = (
            out.speed_range_m_s[0].unwrap_or(0.0),
            out.speed_range_m_s[1].unwrap_or(1.0),
        );
        if let Some(lo) = lo {
            plot = plot.with(
                Series::new(
                    format!("allowable over the range: {lo:.6} {}", out.gap_unit),
                    vec![(v0, lo), (v1, lo)],
                )
                .mark(Mark::Line),
            );
        }
        if let Some(hi) = hi {
            plot = plot.with(
                Series::new(
                    format!("fails over the range: {hi:.6} {}", out.gap_unit),
                    vec![(v0, hi), (v1, hi)],
                )
                .mark(Mark::Line),
            );
        }
    }
    svg_file(
        &format!("{}.allowable-vs-speed.svg", a.name),
        plot.svg(),
        warnings,
        files,
    );
}
