//! `continuation`: the LCO branches behind the thesis' time-domain sweeps (beyond the thesis):
//! shooting, Floquet multipliers and pseudo-arclength continuation (`orbits`, over the
//! aeroelastic family of `studies::continuation`), started from the time-domain LCO and from
//! every describing-function root, to settle what the sweeps leave open — which LCOs exist,
//! which are stable, where they are born and lose stability.

use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use figures::{amplitude_series, bifurcation_series, Plot, Series, Style};
use orbits::{explore, BifurcationKind, ContinuationSettings, Exploration, ShootingSettings};
use studies::continuation::{
    bifurcation_points, branch_curves, start_from_describing_function, start_from_time_run,
    AeroFamily, CurvePoint,
};
use studies::progress::Progress;
use studies::sweep::{Case, Parameter};

use crate::{flutter_speed, push_figure, record, Output, ReproError};

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn sweep_err(e: studies::sweep::SweepError) -> ReproError {
    ReproError::Integration(e.to_string())
}

fn orbit_err(e: orbits::OrbitError) -> ReproError {
    ReproError::Integration(e.to_string())
}

fn model(p: aeromodel::Preset) -> Result<AeroelasticModel, ReproError> {
    Ok(AeroelasticModel::from_section(
        &aeromodel::TypicalSection::new(p.params()).map_err(dynsys::DynError::from)?,
        &aeromodel::AeroConfig::default(),
    )?)
}

/// Explorations from several starts, with the branches found twice dropped (a branch is
/// known when its middle point lies on a known branch).
struct Picture {
    family: AeroFamily,
    explorations: Vec<Exploration>,
    curves: Vec<Vec<Vec<CurvePoint>>>,
}

impl Picture {
    fn new(family: AeroFamily) -> Self {
        Self {
            family,
            explorations: Vec::new(),
            curves: Vec::new(),
        }
    }

    /// Whether a point (value, max of DOF 0, frequency) lies on a known branch.
    fn known(&self, p: &CurvePoint) -> bool {
        self.curves.iter().flatten().any(|c| {
            c.windows(2).any(|w| {
                let (a, b) = (&w[0], &w[1]);
                let (lo, hi) = (a.value.min(b.value), a.value.max(b.value));
                if !(p.value >= lo && p.value <= hi) || hi == lo {
                    return false;
                }
                let u = (p.value - a.value) / (b.value - a.value);
                let hi_ = a.extremes[0].1 + u * (b.extremes[0].1 - a.extremes[0].1);
                let lo_ = a.extremes[0].0 + u * (b.extremes[0].0 - a.extremes[0].0);
                let f = a.frequency + u * (b.frequency - a.frequency);
                let close = |x: f64, y: f64| (x - y).abs() < 1e-3 * y.abs().max(x.abs());
                // The branch itself or its mirror image (x → −x).
                (close(hi_, p.extremes[0].1) && close(lo_, p.extremes[0].0)
                    || close(-lo_, p.extremes[0].1) && close(-hi_, p.extremes[0].0))
                    && close(f, p.frequency)
            })
        })
    }

    /// Adds the exploration from `start` if its first branch is new.
    fn add(
        &mut self,
        start: &orbits::Start,
        settings: &ContinuationSettings,
    ) -> Result<bool, ReproError> {
        let ex = explore(&self.family, start, settings).map_err(orbit_err)?;
        let curves = branch_curves(&self.family, &ex).map_err(sweep_err)?;
        let first = &curves[0];
        if first.is_empty() || self.known(&first[first.len() / 2]) {
            return Ok(false);
        }
        self.explorations.push(ex);
        self.curves.push(curves);
        Ok(true)
    }

    fn n_branches(&self) -> usize {
        self.explorations.iter().map(|e| e.branches.len()).sum()
    }

    fn bifurcations(&self) -> impl Iterator<Item = &orbits::Bifurcation> {
        self.explorations.iter().flat_map(|e| e.bifurcations.iter())
    }
}

