//! LCO orbits of the aeroelastic sections (A1, A3) by shooting: agreement with the time
//! domain, the trivial multiplier, the δ-scaling of a symmetric freeplay, and the monodromy
//! through stick phases against finite differences.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Friction, Nonlinearities};
use faer::Mat;
use henon::{ExactAffine, Integrator, LcoSettings, Observer, Settings, StopReason};
use orbits::{explore, solve, ContinuationSettings, Family, FlowMap, ShootingSettings};
use studies::continuation::{orbit_extremes, start_from_time_run, AeroFamily};
use studies::sweep::{Case, Parameter};

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn model(p: Preset) -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(p.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn a1(delta_deg: f64, speed: f64) -> Case {
    Case {
        model: model(Preset::A1),
        speed,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, deg(delta_deg))],
            ..Default::default()
        },
        observe: vec![2],
    }
}

fn beta0(case: &Case, d: f64) -> Vec<f64> {
    let mut x0 = vec![0.0; case.model.n_states()];
    x0[case.model.displacement_index(2).unwrap()] = deg(d);
    x0
}

/// [`beta0`] with a hinge rate, so that the start is off the friction surface `β̇ = 0`.
fn beta0_moving(case: &Case, d: f64, rate: f64) -> Vec<f64> {
    let mut x0 = beta0(case, d);
    x0[case.model.velocity_index(2).unwrap()] = rate;
    x0
}

/// A long time run to the LCO detector (Eq. 15, tolerance 1e-12): its extremes of β and its
/// frequency.
fn time_domain_lco(case: &Case, x0: &[f64]) -> (f64, f64, f64, Vec<f64>) {
    let sys = AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities).unwrap();
    let (k, v) = (
        case.model.displacement_index(2).unwrap(),
        case.model.velocity_index(2).unwrap(),
    );
    let settings = Settings::new(1e-3, 400.0)
        .unwrap()
        .with_event_recording(false)
        .with_lco(LcoSettings::new(0, k).with_tolerance(1e-12).unwrap());
    let out = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, x0, &settings, &[Observer::extremes(k, v)])
        .unwrap();
    let StopReason::Lco(l) = out.stop else {
        panic!("no LCO: {:?}", out.stop)
    };
    (l.min, l.max, l.frequency, out.x)
}

#[test]
fn a1_orbit_is_the_time_domain_lco() {
    let case = a1(0.5, 30.0);
    let (lo, hi, f, _) = time_domain_lco(&case, &beta0(&case, 1.0));
    let fam = AeroFamily {
        case: case.clone(),
        parameter: Parameter::Airspeed,
    };
    let start = start_from_time_run(&fam, 30.0, &beta0(&case, 1.0), 60.0, 1e-3).unwrap();
    let sys = fam.system(30.0).unwrap();
    let o = solve(
        &sys,
        &start.state,
        start.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    assert!(
        o.trivial_multiplier_error() < 1e-9,
        "{:e}",
        o.trivial_multiplier_error()
    );
    assert!(o.is_stable(), "a time run lands on it");
    let ext = orbit_extremes(&fam, 30.0, &o).unwrap();
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(ext[0].1, hi) < 1e-8, "max {} vs {}", ext[0].1, hi);
    assert!(rel(ext[0].0, lo) < 1e-8, "min {} vs {}", ext[0].0, lo);
    assert!(rel(o.frequency(), f) < 1e-8, "f {} vs {}", o.frequency(), f);
}

