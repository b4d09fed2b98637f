//! `ch5`, the remaining figures of §5.3–5.4: Fig. 42 (scenario *i* at V/V_F ≈ 2 %: 70 s end
//! inside the freeplay), Fig. 45 (scenario *ii* phase portraits), Fig. 46 (scenario *iii* tab
//! responses, and the thesis' claim that the LCO is unique up to V/V_F ≈ 36.5 % and a mirror
//! pair above), Fig. 47 (scenario *iii* portraits above 90 % V_F) and Fig. 49 (zoom of Fig. 48's
//! inversion points, with the claim that scenario *iii*'s upper branch is slightly larger than
//! scenario *i*'s).
//!
//! Portraits and responses start from a sweep point's final state (its attractor) and are
//! sampled every 1 ms with the exact propagator ([`crate::hinge_history`]).

use super::lco::{mirror, same_signature, signature};
use crate::{hinge_history, push_figure, record, Output, ReproError};
use figures::{line_plot_svg, scatter_svg};
use studies::sweep::{Case, Classification, Parameter, Point};

/// A scenario's name, its case (first grid speed), and its increasing and decreasing branches
/// (both in ascending speed order).
pub(super) type ScenarioSweeps<'a> = (&'static str, Case, &'a [Point], &'a [Point]);

/// What these figures need from the chapter-5 sweeps.
pub(super) struct Sweeps<'a> {
    /// The grid speeds [m/s], ascending.
    pub speeds: &'a [f64],
    /// Nominal flutter speed [m/s].
    pub vf: f64,
    /// Every scenario's sweeps.
    pub scenarios: Vec<ScenarioSweeps<'a>>,
    /// `V_F2^γ`, `V_F3^γ` of the inner-of-tab system [m/s].
    pub v_f2_gamma: f64,
    /// See `v_f2_gamma`.
    pub v_f3_gamma: f64,
}

impl Sweeps<'_> {
    fn pct(&self, v: f64) -> f64 {
        100.0 * v / self.vf
    }

    fn scenario(&self, name: &str) -> Result<&ScenarioSweeps<'_>, ReproError> {
        self.scenarios
            .iter()
            .find(|s| s.0 == name)
            .ok_or_else(|| ReproError::Integration(format!("scenario {name} missing")))
    }

    /// Index of the grid speed nearest to `pct` % of V_F.
    fn near_pct(&self, pct: f64) -> usize {
        (0..self.speeds.len())
            .min_by(|&a, &b| {
                (self.pct(self.speeds[a]) - pct)
                    .abs()
                    .total_cmp(&(self.pct(self.speeds[b]) - pct).abs())
            })
            .unwrap_or(0)
    }
}

fn sweep_err(e: studies::sweep::SweepError) -> ReproError {
    ReproError::Integration(e.to_string())
}

/// Phase portrait `(x_l, ẋ_l)` [deg, deg/s] of DOF `l` over `seconds` from `x` at `v`.
fn portrait(
    case: &Case,
    l: usize,
    v: f64,
    x: &[f64],
    seconds: f64,
) -> Result<Vec<(f64, f64)>, ReproError> {
    let c = case.with(Parameter::Airspeed, v).map_err(sweep_err)?;
    Ok(hinge_history(&c, l, x, seconds, 0.0, 1e-3)?
        .into_iter()
        .map(|(_, a, b)| (a, b))
        .collect())
}

/// Portraits of both branches at the grid speeds nearest `pcts`, one figure.
fn portraits_figure(
    sw: &Sweeps,
    name: &str,
    l: usize,
    pcts: &[f64],
    title: &str,
    file: &str,
    out: &mut Output,
) -> Result<(), ReproError> {
    let (_, case, up, down) = sw.scenario(name)?;
    let mut curves = Vec::new();
    for &pct in pcts {
        let i = sw.near_pct(pct);
        for (dir, p) in [("increasing", &up[i]), ("decreasing", &down[i])] {
            if matches!(p.class, Classification::Divergent | Classification::Decay) {
                continue;
            }
            curves.push((
                format!("{:.1} % {dir} ({:?})", sw.pct(p.value), p.class),
                portrait(case, l, p.value, &p.x_end, 1.0)?,
            ));
        }
    }
    let hinge = if l == 3 { "gamma" } else { "beta" };
    push_figure(
        out,
        file,
        line_plot_svg(
            title,
            &format!("{hinge} [deg]"),
            &format!("{hinge}' [deg/s]"),
            &curves,
            false,
            false,
        ),
    )?;
    Ok(())
}

