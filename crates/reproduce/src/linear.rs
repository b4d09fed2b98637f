//! `linear`: the thesis' linear flutter results — A1 (Fig. 20), A2 (§4.3), A3 and its
//! sub-linear systems (Table 4–5, Fig. 36, §5.3.3).
//!
//! Every number comes from one code path: [`dynsys::AeroelasticModel::flutter_analysis`]
//! (MAC-tracked V-g-f sweep, every `g = 0` crossing refined to 1e-6 m/s) on the presets with
//! the default Roger fit (seven lags, `k ∈ [0, 2]`, 100 points).

use aeromodel::{AeroConfig, Preset, RfaSettings, TypicalSection};
use dynsys::{AeroelasticModel, Crossing, Direction, FlutterAnalysis, SweepSettings};
use studies::progress::Progress;

use super::{record, Output, ReproError};
use figures::{vgf_svg_grid, VgfFigure};
use std::sync::{Arc, Mutex};
use studies::report::Record;

/// Crossing refinement tolerance [m/s] (issue: "refined to 1e-6 m/s").
pub const SPEED_TOL: f64 = 1e-6;

/// Speed step of every sweep [m/s] before refinement.
pub const SPEED_STEP: f64 = 0.1;

fn model(preset: Preset, aero: &AeroConfig) -> Result<AeroelasticModel, ReproError> {
    let s = TypicalSection::new(preset.params()).map_err(dynsys::DynError::from)?;
    Ok(AeroelasticModel::from_section(&s, aero)?)
}

/// Sweep range of the nominal V-g-f analysis of each preset [m/s]: A1's flutter speed (47 m/s)
/// needs 80 m/s, A2's and A3's (19 and 25 m/s) 40 m/s.
fn nominal_range(preset: Preset) -> (f64, f64) {
    match preset {
        Preset::A1 => (0.1, 80.0),
        _ => (0.1, 40.0),
    }
}

/// The nominal V-g-f analysis of `preset` (default RFA, [`SPEED_STEP`] steps over
/// `nominal_range`, crossings to [`SPEED_TOL`]): the one computation behind the records
/// `{A1,A2,A3}.V_F` and `.f_F`. Other targets that need a preset's flutter speed take it from
/// here ([`nominal_flutter`]), so one quantity has one value across `all`; computed once per
/// process.
pub fn nominal_analysis(preset: Preset) -> Result<Arc<FlutterAnalysis>, ReproError> {
    static CACHE: Mutex<Vec<(Preset, Arc<FlutterAnalysis>)>> = Mutex::new(Vec::new());
    let cached = |c: &[(Preset, Arc<FlutterAnalysis>)]| {
        c.iter().find(|(p, _)| *p == preset).map(|(_, a)| a.clone())
    };
    if let Some(a) = cached(&CACHE.lock().unwrap_or_else(|e| e.into_inner())) {
        return Ok(a);
    }
    let (lo, hi) = nominal_range(preset);
    let fa = Arc::new(
        model(preset, &AeroConfig::default())?.flutter_analysis(&sweep(lo, hi), SPEED_TOL)?,
    );
    let mut c = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    // Two threads may have computed it at once: both results are the same computation.
    if let Some(a) = cached(&c) {
        return Ok(a);
    }
    c.push((preset, fa.clone()));
    Ok(fa)
}

/// The nominal flutter crossing of `preset` ([`nominal_analysis`]); `id` names the record that
/// needs it when there is none.
pub fn nominal_flutter(preset: Preset, id: &str) -> Result<Crossing, ReproError> {
    let fa = nominal_analysis(preset)?;
    Ok(flutter(id, &fa)?.clone())
}

fn sweep(v_min: f64, v_max: f64) -> SweepSettings {
    let n = ((v_max - v_min) / SPEED_STEP).round() as usize + 1;
    SweepSettings::new(v_min, v_max, n)
}

fn flutter<'a>(id: &str, fa: &'a FlutterAnalysis) -> Result<&'a Crossing, ReproError> {
    fa.flutter().ok_or_else(|| ReproError::Missing {
        id: id.into(),
        why: "no destabilising g = 0 crossing in the sweep range".into(),
    })
}

/// A V-g-f figure of one analysis, with a marker at every crossing.
pub fn figure(title: &str, fa: &FlutterAnalysis) -> VgfFigure {
    VgfFigure::from_analysis(title, fa)
}

