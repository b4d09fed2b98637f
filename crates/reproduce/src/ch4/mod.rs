//! `ch4`: describing functions and the equivalent linearization technique — thesis chapter 4
//! (§4.1.2 Fig. 19–21, §4.2.1 Fig. 26–30, §4.2.2 and §4.3 Fig. 33–35; App. C).
//!
//! **Systems.** A1 and A2 (presets, default Roger fit), freeplay `δ = 0.5°` on β (DOF 2).
//!
//! **Classic ELT** ([`freqdomain::classic_elt`]): 100 values `p = i/101`, each linear
//! equivalent system swept with MAC tracking (A1: 0.5–60 m/s, A2: 0.5–25 m/s, 0.5 m/s steps),
//! every `g = 0` crossing refined to 1e-6 m/s, mapped to `U₁` by the inverse of Eq. 16; branch
//! points carry their LCO stability (`∂g/∂p < 0`) and whether every other mode is stable.
//!
//! **Time domain** (reference): the exact piecewise-affine propagator
//! ([`henon::ExactAffine`], Δt = 2e-3 s) from `β⁰ = 1°` until the LCO detector (Eq. 15) fires,
//! then 8 whole periods sampled 256 times per period; `U_n` by direct quadrature of the Fourier
//! integrals ([`freqdomain::fourier`], no FFT).
//!
//! **Fig. 21 (A1) and Fig. 30 (A2), time-domain part**: a decreasing airspeed sweep
//! ([`studies::sweep::sweep`], each point from the previous one's final state, exact propagator,
//! Δt = 1e-3 s, up to 70 s per point, U₁…U₆ from the steady window; A1 57 → 2 m/s in 1 m/s
//! steps, A2 18.5 → 2 m/s in 0.5 m/s steps) next to the ELT/DF branches and HB3 along them; at
//! every time-domain LCO speed the ELT root of the same mode (nearest in frequency, within
//! 10 %) is compared: `{A1.fig21, A2.fig30}.max_rel_diff_{U1,f}_df_vs_td`.
//!
//! **Fig. 35**: decreasing time-domain sweeps over 45, 40, …, 15 m/s with freeplay and
//! friction `C ∈ {0, 1.25, 2.5, 3.75, 5}·10⁻³` N m/m on β, with the stick friction model
//! ([`dynsys::FrictionModel::Stick`]): the thesis' slip-only Eq. 2 chatters at a finite step
//! (docs/theory/time-integration.md), so its time-domain reference is not reproducible as
//! such. Against them the iterative ELT of the same C, interpolated in V along the branch of
//! the time-domain LCO's mode: `A1.fig35.C{c}.V{v}.U1_deg.{td,elt}`.
//!
//! **A2 at 0.44 V_F** (Fig. 26–27): as shared/SPEC-NOTES.md explains, the thesis' k̂ = 0.097584
//! Nm/rad/m is Eq. 16 at the first-harmonic amplitude of the time-domain LCO; we compute it the
//! same way (`V = 0.44·V_F` with our V_F) and report the ELT root at that speed beside it.
//!
//! **HB3** ([`freqdomain::hb3`]): Newton (ε = 1e-10) with natural continuation in `p` on the
//! branch continuing the classic DF. **Iterative ELT** ([`freqdomain::iterative_elt`]): A1 with
//! `C = 0` and the four torques of [`FRICTION`] (§4.3), `ΔV = 0.5` m/s, `ε = 1e-6` rad/s, 50
//! iterations.
//!
//! Modules: `td` (the time-domain reference), `a2_sweeps` (A2 sweeps both directions,
//! Fig. 30–32), `elt` (classic ELT, DF and HB3 against the
//! time domain), `friction` (iterative ELT with friction).

mod a2_sweeps;
pub(crate) mod elt;
mod friction;
mod td;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Direction, SweepSettings};
use freqdomain::{
    amplitude_ratio, classic_elt, hb3, iterative_elt_torques, roots_at_speed, stiffness_ratio,
    EltSettings, IterativeElt, IterativeSettings, NewtonSettings,
};
use studies::progress::Progress;