/// Fig. 42: scenario *i*, the third speed of the increasing sweep (V/V_F ≈ 2 %): the 70 s
/// point ends inside the freeplay (|β| < δ^β = 0.2°) because the inner-of-CS system has a
/// barely unstable eigenvalue there; a longer run leaves the gap and reaches the LCO.
fn fig42(sw: &Sweeps, out: &mut Output) -> Result<(), ReproError> {
    let (_, case, up, _) = sw.scenario("i")?;
    let (i, v) = (2, sw.speeds[2]);
    let src = "Fig. 42 (§5.3: third speed of scenario i's increasing sweep)";
    let delta = case
        .nonlinearities
        .freeplays
        .first()
        .map_or(0.2f64.to_radians(), |f| f.delta_right);
    let c = case.with(Parameter::Airspeed, v).map_err(sweep_err)?;
    // The sweep point itself: 70 s from the previous point's final state.
    let long = 1500.0;
    let h = hinge_history(&c, 2, &up[i - 1].x_end, long, 0.0, 1e-2)?;
    let max70 = h
        .iter()
        .filter(|q| q.0 <= 70.0)
        .map(|q| q.1.abs())
        .fold(0.0, f64::max);
    let leave = h
        .iter()
        .find(|q| q.1.abs() > delta.to_degrees())
        .map(|q| q.0);
    out.records.push(record(
        "A3.ch5.fig42.i.V_over_VF",
        src,
        Some(2.0),
        sw.pct(v),
        "%",
    )?);
    out.records.push(record(
        "A3.ch5.fig42.i.inside_freeplay_at_70s",
        src,
        Some(1.0),
        if max70 < delta.to_degrees() { 1.0 } else { 0.0 },
        "bool",
    )?);
    out.records.push(record(
        "A3.ch5.fig42.i.max_abs_beta_deg_0_70s",
        "Fig. 42a (ours; δ^β = 0.2°)",
        None,
        max70,
        "deg",
    )?);
    if let Some(t) = leave {
        out.records.push(record(
            "A3.ch5.fig42.i.t_leaves_freeplay_s",
            "Fig. 42b (ours; 1500 s run)",
            None,
            t,
            "s",
        )?);
    }
    // The thesis' explanation: an eigenvalue of the inner-of-CS system with a small positive
    // real part at this speed.
    let inner = c.model.with_zero_stiffness(&[2])?;
    let re_max = dynsys::oscillatory_modes(&inner.dynamic_matrix(v)?, v, 1e-8)?
        .iter()
        .map(|m| m.lambda.re)
        .fold(f64::NEG_INFINITY, f64::max);
    out.records.push(record(
        "A3.ch5.fig42.inner_cs.max_re_lambda",
        "Fig. 42 / Table 5 (\"real part actually positive\"; ours)",
        None,
        re_max,
        "1/s",
    )?);
    let series = vec![
        (
            format!("beta, from the sweep's state ({:.2} m/s)", v),
            h.iter().map(|q| (q.0, q.1)).collect::<Vec<_>>(),
        ),
        (
            "freeplay boundary".to_string(),
            vec![(0.0, delta.to_degrees()), (long, delta.to_degrees())],
        ),
        (
            "70 s (the sweep's limit)".to_string(),
            vec![(70.0, -0.3), (70.0, 0.3)],
        ),
    ];
    let title = format!(
        "Fig. 42: scenario i, V/V_F = {:.1} % (70 s point, continued to {long} s)",
        sw.pct(v)
    );
    push_figure(
        out,
        "ch5_fig42_i_time_solution.svg",
        line_plot_svg(&title, "t [s]", "beta [deg]", &series, false, false),
    )?;
    Ok(())
}

