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
//! ([`crate::sweep::sweep`], each point from the previous one's final state, exact propagator,
//! Δt = 1e-3 s, up to 70 s per point, U₁…U₆ from the steady window; A1 57 → 2 m/s in 1 m/s
//! steps, A2 18.5 → 2 m/s in 0.5 m/s steps) next to the ELT/DF branches and HB3 along them; at
//! every time-domain LCO speed the ELT root of the same mode (nearest in frequency, within
//! 10 %) is compared: `{A1.fig21, A2.fig30}.max_rel_diff_{U1,f}_df_vs_td`.
//!
//! **Fig. 35**: decreasing time-domain sweeps over 45, 40, …, 15 m/s with freeplay and
//! friction `C ∈ {0, 1.25, 2.5, 3.75, 5}·10⁻³` N m/m on β, with the stick friction model
//! ([`FrictionModel::Stick`]): the thesis' slip-only Eq. 2 chatters at a finite step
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

use crate::progress::Progress;
use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{
    AeroPiecewise, AeroelasticModel, Direction, FlutterAnalysis, Freeplay, Friction, FrictionModel,
    Nonlinearities, SweepSettings,
};
use freqdomain::fourier::harmonic_amplitude;
use freqdomain::{
    amplitude_ratio, classic_elt, hb3, iterative_elt_torques, roots_at_speed, stiffness_ratio, Elt,
    EltSettings, IterativeElt, IterativeSettings, NewtonSettings,
};
use henon::{ExactAffine, Integrator, LcoSettings, Observer, Settings, StopReason};

use super::linear::figure;
use super::{push_figure as svg, record as rec, Output, ReproError};
use crate::plot::{line_plot_svg, scatter_svg, vgf_svg_grid};
use crate::sweep::{sweep as td_sweep, Case, Classification, Parameter, Point};

/// Freeplay half gap of every case [deg] (§4.3).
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

/// A decreasing time-domain airspeed sweep ([`crate::sweep::sweep`], each point from the last
/// state of the previous one) of `m` with `δ = 0.5°` on β — and Coulomb friction `C` on β when
/// given, with the stick model ([`FrictionModel::Stick`], see docs/theory/time-integration.md:
/// the thesis' slip-only Eq. 2 chatters at a finite step) — from `β⁰ = 1°`, with
/// [`super::sweep_settings`] (exact propagator, Δt = 2e-3 s, up to 70 s per point, U₁…U₆ from
/// the steady window).
fn td_speed_sweep(
    m: &AeroelasticModel,
    speeds: &[f64],
    torque: Option<f64>,
) -> Result<Vec<Point>, ReproError> {
    let k = m.displacement_index(2).ok_or_else(|| ReproError::Missing {
        id: "beta".into(),
        why: "beta is not a state".into(),
    })?;
    let mut x0 = vec![0.0; m.n_states()];
    x0[k] = 1f64.to_radians();
    let case = Case {
        model: m.clone(),
        speed: speeds.first().copied().unwrap_or(0.0),
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, DELTA_DEG.to_radians())],
            frictions: torque
                .map(|c| vec![Friction { dof: 2, torque: c }])
                .unwrap_or_default(),
            friction_model: FrictionModel::Stick,
        },
        observe: vec![2],
    };
    td_sweep(
        &case,
        Parameter::Airspeed,
        speeds,
        &x0,
        &super::sweep_settings(),
        &|_, _| {},
    )
    .map_err(|e| ReproError::Integration(e.to_string()))
}

