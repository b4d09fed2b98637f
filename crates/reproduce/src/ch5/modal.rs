//! `ch5`, §5.3.2: scenario *ii* from modal initial conditions (Fig. 43 and 45): distinct LCOs
//! per speed, and the LCO that neither sweep direction finds.

use dynsys::Freeplay;

use super::lco::{amplitude, mirror, same_signature, signature, sweep_err};
use super::Ctx;
use crate::readouts::claim;
use crate::{plot_err, record, Output, ReproError};
use figures::scatter_svg;
use studies::poincare::{phase_portrait, run_section, Section, SectionSettings};
use studies::sweep::{independent_runs, Classification, Parameter, Point, RunSettings};

/// The initial states of §5.3.2 at `v`: one per structural mode, γ = 0.5°
/// ([`studies::sweep::modal_initial_states`]).
pub(super) fn modal_states(ctx: &Ctx, v: f64) -> Result<Vec<(f64, Vec<f64>)>, ReproError> {
    studies::sweep::modal_initial_states(ctx.model, v, 3, 0.5f64.to_radians()).map_err(sweep_err)
}

/// Run time of each modal-IC run [s]. Longer than the sweeps' 70 s: the LCO that neither
/// sweep finds (12 Hz, γ ≈ 0.65–0.7°, 21–26 % V_F) converges to Eq. 15's ε_LCO = 1e-10 only
/// after ~100 s; with 70 s every run there is classified quasi-periodic.
pub(super) const MODAL_T_MAX: f64 = 200.0;

/// Whether the modal-IC LCO `lco` is the motion of sweep point `branch` (or its mirror image):
/// same sorted inversion points to 1e-6 rad when the branch point is an LCO; when it is
/// quasi-periodic (not converged within the sweep's 70 s), the same extreme γ values to
/// 1e-4 rad and the same f₁ to 1 %.
pub fn on_branch(branch: &Point, lco: &Point) -> bool {
    let sg = signature(lco);
    match branch.class {
        Classification::Lco => {
            let b = signature(branch);
            same_signature(&b, &sg) || same_signature(&mirror(&b), &sg)
        }
        Classification::QuasiPeriodicOrChaotic => {
            let range = studies::sweep::min_max;
            let (Some(be), Some(le)) = (branch.extremes.first(), lco.extremes.first()) else {
                return false;
            };
            let ((b0, b1), (l0, l1)) = (range(be), range(le));
            let close = |a: f64, b: f64| (a - b).abs() < 1e-4;
            (close(b0, l0) && close(b1, l1) || close(b0, -l1) && close(b1, -l0))
                && (branch.f1_hz - lco.f1_hz).abs() < 0.01 * lco.f1_hz
        }
        _ => false,
    }
}