/// Fig. 46 and the double branch of Fig. 49. The thesis: in (V_F2^γ, V_F3^γ) scenario *iii*'s
/// LCO is unique — "even when simulated with the initial conditions with opposite sign, the
/// LCO obtained is exactly the same" — up to V/V_F ≈ 36.5 %, and above it the run from `−x⁰`
/// gives the mirror image (the double branch). Both freeplays are symmetric, so the run from
/// `−x⁰` is the mirror image of the run from `x⁰` and the test is whether each LCO of the
/// sweeps (both directions) is its own mirror image (sorted inversion points of β and γ equal
/// to those negated, 1e-6 rad): a symmetric LCO is "unique", an asymmetric one has a mirror
/// partner.
fn fig46(sw: &Sweeps, out: &mut Output) -> Result<(), ReproError> {
    let (_, case, up, down) = sw.scenario("iii")?;
    let in_window = |v: f64| v > sw.v_f2_gamma && v < sw.v_f3_gamma;
    let mut data = String::from("speed_m_s,V_over_VF_pct,branch,class,symmetric\n");
    let mut first_asym: Option<f64> = None;
    let (mut n_sym, mut n_asym) = (0, 0);
    let mut symmetric_pcts = Vec::new();
    let mut lcos: Vec<(f64, &Point, bool)> = Vec::new();
    for (branch, pts) in [("increasing", up), ("decreasing", down)] {
        for p in pts.iter().filter(|p| in_window(p.value)) {
            let pct = sw.pct(p.value);
            let sym = (p.class == Classification::Lco).then(|| {
                let sig = signature(p);
                same_signature(&sig, &mirror(&sig))
            });
            if let Some(b) = sym {
                lcos.push((pct, p, b));
            }
            match sym {
                Some(true) => {
                    n_sym += 1;
                    symmetric_pcts.push(pct);
                }
                Some(false) => {
                    n_asym += 1;
                    first_asym = Some(first_asym.map_or(pct, |f: f64| f.min(pct)));
                }
                None => {}
            }
            data.push_str(&format!(
                "{},{pct},{branch},{:?},{}\n",
                p.value,
                p.class,
                sym.map_or("", |b| if b { "yes" } else { "no" })
            ));
        }
    }
    let src = "§5.3.3 / Fig. 46, 49 (LCO unique up to V/V_F ≈ 36.5 %, mirror pair above)";
    if let Some(p) = first_asym {
        out.records.push(record(
            "A3.ch5.iii.asymmetric_lco_from_V_over_VF",
            src,
            Some(36.5),
            p,
            "%",
        )?);
        if let Some(q) = symmetric_pcts
            .iter()
            .copied()
            .filter(|&q| q < p)
            .max_by(f64::total_cmp)
        {
            out.records.push(record(
                "A3.ch5.iii.symmetric_lco_up_to_V_over_VF",
                src,
                Some(36.5),
                q,
                "%",
            )?);
        }
    }
    for (id, n) in [
        ("A3.ch5.iii.window.n_symmetric_lcos", n_sym),
        ("A3.ch5.iii.window.n_asymmetric_lcos", n_asym),
    ] {
        out.records.push(record(
            id,
            "§5.3.3 (ours: sweep LCOs in (V_F2^γ, V_F3^γ), both directions)",
            None,
            n as f64,
            "count",
        )?);
    }
    out.files.push((
        "data/ch5_fig46_iii_lco_symmetry.csv".into(),
        data.into_bytes(),
    ));

    // Fig. 46: γ(t) of LCOs in (V_F2^γ, V_F3^γ) from a sweep's state and from its mirror
    // image (the run from −x⁰), and of the decreasing branch at three speeds in (V_F3^γ, V_F).
    let mid = sw.pct(sw.v_f3_gamma);
    let response = |p: &Point, sign: f64| -> Result<Vec<(f64, f64)>, ReproError> {
        let c = case.with(Parameter::Airspeed, p.value).map_err(sweep_err)?;
        let x: Vec<f64> = p.x_end.iter().map(|v| sign * v).collect();
        Ok(hinge_history(&c, 3, &x, 0.5, 0.0, 1e-3)?
            .into_iter()
            .map(|q| (q.0, q.1))
            .collect())
    };
    // Left: the highest-speed symmetric LCO and the asymmetric LCOs nearest 40 % and 50 %.
    let pick = |sym: bool, pct: f64| {
        lcos.iter()
            .filter(|l| l.2 == sym)
            .min_by(|a, b| (a.0 - pct).abs().total_cmp(&(b.0 - pct).abs()))
            .map(|l| l.1)
    };
    let mut left = Vec::new();
    for p in [pick(true, 100.0), pick(false, 40.0), pick(false, 50.0)]
        .into_iter()
        .flatten()
    {
        for (label, sign) in [("x0", 1.0), ("-x0 (mirror)", -1.0)] {
            left.push((
                format!("{:.1} % {label} ({:?})", sw.pct(p.value), p.class),
                response(p, sign)?,
            ));
        }
    }
    let mut right = Vec::new();
    for f in [0.2, 0.5, 0.8] {
        let p = &down[sw.near_pct(mid + f * (100.0 - mid))];
        if matches!(p.class, Classification::Divergent | Classification::Decay) {
            continue;
        }
        right.push((
            format!("{:.1} % decreasing ({:?})", sw.pct(p.value), p.class),
            response(p, 1.0)?,
        ));
    }
    for (file, title, series) in [
        (
            "ch5_fig46_iii_tab_VF2_VF3.svg",
            "Fig. 46 (left): scenario iii tab response, V_F2^γ < V < V_F3^γ, x0 and -x0",
            &left,
        ),
        (
            "ch5_fig46_iii_tab_VF3_VF.svg",
            "Fig. 46 (right): scenario iii tab response, V_F3^γ < V < V_F",
            &right,
        ),
    ] {
        push_figure(
            out,
            file,
            line_plot_svg(title, "t [s]", "gamma [deg]", series, false, false),
        )?;
    }
    Ok(())
}

