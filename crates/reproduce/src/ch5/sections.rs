//! `ch5`, §5.3.1: Poincaré sections of scenarios *ii* (Fig. 40) and *iii* (Fig. 41) from exact
//! event states ([`studies::poincare`]).

use dynsys::Freeplay;

use super::lco::sweep_err;
use super::{Ctx, DISTINCT_TOL, V_F3_GAMMA};
use crate::{plot_err, record, Output, ReproError};
use figures::scatter_svg;
use studies::poincare::{
    distinct_points, project, run_section, Section, SectionEnd, SectionPoint, SectionRun,
    SectionSettings,
};
use studies::sweep::{Case, Point};

pub(super) fn section_settings() -> SectionSettings {
    // §5.3.1: "a time equal to 300 s … the last 200 s of data".
    SectionSettings {
        t_end: 300.0,
        t_from: 100.0,
        ..Default::default()
    }
}

/// Fig. 40: scenario *ii*, Poincaré sections α̇ = 0 with α > 0 (α at a maximum: α̇ crosses 0
/// downwards) at 4 speeds between V_F2^γ and V_F3^γ, each started from the initial condition
/// the increasing sweep used at that speed (the previous speed's final state), 300 s, last
/// 200 s. Plotted on (γ, γ̇), the freeplay hinge (the thesis' axes are not in its text).
pub(super) fn fig40(ctx: &Ctx, up2: &[Point], out: &mut Output) -> Result<(), ReproError> {
    use rayon::prelude::*;
    let deg = |d: f64| d.to_radians();
    let (ka, kg, vg) = (ctx.index(1)?, ctx.index(3)?, ctx.rate(3)?);
    let section = Section {
        surface: henon::Surface::coordinate(ctx.rate(1)?, 0.0)
            .map_err(|e| ReproError::Integration(e.to_string()))?,
        direction: henon::Direction::Decreasing,
    };
    let idx = ctx.window(4);
    let runs: Vec<(usize, SectionRun)> = idx
        .par_iter()
        .map(|&i| {
            let x0 = if i == 0 {
                ctx.x_g.to_vec()
            } else {
                up2[i - 1].x_end.clone()
            };
            let case = ctx.case(
                vec![Freeplay::symmetric(3, deg(0.4))],
                vec![3],
                ctx.speeds[i],
            );
            run_section(&case, &x0, &section, &section_settings()).map(|r| (i, r))
        })
        .collect::<Result<_, _>>()
        .map_err(sweep_err)?;
    let disp = ctx.displacements()?;
    let mut series = Vec::new();
    let mut data =
        String::from("speed_m_s,V_over_VF_pct,t_s,alpha_deg,gamma_deg,gamma_dot_deg_s\n");
    for (i, run) in &runs {
        let v = ctx.speeds[*i];
        let pts: Vec<SectionPoint> = run
            .points
            .iter()
            .filter(|p| p.x[ka] > 0.0)
            .cloned()
            .collect();
        out.records.push(record(
            &format!("A3.ch5.fig40.V{v:.2}.n_distinct_points"),
            "§5.3.1 Fig. 40 (ours: section points clustered to 1e-6 rad; LCO = 1)",
            None,
            distinct_points(&pts, &disp, DISTINCT_TOL) as f64,
            "-",
        )?);
        for p in &pts {
            data.push_str(&format!(
                "{v},{},{},{},{},{}\n",
                ctx.pct(v),
                p.t,
                p.x[ka].to_degrees(),
                p.x[kg].to_degrees(),
                p.x[vg].to_degrees()
            ));
        }
        series.push((
            format!("V/V_F = {:.1} %", ctx.pct(v)),
            project(&pts, kg, vg, 180.0 / std::f64::consts::PI),
        ));
    }
    let title =
        "Fig. 40: scenario ii, Poincaré sections (alpha' = 0, alpha > 0), increasing-sweep ICs";
    let svg =
        scatter_svg(title, "gamma [deg]", "gamma' [deg/s]", &series).map_err(plot_err(title))?;
    out.files
        .push(("figures/ch5_fig40_ii_poincare.svg".into(), svg.into_bytes()));
    out.files
        .push(("data/ch5_fig40_ii_poincare.csv".into(), data.into_bytes()));
    Ok(())
}

