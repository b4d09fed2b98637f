//! Poincaré sections (`studies::poincare`): known answers on two uncoupled oscillators
//! (periodic: one point; quasi-periodic: a closed curve) and on A1's LCO at 30 m/s.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use faer::Mat;
use henon::{sign_table, AffineSystem, Direction, Surface};
use studies::poincare::{
    distinct_points, phase_portrait, project, run_section, run_section_system, Section, SectionEnd,
    SectionSettings,
};
use studies::sweep::{run_point, Case, Classification, RunSettings};

/// Two undamped uncoupled oscillators `ẍ₁ = −ω₁² x₁`, `ẍ₂ = −ω₂² x₂`; state
/// `[x₁, ẋ₁, x₂, ẋ₂]`, one region, no switching surface.
fn oscillators(w1: f64, w2: f64) -> AffineSystem {
    let mut a = Mat::<f64>::zeros(4, 4);
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -w1 * w1;
    a[(2, 3)] = 1.0;
    a[(3, 2)] = -w2 * w2;
    AffineSystem::new(vec![(a, vec![0.0; 4])], vec![], sign_table(vec![0])).unwrap()
}

/// Section `ẋ₁ = 0` crossed downwards (maxima of `x₁`).
fn maxima_of_x1() -> Section {
    Section {
        surface: Surface::coordinate(1, 0.0).unwrap(),
        direction: Direction::Decreasing,
    }
}

fn settings(t_end: f64, t_from: f64) -> SectionSettings {
    SectionSettings {
        dt: 1e-2,
        t_end,
        t_from,
        ..Default::default()
    }
}

/// Commensurate frequencies (1 : 2, a periodic orbit) give one section point, repeated
/// once per period; incommensurate ones (1 : √2, quasi-periodic) fill a closed curve.
#[test]
fn periodic_motion_gives_one_point_quasi_periodic_a_spread() {
    let x0 = [1.0, 0.0, 0.5, 0.0];
    let per = run_section_system(
        &oscillators(1.0, 2.0),
        &x0,
        &maxima_of_x1(),
        &settings(200.0, 50.0),
    )
    .unwrap();
    assert_eq!(per.end, SectionEnd::EndTime);
    // One crossing per period 2π in [50, 200] s.
    assert!(
        (23..=24).contains(&per.points.len()),
        "{}",
        per.points.len()
    );
    assert_eq!(distinct_points(&per.points, &[0, 2, 3], 1e-9), 1);
    for p in &per.points {
        assert!((p.x[0] - 1.0).abs() < 1e-9 && p.x[1].abs() < 1e-12);
    }
    let qp = run_section_system(
        &oscillators(1.0, 2f64.sqrt()),
        &x0,
        &maxima_of_x1(),
        &settings(200.0, 50.0),
    )
    .unwrap();
    let n = distinct_points(&qp.points, &[2, 3], 1e-6);
    assert_eq!(n, qp.points.len());
    // The points lie on the invariant ellipse x₂² + ẋ₂²/2 = 0.25 and spread over it.
    let proj = project(&qp.points, 2, 3, 1.0);
    for (x, v) in &proj {
        assert!((x * x + v * v / 2.0 - 0.25).abs() < 1e-9);
    }
    let (lo, hi) = proj
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    assert!(lo < -0.4 && hi > 0.4, "{lo} {hi}");
}

#[test]
fn bad_windows_are_rejected() {
    let x0 = [1.0, 0.0, 0.5, 0.0];
    let sys = oscillators(1.0, 2.0);
    assert!(run_section_system(&sys, &x0, &maxima_of_x1(), &settings(10.0, 20.0)).is_err());
    let s = SectionSettings {
        sample_dt: Some(1e-4),
        ..settings(10.0, 0.0)
    };
    assert!(run_section_system(&sys, &x0, &maxima_of_x1(), &s).is_err());
}

/// A real LCO: A1 with 0.5° freeplay at 30 m/s (the sweep's known LCO), continued from the
/// detected state: its β-maximum section is one point to ~1e-9, and the phase portrait is
/// a closed curve through it.
#[test]
fn aeroelastic_lco_gives_a_single_section_point() {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let case = Case {
        model: m.clone(),
        speed: 30.0,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
            ..Default::default()
        },
        observe: vec![2],
    };
    let (kb, vb) = (
        m.displacement_index(2).unwrap(),
        m.velocity_index(2).unwrap(),
    );
    let mut x0 = vec![0.0; m.n_states()];
    x0[kb] = 1f64.to_radians();
    let rs = RunSettings {
        t_max: 60.0,
        ..Default::default()
    };
    let p = run_point(&case, 30.0, &x0, &rs).unwrap();
    assert_eq!(p.class, Classification::Lco);
    let s = SectionSettings {
        t_end: 6.0,
        t_from: 1.0,
        sample_dt: Some(1e-3),
        ..Default::default()
    };
    let sec = Section {
        surface: Surface::coordinate(vb, 0.0).unwrap(),
        direction: Direction::Decreasing,
    };
    let run = run_section(&case, &p.x_end, &sec, &s).unwrap();
    assert!(run.points.len() > 10, "{}", run.points.len());
    let all: Vec<usize> = (0..m.n_states()).collect();
    assert_eq!(distinct_points(&run.points, &all, 1e-9), 1);
    let b_max = run.points[0].x[kb];
    assert!(b_max > 0.5f64.to_radians());
    // Phase portrait over the same window: bounded by the section's maximum.
    let pp = phase_portrait(&run, kb, vb, 1.0);
    assert!(pp.len() > 4000);
    assert!(pp.iter().all(|(b, _)| *b <= b_max + 1e-9));
    assert!(pp.iter().any(|(b, _)| *b < -0.9 * b_max));
    // A section on a switching surface of the system (the freeplay boundary β = δ,
    // crossed outwards as in Fig. 41): located once per period, on the surface.
    let delta = 0.5f64.to_radians();
    let edge = Section {
        surface: Surface::coordinate(kb, delta).unwrap(),
        direction: Direction::Increasing,
    };
    let on_edge = run_section(&case, &p.x_end, &edge, &s).unwrap();
    assert!(
        on_edge.points.len().abs_diff(run.points.len()) <= 1,
        "{} vs {}",
        on_edge.points.len(),
        run.points.len()
    );
    assert_eq!(distinct_points(&on_edge.points, &all, 1e-9), 1);
    for q in &on_edge.points {
        assert!((q.x[kb] - delta).abs() < 1e-12 && q.x[vb] > 0.0);
    }
}