#[test]
fn symmetric_freeplay_orbits_scale_with_delta() {
    // Every region is linear with offsets ∝ δ: x → (δ'/δ) x maps orbits onto orbits.
    let base = a1(0.5, 30.0);
    let fam = AeroFamily {
        case: base.clone(),
        parameter: Parameter::FreeplaySize { index: 0 },
    };
    let start = start_from_time_run(&fam, deg(0.5), &beta0(&base, 1.0), 60.0, 1e-3).unwrap();
    let o1 = solve(
        &fam.system(deg(0.5)).unwrap(),
        &start.state,
        start.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    let x2: Vec<f64> = start.state.iter().map(|v| v * 3.0).collect();
    let o2 = solve(
        &fam.system(deg(1.5)).unwrap(),
        &x2,
        start.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    assert!((o2.period / o1.period - 1.0).abs() < 1e-10);
    let a1_ = orbit_extremes(&fam, deg(0.5), &o1).unwrap()[0].1 / deg(0.5);
    let a2_ = orbit_extremes(&fam, deg(1.5), &o2).unwrap()[0].1 / deg(1.5);
    assert!((a1_ / a2_ - 1.0).abs() < 1e-9, "{a1_} vs {a2_}");
    for (m1, m2) in o1.multipliers.iter().zip(&o2.multipliers) {
        assert!(
            (m1.value - m2.value).norm() < 1e-9,
            "{} vs {}",
            m1.value,
            m2.value
        );
    }
}

#[test]
fn a3_two_freeplay_orbit_has_a_unit_trivial_multiplier() {
    // Chapter 5 scenario iii (freeplay in CS and tab) at 52.6 % of V_F.
    let case = Case {
        model: model(Preset::A3),
        speed: 13.05,
        nonlinearities: Nonlinearities {
            freeplays: vec![
                Freeplay::symmetric(2, deg(0.2)),
                Freeplay::symmetric(3, deg(0.4)),
            ],
            ..Default::default()
        },
        observe: vec![2, 3],
    };
    let mut x0 = vec![0.0; case.model.n_states()];
    x0[case.model.displacement_index(3).unwrap()] = deg(0.5);
    let fam = AeroFamily {
        case,
        parameter: Parameter::Airspeed,
    };
    let start = start_from_time_run(&fam, 13.05, &x0, 200.0, 1e-3).unwrap();
    let o = solve(
        &fam.system(13.05).unwrap(),
        &start.state,
        start.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    assert!(
        o.trivial_multiplier_error() < 1e-9,
        "{:e}",
        o.trivial_multiplier_error()
    );
    assert!(o.switchings() >= 4);
}

#[test]
fn monodromy_through_stick_phases_matches_finite_differences() {
    // A1 with freeplay and Coulomb friction (stick phase model): the flow from a large
    // deflection passes slip sign changes and stick phases; the Jacobian (with the saltation
    // matrices of entering and leaving stick) against central differences.
    // The first friction level (from 5e-3 N m/m, doubling) whose flow sticks.
    let mut c = 5e-3;
    let (case, flow, t) = loop {
        let mut case = a1(0.5, 20.0);
        case.nonlinearities.frictions = vec![Friction { dof: 2, torque: c }];
        let sys = AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities).unwrap();
        let t = 1.5;
        let flow = FlowMap::new(&sys, 1e-3, 1e6)
            .unwrap()
            .flow(&beta0_moving(&case, 2.0, 0.3), t, true)
            .unwrap();
        let sticks = flow
            .crossings
            .iter()
            .any(|cr| format!("{:?}", sys.key(cr.to).friction).contains("Stick"));
        if sticks {
            break (case, flow, t);
        }
        c *= 2.0;
        assert!(c < 1.0, "no stick phase up to C = {c}");
    };
    let sys = AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities).unwrap();
    let mut fm = FlowMap::new(&sys, 1e-3, 1e6).unwrap();
    let x0 = beta0_moving(&case, 2.0, 0.3);
    #[allow(non_snake_case)]
    let J = flow.jacobian.unwrap();
    let n = x0.len();
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for j in 0..n {
        let h = 1e-7 * (1.0 + x0[j].abs());
        let mut xp = x0.clone();
        let mut xm = x0.clone();
        xp[j] += h;
        xm[j] -= h;
        let (fp, fmn) = (
            fm.flow(&xp, t, false).unwrap(),
            fm.flow(&xm, t, false).unwrap(),
        );
        for i in 0..n {
            let fd = (fp.x[i] - fmn.x[i]) / (2.0 * h);
            worst = worst.max((fd - J[(i, j)]).abs());
            scale = scale.max(J[(i, j)].abs());
        }
    }
    eprintln!("stick FD: worst {worst:e} of {scale:e}");
    assert!(worst < 1e-6 * scale, "worst {worst:e} of {scale:e}");
}

#[test]
fn a1_branch_passes_through_the_time_domain_lco_at_other_speeds() {
    let case = a1(0.5, 30.0);
    let fam = AeroFamily {
        case: case.clone(),
        parameter: Parameter::Airspeed,
    };
    let start = start_from_time_run(&fam, 30.0, &beta0(&case, 1.0), 60.0, 1e-3).unwrap();
    let settings = ContinuationSettings::new(20.0, 40.0, 300).unwrap();
    let ex = explore(&fam, &start, &settings).unwrap();
    let b = &ex.branches[0];
    for v in [20.0, 25.0, 35.0, 40.0] {
        let (lo, hi, f, _) = time_domain_lco(&a1(0.5, v), &beta0(&case, 1.0));
        let sols = orbits::solve_on_branch(&fam, b, v, &ShootingSettings::default()).unwrap();
        let o = sols
            .iter()
            .find(|o| o.is_stable())
            .unwrap_or_else(|| panic!("no stable orbit at {v} among {}", sols.len()));
        let ext = orbit_extremes(&fam, v, o).unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(
            rel(ext[0].1, hi) < 1e-8 && rel(ext[0].0, lo) < 1e-8,
            "{v}: {:?} vs {lo} {hi}",
            ext[0]
        );
        assert!(
            rel(o.frequency(), f) < 1e-8,
            "{v}: {} vs {f}",
            o.frequency()
        );
    }
    let _ = Mat::<f64>::zeros(1, 1);
}

#[test]
fn describing_function_starts_converge_to_orbits_of_the_same_stability() {
    // A1, δ = 0.5°, 30 m/s: every DF root (Eq. 16) seeds a shooting solve; the exact orbits
    // are stable exactly where the DF point is observable (Fig. 21) and its frequency to a
    // few per cent (the DF keeps only the first harmonic).
    let case = a1(0.5, 30.0);
    let fam = AeroFamily {
        case: case.clone(),
        parameter: Parameter::Airspeed,
    };
    let mut n = 0;
    while let Ok((start, root)) =
        studies::continuation::start_from_describing_function(&fam, 30.0, 30.0, n)
    {
        let o = orbits::solve_segments(
            &fam.system(30.0).unwrap(),
            &start.segments,
            start.period,
            &ShootingSettings::default(),
        )
        .unwrap_or_else(|e| panic!("DF root {n} (p = {}): {e}", root.p));
        assert!(o.trivial_multiplier_error() < 1e-9);
        assert!(
            (o.frequency() / root.freq_hz - 1.0).abs() < 0.05,
            "root {n}"
        );
        // Observable in the DF sense (the branch stable and every other mode stable) is
        // stable in the Floquet sense.
        assert_eq!(
            o.is_stable(),
            root.observable(),
            "root {n}: max |mu| {}",
            o.max_abs_multiplier()
        );
        n += 1;
    }
    assert!(n >= 2, "{n} DF roots");
}

/// A1 with one β freeplay of total gap `total_deg` split `p_r = δ_R/(δ_L + δ_R)` and a
/// Coulomb friction torque on β (a case of the onset map), with its start: the time-domain LCO
/// at 30 m/s from 2° on β.
fn onset_map_case(total_deg: f64, p_r: f64, torque: f64) -> (AeroFamily, orbits::Start) {
    let mut case = a1(0.5, 30.0);
    let total = deg(total_deg);
    case.nonlinearities.freeplays = vec![Freeplay {
        dof: 2,
        delta_left: (1.0 - p_r) * total,
        delta_right: p_r * total,
    }];
    case.nonlinearities.frictions = vec![Friction { dof: 2, torque }];
    let fam = AeroFamily {
        case: case.clone(),
        parameter: Parameter::Airspeed,
    };
    let start = start_from_time_run(&fam, 30.0, &beta0(&case, 2.0), 60.0, 1e-3).unwrap();
    (fam, start)
}

/// Case `index` of `scenarios/performance/a1-onset-map-10k.json` (`onset_map_case`): index
/// `(i_δ·10 + i_C)·100 + i_p` on its grid of mean gaps 0.25–2° (10), torques 0–0.004 N m/m
/// (10) and p_R 0.05–0.95 (100).
fn onset_map_index_case(index: usize) -> (AeroFamily, orbits::Start) {
    let (i_delta, i_c, i_p) = (index / 1000, index / 100 % 10, index % 100);
    onset_map_case(
        2.0 * (0.25 + 1.75 * i_delta as f64 / 9.0),
        0.05 + 0.9 * i_p as f64 / 99.0,
        0.004 * i_c as f64 / 9.0,
    )
}

/// Every located bifurcation names the step of its branch it lies in, on the walk towards
/// lower speeds (reversed into the branch) as on the one towards higher speeds.
#[test]
fn a1_bifurcations_lie_in_the_step_they_name() {
    // A case of the onset map's sample with folds, period doublings and a grazing below the
    // start and a Neimark–Sacker point above it: mean gap 1.22°, p_R = 0.12, C = 0.0036 N m/m.
    let (fam, start) = onset_map_index_case(5808);
    let settings = ContinuationSettings::new(5.0, 50.0, 200)
        .unwrap()
        .with_branch_switching(false);
    let ex = explore(&fam, &start, &settings).unwrap();
    let pts = &ex.branches[0].points;
    let located: Vec<_> = ex
        .bifurcations
        .iter()
        .filter(|b| b.kind != orbits::BifurcationKind::BranchEnd)
        .collect();
    let seen: Vec<_> = located.iter().map(|b| (b.kind, b.value)).collect();
    assert!(
        located.iter().any(|b| b.value < 30.0) && located.iter().any(|b| b.value > 30.0),
        "{seen:?}"
    );
    let mut checked = 0;
    let mut gaps = Vec::new();
    for b in located {
        let s = b
            .step
            .unwrap_or_else(|| panic!("{:?} at {} has no step", b.kind, b.value));
        let turns = pts[s].tangent_dp * pts[s + 1].tangent_dp < 0.0;
        if b.kind == orbits::BifurcationKind::Fold {
            // The parameter turns back inside the step: its tangent's `p` entry changes sign.
            assert!(turns, "fold at {} in step {s}", b.value);
        }
        if turns {
            // A fold, or a grazing where the branch turns (non-smoothly): beyond both points.
            continue;
        }
        let (lo, hi) = (
            pts[s].value.min(pts[s + 1].value),
            pts[s].value.max(pts[s + 1].value),
        );
        let slack = b.uncertainty + 1e-12;
        assert!(
            b.value >= lo - slack && b.value <= hi + slack,
            "{:?} at {} in step {s}: {lo}..{hi}",
            b.kind,
            b.value
        );
        // Its place in the step, against where it lies between the two speeds (the
        // parameter is not linear in the arclength over a step, but close to it).
        let f = b
            .step_fraction
            .expect("a located bifurcation has its place in the step");
        let (p0, p1) = (pts[s].value, pts[s + 1].value);
        assert!((0.0..=1.0).contains(&f), "{f}");
        gaps.push(((b.value - p0) / (p1 - p0) - f).abs());
        checked += 1;
    }
    assert!(
        checked >= 3,
        "{checked} bifurcations inside their step: {seen:?}"
    );
    let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
    assert!(mean < 0.1, "{gaps:?}");
    // Branch ends have none.
    assert!(ex
        .bifurcations
        .iter()
        .filter(|b| b.kind == orbits::BifurcationKind::BranchEnd)
        .all(|b| b.step.is_none()));
}

/// A step that holds a fold and a period doubling (2 -> 0 unstable multipliers) is split until
/// the two separate: the period doubling that begins the stable segment is located with the
/// default steps as with 10× smaller ones (the sample case of the onset map δ = 0.25°,
/// C = 0.004 N m/m, p_R = 0.09, where it was not).
#[test]
fn a_period_doubling_beside_a_fold_in_one_step_is_located() {
    let (fam, start) = onset_map_case(0.5, 0.05 + 0.9 * 4.0 / 99.0, 0.004);
    let near = |ex: &orbits::Exploration| -> Vec<f64> {
        ex.bifurcations
            .iter()
            .filter(|b| {
                b.kind == orbits::BifurcationKind::PeriodDoubling && (15.0..16.0).contains(&b.value)
            })
            .map(|b| b.value)
            .collect()
    };
    let coarse = ContinuationSettings::new(5.0, 50.0, 200)
        .unwrap()
        .with_branch_switching(false);
    let fine = ContinuationSettings::new(5.0, 50.0, 2000)
        .unwrap()
        .with_branch_switching(false)
        .with_steps(1e-6, 0.005, 0.005)
        .unwrap();
    let (c, f) = (
        near(&explore(&fam, &start, &coarse).unwrap()),
        near(&explore(&fam, &start, &fine).unwrap()),
    );
    assert!(
        !f.is_empty(),
        "the fine run has no period doubling near 15.6 m/s"
    );
    for v in &f {
        assert!(
            c.iter().any(|u| (u - v).abs() < 1e-8 * v),
            "{v} of the fine run not in {c:?}"
        );
    }
}

/// Counts the points the walks add (not a walk's first point, `orbits::Monitor::point`).
struct PointCount(std::sync::atomic::AtomicUsize);

impl orbits::Monitor for PointCount {
    fn point(&self, _value: f64) {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

/// A switched branch is walked only when it is kept. A case of the onset map's sample (mean
/// gap 0.64°, p_R = 0.70, C = 0.0027 N m/m) has two period doublings on its primary branch;
/// with room for one more branch only the first is switched to. Every point the walks add is
/// then a point of a kept branch, in one thread and in parallel (one branch left: a batch of
/// one walk), and the two explorations are the same to the bit. Before, every switch of a wave
/// was walked, and the walks past the last branch and those of branches already known were
/// thrown away (39 % of the switched walks' points on seven cases of the sample).
#[test]
fn a1_switched_walks_are_computed_only_for_the_branches_kept() {
    let (fam, start) = onset_map_index_case(2671);
    let settings = ContinuationSettings::new(5.0, 50.0, 100)
        .unwrap()
        .with_max_branches(2)
        .unwrap();
    let runs: Vec<(orbits::Exploration, usize)> = [false, true]
        .into_iter()
        .map(|parallel| {
            let count = PointCount(0.into());
            let s = settings.clone().with_parallel(parallel);
            let ex = orbits::explore_with(&fam, &start, &s, &count).unwrap();
            (ex, count.0.into_inner())
        })
        .collect();
    let ex = &runs[0].0;
    let doublings = ex
        .bifurcations
        .iter()
        .filter(|b| b.branch == 0 && b.kind == orbits::BifurcationKind::PeriodDoubling)
        .count();
    assert!(doublings >= 2, "{:?}", ex.bifurcations);
    assert_eq!(ex.branches.len(), 2);
    let kept: usize = ex.branches.iter().map(|b| b.points.len() - 1).sum();
    assert_eq!((runs[0].1, runs[1].1), (kept, kept));
    assert_eq!(format!("{:?}", runs[0].0), format!("{:?}", runs[1].0));
}