use super::linear::figure;
use super::{push_figure as svg, record as rec, Output, ReproError};
use figures::{line_plot_svg, vgf_svg_grid, Plot, Series};
use studies::sweep::Point;

use elt::{branch_figures, branch_records, elt_csv, fig27, nearest_root, td_vs_df_figure};
use friction::fig35;
use td::td_speed_sweep;
pub use td::{time_domain_lco, TdLco};

/// Freeplay half gap of every case \[deg\] (§4.3).
pub const DELTA_DEG: f64 = 0.5;

/// Friction torques of the iterative ELT [N m/m] (§4.3, Fig. 33–35: the thesis shows 1.25e-3
/// and 3.75e-3; 2.5e-3 and 5e-3 are the other levels of its Fig. 14).
pub const FRICTION: [f64; 4] = [1.25e-3, 2.5e-3, 3.75e-3, 5e-3];

/// Speeds of the Fig. 35 time-domain runs with friction [m/s] (one decreasing sweep per C).
pub const FIG35_SPEEDS: [f64; 7] = [45.0, 40.0, 35.0, 30.0, 25.0, 20.0, 15.0];

/// A1 decreasing time-domain airspeed sweep of Fig. 21 [m/s]: 57, 56, …, 2.
pub fn fig21_speeds() -> Vec<f64> {
    (2..=57).rev().map(f64::from).collect()
}

/// A2 decreasing time-domain airspeed sweep of Fig. 30 [m/s]: 18.5, 18, …, 2.
pub fn fig30_speeds() -> Vec<f64> {
    (4..=37).rev().map(|i| 0.5 * f64::from(i)).collect()
}

/// Speeds of the A1 DF / time-domain comparison [m/s] (single-harmonic LCOs).
pub const A1_TD_SPEEDS: [f64; 6] = [20.0, 25.0, 30.0, 35.0, 40.0, 44.0];

/// Sweep step of every ELT sweep [m/s] (before refinement).
pub const SPEED_STEP: f64 = 0.5;

fn model(preset: Preset) -> Result<AeroelasticModel, ReproError> {
    let s = TypicalSection::new(preset.params()).map_err(dynsys::DynError::from)?;
    Ok(AeroelasticModel::from_section(&s, &AeroConfig::default())?)
}

fn sweep(v_min: f64, v_max: f64) -> SweepSettings {
    let n = ((v_max - v_min) / SPEED_STEP).round() as usize + 1;
    SweepSettings::new(v_min, v_max, n)
}

fn fq(e: freqdomain::FreqError) -> ReproError {
    match e {
        freqdomain::FreqError::Model(m) => ReproError::Model(m),
        other => ReproError::Integration(format!("frequency domain: {other}")),
    }
}

