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
//! **A2 at 0.44 V_F** (Fig. 26–27): as shared/SPEC-NOTES.md explains, the thesis' k̂ = 0.097584
//! Nm/rad/m is Eq. 16 at the first-harmonic amplitude of the time-domain LCO; we compute it the
//! same way (`V = 0.44·V_F` with our V_F) and report the ELT root at that speed beside it.
//!
//! **HB3** ([`freqdomain::hb3`]): Newton (ε = 1e-10) with natural continuation in `p` on the
//! branch continuing the classic DF. **Iterative ELT** ([`freqdomain::iterative_elt`]): A1 with
//! `C = 1.25e-3` and `3.75e-3` N m/m (§4.3), `ΔV = 0.5` m/s, `ε = 1e-6` rad/s, 50 iterations.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{
    AeroPiecewise, AeroelasticModel, Direction, FlutterAnalysis, Freeplay, Nonlinearities,
    SweepSettings,
};
use freqdomain::fourier::harmonic_amplitude;
use freqdomain::{
    amplitude_ratio, classic_elt, hb3, iterative_elt, roots_at_speed, stiffness_ratio, Elt,
    EltSettings, IterativeElt, IterativeSettings, NewtonSettings,
};
use henon::{ExactAffine, Integrator, LcoSettings, Observer, Settings, StopReason};

use super::linear::figure;
use super::{Output, ReproError};
use crate::plot::{line_plot_svg, vgf_svg_grid};
use crate::report::Record;

/// Freeplay half gap of every case [deg] (§4.3).
pub const DELTA_DEG: f64 = 0.5;
/// Friction torques of the iterative ELT [N m/m] (§4.3, Fig. 33–35).
pub const FRICTION: [f64; 2] = [1.25e-3, 3.75e-3];
/// Speeds of the A1 DF / time-domain comparison [m/s] (single-harmonic LCOs).
pub const A1_TD_SPEEDS: [f64; 6] = [20.0, 25.0, 30.0, 35.0, 40.0, 44.0];
/// Sweep step of every ELT sweep [m/s] (before refinement).
pub const SPEED_STEP: f64 = 0.5;
/// Samples per period and periods of the Fourier quadrature of a time-domain LCO.
const SAMPLES_PER_PERIOD: usize = 256;
const PERIODS: usize = 8;

fn model(preset: Preset) -> Result<AeroelasticModel, ReproError> {
    let s = TypicalSection::new(preset.params()).map_err(dynsys::DynError::from)?;
    Ok(AeroelasticModel::from_section(&s, &AeroConfig::default())?)
}

fn sweep(v_min: f64, v_max: f64) -> SweepSettings {
    let n = ((v_max - v_min) / SPEED_STEP).round() as usize + 1;
    SweepSettings::new(v_min, v_max, n)
}

fn rec(
    id: &str,
    source: &str,
    thesis: Option<f64>,
    ours: f64,
    unit: &str,
) -> Result<Record, ReproError> {
    Ok(Record::new(id, source, thesis, ours, unit)?)
}

fn fq(e: freqdomain::FreqError) -> ReproError {
    match e {
        freqdomain::FreqError::Model(m) => ReproError::Model(m),
        other => ReproError::Integration(format!("frequency domain: {other}")),
    }
}

/// A time-domain LCO.
#[derive(Debug, Clone, Copy)]
pub struct TdLco {
    /// First-harmonic amplitude of β [rad].
    pub u1: f64,
    /// Third-harmonic amplitude of β [rad].
    pub u3: f64,
    /// Fundamental frequency [Hz].
    pub freq_hz: f64,
    /// Extremes of β per period.
    pub extremes_per_period: usize,
    /// Largest β of the period [rad].
    pub max: f64,
}