/// Fig. 27: one LCO period of A2 at 0.44 V_F over the phase θ — the time integration (exact
/// propagator, 200 s from β⁰ = 1°, last period from an upward zero crossing of β), HB3-ELT
/// `U₁ sin θ + U₃ sin 3θ` and the classic DF `U₁ sin θ` at the ELT root.
fn fig27(
    out: &mut Output,
    a2: &AeroelasticModel,
    v: f64,
    td: &TdLco,
    u1_df: f64,
    (u1_hb, u3_hb): (f64, f64),
) -> Result<(), ReproError> {
    let k = a2
        .displacement_index(2)
        .ok_or_else(|| ReproError::Missing {
            id: "beta".into(),
            why: "beta is not a state".into(),
        })?;
    let mut x0 = vec![0.0; a2.n_states()];
    x0[k] = 1f64.to_radians();
    let case = Case {
        model: a2.clone(),
        speed: v,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, DELTA_DEG.to_radians())],
            ..Default::default()
        },
        observe: vec![2],
    };
    let period = 1.0 / td.freq_hz;
    let h = super::beta_history(&case, &x0, 200.0, 200.0 - 3.0 * period, 1e-4)?;
    let start = h
        .windows(2)
        .position(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .ok_or_else(|| ReproError::Missing {
            id: "fig27".into(),
            why: "no upward zero crossing in the last periods".into(),
        })?;
    let t0 =
        h[start].0 - h[start].1 * (h[start + 1].0 - h[start].0) / (h[start + 1].1 - h[start].1);
    let theta = |t: f64| 360.0 * (t - t0) / period;
    let tdc: Vec<(f64, f64)> = h
        .iter()
        .filter(|q| (0.0..=360.0).contains(&theta(q.0)))
        .map(|q| (theta(q.0), q.1))
        .collect();
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (0..=360)
            .map(|d| (d as f64, f((d as f64).to_radians()).to_degrees()))
            .collect()
    };
    let title = format!(
        "Fig. 27: A2 LCO at V/V_F = 0.44 over one period (f = {:.3} Hz)",
        td.freq_hz
    );
    let svg = line_plot_svg(
        &title,
        "theta [deg]",
        "beta [deg]",
        &[
            ("time integration (exact)".to_string(), tdc),
            (
                "HB3-ELT: U1 sin θ + U3 sin 3θ".to_string(),
                curve(&|t| u1_hb * t.sin() + u3_hb * (3.0 * t).sin()),
            ),
            ("DF: U1 sin θ".to_string(), curve(&|t| u1_df * t.sin())),
        ],
        false,
        false,
    )
    .map_err(super::plot_err(&title))?;
    out.files.push((
        "figures/ch4_fig27_a2_lco_period.svg".into(),
        svg.into_bytes(),
    ));
    Ok(())
}

/// Whether a sweep point carries a steady oscillation with harmonics (LCO or quasi-periodic).
fn oscillates(p: &Point) -> bool {
    matches!(
        p.class,
        Classification::Lco | Classification::QuasiPeriodicOrChaotic
    ) && p.harmonics.first().is_some_and(|u| *u > 0.0)
}

/// Largest relative frequency difference for which a DF root is taken as the same mode as a
/// time-domain LCO (the A1 modes are 3–5 Hz, 5.6 Hz and 13–15.4 Hz apart).
const SAME_MODE_REL_F: f64 = 0.1;