/// §5.3.2, Fig. 43 and 45: scenario *ii* from modal initial conditions at every 4th grid speed
/// and at every grid speed with 21 % ≤ V/V_F ≤ 26 % (where the thesis reports an LCO that
/// neither sweep finds), [`MODAL_T_MAX`] per run, all runs in parallel
/// ([`independent_runs`]).
///
/// Distinct LCOs: the runs classified LCO, told apart by their sorted inversion points
/// (γ and β) to 1e-6 rad; an LCO and its mirror image are counted as two (the number of such
/// mirror pairs is in the summary file). An LCO is *new* when it is on neither sweep branch
/// at that speed nor on their mirror images ([`on_branch`]).
pub(super) fn modal_ic(
    ctx: &Ctx,
    up2: &[Point],
    down2: &[Point],
    s: &RunSettings,
    out: &mut Output,
) -> Result<(), ReproError> {
    let deg = |d: f64| d.to_radians();
    let band = |i: usize| (21.0..=26.0).contains(&ctx.pct(ctx.speeds[i]));
    let idx: Vec<usize> = (0..ctx.speeds.len())
        .filter(|&i| i % 4 == 0 || band(i))
        .collect();
    let mut jobs = Vec::new();
    let mut meta = Vec::new();
    for &i in &idx {
        for (mode, (f, x0)) in modal_states(ctx, ctx.speeds[i])?.into_iter().enumerate() {
            jobs.push((ctx.speeds[i], x0));
            meta.push((i, mode, f));
        }
    }
    // γ drives the detector, β is observed too (as in the scenario ii sweeps).
    let fp = vec![Freeplay::symmetric(3, deg(0.4))];
    let case = ctx.case(fp.clone(), vec![3, 2], ctx.speeds[0]);
    let rs = RunSettings {
        t_max: MODAL_T_MAX,
        ..s.clone()
    };
    let pts = independent_runs(&case, Parameter::Airspeed, &jobs, &rs).map_err(sweep_err)?;
    let mut data = String::from(
        "speed_m_s,V_over_VF_pct,mode,mode_freq_hz,class,n_extremes_gamma,max_abs_gamma_deg,f1_hz,new_lco\n",
    );
    let mut summary =
        String::from("speed_m_s,V_over_VF_pct,n_runs,n_distinct_lcos,n_mirror_pairs,n_new_lcos\n");
    let mut new_lcos: Vec<(usize, &Point)> = Vec::new();
    let mut mirrored: Vec<f64> = Vec::new();
    for &i in &idx {
        let v = ctx.speeds[i];
        let mut distinct: Vec<Vec<Vec<f64>>> = Vec::new();
        let mut n_new = 0usize;
        for (p, &(_, mode, f)) in pts.iter().zip(&meta).filter(|(_, m)| m.0 == i) {
            let is_lco = p.class == Classification::Lco;
            let new = is_lco && !on_branch(&up2[i], p) && !on_branch(&down2[i], p);
            let sg = signature(p);
            if is_lco && !distinct.iter().any(|d| same_signature(d, &sg)) {
                distinct.push(sg);
                if new {
                    n_new += 1;
                    new_lcos.push((i, p));
                }
            }
            data.push_str(&format!(
                "{v},{},{mode},{f},{:?},{},{},{},{}\n",
                ctx.pct(v),
                p.class,
                p.extremes.first().map_or(0, |e| e.len()),
                amplitude(p, 0).unwrap_or(f64::NAN),
                p.f1_hz,
                u8::from(new)
            ));
        }
        let pairs = distinct
            .iter()
            .enumerate()
            .filter(|(k, d)| {
                distinct[k + 1..]
                    .iter()
                    .any(|e| same_signature(e, &mirror(d)))
            })
            .count();
        if pairs > 0 {
            mirrored.push(ctx.pct(v));
        }
        summary.push_str(&format!(
            "{v},{},{},{},{pairs},{n_new}\n",
            ctx.pct(v),
            meta.iter().filter(|m| m.0 == i).count(),
            distinct.len()
        ));
        out.records.push(record(
            &format!("A3.ch5.ii.modal_ic.n_distinct_lcos.V{v:.2}"),
            "§5.3.2 (ours: LCOs from the modal ICs, 200 s runs, distinct to 1e-6 rad, mirror images counted separately)",
            None,
            distinct.len() as f64,
            "-",
        )?);
    }
    let extra_21_26 = new_lcos.iter().any(|&(i, _)| band(i));
    out.records.push(record(
        "A3.ch5.ii.modal_ic.extra_lco_found_21_26",
        "§5.3.2 (\"a different LCO present in 21 % < V/V_F < 26 % not identified in any of those branches\"; 1 = found)",
        Some(1.0),
        f64::from(u8::from(extra_21_26)),
        "-",
    )?);
    let mut speeds_new: Vec<usize> = new_lcos.iter().map(|&(i, _)| i).collect();
    speeds_new.dedup();
    out.records.push(record(
        "A3.ch5.ii.modal_ic.n_speeds_with_new_lco",
        "§5.3.2 (ours: modal-IC speeds with an LCO on neither sweep branch nor its mirror)",
        None,
        speeds_new.len() as f64,
        "-",
    )?);
    if let Some(&(i, p)) = new_lcos.iter().find(|&&(i, _)| band(i)) {
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.V_over_VF",
            "§5.3.2 (ours: lowest speed of the band with a new LCO)",
            None,
            ctx.pct(ctx.speeds[i]),
            "%",
        )?);
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.f1_hz",
            "§5.3.2 (ours: its fundamental frequency)",
            None,
            p.f1_hz,
            "Hz",
        )?);
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.gamma_amp_deg",
            "§5.3.2 (ours: its largest |gamma| inversion point)",
            None,
            amplitude(p, 0).unwrap_or(f64::NAN),
            "deg",
        )?);
    }

    // §5.3.2–5.3.3 read-outs: the band's upper edge, a second missed range (Fig. 43b, ~70 %),
    // and where mirror-image LCO pairs occur.
    if let Some(hi) = new_lcos
        .iter()
        .filter(|&&(i, _)| band(i))
        .map(|&(i, _)| ctx.pct(ctx.speeds[i]))
        .reduce(f64::max)
    {
        out.records.push(record(
            "A3.ch5.ii.modal_ic.extra_lco_21_26.V_over_VF_hi",
            "§5.3.2 (\"a different LCO present in 21 % < V/V_F < 26 %\"; highest band speed with a new LCO, every grid speed of the band searched)",
            Some(26.0),
            hi,
            "%",
        )?);
    }
    out.records.push(claim(
        "A3.ch5.ii.modal_ic.new_lco_outside_21_26_found",
        "§5.3.2 (Fig. 43: missed LCOs in \"two different ranges for scenario ii.\", the second near 70 %; a new LCO at a modal-IC speed outside 21–26 %)",
        new_lcos.iter().any(|&(i, _)| !band(i)),
    )?);
    for (id, t, v, what) in [
        ("from", 27.6, mirrored.first(), "lowest"),
        ("up_to", 55.4, mirrored.last(), "highest"),
    ] {
        if let Some(&v) = v {
            out.records.push(record(
                &format!("A3.ch5.ii.modal_ic.mirror_lco_pairs_{id}_V_over_VF"),
                &format!("§5.3.3 (mirror-image LCOs \"particularly for phase portraits from V/V_F = 27.6 % to V = V_F3^γ\" = 55.4 %; {what} modal-IC speed with a mirror pair)"),
                Some(t),
                v,
                "%",
            )?);
        }
    }

    let branch = |b: &[Point]| -> Vec<(f64, f64)> {
        b.iter()
            .filter(|p| !matches!(p.class, Classification::Divergent | Classification::Decay))
            .flat_map(|p| {
                p.extremes[0]
                    .iter()
                    .map(move |e| (ctx.pct(p.value), e.to_degrees()))
            })
            .collect()
    };
    let new_pts: Vec<(f64, f64)> = new_lcos
        .iter()
        .flat_map(|&(i, p)| {
            p.extremes[0]
                .iter()
                .map(move |e| (ctx.pct(ctx.speeds[i]), e.to_degrees()))
        })
        .collect();
    let title = "Fig. 43/45: scenario ii, gamma inversion points with new LCOs from modal ICs";
    let svg = scatter_svg(
        title,
        "V/V_F [%]",
        "gamma [deg]",
        &[
            ("increasing".into(), branch(up2)),
            ("decreasing".into(), branch(down2)),
            ("modal IC, new LCO".into(), new_pts),
        ],
    )
    .map_err(plot_err(title))?;
    out.files
        .push(("figures/ch5_fig43_ii_modal_ic.svg".into(), svg.into_bytes()));

    // Fig. 43a: phase portraits (γ, γ̇) at the band speed with a new LCO nearest 25 % V_F:
    // both sweep branches and the new LCOs, 1 s from each run's final state.
    let near25 = new_lcos
        .iter()
        .filter(|&&(i, _)| band(i))
        .map(|&(i, _)| i)
        .min_by(|&a, &b| {
            (ctx.pct(ctx.speeds[a]) - 25.0)
                .abs()
                .total_cmp(&(ctx.pct(ctx.speeds[b]) - 25.0).abs())
        });
    if let Some(i) = near25 {
        let v = ctx.speeds[i];
        let (kg, vg) = (ctx.index(3)?, ctx.rate(3)?);
        let section = Section {
            surface: henon::Surface::coordinate(vg, 0.0)
                .map_err(|e| ReproError::Integration(e.to_string()))?,
            direction: henon::Direction::Both,
        };
        let ss = SectionSettings {
            t_end: 1.0,
            t_from: 0.0,
            sample_dt: Some(1e-3),
            ..Default::default()
        };
        let case = ctx.case(fp, vec![3, 2], v);
        let mut curves = Vec::new();
        let mut starts: Vec<(String, &Point)> = vec![
            (format!("increasing ({:?})", up2[i].class), &up2[i]),
            (format!("decreasing ({:?})", down2[i].class), &down2[i]),
        ];
        for (k, &(_, p)) in new_lcos.iter().filter(|&&(j, _)| j == i).enumerate() {
            starts.push((format!("modal IC, new LCO {}", k + 1), p));
        }
        for (label, p) in starts {
            let run = run_section(&case, &p.x_end, &section, &ss).map_err(sweep_err)?;
            curves.push((
                label,
                phase_portrait(&run, kg, vg, 180.0 / std::f64::consts::PI),
            ));
        }
        let title = format!(
            "Fig. 43a: scenario ii, phase portraits at V/V_F = {:.1} %",
            ctx.pct(v)
        );
        let svg = figures::line_plot_svg(
            &title,
            "gamma [deg]",
            "gamma' [deg/s]",
            &curves,
            false,
            false,
        )
        .map_err(plot_err(&title))?;
        out.files.push((
            "figures/ch5_fig43a_ii_phase_portraits.svg".into(),
            svg.into_bytes(),
        ));
    }
    out.files
        .push(("data/ch5_ii_modal_ic_runs.csv".into(), data.into_bytes()));
    out.files.push((
        "data/ch5_ii_modal_ic_summary.csv".into(),
        summary.into_bytes(),
    ));
    Ok(())
}