/// Runs the exact propagator on `m` at `speed` with freeplay δ on β from β⁰ = 1° to an LCO and
/// returns its harmonics (see the module doc); `None` when no LCO is detected within 300 s.
pub fn time_domain_lco(m: &AeroelasticModel, speed: f64) -> Result<Option<TdLco>, ReproError> {
    let henon = |e: henon::HenonError| ReproError::Integration(e.to_string());
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, DELTA_DEG.to_radians())],
        ..Default::default()
    };
    let sys = AeroPiecewise::new(m, speed, &nl)?;
    let k = m.displacement_index(2).ok_or_else(|| ReproError::Missing {
        id: "beta".into(),
        why: "beta is not a state".into(),
    })?;
    let rate = m.velocity_index(2).unwrap_or(k);
    let mut x0 = vec![0.0; m.n_states()];
    x0[k] = 1f64.to_radians();
    let obs = [Observer::extremes(k, rate)];
    let st = Settings::new(2e-3, 300.0)
        .map_err(henon)?
        .with_lco(LcoSettings::new(0, k))
        .with_event_recording(false);
    let out = ExactAffine::new(&sys)
        .map_err(henon)?
        .integrate(0.0, &x0, &st, &obs)
        .map_err(henon)?;
    let StopReason::Lco(r) = &out.stop else {
        return Ok(None);
    };
    let st = Settings::new(
        r.period / SAMPLES_PER_PERIOD as f64,
        out.t + PERIODS as f64 * r.period,
    )
    .map_err(henon)?
    .with_sampling(1)
    .with_event_recording(false);
    let o = ExactAffine::new(&sys)
        .map_err(henon)?
        .integrate(out.t, &out.x, &st, &[])
        .map_err(henon)?;
    let s: Vec<f64> = o
        .samples
        .iter()
        .take(SAMPLES_PER_PERIOD * PERIODS)
        .map(|q| q.x[k])
        .collect();
    Ok(Some(TdLco {
        u1: harmonic_amplitude(&s, PERIODS, 1).map_err(fq)?,
        u3: harmonic_amplitude(&s, PERIODS, 3).map_err(fq)?,
        freq_hz: r.frequency,
        extremes_per_period: r.extremes_per_period,
        max: r.max,
    }))
}

fn flutter_records(
    out: &mut Output,
    name: &str,
    fa: &FlutterAnalysis,
    source: &str,
    thesis: (f64, f64),
) -> Result<f64, ReproError> {
    let f = fa.flutter().ok_or_else(|| ReproError::Missing {
        id: format!("{name}.V_F"),
        why: "no destabilising crossing".into(),
    })?;
    out.records.push(rec(
        &format!("{name}.V_F"),
        source,
        Some(thesis.0),
        f.speed,
        "m/s",
    )?);
    out.records.push(rec(
        &format!("{name}.f_F"),
        source,
        Some(thesis.1),
        f.freq_hz,
        "Hz",
    )?);
    Ok(f.speed)
}

/// CSV of every ELT branch point.
fn elt_csv(elt: &Elt, delta: f64) -> String {
    let mut s = String::from(
        "branch,p,u1_over_delta,u1_deg,speed_m_s,freq_hz,direction,dg_dp,stable,others_stable,observable,reduced_frequency\n",
    );
    for b in &elt.branches {
        for q in &b.points {
            s.push_str(&format!(
                "{},{},{},{},{},{},{:?},{},{},{},{},{}\n",
                b.id,
                q.p,
                q.u1_over_delta,
                (delta * q.u1_over_delta).to_degrees(),
                q.speed,
                q.freq_hz,
                q.direction,
                q.dg_dp,
                q.stable,
                q.others_stable,
                q.observable(),
                q.reduced_frequency
            ));
        }
    }
    s
}

/// Series of `(V, y)` over every branch split by class (stable and observable / stable with
/// another mode unstable / unstable), runs separated by NaN so that lines do not jump.
fn class_series(
    elt: &Elt,
    y: impl Fn(&freqdomain::EltPoint) -> f64,
) -> Vec<(String, Vec<(f64, f64)>)> {
    let class = |q: &freqdomain::EltPoint| {
        if q.observable() {
            0
        } else if q.stable {
            1
        } else {
            2
        }
    };
    let names = [
        "stable, others stable (observable)",
        "stable, another mode unstable",
        "unstable LCO",
    ];
    (0..3)
        .map(|c| {
            let mut pts = Vec::new();
            for b in &elt.branches {
                for q in &b.points {
                    if class(q) == c {
                        pts.push((q.speed, y(q)));
                    } else if pts.last().is_some_and(|p: &(f64, f64)| p.0.is_finite()) {
                        pts.push((f64::NAN, f64::NAN));
                    }
                }
                pts.push((f64::NAN, f64::NAN));
            }
            (names[c].to_string(), pts)
        })
        .collect()
}

fn svg(
    out: &mut Output,
    name: &str,
    s: Result<String, crate::plot::PlotError>,
) -> Result<(), ReproError> {
    let s = s.map_err(|source| ReproError::Plot {
        name: name.into(),
        source,
    })?;
    out.files.push((format!("figures/{name}"), s.into_bytes()));
    Ok(())
}

fn branch_figures(
    out: &mut Output,
    tag: &str,
    fig: &str,
    elt: &Elt,
    delta: f64,
) -> Result<(), ReproError> {
    svg(
        out,
        &format!("{fig}_{tag}_elt_amplitude.svg"),
        line_plot_svg(
            &format!("{fig}: {tag} ELT LCO branches, delta = {DELTA_DEG} deg"),
            "V [m/s]",
            "U1 [deg]",
            &class_series(elt, |q| (delta * q.u1_over_delta).to_degrees()),
            false,
            false,
        ),
    )?;
    svg(
        out,
        &format!("{fig}_{tag}_elt_frequency.svg"),
        line_plot_svg(
            &format!("{fig}: {tag} ELT LCO frequency"),
            "V [m/s]",
            "f [Hz]",
            &class_series(elt, |q| q.freq_hz),
            false,
            false,
        ),
    )
}