/// Fig. 21 (A1) / Fig. 30 (A2): a decreasing time-domain airspeed sweep next to the ELT/DF
/// branches and HB3 along them. For every speed where the time domain finds an LCO, the ELT
/// root at that speed of the same mode (nearest in frequency, within [`SAME_MODE_REL_F`]) gives
/// the DF U₁ and f, and HB3 at the root's p the HB3 U₁, U₃; records
/// `{tag}.{fig}.max_rel_diff_U1_df_vs_td` and `…_f_df_vs_td` over those speeds.
fn td_vs_df_figure(
    out: &mut Output,
    tag: &str,
    fig: &str,
    m: &AeroelasticModel,
    elt: &Elt,
    pts: Vec<Point>,
    delta: f64,
    vf: f64,
) -> Result<(), ReproError> {
    // DF root of the same mode at each LCO speed.
    // The speeds are independent: their roots are found in parallel, in order.
    let rows = {
        use rayon::prelude::*;
        pts.par_iter()
            .map(|q| {
                if q.class != Classification::Lco {
                    return Ok((q, None));
                }
                let roots = roots_at_speed(m, 2, q.value, 1e-3, 0.995, 200, 1e-10).map_err(fq)?;
                let r = nearest_root(&roots, q.f1_hz)
                    .filter(|r| (r.freq_hz - q.f1_hz).abs() < SAME_MODE_REL_F * q.f1_hz)
                    .cloned();
                Ok((q, r))
            })
            .collect::<Result<Vec<_>, ReproError>>()?
    };
    // HB3 along the ELT grid and at every root p (one continuation over the merged grid).
    let mut grid: Vec<f64> = elt.settings.p_values.clone();
    grid.extend(rows.iter().filter_map(|(_, r)| r.as_ref().map(|r| r.p)));
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let hb = hb3::universal_curves(&grid, &NewtonSettings::default()).map_err(fq)?;
    let hb_at = |p: f64| {
        grid.binary_search_by(|g| g.total_cmp(&p))
            .ok()
            .map(|i| &hb[i])
            .filter(|h| h.stop == hb3::NewtonStop::Converged)
    };
    let deg = |x: f64| x.to_degrees();
    let mut csv = String::from(
        "speed_m_s,td_class,td_u1_deg,td_u2_deg,td_u3_deg,td_f1_hz,df_u1_deg,df_f_hz,df_p,df_stable,df_others_stable,hb3_u1_deg,hb3_u3_deg\n",
    );
    let (mut du, mut df, mut v_du, mut n) = (0.0f64, 0.0f64, f64::NAN, 0usize);
    // (V/V_F, |DF U₁ error|, |HB3 U₁ error|, |HB3 U₃ error|) relative to the time domain.
    type Errors = (f64, f64, f64, f64);
    let mut errs: Vec<Errors> = Vec::new();
    for (q, r) in &rows {
        let h = |i: usize| q.harmonics.get(i).copied().unwrap_or(f64::NAN);
        let (ru, rf, rp, rs, ro, h1, h3) = match r {
            Some(r) => {
                let hh = hb_at(r.p);
                (
                    deg(delta * r.u1_over_delta),
                    r.freq_hz,
                    r.p,
                    r.stable().to_string(),
                    r.others_stable.to_string(),
                    hh.map_or(f64::NAN, |h| deg(delta * h.u1)),
                    hh.map_or(f64::NAN, |h| deg(delta * h.u3)),
                )
            }
            None => (
                f64::NAN,
                f64::NAN,
                f64::NAN,
                String::new(),
                String::new(),
                f64::NAN,
                f64::NAN,
            ),
        };
        csv.push_str(&format!(
            "{},{:?},{},{},{},{},{ru},{rf},{rp},{rs},{ro},{h1},{h3}\n",
            q.value,
            q.class,
            deg(h(0)),
            deg(h(1)),
            deg(h(2)),
            q.f1_hz
        ));
        if r.is_some() {
            n += 1;
            let e = ((ru - deg(h(0))) / deg(h(0))).abs();
            if e > du {
                du = e;
                v_du = q.value;
            }
            df = df.max(((rf - q.f1_hz) / q.f1_hz).abs());
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            errs.push((q.value / vf, e, rel(h1, deg(h(0))), rel(h3, deg(h(2)))));
        }
    }
    out.files
        .push((format!("data/{tag}_{fig}_td_vs_df.csv"), csv.into_bytes()));
    let src = format!("{fig} (DF vs time domain, decreasing sweep, ours)");
    let n_lco = pts
        .iter()
        .filter(|q| q.class == Classification::Lco)
        .count();
    for (id, v, unit) in [
        ("n_td_lco", n_lco as f64, "count"),
        ("n_compared", n as f64, "count"),
        ("max_rel_diff_U1_df_vs_td", du, "-"),
        ("speed_of_max_rel_diff_U1", v_du, "m/s"),
        ("max_rel_diff_f_df_vs_td", df, "-"),
    ] {
        if n == 0 && id != "n_td_lco" && id != "n_compared" {
            continue;
        }
        out.records
            .push(rec(&format!("{tag}.{fig}.{id}"), &src, None, v, unit)?);
    }
    // §4.3: "the first harmonic is more accurately predicted by classic DF, especially for the
    // range V/V_F > 0.77"; HB3's U₃ is its extra information. Mean relative errors against the
    // time domain, over every compared speed and over V/V_F > 0.77.
    let mean = |sel: &dyn Fn(&Errors) -> f64, above: f64| -> Option<f64> {
        let v: Vec<f64> = errs
            .iter()
            .filter(|e| e.0 > above)
            .map(sel)
            .filter(|x| x.is_finite())
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let src = format!("{fig} / §4.3 (DF and HB3-ELT against the time domain, ours)");
    for (range, above) in [("", 0.0), (".above_0.77VF", 0.77)] {
        let (e_df, e_h1, e_h3) = (
            mean(&|e| e.1, above),
            mean(&|e| e.2, above),
            mean(&|e| e.3, above),
        );
        for (name, v) in [
            ("mean_rel_err_U1_df_vs_td", e_df),
            ("mean_rel_err_U1_hb3_vs_td", e_h1),
            ("mean_rel_err_U3_hb3_vs_td", e_h3),
        ] {
            if let Some(v) = v {
                out.records.push(rec(
                    &format!("{tag}.{fig}.{name}{range}"),
                    &src,
                    None,
                    v,
                    "-",
                )?);
            }
        }
        if let (Some(a), Some(b), "A2", ".above_0.77VF") = (e_df, e_h1, tag, range) {
            out.records.push(rec(
                "A2.fig30.df_more_accurate_U1_than_hb3.above_0.77VF",
                "§4.3 (\"first harmonic is more accurately predicted by classic DF, especially for V/V_F > 0.77\")",
                Some(1.0),
                if a < b { 1.0 } else { 0.0 },
                "bool",
            )?);
        }
    }
    // Figures: ELT branches by class, HB3 at the observable branch points, time domain.
    let td_line = |y: &dyn Fn(&Point) -> f64| -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = pts
            .iter()
            .map(|q| {
                if q.class == Classification::Lco {
                    (q.value, y(q))
                } else {
                    (f64::NAN, f64::NAN)
                }
            })
            .collect();
        v.reverse();
        v
    };
    let hb_series = |third: bool| -> Vec<(f64, f64)> {
        let mut v = Vec::new();
        for b in &elt.branches {
            for q in b.points.iter().filter(|q| q.observable()) {
                if let Some(h) = hb_at(q.p) {
                    v.push((q.speed, deg(delta * if third { h.u3 } else { h.u1 })));
                }
            }
            v.push((f64::NAN, f64::NAN));
        }
        v
    };
    let mut amp = class_series(elt, |q| deg(delta * q.u1_over_delta));
    amp.push(("HB3 U1 (observable ELT points)".into(), hb_series(false)));
    amp.push(("HB3 U3 (observable ELT points)".into(), hb_series(true)));
    amp.push((
        "time domain U1".into(),
        td_line(&|q| deg(q.harmonics.first().copied().unwrap_or(f64::NAN))),
    ));
    amp.push((
        "time domain U3".into(),
        td_line(&|q| deg(q.harmonics.get(2).copied().unwrap_or(f64::NAN))),
    ));
    svg(
        out,
        &format!("{fig}_{tag}_td_vs_df_amplitude.svg"),
        line_plot_svg(
            &format!("{fig}: {tag} LCO amplitude, ELT/DF, HB3 and time domain (decreasing V)"),
            "V [m/s]",
            "U_n [deg]",
            &amp,
            false,
            false,
        ),
    )?;
    let mut fr = class_series(elt, |q| q.freq_hz);
    fr.push(("time domain f1".into(), td_line(&|q| q.f1_hz)));
    svg(
        out,
        &format!("{fig}_{tag}_td_vs_df_frequency.svg"),
        line_plot_svg(
            &format!("{fig}: {tag} LCO frequency, ELT/DF and time domain"),
            "V [m/s]",
            "f [Hz]",
            &fr,
            false,
            false,
        ),
    )
}