/// A1 with δ = 0.5° on β, 5–50 m/s.
fn a1(out: &mut Output, progress: &dyn Progress) -> Result<(), ReproError> {
    let m = model(aeromodel::Preset::A1)?;
    let kb = m.displacement_index(2).expect("beta is a state");
    let case = Case {
        model: m.clone(),
        speed: 30.0,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, deg(0.5))],
            ..Default::default()
        },
        observe: vec![2],
    };
    let family = AeroFamily {
        case: case.clone(),
        parameter: Parameter::Airspeed,
    };
    let settings = ContinuationSettings::new(5.0, 50.0, 400).map_err(orbit_err)?;
    let mut pic = Picture::new(family.clone());
    let mut x0 = vec![0.0; m.n_states()];
    x0[kb] = deg(1.0);
    let start = start_from_time_run(&family, 30.0, &x0, 60.0, 1e-3).map_err(sweep_err)?;
    pic.add(&start, &settings)?;
    // What each DF start gave: which roots' shooting converges (from a first-harmonic
    // guess) decides how many branches the picture has, so the record says it.
    let mut outcomes = Vec::new();
    for v in [10.0, 20.0, 30.0, 40.0] {
        let mut n = 0;
        let (mut new, mut known, mut failed) = (0, 0, 0);
        while let Ok((start, _)) = start_from_describing_function(&family, v, v, n) {
            // A DF root whose shooting does not converge adds nothing; a converged one adds
            // its branches when they are new.
            match pic.add(&start, &settings) {
                Ok(true) => new += 1,
                Ok(false) => known += 1,
                Err(_) => failed += 1,
            }
            n += 1;
        }
        outcomes.push(format!(
            "{v} m/s: {new} new, {known} known, {failed} not converged"
        ));
    }
    progress.stage("A1 branches done");
    out.records.push(record(
        "A1.cont.n_branches",
        &format!(
            "Fig. 21 (ours: distinct LCO branches from the time-domain LCO and every DF root at 10-40 m/s; DF roots {})",
            outcomes.join("; ")
        ),
        None,
        pic.n_branches() as f64,
        "-",
    )?);
    let mut folds: Vec<f64> = pic
        .bifurcations()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.value)
        .collect();
    folds.sort_by(f64::total_cmp);
    // One record per distinct fold (the same fold is met by several starts, and by a branch
    // and its mirror image).
    folds.dedup_by(|a, b| (*a - *b).abs() < 1e-6 * b.abs());
    for (i, f) in folds.iter().enumerate() {
        out.records.push(record(
            &format!("A1.cont.fold_speed.{}", i + 1),
            "Fig. 21 (ours: folds of the exact LCO branches)",
            None,
            *f,
            "m/s",
        )?);
    }
    // At 30 m/s: the time-domain LCO solved exactly.
    let sys = orbits::Family::system(&family, 30.0)
        .map_err(|e| ReproError::Integration(e.to_string()))?;
    let o = orbits::solve(
        &sys,
        &start.state,
        start.period,
        &ShootingSettings::default(),
    )
    .map_err(orbit_err)?;
    let ext = studies::continuation::orbit_extremes(&family, 30.0, &o).map_err(sweep_err)?;
    out.records.push(record(
        "A1.cont.mu_max_V30",
        "ours: largest nontrivial Floquet multiplier of the time-domain LCO at 30 m/s",
        None,
        o.max_abs_multiplier(),
        "-",
    )?);
    out.records.push(record(
        "A1.cont.amp_V30_deg",
        "ours: max beta of the LCO at 30 m/s by shooting",
        None,
        ext[0].1.to_degrees(),
        "deg",
    )?);
    // Figure.
    let mut plot = Plot::new(
        "A1: LCO branches by shooting and continuation",
        "V [m/s]",
        "max beta [deg]",
    )
    .subtitle("A1, delta = 0.5 deg on beta; DF = describing function (first harmonic U1)");
    let drawn: Vec<_> = pic.explorations.iter().zip(&pic.curves).collect();
    plot = with_branches(plot, &pic.family, &drawn, 0, 1.0)?;
    let elt = freqdomain::classic_elt(
        &m,
        &freqdomain::EltSettings::new(2, dynsys::SweepSettings::new(5.0, 50.0, 200)),
    )
    .map_err(|e| ReproError::Integration(e.to_string()))?;
    // The DF branches by stability class, in the classes' fixed styles (unstable dashed), as
    // in every other branch figure.
    let classes = crate::ch4::elt::elt_class_series(
        &elt,
        [
            "DF: stable LCO, others stable",
            "DF: stable LCO, another mode unstable",
            "DF: unstable LCO",
        ],
        |q| (q.speed, 0.5 * q.u1_over_delta),
    );
    let styles = [
        Style::DF_OBSERVABLE,
        Style::DF_OTHER_MODE_UNSTABLE,
        Style::DF_UNSTABLE,
    ];
    for (((label, pts), style), unstable) in
        classes.into_iter().zip(styles).zip([false, false, true])
    {
        if pts.iter().any(|p| p.0.is_finite()) {
            plot = plot.with(
                Series::new(label, pts)
                    .style(style)
                    .unstable(unstable)
                    .may_diverge(),
            );
        }
    }
    push_figure(out, "continuation_a1.svg", plot.svg())?;
    Ok(())
}

