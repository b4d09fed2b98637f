//! The `poincare` analysis: Poincaré section points from exact event states (§5.3.1).

use henon::Surface;
use serde_json::json;

use super::{err, j, method, state_csv, svg_file, Ctx, Produced, Res};
use crate::spec::{Analysis, CrossingSpec, PoincareSpec, SectionQuantity};

use figures::{Mark, Plot, Series};
use studies::poincare::{distinct_points, run_section, Section, SectionEnd, SectionSettings};

/// §5.3.1: the crossings of `u_l = c` or `u̇_l = c`, each the exact state on the surface.
pub(super) fn poincare(ctx: &Ctx, a: &Analysis, p: &PoincareSpec) -> Res<Produced> {
    let sec = &p.section;
    let k = match sec.quantity {
        SectionQuantity::Displacement => ctx.disp(sec.dof)?,
        SectionQuantity::Velocity => ctx.vel(sec.dof)?,
    };
    let surface = Surface::coordinate(k, ctx.to_internal(sec.dof, sec.value)).map_err(err)?;
    let direction = match sec.direction {
        CrossingSpec::Increasing => henon::Direction::Increasing,
        CrossingSpec::Decreasing => henon::Direction::Decreasing,
        CrossingSpec::Both => henon::Direction::Both,
    };
    let plot = p.plot_dof.unwrap_or_else(|| ctx.default_observe()[0]);
    let x0 = ctx.x0(&p.initial_conditions, plot)?;
    let case = ctx.case(p.speed_m_s, vec![plot]);
    let settings = SectionSettings {
        dt: p.integration.dt_s,
        t_end: p.t_end_s,
        t_from: p.t_from_s,
        method: method(p.integration.method),
        divergence_bound: p.integration.divergence_bound,
        sample_dt: None,
    };
    ctx.progress.start(&a.name, 1);
    let run = run_section(&case, &x0, &Section { surface, direction }, &settings).map_err(err)?;
    ctx.progress.inc(1);
    let csv = state_csv(ctx, run.points.iter().map(|q| (q.t, q.x.as_slice())));
    let disp: Vec<usize> = (0..ctx.model().n_phys())
        .filter_map(|l| ctx.model().displacement_index(l))
        .collect();
    let distinct = distinct_points(&run.points, &disp, 1e-6);
    let (kd, kv) = (ctx.disp(plot)?, ctx.vel(plot)?);
    let pts: Vec<(f64, f64)> = run
        .points
        .iter()
        .map(|q| (ctx.to_user(plot, q.x[kd]), ctx.to_user(plot, q.x[kv])))
        .collect();
    let mut warnings = Vec::new();
    let end = match run.end {
        SectionEnd::EndTime => "end-time",
        SectionEnd::Diverged => "diverged",
        SectionEnd::TooManyEvents => "too-many-events",
    };
    if run.end != SectionEnd::EndTime {
        warnings.push(format!("the run stopped at t = {} s: {end}", run.t_stop));
    }
    let mut files = vec![(format!("{}.section.csv", a.name), csv.into_bytes())];
    svg_file(
        &format!("{}.section.svg", a.name),
        Plot::new(
            format!("{}: Poincaré section at {} m/s", ctx.title(a), p.speed_m_s),
            format!("{} [{}]", ctx.name(plot), ctx.unit(plot)),
            format!("d{}/dt [{}/s]", ctx.name(plot), ctx.unit(plot)),
        )
        .subtitle(ctx.case_label())
        .with(Series::new(format!("{} points", run.points.len()), pts).mark(Mark::Markers))
        .svg(),
        &mut warnings,
        &mut files,
    );
    Ok(Produced {
        result: json!({
            "speed_m_s": j(p.speed_m_s),
            "end": end,
            "t_stop_s": j(run.t_stop),
            "n_points": run.points.len(),
            "n_distinct_points": distinct,
            "plot_dof": plot,
        }),
        warnings,
        files,
    })
}

// ---------------------------------------------------------------- frequency domain