/// `(U₁, f)` of the iterative ELT at speed `v` on the mode of frequency `f_ref` (within
/// [`SAME_MODE_REL_F`]): linear interpolation in V between converged points of consecutive p
/// values with the same direction that bracket `v`, or — across a fold in p, where the
/// destabilising and the stabilising crossing of the last p of the mode bracket `v` (the next
/// p has no crossing of that mode) — the U₁ of that p (the tip lies between it and the next
/// p, so this slightly underestimates U₁ there). Of several
/// candidates, the one whose frequency is nearest `f_ref`.
fn iterative_at_speed(r: &IterativeElt, v: f64, f_ref: f64) -> Option<(f64, f64)> {
    let close = |a: &freqdomain::IterativePoint, b: &freqdomain::IterativePoint| {
        (a.freq_hz - b.freq_hz).abs() < SAME_MODE_REL_F * a.freq_hz
            && (a.speed - v) * (b.speed - v) <= 0.0
            && a.speed != b.speed
    };
    let mut cands: Vec<(f64, f64)> = Vec::new();
    for (j, pts) in r.per_p.iter().enumerate() {
        for a in pts.iter().filter(|a| a.converged) {
            for b in pts.iter().filter(|b| b.converged) {
                let tip = r.per_p.get(j + 1).is_some_and(|next| {
                    !next.iter().any(|c| {
                        c.converged && (c.freq_hz - a.freq_hz).abs() < SAME_MODE_REL_F * a.freq_hz
                    })
                });
                if tip
                    && a.direction == Direction::Destabilising
                    && b.direction == Direction::Stabilising
                    && close(a, b)
                {
                    let t = (v - a.speed) / (b.speed - a.speed);
                    cands.push((a.u1, a.freq_hz + t * (b.freq_hz - a.freq_hz)));
                }
            }
            let Some(next) = r.per_p.get(j + 1) else {
                continue;
            };
            for b in next.iter().filter(|b| b.converged) {
                if a.direction == b.direction && close(a, b) {
                    let t = (v - a.speed) / (b.speed - a.speed);
                    cands.push((
                        a.u1 + t * (b.u1 - a.u1),
                        a.freq_hz + t * (b.freq_hz - a.freq_hz),
                    ));
                }
            }
        }
    }
    cands
        .into_iter()
        .filter(|c| (c.1 - f_ref).abs() < SAME_MODE_REL_F * f_ref)
        .min_by(|x, y| (x.1 - f_ref).abs().total_cmp(&(y.1 - f_ref).abs()))
}