/// The code of a bifurcation kind in the `…_kind` records: 1 fold, 2 period doubling,
/// 3 Neimark–Sacker, 4 symmetry breaking, 5 branch point, 6 grazing, 7 branch end.
fn kind_code(k: BifurcationKind) -> f64 {
    match k {
        BifurcationKind::Fold => 1.0,
        BifurcationKind::PeriodDoubling => 2.0,
        BifurcationKind::NeimarkSacker => 3.0,
        BifurcationKind::SymmetryBreaking => 4.0,
        BifurcationKind::BranchPoint => 5.0,
        BifurcationKind::Grazing => 6.0,
        BifurcationKind::BranchEnd => 7.0,
    }
}

const KIND_CODES: &str = "kind code: 1 fold, 2 period doubling, 3 Neimark-Sacker, 4 symmetry breaking, 5 branch point, 6 grazing, 7 branch end";

/// The bifurcation of branch `b` of `ex` located between the parameter values `lo` and `hi`.
///
/// A branch point comes first: where another branch crosses, the walk may leave the crossing
/// on either branch, and when round-off sends it onto the one that turns back, a fold is
/// located at the same value. The crossing is what the orbit meets there either way.
fn between(ex: &Exploration, b: usize, lo: f64, hi: f64) -> Option<&orbits::Bifurcation> {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let mut inside = ex
        .bifurcations
        .iter()
        .filter(|x| x.branch == b && x.kind != BifurcationKind::BranchEnd)
        .filter(|x| x.value >= lo - 1e-9 && x.value <= hi + 1e-9);
    let first = inside.clone().next();
    inside
        .find(|x| x.kind == BifurcationKind::BranchPoint)
        .or(first)
}

/// From the start point of branch 0, the first point along `dir` (+1: increasing index) at
/// which `keep` fails, and the bifurcation located before it.
fn first_loss<'a>(
    ex: &'a Exploration,
    v0: f64,
    dir: isize,
    keep: &dyn Fn(usize) -> bool,
) -> Option<(usize, Option<&'a orbits::Bifurcation>)> {
    let pts = &ex.branches[0].points;
    let i0 = pts.iter().position(|p| (p.value - v0).abs() < 1e-12)?;
    let mut i = i0 as isize;
    loop {
        let j = i + dir;
        if j < 0 || j as usize >= pts.len() {
            return None;
        }
        if !keep(j as usize) {
            let (a, b) = (&pts[i as usize], &pts[j as usize]);
            return Some((i as usize, between(ex, 0, a.value, b.value)));
        }
        i = j;
    }
}