/// CSV of every tracked point of an analysis: `branch,speed_m_s,g,freq_hz,re_lambda,im_lambda`.
pub fn csv(fa: &FlutterAnalysis) -> String {
    let mut s = String::from("branch,speed_m_s,g,freq_hz,re_lambda,im_lambda\n");
    for b in &fa.sweep.branches {
        for p in &b.points {
            s.push_str(&format!(
                "{},{},{},{},{},{}\n",
                b.id, p.speed, p.g, p.freq_hz, p.lambda.re, p.lambda.im
            ));
        }
    }
    s
}

fn svg(out: &mut Output, name: &str, figs: &[VgfFigure], columns: usize) -> Result<(), ReproError> {
    super::push_figure(out, name, vgf_svg_grid(figs, columns))
}

/// Runs the target.
pub fn run(progress: &dyn Progress) -> Result<Output, ReproError> {
    let aero = AeroConfig::default();
    let mut out = Output::default();
    let r = &mut out.records;

    // A1 (Fig. 20): nominal system, and the inside-of-freeplay system k̂_β = 0.
    progress.stage("A1: V-g-f sweep 0.1–80 m/s");
    let a1 = model(Preset::A1, &aero)?;
    let a1_nominal = nominal_analysis(Preset::A1)?;
    let a1_fa: &FlutterAnalysis = &a1_nominal;
    let f = flutter("A1.V_F", a1_fa)?;
    r.push(record("A1.V_F", "Fig. 20", Some(47.09), f.speed, "m/s")?);
    r.push(record("A1.f_F", "Fig. 20", Some(5.62), f.freq_hz, "Hz")?);
    let a1_in = a1
        .with_zero_stiffness(&[2])?
        .flutter_analysis(&sweep(0.1, 80.0), SPEED_TOL)?;
    r.push(record(
        "A1.rfa.worst_rel_error",
        "RFA fit (ours)",
        None,
        rfa_worst(Preset::A1)?,
        "-",
    )?);

    // A2 (§4.3).
    progress.stage("A2: V-g-f sweep 0.1–40 m/s");
    let a2_nominal = nominal_analysis(Preset::A2)?;
    let a2_fa: &FlutterAnalysis = &a2_nominal;
    let f = flutter("A2.V_F", a2_fa)?;
    r.push(record("A2.V_F", "§4.3", Some(18.70), f.speed, "m/s")?);
    r.push(record("A2.f_F", "§4.3", Some(4.99), f.freq_hz, "Hz")?);

    // A3 nominal (Table 5, §5.3.3).
    progress.stage("A3: V-g-f sweep 0.1–40 m/s, nominal and the sub-linear systems of Table 4");
    let a3 = model(Preset::A3, &aero)?;
    let a3_nominal = nominal_analysis(Preset::A3)?;
    let a3_fa: &FlutterAnalysis = &a3_nominal;
    let f = flutter("A3.V_F", a3_fa)?;
    let vf = f.speed;
    r.push(record("A3.V_F", "Table 5", Some(24.81), vf, "m/s")?);
    r.push(record("A3.f_F", "§5.3.3", Some(25.9), f.freq_hz, "Hz")?);

    // Table 5: the sub-linear systems over chapter 5's range 0 < V ≤ V_F.
    let sub = |dofs: &[usize]| -> Result<FlutterAnalysis, ReproError> {
        Ok(a3
            .with_zero_stiffness(dofs)?
            .flutter_analysis(&sweep(0.1, vf), SPEED_TOL)?)
    };
    let both = sub(&[2, 3])?;
    let cs = sub(&[2])?;
    let tab = sub(&[3])?;
    r.push(record(
        "A3.inner_both.n_crossings",
        "Table 5",
        Some(0.0),
        both.crossings.len() as f64,
        "count",
    )?);
    let table5 = |r: &mut Vec<Record>,
                  name: &str,
                  fa: &FlutterAnalysis,
                  thesis: &[(f64, f64)]|
     -> Result<(), ReproError> {
        for (i, &(v, pct)) in thesis.iter().enumerate() {
            let id = format!("A3.{name}.V_F{}", i + 1);
            let c = fa.crossings.get(i).ok_or_else(|| ReproError::Missing {
                id: id.clone(),
                why: format!("only {} crossings in 0.1–{vf:.2} m/s", fa.crossings.len()),
            })?;
            r.push(record(&id, "Table 5", Some(v), c.speed, "m/s")?);
            r.push(record(
                &format!("{id}_over_VF"),
                "Table 5",
                Some(pct),
                100.0 * c.speed / vf,
                "%",
            )?);
        }
        Ok(())
    };
    table5(r, "inner_cs", &cs, &[(5.17, 20.8)])?;
    table5(
        r,
        "inner_tab",
        &tab,
        &[(2.13, 8.6), (5.47, 22.0), (13.73, 55.4)],
    )?;

    // §5.2 / Fig. 36: how many modes have g > 0 between the crossings. The thesis: inside both
    // freeplays one for the whole range; inside the CS one before V_F1^β (so the system is
    // unstable before its first crossing) and two after; inside the tab one, two, three and two
    // in the four ranges cut by V_F1^γ, V_F2^γ, V_F3^γ. Counted at every grid speed strictly
    // inside each range; min and max over the range.
    let unstable_counts = |fa: &FlutterAnalysis| -> Vec<(f64, usize)> {
        let mut by_speed: Vec<(f64, usize)> = Vec::new();
        for br in &fa.sweep.branches {
            for p in &br.points {
                match by_speed.iter_mut().find(|q| (q.0 - p.speed).abs() < 1e-9) {
                    Some(q) => q.1 += usize::from(p.lambda.re > 0.0),
                    None => by_speed.push((p.speed, usize::from(p.lambda.re > 0.0))),
                }
            }
        }
        by_speed.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_speed
    };
    let src = "§5.2 / Fig. 36 (modes with g > 0 between the crossings)";
    for (name, fa, thesis) in [
        ("inner_both", &both, vec![1.0]),
        ("inner_cs", &cs, vec![1.0, 2.0]),
        ("inner_tab", &tab, vec![1.0, 2.0, 3.0, 2.0]),
    ] {
        let counts = unstable_counts(fa);
        let mut edges = vec![0.0];
        edges.extend(fa.crossings.iter().map(|c| c.speed));
        edges.push(f64::INFINITY);
        for (k, w) in edges.windows(2).enumerate() {
            let inside: Vec<usize> = counts
                .iter()
                .filter(|q| q.0 > w[0] && q.0 < w[1])
                .map(|q| q.1)
                .collect();
            let (Some(&lo), Some(&hi)) = (inside.iter().min(), inside.iter().max()) else {
                continue;
            };
            for (tag, n) in [("min", lo), ("max", hi)] {
                r.push(record(
                    &format!("A3.{name}.n_unstable_modes.range{}.{tag}", k + 1),
                    src,
                    thesis.get(k).copied(),
                    n as f64,
                    "count",
                )?);
            }
        }
    }

    // Above V_F (outside Table 5's range) the inner-tab system restabilises one more mode;
    // recorded for completeness, the thesis prints nothing there.
    let tab_ext = a3
        .with_zero_stiffness(&[3])?
        .flutter_analysis(&sweep(0.1, 40.0), SPEED_TOL)?;
    for (i, c) in tab_ext
        .crossings
        .iter()
        .filter(|c| c.speed > vf)
        .enumerate()
    {
        r.push(record(
            &format!("A3.inner_tab.above_VF.V_{}", i + 1),
            "beyond Table 5 (ours)",
            None,
            c.speed,
            "m/s",
        )?);
    }

    // V_F2 of the inner-tab system sits at k ≈ 4, outside the fit grid: its sensitivity to
    // k_max (shared/SPEC-NOTES.md). The default result above is the reproduced value; these
    // show why the thesis' 5.47 m/s is not a hard number.
    progress.stage("A3 inner tab: V_F2 sensitivity to the RFA grid k_max");
    let f2 = tab.crossings.get(1).map(|c| c.freq_hz).unwrap_or(f64::NAN);
    for k_max in [1.5, 1.8, 2.05, 2.2, 3.0, 4.0, 6.0] {
        let cfg = AeroConfig {
            rfa: RfaSettings {
                k_max,
                ..RfaSettings::default()
            },
            ..AeroConfig::default()
        };
        let m = model(Preset::A3, &cfg)?.with_zero_stiffness(&[3])?;
        let fa = m.flutter_analysis(&sweep(0.1, vf), SPEED_TOL)?;
        // The same physical crossing is the one of the same (≈ 23.6 Hz) mode; with a wider
        // grid other, low-speed crossings appear, so the index in the list is not stable.
        let same_mode = fa
            .crossings
            .iter()
            .filter(|c| c.direction == Direction::Destabilising)
            .min_by(|a, b| (a.freq_hz - f2).abs().total_cmp(&(b.freq_hz - f2).abs()));
        if let Some(c) = same_mode {
            r.push(record(
                &format!("A3.inner_tab.V_F2.k_max_{k_max}"),
                "Table 5 (RFA grid sensitivity)",
                Some(5.47),
                c.speed,
                "m/s",
            )?);
        }
        r.push(record(
            &format!("A3.inner_tab.n_crossings.k_max_{k_max}"),
            "Table 5 (RFA grid sensitivity)",
            Some(3.0),
            fa.crossings.len() as f64,
            "count",
        )?);
    }

    // The exact Theodorsen flutter determinant (no RFA; dynsys::exact): the model error of
    // the Roger fit behind every number above, and an RFA-free answer for the grid-sensitive
    // V_F2^γ.
    progress.stage("exact Theodorsen flutter determinant (V-g method) for every system");
    let exact = |p: Preset,
                 zero: &[usize],
                 v_max: f64|
     -> Result<Vec<dynsys::ExactFlutterPoint>, ReproError> {
        let s = TypicalSection::new(p.params()).map_err(dynsys::DynError::from)?;
        let mut k = s.stiffness();
        zero.iter().for_each(|&l| k[l] = 0.0);
        let pts = dynsys::exact_flutter_points(&s, aero.rho, &k, 1e-3, 300.0, 4000)?;
        Ok(pts
            .into_iter()
            .filter(|p| p.speed >= 0.1 && p.speed <= v_max)
            .collect())
    };
    // Each RFA crossing is paired with the exact point of the same mode (nearest frequency,
    // within 5 %); exact points with no RFA counterpart are reported on their own.
    let mut pair = |sys: &str,
                    source: &str,
                    fa_crossings: &[Crossing],
                    names: &[(&str, f64)],
                    pts: &[dynsys::ExactFlutterPoint]|
     -> Result<(), ReproError> {
        let mut used = vec![false; pts.len()];
        for (c, (name, thesis)) in fa_crossings.iter().zip(names) {
            let best = pts
                .iter()
                .enumerate()
                .filter(|(j, p)| !used[*j] && (p.freq_hz - c.freq_hz).abs() < 0.05 * c.freq_hz)
                .min_by(|a, b| {
                    (a.1.speed - c.speed)
                        .abs()
                        .total_cmp(&(b.1.speed - c.speed).abs())
                });
            if let Some((j, p)) = best {
                used[j] = true;
                r.push(record(
                    &format!("{sys}.{name}.exact"),
                    source,
                    Some(*thesis),
                    p.speed,
                    "m/s",
                )?);
            }
        }
        let extra: Vec<_> = pts
            .iter()
            .zip(&used)
            .filter(|(_, u)| !**u)
            .map(|(p, _)| p)
            .collect();
        r.push(record(
            &format!("{sys}.exact_only.n_points"),
            source,
            None,
            extra.len() as f64,
            "count",
        )?);
        for (i, p) in extra.iter().enumerate() {
            r.push(record(
                &format!("{sys}.exact_only.V_{}", i + 1),
                source,
                None,
                p.speed,
                "m/s",
            )?);
            r.push(record(
                &format!("{sys}.exact_only.f_{}", i + 1),
                source,
                None,
                p.freq_hz,
                "Hz",
            )?);
        }
        Ok(())
    };
    let src = "exact C(k), no RFA (ours)";
    pair(
        "A1",
        src,
        &a1_fa.crossings,
        &[("V_F", 47.09)],
        &exact(Preset::A1, &[], 80.0)?,
    )?;
    pair(
        "A2",
        src,
        &a2_fa.crossings,
        &[("V_F", 18.70)],
        &exact(Preset::A2, &[], 40.0)?,
    )?;
    pair(
        "A3",
        src,
        &a3_fa.crossings,
        &[("V_F", 24.81)],
        &exact(Preset::A3, &[], 1.02 * vf)?,
    )?;
    pair(
        "A3.inner_cs",
        src,
        &cs.crossings,
        &[("V_F1", 5.17)],
        &exact(Preset::A3, &[2], vf)?,
    )?;
    pair(
        "A3.inner_tab",
        src,
        &tab.crossings,
        &[("V_F1", 2.13), ("V_F2", 5.47), ("V_F3", 13.73)],
        &exact(Preset::A3, &[3], vf)?,
    )?;
    pair(
        "A3.inner_both",
        src,
        &both.crossings,
        &[],
        &exact(Preset::A3, &[2, 3], vf)?,
    )?;

    progress.stage("figures");
    svg(
        &mut out,
        "A1_vgf.svg",
        &[
            figure("A1 nominal (k_beta = k_beta)", a1_fa),
            figure("A1 inside freeplay (k_beta = 0)", &a1_in),
        ],
        2,
    )?;
    svg(&mut out, "A2_vgf.svg", &[figure("A2 nominal", a2_fa)], 1)?;
    svg(
        &mut out,
        "A3_sublinear_vgf.svg",
        &[
            figure("A3 inner of both freeplays", &both),
            figure("A3 inner of CS freeplay", &cs),
            figure("A3 inner of tab freeplay", &tab),
            figure("A3 nominal system", a3_fa),
        ],
        2,
    )?;
    for (name, fa) in [
        ("A1", a1_fa),
        ("A1_inner", &a1_in),
        ("A2", a2_fa),
        ("A3", a3_fa),
        ("A3_inner_both", &both),
        ("A3_inner_cs", &cs),
        ("A3_inner_tab", &tab),
    ] {
        out.files
            .push((format!("data/linear_{name}_vgf.csv"), csv(fa).into_bytes()));
    }
    minimum_state(progress, &mut out.records)?;
    Ok(out)
}