/// Fig. 41: scenario *iii* with δ^β = 0.2° and δ^γ = R δ^β, R ∈ {0.25, 2, 4}, Poincaré sections
/// at ~5 speeds between V_F2^γ and V_F3^γ, 300 s, last 200 s.
///
/// The thesis' caption reads "β̇ = δ^β and β̇ > 0"; a rate equal to a gap size is not
/// dimensionally meaningful, so, as shared/SPEC-NOTES.md does for other typos, we read it as
/// the CS freeplay boundary **β = δ^β crossed with β̇ > 0** (β increasing through δ^β).
///
/// Initial conditions follow the decreasing direction: each R's chain starts at the first grid
/// speed above V_F3^γ from γ⁰ = 0.5° (a 300 s seed run, not plotted) and goes down through the
/// window speeds, each from the previous run's final state. Plotted on (γ, γ̇).
pub(super) fn fig41(ctx: &Ctx, out: &mut Output) -> Result<(), ReproError> {
    use rayon::prelude::*;
    let d_beta = 0.2f64.to_radians();
    let (kb, kg, vg) = (ctx.index(2)?, ctx.index(3)?, ctx.rate(3)?);
    let section = Section {
        surface: henon::Surface::coordinate(kb, d_beta)
            .map_err(|e| ReproError::Integration(e.to_string()))?,
        direction: henon::Direction::Increasing,
    };
    let mut chain: Vec<usize> = ctx.window(5);
    let seed = ctx
        .speeds
        .iter()
        .position(|&v| v > V_F3_GAMMA)
        .unwrap_or(ctx.speeds.len() - 1);
    chain.push(seed);
    chain.reverse();
    let ratios = [0.25, 2.0, 4.0];
    let runs: Vec<Vec<(usize, SectionRun)>> = ratios
        .par_iter()
        .map(|&r| {
            let case0 = ctx.case(
                vec![
                    Freeplay::symmetric(2, d_beta),
                    Freeplay::symmetric(3, r * d_beta),
                ],
                vec![2, 3],
                0.0,
            );
            let mut x = ctx.x_g.to_vec();
            let mut res = Vec::new();
            for &i in &chain {
                let case = Case {
                    speed: ctx.speeds[i],
                    ..case0.clone()
                };
                let run = run_section(&case, &x, &section, &section_settings())?;
                x = if run.end == SectionEnd::Diverged {
                    ctx.x_g.to_vec()
                } else {
                    run.x_end.clone()
                };
                res.push((i, run));
            }
            Ok(res)
        })
        .collect::<Result<_, studies::sweep::SweepError>>()
        .map_err(sweep_err)?;
    let disp = ctx.displacements()?;
    let mut data =
        String::from("R,speed_m_s,V_over_VF_pct,t_s,beta_dot_deg_s,gamma_deg,gamma_dot_deg_s\n");
    let vb = ctx.rate(2)?;
    for (r, runs) in ratios.iter().zip(&runs) {
        let mut series = Vec::new();
        // The seed run (first of the chain) is not part of the figure.
        for (i, run) in runs.iter().skip(1) {
            let v = ctx.speeds[*i];
            out.records.push(record(
                &format!("A3.ch5.fig41.R{r}.V{v:.2}.n_distinct_points"),
                "§5.3.1 Fig. 41 (ours: section beta = delta^beta, beta' > 0; points clustered to 1e-6 rad; LCO = 1 or a few)",
                None,
                distinct_points(&run.points, &disp, DISTINCT_TOL) as f64,
                "-",
            )?);
            for p in &run.points {
                data.push_str(&format!(
                    "{r},{v},{},{},{},{},{}\n",
                    ctx.pct(v),
                    p.t,
                    p.x[vb].to_degrees(),
                    p.x[kg].to_degrees(),
                    p.x[vg].to_degrees()
                ));
            }
            series.push((
                format!("V/V_F = {:.1} %", ctx.pct(v)),
                project(&run.points, kg, vg, 180.0 / std::f64::consts::PI),
            ));
        }
        let title = format!(
            "Fig. 41: scenario iii, R = {r}, Poincaré sections (beta = delta^beta, beta' > 0), decreasing ICs"
        );
        let svg = scatter_svg(&title, "gamma [deg]", "gamma' [deg/s]", &series)
            .map_err(plot_err(&title))?;
        out.files.push((
            format!("figures/ch5_fig41_iii_poincare_R{r}.svg"),
            svg.into_bytes(),
        ));
    }
    out.files
        .push(("data/ch5_fig41_iii_poincare.csv".into(), data.into_bytes()));
    Ok(())
}