/// The two ends of the range, along branch 0 of `ex` from the start point at `v0`, where
/// `keep` holds: records `{id}_lo`/`{id}_hi` (V/V_F, against `thesis`) and their `_kind`s, the
/// bifurcation located at each end or the branch's end point. Returns the lower end's value.
fn range_end_records(
    out: &mut Output,
    ex: &Exploration,
    v0: f64,
    vf: f64,
    keep: &dyn Fn(usize) -> bool,
    id: &str,
    src: &str,
    thesis: [f64; 2],
) -> Result<f64, ReproError> {
    let pts = &ex.branches[0].points;
    let mut lo = f64::NAN;
    for (tag, dir, thesis) in [("lo", -1isize, thesis[0]), ("hi", 1, thesis[1])] {
        let id = format!("{id}_{tag}");
        let (value, kind) = match first_loss(ex, v0, dir, keep) {
            Some((i, bif)) => (
                bif.map_or(pts[i].value, |b| b.value),
                bif.map_or(0.0, |b| kind_code(b.kind)),
            ),
            None => {
                let end = if dir < 0 {
                    &pts[0]
                } else {
                    &pts[pts.len() - 1]
                };
                (end.value, kind_code(BifurcationKind::BranchEnd))
            }
        };
        if dir < 0 {
            lo = value;
        }
        out.records
            .push(record(&id, src, Some(thesis), value / vf, "V/V_F")?);
        out.records.push(record(
            &format!("{id}_kind"),
            &format!("ours: what ends it there ({KIND_CODES}; 0: none located)"),
            None,
            kind,
            "-",
        )?);
    }
    Ok(lo)
}

/// `plot` with the branches of every exploration — the largest value of observed DOF `dof`
/// \[deg\] against `x_scale · value`, in the fixed style of every branch figure (stable
/// solid, unstable dashed) — and their bifurcations, one marker series per kind in the kind's
/// fixed style (docs/figures.md).
fn with_branches(
    mut plot: Plot,
    family: &AeroFamily,
    drawn: &[(&Exploration, &Vec<Vec<CurvePoint>>)],
    dof: usize,
    x_scale: f64,
) -> Result<Plot, ReproError> {
    let y_scale = 180.0 / std::f64::consts::PI;
    let curves: Vec<&[Vec<CurvePoint>]> = drawn.iter().map(|(_, c)| c.as_slice()).collect();
    for s in amplitude_series(&curves, dof, x_scale, y_scale) {
        plot = plot.with(s);
    }
    let mut marks = Vec::new();
    for (ex, _) in drawn {
        marks.extend(bifurcation_points(family, ex, dof, x_scale, y_scale).map_err(sweep_err)?);
    }
    for s in bifurcation_series(&marks) {
        plot = plot.with(s);
    }
    Ok(plot)
}

