//! The run of an `lco-continuation`: the exploration's branches as orbits with their
//! extremes, the exact solves at the `report_at` values, the CSV tables, and the branch figure
//! with the time-domain sweeps and describing-function branches of the same scenario overlaid.

use std::fmt::Write as _;

use figures::{Mark, Plot, Series, Style};
use orbits::{solve_on_branch, EndReason, Orbit};
use studies::continuation::orbit_extremes;

use super::result::{
    BifurcationPoint, Complex, ContinuationEnvelope, ContinuationResult, DfRootResult, EndResult,
    EnvelopeAtSpeed, OnsetResult, OrbitBranch, OrbitPoint, OriginResult, ReportedOrbit,
    StartAttemptResult, StartResult,
};
use super::{
    at, parameter_name, point_budget, run_exploration, setup, shooting, ContinuationSpec, Setup,
};
use crate::analysis::context::{c, err, svg_file, Ctx, Produced, Res};
use crate::analysis::describing::EltPoint;
use crate::analysis::point::fin;
use crate::analysis::{Analysis, AnalysisOutput, AnalysisSpec, Earlier};
use crate::spec::ParameterSpec;
use studies::envelope::{BranchOrbit, Located};

/// One orbit with what the tables and the figure need.
struct Solved {
    /// Parameter value in the scenario's unit.
    value: f64,
    orbit: Orbit,
    symmetric: bool,
    /// `(min, max)` of each observed DOF in its scenario unit.
    extremes: Vec<(f64, f64)>,
    /// The peak acceleration at `acceleration_at` [m/s²], when asked for.
    peak_acceleration: Option<f64>,
}

impl Solved {
    /// The orbit as it is listed in the result.
    fn result(&self, s: &Setup) -> OrbitPoint {
        OrbitPoint {
            peak_acceleration_m_s2: self.peak_acceleration.and_then(fin),
            ..OrbitPoint::new(
                self.value,
                &self.orbit,
                self.symmetric,
                &s.observe,
                &self.extremes,
                &s.rotation,
            )
        }
    }
}

fn solved(s: &Setup, value: f64, lib: f64, orbit: Orbit, symmetric: bool) -> Res<Solved> {
    let ext = orbit_extremes(&s.family, lib, &orbit).map_err(err)?;
    let extremes = s
        .observe
        .iter()
        .zip(ext)
        .map(|(&l, (lo, hi))| {
            let r = s.rotation.get(l).copied().unwrap_or(l != 0);
            (crate::dof::to_user(r, lo), crate::dof::to_user(r, hi))
        })
        .collect();
    let peak_acceleration = match &s.accel {
        Some(w) => Some(
            studies::acceleration::orbit_peak_acceleration(
                &s.family,
                lib,
                &orbit,
                w,
                studies::acceleration::DEFAULT_SAMPLES,
            )
            .map_err(err)?
            .peak,
        ),
        None => None,
    };
    Ok(Solved {
        value,
        orbit,
        symmetric,
        extremes,
        peak_acceleration,
    })
}