fn branch_records(out: &mut Output, tag: &str, elt: &Elt) -> Result<(), ReproError> {
    let src = "ELT branches (ours)";
    out.records.push(rec(
        &format!("{tag}.elt.n_branches"),
        src,
        None,
        elt.branches.len() as f64,
        "count",
    )?);
    out.records.push(rec(
        &format!("{tag}.elt.n_points"),
        src,
        None,
        elt.points().count() as f64,
        "count",
    )?);
    for b in &elt.branches {
        let obs: Vec<&freqdomain::EltPoint> = b.points.iter().filter(|q| q.observable()).collect();
        if obs.is_empty() {
            continue;
        }
        let vmin = obs.iter().map(|q| q.speed).fold(f64::INFINITY, f64::min);
        let vmax = obs
            .iter()
            .map(|q| q.speed)
            .fold(f64::NEG_INFINITY, f64::max);
        let id = format!("{tag}.elt.branch{}", b.id);
        out.records.push(rec(
            &format!("{id}.observable.V_min"),
            src,
            None,
            vmin,
            "m/s",
        )?);
        out.records.push(rec(
            &format!("{id}.observable.V_max"),
            src,
            None,
            vmax,
            "m/s",
        )?);
    }
    Ok(())
}

/// The root of `roots` whose frequency is nearest `f` (the LCO's mode), observable or not.
fn nearest_root(roots: &[freqdomain::SpeedRoot], f: f64) -> Option<&freqdomain::SpeedRoot> {
    roots
        .iter()
        .min_by(|a, b| (a.freq_hz - f).abs().total_cmp(&(b.freq_hz - f).abs()))
}

/// Runs the target.
pub fn run(progress: &dyn Fn(&str)) -> Result<Output, ReproError> {
    let mut out = Output::default();
    let delta = DELTA_DEG.to_radians();

    // ---- A1: nominal flutter, classic ELT (Fig. 20–21).
    progress("A1: nominal flutter and classic ELT (100 p values, 0.5–60 m/s)");
    let a1 = model(Preset::A1)?;
    let a1_fa = a1.flutter_analysis(&sweep(0.5, 60.0), 1e-6)?;
    flutter_records(&mut out, "A1", &a1_fa, "Fig. 20", (47.09, 5.62))?;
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
    progress("A1: DF roots against time-domain LCOs (exact propagator)");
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

    // ---- A2: nominal flutter, ELT (Fig. 28), the 0.44 V_F case (Fig. 26–27).
    progress("A2: nominal flutter, classic ELT, time domain at 0.44 V_F");
    let a2 = model(Preset::A2)?;
    let a2_fa = a2.flutter_analysis(&sweep(0.5, 25.0), 1e-6)?;
    let vf2 = flutter_records(&mut out, "A2", &a2_fa, "§4.3", (18.70, 4.99))?;
    let a2_elt = classic_elt(&a2, &EltSettings::new(2, sweep(0.5, 25.0))).map_err(fq)?;
    branch_records(&mut out, "A2", &a2_elt)?;
    branch_figures(&mut out, "A2", "fig28", &a2_elt, delta)?;
    out.files.push((
        "data/A2_elt.csv".into(),
        elt_csv(&a2_elt, delta).into_bytes(),
    ));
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
    }

    // ---- HB3 universal curves (Fig. 29) and along A2's branches (Fig. 30).
    progress("HB3: universal curves by Newton continuation");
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
        line_plot_svg(
            "Fig. 30: A2 observable ELT branch, DF and HB3 amplitudes",
            "V / V_F",
            "U_n [deg]",
            &[
                ("DF U1".into(), df1),
                ("HB3 U1".into(), hb1),
                ("HB3 U3".into(), hb3s),
                ("time domain U1 (0.44 V_F)".into(), td1),
                ("time domain U3 (0.44 V_F)".into(), td3),
            ],
            false,
            false,
        ),
    )?;

    // ---- Iterative ELT (Fig. 33–35).
    progress("A1: iterative ELT with friction (two torques)");
    let mut runs: Vec<(f64, IterativeElt)> = Vec::new();
    for &c in [0.0].iter().chain(FRICTION.iter()) {
        let s = IterativeSettings::new(2, delta, c, 0.5, 55.0, SPEED_STEP);
        runs.push((c, iterative_elt(&a1, &s).map_err(fq)?));
    }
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
    Ok(out)
}