/// A2 with δ = 0.5° on β: where the symmetric LCO loses stability, and to what.
fn a2(out: &mut Output, progress: &dyn Progress) -> Result<(), ReproError> {
    progress.stage("A2 branches");
    let m = model(aeromodel::Preset::A2)?;
    let vf = flutter_speed(&m, "A2.V_F")?;
    let kb = m.displacement_index(2).expect("beta is a state");
    let case = Case {
        model: m.clone(),
        speed: 0.5 * vf,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, deg(0.5))],
            ..Default::default()
        },
        observe: vec![2],
    };
    let family = AeroFamily {
        case,
        parameter: Parameter::Airspeed,
    };
    let mut x0 = vec![0.0; m.n_states()];
    x0[kb] = deg(1.0);
    let v0 = 0.5 * vf;
    let start = start_from_time_run(&family, v0, &x0, 70.0, 1e-3).map_err(sweep_err)?;
    let settings = ContinuationSettings::new(0.3 * vf, 0.99 * vf, 500)
        .and_then(|s| s.with_max_branches(6))
        .map_err(orbit_err)?;
    let ex = explore(&family, &start, &settings).map_err(orbit_err)?;
    let pts = &ex.branches[0].points;
    let keep = |j: usize| pts[j].symmetric && pts[j].orbit.is_stable();
    let src = "Fig. 30/32 (\"V/V_F = 0.77, even harmonics appear\"; ours: the stable symmetric LCO, continued up from the time-domain LCO at 0.5 V_F, loses stability; our sweep's even harmonics: 0.93)";
    match first_loss(&ex, v0, 1, &keep) {
        Some((i, bif)) => {
            let value = bif.map_or(pts[i].value, |b| b.value);
            out.records.push(record(
                "A2.cont.symmetric_lco_loses_stability_V_over_VF",
                src,
                Some(0.77),
                value / vf,
                "V/V_F",
            )?);
            out.records.push(record(
                "A2.cont.symmetric_lco_loses_stability_kind",
                &format!("ours: the bifurcation where it does ({KIND_CODES}; 0: none located)"),
                None,
                bif.map_or(0.0, |b| kind_code(b.kind)),
                "-",
            )?);
        }
        None => {
            return Err(ReproError::Missing {
                id: "A2.cont.symmetric_lco_loses_stability_V_over_VF".into(),
                why: "the symmetric LCO stays stable up to 0.99 V_F".into(),
            })
        }
    }
    let asym: Vec<f64> = ex
        .branches
        .iter()
        .flat_map(|b| b.points.iter())
        .filter(|p| !p.symmetric)
        .map(|p| p.value / vf)
        .collect();
    if !asym.is_empty() {
        let lo = asym.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = asym.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let stable = ex
            .branches
            .iter()
            .flat_map(|b| b.points.iter())
            .filter(|p| !p.symmetric && p.orbit.is_stable())
            .count();
        let n = ex
            .branches
            .iter()
            .flat_map(|b| b.points.iter())
            .filter(|p| !p.symmetric)
            .count();
        let src = format!("ours: asymmetric LCOs found ({stable} of {n} points stable)");
        out.records.push(record(
            "A2.cont.asymmetric_lco_range_lo",
            &src,
            None,
            lo,
            "V/V_F",
        )?);
        out.records.push(record(
            "A2.cont.asymmetric_lco_range_hi",
            &src,
            None,
            hi,
            "V/V_F",
        )?);
    }
    let curves = branch_curves(&family, &ex).map_err(sweep_err)?;
    let k = 1.0 / vf;
    let plot = Plot::new(
        "A2: LCO branches by shooting and continuation",
        "V/V_F [-]",
        "max beta [deg]",
    )
    .subtitle("A2, delta = 0.5 deg on beta; start: time-domain LCO at 0.5 V_F");
    let plot = with_branches(plot, &family, &[(&ex, &curves)], 0, k)?;
    push_figure(out, "continuation_a2.svg", plot.svg())?;
    Ok(())
}

