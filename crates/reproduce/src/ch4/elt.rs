//! `ch4`, §4.1.2 and §4.2.1: the classic ELT's branches (Fig. 20, 28), their records, CSV
//! and figures, DF/HB3 against the time domain (Fig. 21, 30), and A2 at 0.44 V_F (Fig. 26–27).

use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use freqdomain::{hb3, roots_at_speed, Elt, NewtonSettings};

use super::td::TdLco;
use super::{fq, DELTA_DEG};
use crate::{push_figure as svg, record as rec, Output, ReproError};
use figures::{line_plot_svg, Mark, Plot, Series};
use studies::sweep::{Case, Classification, Point};

/// Fig. 27: one LCO period of A2 at 0.44 V_F over the phase θ — the time integration (exact
/// propagator, 200 s from β⁰ = 1°, last period from an upward zero crossing of β), HB3-ELT
/// `U₁ sin θ + U₃ sin 3θ` and the classic DF `U₁ sin θ` at the ELT root.
pub(super) fn fig27(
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
    let h = crate::beta_history(&case, &x0, 200.0, 200.0 - 3.0 * period, 1e-4)?;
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
    .map_err(crate::plot_err(&title))?;
    out.files.push((
        "figures/ch4_fig27_a2_lco_period.svg".into(),
        svg.into_bytes(),
    ));
    Ok(())
}

/// Largest relative frequency difference for which a DF root is taken as the same mode as a
/// time-domain LCO (the A1 modes are 3–5 Hz, 5.6 Hz and 13–15.4 Hz apart).
pub(super) const SAME_MODE_REL_F: f64 = 0.1;

/// Fig. 21 (A1) / Fig. 30 (A2): a decreasing time-domain airspeed sweep next to the ELT/DF
/// branches and HB3 along them. For every speed where the time domain finds an LCO, the ELT
/// root at that speed of the same mode (nearest in frequency, within [`SAME_MODE_REL_F`]) gives
/// the DF U₁ and f, and HB3 at the root's p the HB3 U₁, U₃; records
/// `{tag}.{fig}.max_rel_diff_U1_df_vs_td` and `…_f_df_vs_td` over those speeds.
pub(super) fn td_vs_df_figure(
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
    // The time-domain LCOs are what the figure is for: they set the y range; DF and HB3
    // branches run off to U₁ → ∞ as p → 1 near V_F and are clipped (thesis Fig. 21: 0–4°).
    let mut amp = branch_plot_series(class_series(elt, |q| deg(delta * q.u1_over_delta)));
    amp.push(Series::new("HB3 U1 (observable ELT points)", hb_series(false)).may_diverge());
    amp.push(Series::new("HB3 U3 (observable ELT points)", hb_series(true)).may_diverge());
    amp.push(
        Series::new(
            "time domain U1",
            td_line(&|q| deg(q.harmonics.first().copied().unwrap_or(f64::NAN))),
        )
        .mark(Mark::LineMarkers),
    );
    amp.push(
        Series::new(
            "time domain U3",
            td_line(&|q| deg(q.harmonics.get(2).copied().unwrap_or(f64::NAN))),
        )
        .mark(Mark::LineMarkers),
    );
    let mut plot = amp.into_iter().fold(
        Plot::new(
            format!("{fig}: {tag} LCO amplitude, ELT/DF, HB3 and time domain"),
            "V [m/s]",
            "U_n [deg]",
        )
        .subtitle(format!(
            "{tag} · control-surface freeplay ±{DELTA_DEG} deg · time domain: decreasing sweep"
        )),
        Plot::with,
    );
    if fig == "fig21" {
        plot = plot.y_range(0.0, 4.0);
    }
    svg(
        out,
        &format!("{fig}_{tag}_td_vs_df_amplitude.svg"),
        plot.svg(),
    )?;
    let fr = class_series(elt, |q| q.freq_hz)
        .into_iter()
        .map(|(l, pts)| {
            let unstable = l.starts_with("unstable");
            Series::new(l, pts).unstable(unstable)
        })
        .chain([Series::new("time domain f1", td_line(&|q| q.f1_hz)).mark(Mark::LineMarkers)])
        .fold(
            Plot::new(
                format!("{fig}: {tag} LCO frequency, ELT/DF and time domain"),
                "V [m/s]",
                "f [Hz]",
            )
            .subtitle(format!(
                "{tag} · control-surface freeplay ±{DELTA_DEG} deg · time domain: decreasing sweep"
            )),
            Plot::with,
        );
    svg(
        out,
        &format!("{fig}_{tag}_td_vs_df_frequency.svg"),
        fr.svg(),
    )
}