/// The run of an `lco-continuation`: the exploration, the exact solves at the `report_at`
/// values, the tables and the branch figure (with the scenario's other analyses overlaid).
pub(super) fn continuation(
    ctx: &Ctx,
    a: &Analysis,
    k: &ContinuationSpec,
    others: &Earlier,
) -> Res<Produced<ContinuationResult>> {
    let s = setup(ctx, k)?;
    // Steps: the start, every point the walks may add, the results, each report_at value.
    ctx.progress
        .start(&a.name, 2 + point_budget(k) + k.report_at.len() as u64);
    let (st, (solved_start, root), ex) = run_exploration(ctx, k, &s)?;
    ctx.progress.inc(1);
    let mut warnings = Vec::new();
    let l0 = s.observe[0];
    let u0 = ctx.unit(l0);
    let pu = s.unit;
    let pname = parameter_name(k);
    let from_lib = |v: f64| (s.from_lib)(v);

    // Branches and their points.
    let mut branch_results = Vec::new();
    let mut branch_points: Vec<Vec<Solved>> = Vec::new();
    for b in &ex.branches {
        let pts: Vec<Solved> = b
            .points
            .iter()
            .map(|p| solved(&s, from_lib(p.value), p.value, p.orbit.clone(), p.symmetric))
            .collect::<Res<_>>()?;
        branch_results.push(OrbitBranch {
            id: b.id,
            origin: OriginResult::new(&b.origin, &from_lib),
            ends: b.ends.iter().map(EndResult::new).collect(),
            n_points: pts.len(),
            points: pts.iter().map(|p| p.result(&s)).collect(),
        });
        branch_points.push(pts);
    }
    ctx.progress.inc(1);

    // Exact solves at the report_at values.
    let sh = shooting(k)?;
    let mut reported: Vec<(usize, Solved)> = Vec::new();
    for &v in &k.report_at {
        let lib = (s.to_lib)(v);
        let mut reached = false;
        for b in &ex.branches {
            let sym = s.family.is_symmetric();
            match solve_on_branch(&s.family, b, lib, &sh) {
                Ok(orbits) => {
                    for o in orbits {
                        reached = true;
                        // Symmetric: the branch's own points around v say so (the involution
                        // maps a symmetric orbit onto itself).
                        let symmetric = sym && near_symmetric(b, lib);
                        reported.push((b.id, solved(&s, v, lib, o, symmetric)?));
                    }
                }
                Err(e) => warnings.push(format!(
                    "report_at {v} {pu}: branch {} could not be solved there: {e}",
                    b.id
                )),
            }
        }
        if !reached {
            warnings.push(format!("report_at {v} {pu}: no branch reaches this value"));
        }
        ctx.progress.inc(1);
    }
    let reported_results: Vec<ReportedOrbit> = reported
        .iter()
        .map(|(b, p)| ReportedOrbit {
            orbit: p.result(&s),
            branch: *b,
        })
        .collect();

    // Bifurcations.
    let bifurcation_results: Vec<BifurcationPoint> = ex
        .bifurcations
        .iter()
        .map(|bf| BifurcationPoint {
            kind: bf.kind.name(),
            value: fin(from_lib(bf.value)),
            branch: bf.branch,
            uncertainty: fin((from_lib(bf.value + bf.uncertainty) - from_lib(bf.value)).abs()),
            multiplier: bf.multiplier.map(|m| Complex::new(m.re, m.im)),
            detail: bf.detail.clone(),
            started_branch: bf.started,
            period_s: fin(bf.orbit.period),
            frequency_hz: fin(bf.orbit.frequency()),
        })
        .collect();
    for b in &ex.branches {
        for e in &b.ends {
            if let EndReason::StepFailed(why) = e {
                warnings.push(format!(
                    "branch {} ended where no step converged: {why}",
                    b.id
                ));
            }
        }
    }

    // CSV files.
    let dof_cols: String = s
        .observe
        .iter()
        .map(|&l| {
            let u = ctx.unit(l);
            format!(",{n}_max_{u},{n}_min_{u}", n = ctx.name(l))
        })
        .collect();
    // The peak acceleration's column only when asked for (the other tables are unchanged).
    let acc_col = if s.accel.is_some() {
        ",peak_acceleration_m_s2"
    } else {
        ""
    };
    let header = format!("branch,value,period_s,frequency_hz,stable,max_abs_multiplier,trivial_multiplier_error,symmetric,switchings_per_period{dof_cols}{acc_col}\n");
    let row = |csv: &mut String, b: usize, p: &Solved| {
        let o = &p.orbit;
        let _ = write!(
            csv,
            "{b},{},{},{},{},{},{},{},{}",
            c(p.value),
            c(o.period),
            c(o.frequency()),
            o.is_stable(),
            c(o.max_abs_multiplier()),
            c(o.trivial_multiplier_error()),
            p.symmetric,
            o.switchings()
        );
        for &(lo, hi) in &p.extremes {
            let _ = write!(csv, ",{},{}", c(hi), c(lo));
        }
        if let Some(a) = p.peak_acceleration {
            let _ = write!(csv, ",{}", c(a));
        }
        csv.push('\n');
    };
    let mut points_csv = header.clone();
    for (b, pts) in ex.branches.iter().zip(&branch_points) {
        for p in pts {
            row(&mut points_csv, b.id, p);
        }
    }
    let mut reported_csv = header;
    for (b, p) in &reported {
        row(&mut reported_csv, *b, p);
    }
    let mut bif_csv =
        String::from("kind,value,branch,uncertainty,multiplier_re,multiplier_im,detail\n");
    for bf in &ex.bifurcations {
        let (re, im) = bf.multiplier.map_or((f64::NAN, f64::NAN), |m| (m.re, m.im));
        let _ = writeln!(
            bif_csv,
            "{},{},{},{},{},{},\"{}\"",
            bf.kind.name(),
            c(from_lib(bf.value)),
            bf.branch,
            c(bf.uncertainty),
            c(re),
            c(im),
            bf.detail.replace('"', "'")
        );
    }
    let mut files = vec![
        (format!("{}.points.csv", a.name), points_csv.into_bytes()),
        (
            format!("{}.reported.csv", a.name),
            reported_csv.into_bytes(),
        ),
        (format!("{}.bifurcations.csv", a.name), bif_csv.into_bytes()),
    ];

    // Figure: max of the first observed DOF against the parameter.
    let mut plot = Plot::new(
        format!(
            "{}: LCO branches, max {} vs {pname}",
            ctx.title(a),
            ctx.name(l0)
        ),
        format!("{pname} [{pu}]"),
        format!("max {} [{u0}]", ctx.name(l0)),
    )
    .subtitle(format!(
        "{} · shooting + continuation from {}",
        ctx.case_label(),
        match &k.start.describing_function {
            Some(d) => format!("DF root {} at {} m/s", d.branch, d.speed_m_s),
            None => format!("a time run at {}", at(k)),
        }
    ));
    // The fixed styles of every branch figure (docs/figures.md): LCO lines black, stable
    // solid and unstable dashed; each bifurcation kind its own colour and shape.
    let lines: Vec<Vec<(f64, f64, bool)>> = branch_points
        .iter()
        .map(|b| {
            b.iter()
                .map(|p| (p.value, p.extremes[0].1, p.orbit.is_stable()))
                .collect()
        })
        .collect();
    for line in figures::lco_branch_series(&lines) {
        plot = plot.with(line);
    }
    if !reported.is_empty() {
        plot = plot.with(
            Series::new(
                "report_at orbits",
                reported
                    .iter()
                    .map(|(_, p)| (p.value, p.extremes[0].1))
                    .collect(),
            )
            .mark(Mark::Markers)
            .style(Style::REPORTED)
            .hollow(true),
        );
    }
    // The start orbit (the time-domain LCO or the DF root's converged orbit), drawn over
    // the report_at marker at the same value.
    if let Some(p0) = branch_points.first().and_then(|b| {
        b.iter().min_by(|x, y| {
            (x.value - k.start_value())
                .abs()
                .total_cmp(&(y.value - k.start_value()).abs())
        })
    }) {
        let label = match &root {
            Some(_) => "start (from the DF root)",
            None => "start (time-domain LCO)",
        };
        plot = plot.with(
            Series::new(label, vec![(p0.value, p0.extremes[0].1)])
                .mark(Mark::Markers)
                .style(Style::START),
        );
    }
    // Bifurcations, one series per kind (the branch ends are the lines' own ends).
    let marks: Vec<studies::continuation::KindPoints> = ex
        .bifurcations
        .iter()
        .filter(|bf| bf.kind != orbits::BifurcationKind::BranchEnd)
        .filter_map(|bf| {
            let ext = orbit_extremes(&s.family, bf.value, &bf.orbit).ok()?;
            Some((
                bf.kind,
                vec![(from_lib(bf.value), ctx.to_user(l0, ext.first()?.1))],
            ))
        })
        .collect();
    for series in figures::bifurcation_series(&marks) {
        plot = plot.with(series);
    }
    // The time-domain sweeps and describing-function branches of the same scenario.
    let plot = overlays(k, l0, others, plot);
    svg_file(
        &format!("{}.branches.svg", a.name),
        plot.svg(),
        &mut warnings,
        &mut files,
    );

    let n_stable: usize = branch_points
        .iter()
        .flatten()
        .filter(|p| p.orbit.is_stable())
        .count();
    // Orbits whose trivial multiplier is far from 1 (their monodromy is wrong) are never
    // reported silently.
    let inaccurate: Vec<&Solved> = branch_points
        .iter()
        .flatten()
        .chain(reported.iter().map(|(_, p)| p))
        .filter(|p| {
            let e = p.orbit.trivial_multiplier_error();
            e.is_nan() || e > orbits::TRIVIAL_ERROR_LIMIT
        })
        .collect();
    if let Some(worst) = inaccurate.iter().max_by(|a, b| {
        a.orbit
            .trivial_multiplier_error()
            .total_cmp(&b.orbit.trivial_multiplier_error())
    }) {
        warnings.push(format!(
            "{} orbit(s) have a trivial Floquet multiplier farther than {:.0e} from 1 (the worst {:.3e} at {pname} = {} {pu}): their multipliers and stability are not accurate",
            inaccurate.len(),
            orbits::TRIVIAL_ERROR_LIMIT,
            worst.orbit.trivial_multiplier_error(),
            worst.value
        ));
    }
    let envelope = if k.envelope {
        Some(envelope_of(
            &s,
            k,
            &branch_points,
            &reported,
            &bifurcation_results,
            &ex.bifurcations,
        )?)
    } else {
        None
    };
    let start_result = start_result(k, &st, &solved_start, root.as_ref());
    Ok(Produced {
        result: ContinuationResult {
            parameter: pname,
            unit: pu,
            speed_m_s: if k.parameter != ParameterSpec::Airspeed {
                fin(k.start_speed())
            } else {
                None
            },
            observed_dofs: s.observe.clone(),
            start: start_result,
            n_branches: ex.branches.len(),
            n_points: branch_points.iter().map(Vec::len).sum::<usize>(),
            n_stable_points: n_stable,
            branches: branch_results,
            reported: reported_results,
            bifurcations: bifurcation_results,
            envelope,
        },
        warnings,
        files,
    })
}