/// Karpel's minimum-state fit (beyond the thesis; issue 13 item 4) with the same seven lags
/// as shared aerodynamic states: each preset's flutter speed and frequency against the
/// thesis' (which come from Roger's fit) and against our Roger value, with the state size
/// and the fit's worst relative error.
fn minimum_state(progress: &dyn Progress, r: &mut Vec<Record>) -> Result<(), ReproError> {
    let ms = AeroConfig {
        rfa: RfaSettings {
            method: aeromodel::RfaMethod::MinimumState,
            ..RfaSettings::default()
        },
        ..AeroConfig::default()
    };
    for (p, name, src, v_th, f_th) in [
        (Preset::A1, "A1", "Fig. 20", 47.09, 5.62),
        (Preset::A2, "A2", "§4.3", 18.70, 4.99),
        (Preset::A3, "A3", "Table 5", 24.81, 25.9),
    ] {
        progress.stage(&format!("{name}: minimum-state fit and V-g-f sweep"));
        let m = model(p, &ms)?;
        let (lo, hi) = nominal_range(p);
        let fa = m.flutter_analysis(&sweep(lo, hi), SPEED_TOL)?;
        let id = format!("{name}.ms.V_F");
        let c = flutter(&id, &fa)?;
        let roger = nominal_flutter(p, &id)?;
        let source = format!("{src} (thesis: Roger fit); ours: minimum-state, 7 shared lags");
        r.push(record(&id, &source, Some(v_th), c.speed, "m/s")?);
        r.push(record(
            &format!("{name}.ms.f_F"),
            &source,
            Some(f_th),
            c.freq_hz,
            "Hz",
        )?);
        r.push(record(
            &format!("{name}.ms.V_F_over_roger"),
            "ours: minimum-state / Roger V_F",
            None,
            c.speed / roger.speed,
            "-",
        )?);
        r.push(record(
            &format!("{name}.ms.n_states"),
            "ours: 2n + n_ms (Roger: (n_lag + 2)·n)",
            None,
            m.n_states() as f64,
            "count",
        )?);
        r.push(record(
            &format!("{name}.ms.rfa.worst_rel_error"),
            "minimum-state fit (ours)",
            None,
            m.fit_summary().worst.unwrap_or(f64::NAN),
            "-",
        )?);
    }
    Ok(())
}

fn rfa_worst(p: Preset) -> Result<f64, ReproError> {
    let s = TypicalSection::new(p.params()).map_err(dynsys::DynError::from)?;
    let aero = aeromodel::AeroMatrices::new(&s.geometry());
    let rfa =
        aeromodel::RogerRfa::fit(&aero, &RfaSettings::default()).map_err(dynsys::DynError::from)?;
    Ok(rfa.report.worst())
}