/// Fig. 49: zoom of Fig. 48's CS inversion points (LCOs of both directions) on the range of
/// scenario *iii*'s double branch, (V_F2^γ, V_F3^γ); and the thesis' "the upper side of the
/// double branch has amplitudes slightly larger if freeplay is considered in both hinges":
/// the mean over that range of max|β| of *iii* over *i* (speeds where both are LCOs).
fn fig49(sw: &Sweeps, out: &mut Output) -> Result<(), ReproError> {
    let (lo, hi) = (sw.v_f2_gamma, sw.v_f3_gamma);
    let mut series = Vec::new();
    let mut max_beta: Vec<Vec<Option<f64>>> = Vec::new();
    for (name, j) in [("i", 0usize), ("iii", 0usize)] {
        let (_, _, up, down) = sw.scenario(name)?;
        let mut pts = Vec::new();
        let mut m = vec![None; sw.speeds.len()];
        for branch in [up, down] {
            for (i, p) in branch.iter().enumerate() {
                if p.class != Classification::Lco || p.value <= lo || p.value >= hi {
                    continue;
                }
                let e = &p.extremes[j];
                let a = e.iter().map(|v| v.abs()).fold(0.0, f64::max);
                m[i] = Some(m[i].map_or(a, |b: f64| b.max(a)));
                pts.extend(e.iter().map(|v| (sw.pct(p.value), v.to_degrees())));
            }
        }
        series.push((name.to_string(), pts));
        max_beta.push(m);
    }
    let ratios: Vec<f64> = (0..sw.speeds.len())
        .filter_map(|i| match (max_beta[0][i], max_beta[1][i]) {
            (Some(a), Some(b)) if a > 0.0 => Some(b / a),
            _ => None,
        })
        .collect();
    if !ratios.is_empty() {
        out.records.push(record(
            "A3.ch5.fig49.iii_over_i.mean_max_cs_amp_VF2_VF3",
            "Fig. 49 (\"slightly larger\" with freeplay in both hinges; ours: mean ratio)",
            None,
            ratios.iter().sum::<f64>() / ratios.len() as f64,
            "-",
        )?);
        out.records.push(record(
            "A3.ch5.fig49.iii_over_i.n_speeds",
            "Fig. 49 (ours)",
            None,
            ratios.len() as f64,
            "count",
        )?);
    }
    let title = "Fig. 49: zoom of Fig. 48, CS inversion points of the LCOs, V_F2^γ < V < V_F3^γ";
    push_figure(
        out,
        "ch5_fig49_zoom_cs_inversion_points.svg",
        scatter_svg(title, "V/V_F [%]", "beta [deg]", &series),
    )?;
    Ok(())
}

/// Fig. 42, 45, 46, 47 and 49 (see the module documentation).
pub(super) fn figures(sw: &Sweeps, out: &mut Output) -> Result<(), ReproError> {
    fig42(sw, out)?;
    portraits_figure(
        sw,
        "ii",
        3,
        &[25.0, 35.0, 45.0, 55.0, 70.0, 90.0],
        "Fig. 45: scenario ii phase portraits (gamma)",
        "ch5_fig45_ii_portraits.svg",
        out,
    )?;
    fig46(sw, out)?;
    portraits_figure(
        sw,
        "iii",
        3,
        &[91.0, 94.0, 97.0, 99.5],
        "Fig. 47: scenario iii phase portraits above 90 % V_F (gamma)",
        "ch5_fig47_iii_portraits.svg",
        out,
    )?;
    fig49(sw, out)?;
    Ok(())
}