/// What the start of a continuation gave: the period guess, the orbit solved, and every
/// attempt.
pub(super) fn start_result(
    k: &ContinuationSpec,
    st: &orbits::Start,
    solved_start: &studies::continuation::SolvedStart,
    root: Option<&freqdomain::SpeedRoot>,
) -> StartResult {
    let so = &solved_start.orbit;
    StartResult {
        value: fin(k.start_value()),
        speed_m_s: fin(k.start_speed()),
        period_s: fin(st.period),
        orbit_period_s: fin(so.period),
        orbit_frequency_hz: fin(so.frequency()),
        orbit_switchings_per_period: so.switchings(),
        orbit_stable: so.is_stable(),
        cover: solved_start.report.cover,
        moved_off_surface: solved_start.report.moved_off_surface,
        attempts: solved_start
            .attempts
            .iter()
            .map(|a| StartAttemptResult {
                what: a.what.clone(),
                accepted: a.accepted,
                outcome: a.outcome.clone(),
            })
            .collect(),
        describing_function: root.map(DfRootResult::new),
    }
}

/// The freeplay envelope of an airspeed continuation from its branches, its `report_at`
/// orbits and its bifurcations, by the queries of `studies::envelope` (the ones the map and
/// `freeplay-allowable` use): amplitudes of the first observed DOF, in its unit.
fn envelope_of(
    s: &Setup,
    k: &ContinuationSpec,
    branch_points: &[Vec<Solved>],
    reported: &[(usize, Solved)],
    bifurcations: &[BifurcationPoint],
    located_in: &[orbits::Bifurcation],
) -> Res<ContinuationEnvelope> {
    use studies::envelope::{equilibrium_stable, half_gap, onset, stable_amplitude, trigger};
    let l0 = s.observe[0];
    let rot = s.rotation.get(l0).copied().unwrap_or(l0 != 0);
    let orbit = |p: &Solved| BranchOrbit {
        speed: p.value,
        amplitude: 0.5 * (p.extremes[0].1 - p.extremes[0].0),
        stable: p.orbit.is_stable(),
    };
    let branches: Vec<Vec<BranchOrbit>> = branch_points
        .iter()
        .map(|b| b.iter().map(orbit).collect())
        .collect();
    let located: Vec<Located> = bifurcations
        .iter()
        .zip(located_in)
        .filter_map(|(b, l)| {
            Some(Located {
                kind: b.kind.to_string(),
                speed: b.value?,
                branch: b.branch,
                uncertainty: b.uncertainty.unwrap_or(0.0),
                step: l.step,
                step_fraction: l.step_fraction,
            })
        })
        .collect();
    let gap = half_gap(&s.family.case, l0)
        .map(|g| crate::dof::to_user(rot, g))
        .filter(|&g| g > 0.0);
    let per = |a: Option<f64>| a.zip(gap).and_then(|(a, g)| fin(a / g));
    let mut speeds = Vec::with_capacity(k.report_at.len());
    for &v in &k.report_at {
        let at: Vec<BranchOrbit> = reported
            .iter()
            .filter(|(_, p)| p.value == v)
            .map(|(_, p)| orbit(p))
            .collect();
        let eq = equilibrium_stable(&s.family.case, v).map_err(err)?;
        let amp = stable_amplitude(&at);
        let t = trigger(&at, eq);
        speeds.push(EnvelopeAtSpeed {
            speed_m_s: fin(v),
            equilibrium_stable: eq,
            stable_amplitude: amp.and_then(fin),
            amplitude_per_gap: per(amp),
            trigger: t.name(),
            trigger_amplitude: t.amplitude().and_then(fin),
            trigger_per_gap: per(t.amplitude()),
        });
    }
    Ok(ContinuationEnvelope {
        dof: l0,
        unit: if rot { "deg" } else { "m" },
        half_gap: gap,
        onset: onset(&branches, &located, k.from.min(k.to)).map(|o| OnsetResult {
            speed_m_s: fin(o.speed),
            kind: o.kind,
            uncertainty_m_s: fin(o.uncertainty),
            branch: o.branch,
        }),
        speeds,
    })
}