/// A3 (chapter 5): scenario ii at 52.6 % V_F, scenario iii's simple LCO.
fn a3(out: &mut Output, progress: &dyn Progress) -> Result<(), ReproError> {
    progress.stage("A3 branches");
    let m = model(aeromodel::Preset::A3)?;
    let vf = flutter_speed(&m, "A3.V_F")?;
    let kb = m.displacement_index(2).expect("beta is a state");
    let kg = m.displacement_index(3).expect("gamma is a state");
    let v526 = 13.05;
    // Scenario ii: freeplay in the tab only.
    let ii = AeroFamily {
        case: Case {
            model: m.clone(),
            speed: v526,
            nonlinearities: Nonlinearities {
                freeplays: vec![Freeplay::symmetric(3, deg(0.4))],
                ..Default::default()
            },
            observe: vec![3, 2],
        },
        parameter: Parameter::Airspeed,
    };
    let settings = ContinuationSettings::new(0.2 * vf, 0.99 * vf, 500)
        .and_then(|s| s.with_max_branches(6))
        .map_err(orbit_err)?;
    let mut pic = Picture::new(ii.clone());
    // Time runs from several tab and CS deflections at 52.6 % V_F (the sweeps arrive with
    // different states; both of their LCOs are among these).
    for (dof, d) in [(kg, 0.5), (kg, 2.0), (kg, 5.0), (kb, 1.0), (kb, 3.0)] {
        let mut x0 = vec![0.0; m.n_states()];
        x0[dof] = deg(d);
        if let Ok(start) = start_from_time_run(&ii, v526, &x0, 70.0, 1e-3) {
            let _ = pic.add(&start, &settings);
        }
    }
    // Every orbit on every branch at 52.6 % V_F.
    let mut found: Vec<(orbits::Orbit, Vec<(f64, f64)>)> = Vec::new();
    for ex in &pic.explorations {
        for b in &ex.branches {
            for o in orbits::solve_on_branch(&ii, b, v526, &ShootingSettings::default())
                .unwrap_or_default()
            {
                let ext =
                    studies::continuation::orbit_extremes(&ii, v526, &o).map_err(sweep_err)?;
                let dup = found.iter().any(|(p, e)| {
                    (p.period / o.period - 1.0).abs() < 1e-6
                        && ((e[0].1 - ext[0].1).abs() < 1e-7 && (e[0].0 - ext[0].0).abs() < 1e-7
                            || (e[0].1 + ext[0].0).abs() < 1e-7 && (e[0].0 + ext[0].1).abs() < 1e-7)
                });
                if !dup {
                    found.push((o, ext));
                }
            }
        }
    }
    let n_stable = found.iter().filter(|(o, _)| o.is_stable()).count();
    let list: Vec<String> = found
        .iter()
        .map(|(o, e)| {
            format!(
                "{:.3} deg {:.2} Hz {}",
                e[0].1.to_degrees(),
                o.frequency(),
                if o.is_stable() { "stable" } else { "unstable" }
            )
        })
        .collect();
    out.records.push(record(
        "A3.ch5.ii.cont.n_lco_at_52.6",
        &format!("§5.4 (two coexisting LCOs reached by the sweeps at 52.6 % V_F; ours, every LCO on the branches through the time-domain LCOs, mirror images once: {}; {n_stable} stable)", list.join("; ")),
        Some(2.0),
        found.len() as f64,
        "-",
    )?);
    // Scenario iii: both freeplays; the simple LCO branch through the time-domain LCO at
    // 0.7 V_F, and what ends it.
    let iii = AeroFamily {
        case: Case {
            model: m.clone(),
            speed: 0.7 * vf,
            nonlinearities: Nonlinearities {
                freeplays: vec![
                    Freeplay::symmetric(2, deg(0.2)),
                    Freeplay::symmetric(3, deg(0.4)),
                ],
                ..Default::default()
            },
            observe: vec![2, 3],
        },
        parameter: Parameter::Airspeed,
    };
    let mut x0 = vec![0.0; m.n_states()];
    x0[kg] = deg(0.5);
    let v0 = 0.7 * vf;
    let start = start_from_time_run(&iii, v0, &x0, 70.0, 1e-3).map_err(sweep_err)?;
    let ex =
        explore(&iii, &start, &settings.clone().with_branch_switching(false)).map_err(orbit_err)?;
    let pts = &ex.branches[0].points;
    let simple: Vec<bool> = pts
        .iter()
        .map(|p| {
            studies::continuation::orbit_inversions(&iii, p.value, &p.orbit)
                .map(|n| n.iter().all(|&k| k == 2) && p.orbit.is_stable())
        })
        .collect::<Result<_, _>>()
        .map_err(sweep_err)?;
    let lo = range_end_records(
        out,
        &ex,
        v0,
        vf,
        &|j| simple[j],
        "A3.ch5.iii.cont.simple_lco",
        "§5.4 (\"the same LCO in both directions from 47 % to 89 % V_F\"; ours: the stable simple LCO continued from the time-domain LCO at 0.7 V_F)",
        [0.47, 0.89],
    )?;
    // Between the thesis' 47 % and our lower end: every orbit of the branch there (all its
    // passes through that speed band, not only the simple LCO's) and how many are stable.
    let band: Vec<&orbits::BranchPoint> = pts
        .iter()
        .filter(|p| p.value >= 0.47 * vf && p.value < lo)
        .collect();
    let n_stable = band.iter().filter(|p| p.orbit.is_stable()).count();
    out.records.push(record(
        "A3.ch5.iii.cont.n_stable_points_0.47_to_lo",
        &format!(
            "ours: stable orbits among the branch's {} points between 0.47 V_F and the lower end (the simple LCO there keeps a real multiplier above 1)",
            band.len()
        ),
        None,
        n_stable as f64,
        "count",
    )?);
    // Scenario i: the CS freeplay alone. The sweeps' "complex LCO from 18 %" counted the flat
    // turning points of single-loop orbits; the branch picture follows the multi-loop LCO a
    // time run lands on at 0.55 V_F (period ≈ 0.6 s, 24–32 inversion points) and reports
    // where it stops being stable.
    let i_fam = AeroFamily {
        case: Case {
            nonlinearities: Nonlinearities {
                freeplays: vec![Freeplay::symmetric(2, deg(0.2))],
                ..Default::default()
            },
            ..iii.case.clone()
        },
        parameter: Parameter::Airspeed,
    };
    let vi = 0.55 * vf;
    let mut xb = vec![0.0; m.n_states()];
    xb[kb] = deg(0.3);
    // The multi-loop orbit settles slowly: Eq. 15 holds only after a few hundred seconds.
    let start_i = start_from_time_run(&i_fam, vi, &xb, 400.0, 1e-3).map_err(sweep_err)?;
    let settings_i = ContinuationSettings::new(0.02 * vf, 0.99 * vf, 600)
        .and_then(|s| s.with_max_branches(1))
        .map_err(orbit_err)?
        .with_branch_switching(false);
    let ex_i = explore(&i_fam, &start_i, &settings_i).map_err(orbit_err)?;
    let pts_i = &ex_i.branches[0].points;
    let complex_i = pts_i
        .iter()
        .map(|p| {
            studies::continuation::orbit_inversions(&i_fam, p.value, &p.orbit)
                .map(|n| n[0] > 2 && p.orbit.is_stable())
        })
        .collect::<Result<Vec<bool>, _>>()
        .map_err(sweep_err)?;
    range_end_records(
        out,
        &ex_i,
        vi,
        vf,
        &|j| complex_i[j],
        "A3.ch5.i.cont.complex_lco",
        "§5.3.3/§5.4 (scenario i: \"more complex LCO\" from about 46 % V_F until V_F; ours: the stable multi-loop LCO continued from the time-domain LCO at 0.55 V_F)",
        [0.46, 1.0],
    )?;
    let at = pts_i
        .iter()
        .position(|p| (p.value - vi).abs() < 1e-12)
        .map(|i| &pts_i[i])
        .ok_or_else(|| ReproError::Missing {
            id: "A3.ch5.i.cont.complex_lco_period_s".into(),
            why: "the start point is not on the branch".into(),
        })?;
    out.records.push(record(
        "A3.ch5.i.cont.complex_lco_period_s",
        "ours: period of the multi-loop LCO at 0.55 V_F (the simple LCO's is about 0.08 s)",
        None,
        at.orbit.period,
        "s",
    )?);
    let curves = branch_curves(&iii, &ex).map_err(sweep_err)?;
    let k = 1.0 / vf;
    let plot = Plot::new(
        "A3 scenario iii: the LCO branch by shooting and continuation",
        "V/V_F [-]",
        "max gamma [deg]",
    )
    .subtitle("A3, delta_beta = 0.2 deg, delta_gamma = 0.4 deg; start: time-domain LCO at 0.7 V_F");
    let plot = with_branches(plot, &iii, &[(&ex, &curves)], 1, k)?;
    push_figure(out, "continuation_a3_iii.svg", plot.svg())?;
    let curves_i = branch_curves(&i_fam, &ex_i).map_err(sweep_err)?;
    let plot = Plot::new(
        "A3 scenario i: the multi-loop LCO branch by shooting and continuation",
        "V/V_F [-]",
        "max beta [deg]",
    )
    .subtitle("A3, delta_beta = 0.2 deg (CS freeplay only); start: time-domain LCO at 0.55 V_F");
    let plot = with_branches(plot, &i_fam, &[(&ex_i, &curves_i)], 0, k)?;
    push_figure(out, "continuation_a3_i.svg", plot.svg())?;
    Ok(())
}

/// Runs the target.
pub fn run(progress: &dyn Progress) -> Result<Output, ReproError> {
    let mut out = Output::default();
    a1(&mut out, progress)?;
    a2(&mut out, progress)?;
    a3(&mut out, progress)?;
    Ok(out)
}
