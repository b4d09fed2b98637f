//! The in-step crossing search (thesis §3.1.1 step 2): the cubic Hermite interpolant and its
//! critical points, the verdict on one step, and the safeguarded Newton root on a bracket.

use faer::Mat;
use henon::{
    bracketed_root, hermite, hermite_critical_points, intervals, AffineSystem, ButcherTableau,
    Direction, ExactAffine, Integrator, Observer, RkHenon, Settings, Surface,
};

#[test]
fn hermite_reproduces_cubic_and_finds_its_critical_points() {
    // p(u) = (u − 0.3)(u − 0.8)·u·... use p(u) = u³ − 1.5u² + 0.56u (p' roots 0.2 and ~0.8).
    let p = |u: f64| u * u * u - 1.5 * u * u + 0.56 * u;
    let dp = |u: f64| 3.0 * u * u - 3.0 * u + 0.56;
    let (ya, ga, yb, gb) = (p(0.0), dp(0.0), p(1.0), dp(1.0));
    for k in 0..=10 {
        let u = k as f64 / 10.0;
        assert!((hermite(ya, ga, yb, gb, u) - p(u)).abs() < 1e-14);
    }
    let mut crit: Vec<f64> = hermite_critical_points(ya, ga, yb, gb)
        .iter()
        .flatten()
        .copied()
        .collect();
    crit.sort_by(f64::total_cmp);
    assert_eq!(crit.len(), 2);
    for c in crit {
        assert!(dp(c).abs() < 1e-12);
    }
}

/// The in-step crossing search's verdict on one step, seen through runs of one step `Δt = 1`
/// of `s̈ = a` (state `[s, ṡ]`, a section observer on `s = 0`) whose `s` and `ṡ` at the step
/// ends are the four cases of the search's classification: a straight crossing `s = 1 − 2t`
/// (decided on the whole step: one event at `t = 0.5`, no bisection); a dip through the
/// surface and back, `s = (t − 0.5)² − 0.01` with both ends above (bisected: events at 0.4
/// and 0.6); an extreme far above the surface, `s = (t − 0.5)² + 9.99`, and a motion away
/// from it, `s = t` (both clear on the whole step: no bisection, no event). `s` is a
/// quadratic in `t`, which RK4 and the exact propagator both follow exactly.
#[test]
fn verdicts_for_simple_double_and_far_cases() {
    // (s(0), ṡ(0), s̈, crossing times)
    let cases: [(f64, f64, f64, &[f64]); 4] = [
        (1.0, -2.0, 0.0, &[0.5]),
        (0.24, -1.0, 2.0, &[0.4, 0.6]),
        (10.24, -1.0, 2.0, &[]),
        (0.0, 1.0, 0.0, &[]),
    ];
    let settings = Settings::new(1.0, 1.0).unwrap();
    let obs = [Observer::section(
        Surface::coordinate(0, 0.0).unwrap(),
        Direction::Both,
    )];
    for (s0, v0, acc, want) in cases {
        let a = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
        let sys = AffineSystem::new(vec![(a, vec![0.0, acc])], vec![], intervals()).unwrap();
        let rk = RkHenon::new(&sys, ButcherTableau::rk4())
            .integrate(0.0, &[s0, v0], &settings, &obs)
            .unwrap();
        let ex = ExactAffine::new(&sys)
            .unwrap()
            .integrate(0.0, &[s0, v0], &settings, &obs)
            .unwrap();
        for (label, out) in [("RK4", &rk), ("exact", &ex)] {
            let times: Vec<f64> = out.events.iter().map(|e| e.t).collect();
            assert_eq!(times.len(), want.len(), "{label}, s(0) = {s0}: {times:?}");
            for (t, w) in times.iter().zip(want) {
                assert!((t - w).abs() < 1e-12, "{label}, s(0) = {s0}: {t} vs {w}");
            }
            // Only the dip through the surface is bisected.
            assert_eq!(
                out.stats.subdivisions > 0,
                want.len() == 2,
                "{label}, s(0) = {s0}: {:?}",
                out.stats
            );
        }
    }
}

#[test]
fn bracketed_root_converges_to_machine_precision() {
    let root = bracketed_root(
        |t| (t.cos() - t, -t.sin() - 1.0),
        0.0,
        1.0,
        1.0,
        1f64.cos() - 1.0,
    );
    assert!((root - 0.739_085_133_215_160_6).abs() < 2e-16);
}