/// Whether the branch's points around library value `lib` are symmetric orbits.
fn near_symmetric(b: &orbits::Branch, lib: f64) -> bool {
    b.points
        .windows(2)
        .find(|w| lib >= w[0].value.min(w[1].value) && lib <= w[0].value.max(w[1].value))
        .is_some_and(|w| w[0].symmetric && w[1].symmetric)
}

/// Overlays on the branch figure, from the results of the scenario's other analyses (not
/// rerun): the LCO points of every `bifurcation` sweep in the same parameter (same
/// nonlinearity, and the same airspeed unless the parameter is the airspeed) — the largest
/// inversion point of the first observed DOF, hollow markers — and, for an airspeed
/// continuation, the branch points of every `describing-function` and `hb3` analysis on the
/// same DOF (their first-harmonic amplitude `U₁`, which the DF takes for the peak;
/// observable and not observable points apart, clipped where `U₁ → ∞` as `p → 1`).
fn overlays(k: &ContinuationSpec, l0: usize, others: &Earlier, mut plot: Plot) -> Plot {
    for (a, r) in others {
        match (&a.spec, r) {
            (AnalysisSpec::Bifurcation(b), AnalysisOutput::Bifurcation(r))
                if b.parameter == k.parameter
                    && b.nonlinearity == k.nonlinearity
                    && b.reference == k.reference
                    && b.total_deg == k.total_deg
                    && b.total_m == k.total_m
                    && (k.parameter == ParameterSpec::Airspeed
                        || b.speed_m_s == Some(k.start_speed())) =>
            {
                for br in &r.branches {
                    let label = br.branch.as_str();
                    let pts: Vec<(f64, f64)> = br
                        .points
                        .iter()
                        .filter(|p| p.motion.classification == "lco")
                        .filter_map(|p| {
                            let d = p.motion.dofs.iter().find(|d| d.dof == l0)?;
                            Some((p.value?, (*d.max.value())?))
                        })
                        .collect();
                    if !pts.is_empty() {
                        // The increasing sweep (`up`) filled, the others (`down`, `modal`)
                        // hollow over it.
                        plot = plot.with(
                            Series::new(format!("{}: time-domain sweep ({label})", a.name), pts)
                                .mark(Mark::Markers)
                                .style(Style::TIME_DOMAIN)
                                .hollow(label != "up"),
                        );
                    }
                }
            }
            (
                AnalysisSpec::DescribingFunction(_) | AnalysisSpec::Hb3(_),
                AnalysisOutput::DescribingFunction(r) | AnalysisOutput::Hb3(r),
            ) if k.parameter == ParameterSpec::Airspeed && r.dof == l0 => {
                // Observable (stable, every other mode stable) is what Floquet stability
                // corresponds to (studies' DF-start test). The classes and styles of the
                // DF figure itself; unstable LCOs hollow.
                let class = |p: &EltPoint| match (p.stable, p.others_stable) {
                    (true, true) => 0,
                    (true, _) => 1,
                    _ => 2,
                };
                let classes = [
                    ("observable", Style::DF_OBSERVABLE),
                    (
                        "not observable, another mode unstable",
                        Style::DF_OTHER_MODE_UNSTABLE,
                    ),
                    ("not observable, unstable LCO", Style::DF_UNSTABLE),
                ];
                for (c, (what, style)) in classes.into_iter().enumerate() {
                    let pts: Vec<(f64, f64)> = r
                        .branches
                        .iter()
                        .flat_map(|b| &b.points)
                        .filter(|p| class(p) == c)
                        .filter_map(|p| Some((p.lco.speed_m_s?, (*p.lco.amplitude.value())?)))
                        .collect();
                    if !pts.is_empty() {
                        plot = plot.with(
                            Series::new(format!("{}: DF {what} (U1)", a.name), pts)
                                .mark(Mark::Markers)
                                .style(style)
                                .hollow(c == 2)
                                .may_diverge(),
                        );
                    }
                }
            }
            _ => {}
        }
    }
    plot
}