/// Fig. 35: time-domain runs with freeplay and friction (decreasing sweeps over
/// [`FIG35_SPEEDS`], stick model) against the iterative ELT of the same C.
fn fig35(
    out: &mut Output,
    runs: &[(f64, IterativeElt)],
    td: Vec<Vec<Point>>,
) -> Result<(), ReproError> {
    let mut csv = String::from(
        "torque,speed_m_s,td_class,td_u1_deg,td_u3_deg,td_f1_hz,elt_u1_deg,elt_f_hz\n",
    );
    let (mut amp, mut fr) = (Vec::new(), Vec::new());
    let mut f_free: Vec<(f64, f64)> = Vec::new();
    for ((c, r), pts) in runs.iter().zip(td) {
        let label = if *c == 0.0 {
            "C = 0".to_string()
        } else {
            format!("C = {c:e}")
        };
        let (mut ta, mut tf, mut ea, mut ef) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for q in &pts {
            let v = q.value;
            let osc = oscillates(q);
            if *c == 0.0 && osc {
                f_free.push((v, q.f1_hz));
            }
            // The mode: the time-domain LCO's, else the friction-free LCO's at this speed.
            let f_ref = if osc {
                Some(q.f1_hz)
            } else {
                f_free.iter().find(|(w, _)| *w == v).map(|(_, f)| *f)
            };
            let e = f_ref.and_then(|f| iterative_at_speed(r, v, f));
            let u = |i: usize| q.harmonics.get(i).copied().unwrap_or(f64::NAN).to_degrees();
            let (eu, ev) = e.map_or((f64::NAN, f64::NAN), |(a, b)| (a.to_degrees(), b));
            csv.push_str(&format!(
                "{c},{v},{:?},{},{},{},{eu},{ev}\n",
                q.class,
                u(0),
                u(2),
                q.f1_hz
            ));
            let id = format!("A1.fig35.C{c:e}.V{v}.U1_deg");
            let src = "Fig. 35 (time domain: exact propagator, stick friction; ours)";
            if osc {
                out.records
                    .push(rec(&format!("{id}.td"), src, None, u(0), "deg")?);
                ta.push((v, u(0)));
                tf.push((v, q.f1_hz));
            }
            if e.is_some() {
                out.records.push(rec(
                    &format!("{id}.elt"),
                    "Fig. 35 (iterative ELT, interpolated in V; ours)",
                    None,
                    eu,
                    "deg",
                )?);
            }
        }
        for q in r.points().filter(|q| q.converged) {
            ea.push((q.speed, q.u1.to_degrees()));
            ef.push((q.speed, q.freq_hz));
        }
        amp.push((format!("iterative ELT, {label}"), ea));
        amp.push((format!("time domain, {label}"), ta));
        fr.push((format!("iterative ELT, {label}"), ef));
        fr.push((format!("time domain, {label}"), tf));
    }
    out.files.push((
        "data/A1_fig35_td_vs_iterative_elt.csv".into(),
        csv.into_bytes(),
    ));
    svg(
        out,
        "fig35_A1_iterative_vs_td_amplitude.svg",
        scatter_svg(
            "Fig. 35: A1 LCO amplitude, iterative ELT and time domain (stick friction)",
            "V [m/s]",
            "U1 [deg]",
            &amp,
        ),
    )?;
    svg(
        out,
        "fig35_A1_iterative_vs_td_frequency.svg",
        scatter_svg(
            "Fig. 35: A1 LCO frequency, iterative ELT and time domain (stick friction)",
            "V [m/s]",
            "f [Hz]",
            &fr,
        ),
    )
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
pub fn run(progress: &Progress) -> Result<Output, ReproError> {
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
    let vf1 = a1_fa.flutter().map_or(f64::NAN, |c| c.speed);
    td_vs_df_figure(&mut out, "A1", "fig21", &a1, &a1_elt, fig21_pts, delta, vf1)?;

    // ---- A2: nominal flutter, ELT (Fig. 28), the 0.44 V_F case (Fig. 26–27).
    progress.stage("A2: nominal flutter, classic ELT, time domain at 0.44 V_F");
    let a2_fa = a2.flutter_analysis(&sweep(0.5, 25.0), 1e-6)?;
    let vf2 = flutter_records(&mut out, "A2", &a2_fa, "§4.3", (18.70, 4.99))?;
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
    let td = super::ch4_time::a2_time_domain(progress)?;
    out.records.extend(td.records);
    out.files.extend(td.files);
    Ok(out)
}