/// CSV of every ELT branch point.
pub(super) fn elt_csv(elt: &Elt, delta: f64) -> String {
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
pub(super) fn class_series(
    elt: &Elt,
    y: impl Fn(&freqdomain::EltPoint) -> f64,
) -> Vec<(String, Vec<(f64, f64)>)> {
    elt_class_series(
        elt,
        [
            "stable, others stable (observable)",
            "stable, another mode unstable",
            "unstable LCO",
        ],
        |q| (q.speed, y(q)),
    )
}

/// Points `xy(q)` of every ELT branch split by class — 0: a stable LCO with every other mode
/// stable (observable), 1: a stable LCO with another mode unstable, 2: an unstable LCO — as
/// series named `names[class]`, each branch ended and each run of one class separated by NaN
/// (so that lines neither jump between branches nor across another class's points). Shared
/// by the chapter 4 figures and the `wings` target.
pub(crate) fn elt_class_series(
    elt: &Elt,
    names: [&str; 3],
    xy: impl Fn(&freqdomain::EltPoint) -> (f64, f64),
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
    (0..3)
        .map(|c| {
            let mut pts = Vec::new();
            for b in &elt.branches {
                for q in &b.points {
                    if class(q) == c {
                        pts.push(xy(q));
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

/// [`class_series`] as plot series: continuous branches (lines), the unstable class dashed,
/// every branch allowed to run off as `p → 1` (U₁ → ∞ at V_F) and clipped there.
pub(super) fn branch_plot_series(series: Vec<(String, Vec<(f64, f64)>)>) -> Vec<Series> {
    series
        .into_iter()
        .map(|(l, pts)| {
            let unstable = l.starts_with("unstable");
            Series::new(l, pts).unstable(unstable).may_diverge()
        })
        .collect()
}

pub(super) fn branch_figures(
    out: &mut Output,
    tag: &str,
    fig: &str,
    elt: &Elt,
    delta: f64,
) -> Result<(), ReproError> {
    let case = format!("{tag} · control-surface freeplay ±{DELTA_DEG} deg · classic DF (Eq. 16)");
    let amp = branch_plot_series(class_series(elt, |q| {
        (delta * q.u1_over_delta).to_degrees()
    }))
    .into_iter()
    .fold(
        Plot::new(
            format!("{fig}: {tag} ELT LCO branches, delta = {DELTA_DEG} deg"),
            "V [m/s]",
            "U1 [deg]",
        )
        .subtitle(case.as_str()),
        Plot::with,
    );
    svg(out, &format!("{fig}_{tag}_elt_amplitude.svg"), amp.svg())?;
    svg(
        out,
        &format!("{fig}_{tag}_elt_frequency.svg"),
        class_series(elt, |q| q.freq_hz)
            .into_iter()
            .map(|(l, pts)| {
                let unstable = l.starts_with("unstable");
                Series::new(l, pts).unstable(unstable)
            })
            .fold(
                Plot::new(
                    format!("{fig}: {tag} ELT LCO frequency"),
                    "V [m/s]",
                    "f [Hz]",
                )
                .subtitle(case.as_str()),
                Plot::with,
            )
            .svg(),
    )
}

pub(super) fn branch_records(out: &mut Output, tag: &str, elt: &Elt) -> Result<(), ReproError> {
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
pub(super) fn nearest_root(
    roots: &[freqdomain::SpeedRoot],
    f: f64,
) -> Option<&freqdomain::SpeedRoot> {
    roots
        .iter()
        .min_by(|a, b| (a.freq_hz - f).abs().total_cmp(&(b.freq_hz - f).abs()))
}