/// Runs the target.
pub fn run(progress: &dyn Progress) -> Result<Output, ReproError> {
    let mut out = Output::default();
    let delta = DELTA_DEG.to_radians();
    let a1 = model(Preset::A1)?;
    let a2 = model(Preset::A2)?;

    // The long computations are independent: the iterative ELT (Fig. 33–35, parallel over p)
    // and the time-domain chains of Fig. 21, 30 and 35 (each sequential, §3.3) run together;
    // the sections below consume them in this order.
    progress
        .stage("iterative ELT (100 p × 5 torques) and the time-domain sweeps of Fig. 21, 30, 35");
    let torques: Vec<f64> = [0.0].iter().chain(FRICTION.iter()).copied().collect();
    let (td_chains, iterative) = {
        use rayon::prelude::*;
        let fig21 = fig21_speeds();
        let fig30 = fig30_speeds();
        let mut jobs: Vec<(&AeroelasticModel, &[f64], Option<f64>)> =
            vec![(&a1, &fig21, None), (&a2, &fig30, None)];
        for &c in &torques {
            jobs.push((&a1, &FIG35_SPEEDS, (c > 0.0).then_some(c)));
        }
        let s = IterativeSettings::new(2, delta, 0.0, 0.5, 55.0, SPEED_STEP);
        rayon::join(
            || {
                jobs.par_iter()
                    .map(|(m, v, c)| td_speed_sweep(m, v, *c))
                    .collect::<Result<Vec<_>, _>>()
            },
            || iterative_elt_torques(&a1, &s, &torques),
        )
    };
    let mut td_chains = td_chains?.into_iter();
    let (fig21_pts, fig30_pts) = match (td_chains.next(), td_chains.next()) {
        (Some(a), Some(b)) => (a, b),
        _ => {
            return Err(ReproError::Integration(
                "a chapter-4 sweep is missing".into(),
            ))
        }
    };
    let fig35_pts: Vec<Vec<Point>> = td_chains.collect();
    let runs: Vec<(f64, IterativeElt)> = torques
        .iter()
        .copied()
        .zip(iterative.map_err(fq)?)
        .collect();

    // ---- A1: nominal flutter, classic ELT (Fig. 20–21).
    progress.stage("A1: nominal flutter and classic ELT (100 p values, 0.5–60 m/s)");
    let a1_fa = a1.flutter_analysis(&sweep(0.5, 60.0), 1e-6)?;
    let a1_in = a1
        .with_zero_stiffness(&[2])?
        .flutter_analysis(&sweep(0.5, 60.0), 1e-6)?;
    let a1_elt = classic_elt(&a1, &EltSettings::new(2, sweep(0.5, 60.0))).map_err(fq)?;
    branch_records(&mut out, "A1", &a1_elt)?;
    svg(
        &mut out,
        "fig20_A1_vgf_kbeta0_and_kbeta.svg",
        vgf_svg_grid(
            &[
                figure("A1, k_hat = k_beta (nominal)", &a1_fa),
                figure("A1, k_hat = 0 (inside the freeplay)", &a1_in),
            ],
            2,
        ),
    )?;
    branch_figures(&mut out, "A1", "fig20", &a1_elt, delta)?;
    out.files.push((
        "data/A1_elt.csv".into(),
        elt_csv(&a1_elt, delta).into_bytes(),
    ));

    // ---- A1: DF against the time domain where the LCO is single-harmonic (Fig. 21).
    progress.stage("A1: DF roots against time-domain LCOs (exact propagator)");
    let mut csv = String::from("speed_m_s,td_u1_deg,td_u3_over_u1,td_f_hz,td_extremes_per_period,df_u1_deg,df_f_hz,df_p,df_stable,df_others_stable\n");
    for &v in &A1_TD_SPEEDS {
        let Some(td) = time_domain_lco(&a1, v)? else {
            continue;
        };
        let roots = roots_at_speed(&a1, 2, v, 1e-3, 0.995, 200, 1e-10).map_err(fq)?;
        let Some(r) = nearest_root(&roots, td.freq_hz) else {
            continue;
        };
        let single = td.extremes_per_period == 2 && td.u3 < 0.05 * td.u1;
        let df_u1 = (delta * r.u1_over_delta).to_degrees();
        csv.push_str(&format!(
            "{v},{},{},{},{},{df_u1},{},{},{},{}\n",
            td.u1.to_degrees(),
            td.u3 / td.u1,
            td.freq_hz,
            td.extremes_per_period,
            r.freq_hz,
            r.p,
            r.stable(),
            r.others_stable
        ));
        if !single {
            continue;
        }
        let src = "Fig. 21 (DF vs time domain, ours)";
        let vs = format!("V{v}");
        out.records.push(rec(
            &format!("A1.df_vs_td.U1_deg.{vs}"),
            src,
            None,
            df_u1,
            "deg",
        )?);
        out.records.push(rec(
            &format!("A1.td.U1_deg.{vs}"),
            src,
            None,
            td.u1.to_degrees(),
            "deg",
        )?);
        out.records.push(rec(
            &format!("A1.df_vs_td.U1_rel_diff.{vs}"),
            src,
            None,
            (df_u1 - td.u1.to_degrees()) / td.u1.to_degrees(),
            "-",
        )?);
        out.records.push(rec(
            &format!("A1.df_vs_td.f_Hz.{vs}"),
            src,
            None,
            r.freq_hz,
            "Hz",
        )?);
        out.records.push(rec(
            &format!("A1.td.f_Hz.{vs}"),
            src,
            None,
            td.freq_hz,
            "Hz",
        )?);
        out.records.push(rec(
            &format!("A1.df_vs_td.root_observable.{vs}"),
            src,
            None,
            if r.observable() { 1.0 } else { 0.0 },
            "bool",
        )?);
    }
    out.files
        .push(("data/A1_df_vs_td.csv".into(), csv.into_bytes()));
    progress.stage("A1: Fig. 21, decreasing time-domain airspeed sweep against the ELT/DF and HB3");
    let vf1 = crate::linear::nominal_flutter(Preset::A1, "A1.V_F")?.speed;
    td_vs_df_figure(&mut out, "A1", "fig21", &a1, &a1_elt, fig21_pts, delta, vf1)?;

    // ---- A2: nominal flutter, ELT (Fig. 28), the 0.44 V_F case (Fig. 26–27).
    progress.stage("A2: classic ELT, time domain at 0.44 V_F (V_F from the linear target)");
    let vf2 = crate::linear::nominal_flutter(Preset::A2, "A2.V_F")?.speed;
    let a2_elt = classic_elt(&a2, &EltSettings::new(2, sweep(0.5, 25.0))).map_err(fq)?;
    branch_records(&mut out, "A2", &a2_elt)?;
    branch_figures(&mut out, "A2", "fig28", &a2_elt, delta)?;
    out.files.push((
        "data/A2_elt.csv".into(),
        elt_csv(&a2_elt, delta).into_bytes(),
    ));
    progress.stage("A2: Fig. 30, decreasing time-domain airspeed sweep against the ELT/DF and HB3");
    td_vs_df_figure(&mut out, "A2", "fig30", &a2, &a2_elt, fig30_pts, delta, vf2)?;
    let v44 = 0.44 * vf2;
    let td = time_domain_lco(&a2, v44)?.ok_or_else(|| ReproError::Missing {
        id: "A2.k_hat_at_0.44VF".into(),
        why: format!("no time-domain LCO at {v44} m/s"),
    })?;
    let k_beta = a2.hinge_stiffness()[2];
    let p_td = stiffness_ratio(td.u1 / delta).map_err(fq)?;
    let src = "Fig. 26–27";
    out.records.push(rec(
        "A2.k_hat_at_0.44VF",
        src,
        Some(0.097584),
        k_beta * p_td,
        "Nm/rad/m",
    )?);
    out.records
        .push(rec("A2.f1_at_0.44VF", src, Some(3.50), td.freq_hz, "Hz")?);
    out.records.push(rec(
        "A2.td.U1_deg_at_0.44VF",
        "Fig. 27 (ours)",
        None,
        td.u1.to_degrees(),
        "deg",
    )?);
    out.records.push(rec(
        "A2.td.U3_deg_at_0.44VF",
        "Fig. 27 (ours)",
        None,
        td.u3.to_degrees(),
        "deg",
    )?);
    out.records
        .push(rec("A2.td.p_at_0.44VF", "Fig. 26 (ours)", None, p_td, "-")?);
    let roots = roots_at_speed(&a2, 2, v44, 1e-3, 0.995, 200, 1e-10).map_err(fq)?;
    let root = nearest_root(&roots, td.freq_hz).ok_or_else(|| ReproError::Missing {
        id: "A2.k_hat_at_0.44VF.elt_root".into(),
        why: format!("no ELT root at {v44} m/s"),
    })?;
    let src = "Fig. 26–27 (ELT root, ours)";
    out.records.push(rec(
        "A2.k_hat_at_0.44VF.elt_root",
        src,
        Some(0.097584),
        k_beta * root.p,
        "Nm/rad/m",
    )?);
    out.records.push(rec(
        "A2.f_at_0.44VF.elt_root",
        src,
        Some(3.50),
        root.freq_hz,
        "Hz",
    )?);
    out.records.push(rec(
        "A2.U1_deg_at_0.44VF.elt_root",
        src,
        None,
        (delta * root.u1_over_delta).to_degrees(),
        "deg",
    )?);
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    out.records.push(rec(
        "A2.elt_root_at_0.44VF.stable",
        src,
        None,
        flag(root.stable()),
        "bool",
    )?);
    out.records.push(rec(
        "A2.elt_root_at_0.44VF.others_stable",
        src,
        None,
        flag(root.others_stable),
        "bool",
    )?);
    let hb = hb3::universal_curves(&[root.p], &NewtonSettings::default()).map_err(fq)?;
    if let Some(h) = hb.first().filter(|h| h.stop == hb3::NewtonStop::Converged) {
        let src = "Fig. 27 (HB3 at the ELT root, ours)";
        out.records.push(rec(
            "A2.hb3.U1_deg_at_0.44VF",
            src,
            None,
            (delta * h.u1).to_degrees(),
            "deg",
        )?);
        out.records.push(rec(
            "A2.hb3.U3_deg_at_0.44VF",
            src,
            None,
            (delta * h.u3).to_degrees(),
            "deg",
        )?);
        fig27(
            &mut out,
            &a2,
            v44,
            &td,
            delta * root.u1_over_delta,
            (delta * h.u1, delta * h.u3),
        )?;
    }

    // ---- HB3 universal curves (Fig. 29) and along A2's branches (Fig. 30).
    progress.stage("HB3: universal curves by Newton continuation");
    let ps = freqdomain::elt::uniform_p(99);
    let curves = hb3::universal_curves(&ps, &NewtonSettings::default()).map_err(fq)?;
    let at_half = curves
        .iter()
        .find(|q| (q.p - 0.5).abs() < 1e-12)
        .ok_or_else(|| ReproError::Missing {
            id: "hb3.U1_over_delta_at_p0.5".into(),
            why: "p = 0.5 not on the grid".into(),
        })?;
    let src = "Fig. 29 (read-off not possible: thesis prints no number)";
    out.records.push(rec(
        "hb3.U1_over_delta_at_p0.5",
        src,
        None,
        at_half.u1,
        "-",
    )?);
    out.records.push(rec(
        "hb3.U3_over_delta_at_p0.5",
        src,
        None,
        at_half.u3,
        "-",
    )?);
    out.records.push(rec(
        "df.U1_over_delta_at_p0.5",
        "Eq. 16 / Fig. 19b",
        None,
        amplitude_ratio(0.5).map_err(fq)?,
        "-",
    )?);
    let worst = curves.iter().map(|q| q.residual).fold(0.0, f64::max);
    out.records.push(rec(
        "hb3.max_newton_residual",
        "Eq. 19 (ours)",
        None,
        worst,
        "-",
    )?);
    out.records.push(rec(
        "hb3.n_unconverged",
        "Eq. 19 (ours)",
        None,
        curves
            .iter()
            .filter(|q| q.stop != hb3::NewtonStop::Converged)
            .count() as f64,
        "count",
    )?);
    let mut csv = String::from("p,df_u1_over_delta,hb3_u1_over_delta,hb3_u3_over_delta,theta1,theta2,n_roots,residual,iterations\n");
    for q in &curves {
        let a = q.angles.unwrap_or(hb3::CrossingAngles {
            theta1: f64::NAN,
            theta2: f64::NAN,
            n_roots: 0,
        });
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            q.p,
            amplitude_ratio(q.p).map_err(fq)?,
            q.u1,
            q.u3,
            a.theta1,
            a.theta2,
            a.n_roots,
            q.residual,
            q.iterations
        ));
    }
    out.files
        .push(("data/hb3_universal_curves.csv".into(), csv.into_bytes()));
    let df_curve: Vec<(f64, f64)> = ps
        .iter()
        .map(|&p| (p, amplitude_ratio(p).unwrap_or(f64::NAN)))
        .collect();
    svg(
        &mut out,
        "fig19b_df.svg",
        line_plot_svg(
            "Fig. 19b: classic freeplay DF (Eq. 16)",
            "p = k_hat / k",
            "U1 / delta",
            &[
                ("classic DF".into(), df_curve.clone()),
                ("U1/delta = 1".into(), vec![(0.0, 1.0), (1.0, 1.0)]),
            ],
            false,
            true,
        ),
    )?;
    svg(
        &mut out,
        "fig29_hb3.svg",
        line_plot_svg(
            "Fig. 29: HB3 universal curves (Eq. 17)",
            "p = k_hat / k",
            "U_n / delta",
            &[
                ("classic DF U1/delta".into(), df_curve),
                (
                    "HB3 U1/delta".into(),
                    curves.iter().map(|q| (q.p, q.u1)).collect(),
                ),
                (
                    "HB3 U3/delta".into(),
                    curves.iter().map(|q| (q.p, q.u3)).collect(),
                ),
            ],
            false,
            true,
        ),
    )?;
    // Fig. 30: A2's observable branch points with DF U1 and HB3 U1, U3 at the same p.
    let hb_a2 =
        hb3::universal_curves(&a2_elt.settings.p_values, &NewtonSettings::default()).map_err(fq)?;
    let (mut df1, mut hb1, mut hb3s) = (Vec::new(), Vec::new(), Vec::new());
    for (j, pts) in a2_elt.per_p.iter().enumerate() {
        for q in pts.iter().filter(|q| q.observable()) {
            df1.push((q.speed / vf2, (delta * q.u1_over_delta).to_degrees()));
            hb1.push((q.speed / vf2, (delta * hb_a2[j].u1).to_degrees()));
            hb3s.push((q.speed / vf2, (delta * hb_a2[j].u3).to_degrees()));
        }
    }
    let sort = |v: &mut Vec<(f64, f64)>| v.sort_by(|a, b| a.0.total_cmp(&b.0));
    sort(&mut df1);
    sort(&mut hb1);
    sort(&mut hb3s);
    let mut td1 = vec![(v44 / vf2, td.u1.to_degrees())];
    let td3 = vec![(v44 / vf2, td.u3.to_degrees())];
    td1.sort_by(|a, b| a.0.total_cmp(&b.0));
    svg(
        &mut out,
        "fig30_A2_df_hb3_amplitudes.svg",
        // DF and HB3 run to U₁ → ∞ as p → 1 (V → V_F): clipped so that the LCOs of interest
        // (0.5–2°) are readable.
        Plot::new(
            "Fig. 30: A2 observable ELT branch, DF and HB3 amplitudes",
            "V / V_F",
            "U_n [deg]",
        )
        .subtitle(format!("A2 · control-surface freeplay ±{DELTA_DEG} deg"))
        .with(Series::new("DF U1", df1).may_diverge())
        .with(Series::new("HB3 U1", hb1).may_diverge())
        .with(Series::new("HB3 U3", hb3s).may_diverge())
        .with(Series::new("time domain U1 (0.44 V_F)", td1))
        .with(Series::new("time domain U3 (0.44 V_F)", td3))
        .svg(),
    )?;

    // ---- Iterative ELT (Fig. 33–35).
    progress.stage("A1: iterative ELT with friction (records and figures)");
    let mut csv = String::from(
        "torque,p,u1_deg,speed_m_s,freq_hz,direction,d_hat,xi_eq,iterations,converged\n",
    );
    let (mut f33, mut x34, mut d34, mut a35) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (c, r) in &runs {
        let src = "Fig. 33–34 (ours)";
        let tag = format!("A1.iterative.C{c:e}");
        out.records.push(rec(
            &format!("{tag}.n_converged"),
            src,
            None,
            r.points().filter(|q| q.converged).count() as f64,
            "count",
        )?);
        out.records.push(rec(
            &format!("{tag}.n_unconverged"),
            src,
            None,
            r.n_unconverged() as f64,
            "count",
        )?);
        // Fig. 33–34: "a single value of equivalent stiffness may present multiple marginally
        // stable conditions", "multiple pairs (V, f) for a single p … for V/V_F < 0.15".
        let multi = |below: f64| {
            r.per_p
                .iter()
                .filter(|pts| {
                    pts.iter()
                        .filter(|q| q.converged && q.speed < below * vf1)
                        .count()
                        >= 2
                })
                .count()
        };
        let max_per_p = r
            .per_p
            .iter()
            .map(|pts| pts.iter().filter(|q| q.converged).count())
            .max()
            .unwrap_or(0);
        let src_m = "Fig. 33–34 (\"multiple marginally stable conditions\" for one p; ours)";
        out.records.push(rec(
            &format!("{tag}.max_points_per_p"),
            src_m,
            None,
            max_per_p as f64,
            "count",
        )?);
        out.records.push(rec(
            &format!("{tag}.n_p_with_two_or_more_points_below_0.15VF"),
            src_m,
            None,
            multi(0.15) as f64,
            "count",
        )?);
        let (mut f, mut x, mut d, mut a) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for q in r.points() {
            csv.push_str(&format!(
                "{c},{},{},{},{},{:?},{},{},{},{}\n",
                q.p,
                q.u1.to_degrees(),
                q.speed,
                q.freq_hz,
                q.direction,
                q.d_hat,
                q.xi_eq,
                q.iterations,
                q.converged
            ));
            if q.converged {
                f.push((q.speed, q.freq_hz));
                x.push((q.speed, q.xi_eq));
                d.push((q.p, q.d_hat));
                a.push((q.speed, q.u1.to_degrees()));
            }
        }
        let label = if *c == 0.0 {
            "no friction".to_string()
        } else {
            format!("C = {c:e} Nm/m")
        };
        f33.push((label.clone(), f));
        if *c > 0.0 {
            x34.push((label.clone(), x));
            d34.push((label.clone(), d));
        }
        a35.push((label, a));
    }
    out.files
        .push(("data/A1_iterative_elt.csv".into(), csv.into_bytes()));
    // Scatter-like figures: points in scan order of each p, so lines are dropped by NaN breaks.
    let scatter = |v: Vec<(String, Vec<(f64, f64)>)>| -> Vec<(String, Vec<(f64, f64)>)> {
        v.into_iter()
            .map(|(l, pts)| {
                (
                    l,
                    pts.into_iter()
                        .flat_map(|p| [p, (f64::NAN, f64::NAN)])
                        .collect(),
                )
            })
            .collect()
    };
    svg(
        &mut out,
        "fig33_A1_iterative_frequency.svg",
        line_plot_svg(
            "Fig. 33: A1 marginally stable conditions (iterative ELT)",
            "V_g=0 [m/s]",
            "f_g=0 [Hz]",
            &scatter(f33),
            false,
            false,
        ),
    )?;
    svg(
        &mut out,
        "fig34_A1_xi_eq.svg",
        line_plot_svg(
            "Fig. 34 (right): equivalent damping ratio",
            "V_g=0 [m/s]",
            "xi_eq",
            &scatter(x34),
            false,
            false,
        ),
    )?;
    svg(
        &mut out,
        "fig34_A1_d_hat.svg",
        line_plot_svg(
            "Fig. 34 (left): equivalent damping d_hat",
            "p = k_hat / k",
            "d_hat [N m s/rad/m]",
            &scatter(d34),
            false,
            false,
        ),
    )?;
    svg(
        &mut out,
        "fig35_A1_iterative_amplitude.svg",
        line_plot_svg(
            "Fig. 35: A1 LCO amplitude, iterative ELT",
            "V [m/s]",
            "U1 [deg]",
            &scatter(a35),
            false,
            false,
        ),
    )?;

    progress.stage("A1: Fig. 35, time-domain runs with friction against the iterative ELT");
    fig35(&mut out, &runs, fig35_pts)?;

    // Reference for the docs: how many A1 points lie beyond the RFA grid (k > 2).
    let beyond = a1_elt
        .points()
        .filter(|q| q.reduced_frequency > 2.0)
        .count();
    out.records.push(rec(
        "A1.elt.n_points_k_above_2",
        "RFA grid k <= 2 (ours)",
        None,
        beyond as f64,
        "count",
    )?);
    let destab = a1_elt
        .points()
        .filter(|q| q.direction == Direction::Destabilising)
        .count();
    out.records.push(rec(
        "A1.elt.n_destabilising",
        "ELT (ours)",
        None,
        destab as f64,
        "count",
    )?);
    // The A2 time-domain bifurcation study of §4.3 (Fig. 30–32 ids of issue 5).
    let td = a2_sweeps::a2_time_domain(progress)?;
    out.records.extend(td.records);
    out.files.extend(td.files);
    Ok(out)
}
