//! Periodic orbits, multipliers, continuation and bifurcations of 2-state piecewise-affine
//! oscillators against closed-form references (common/mod.rs).

#![allow(non_snake_case)]

use crate::common;

use faer::Mat;
use henon::AffineSystem;
use orbits::{
    explore, solve, BifurcationKind, ContinuationSettings, Family, ShootingSettings, Start,
};

const ZI: f64 = -0.1;
const ZO: f64 = 0.3;

#[test]
fn shooting_finds_the_closed_form_lco() {
    let r = common::reference(ZI, ZO);
    let sys = common::damping_switch(ZI, ZO);
    // A rough start: the right exit point and period, each 5 % off.
    let o = solve(
        &sys,
        &[1.0, 1.05 * r.v_exit],
        0.95 * r.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    assert!(
        (o.period / r.period - 1.0).abs() < 1e-10,
        "{} vs {}",
        o.period,
        r.period
    );
    assert!(
        o.trivial_multiplier_error() < 1e-9,
        "{:e}",
        o.trivial_multiplier_error()
    );
    // 2 states: the nontrivial multiplier is det M = exp(∫ tr A) Π (w·f⁺)/(w·f⁻). On the orbit
    // each crossing at x = ±1 has ẋ = v with the same f₀ = v on both sides, so the saltation
    // determinants are 1 and the trace integral is −2(ζ_out t_out + ζ_in t_in) per half.
    let det = o.monodromy[(0, 0)] * o.monodromy[(1, 1)] - o.monodromy[(0, 1)] * o.monodromy[(1, 0)];
    let mu = o.multipliers.iter().find(|m| !m.trivial).unwrap().value;
    assert!((mu.re - det).abs() < 1e-12 && mu.im == 0.0);
    assert!(o.is_stable());
    assert_eq!(o.switchings(), 4);
    // The largest x on the orbit.
    let x_max = max_x(&sys, &o.states[0], o.period);
    assert!((x_max - r.x_max).abs() < 1e-10, "{x_max} vs {}", r.x_max);
}

fn max_x(sys: &AffineSystem, x0: &[f64], period: f64) -> f64 {
    use henon::{ExactAffine, Integrator, Observer, Settings};
    let out = ExactAffine::new(sys)
        .unwrap()
        .integrate(
            0.0,
            x0,
            &Settings::new(period / 64.0, period).unwrap(),
            &[Observer::extremes(0, 1)],
        )
        .unwrap();
    out.events
        .iter()
        .map(|e| e.x[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn multiple_shooting_gives_the_same_orbit() {
    let r = common::reference(ZI, ZO);
    let sys = common::damping_switch(ZI, ZO);
    let single = solve(
        &sys,
        &[1.0, r.v_exit],
        r.period,
        &ShootingSettings::default(),
    )
    .unwrap();
    let multi = solve(
        &sys,
        &[1.0, r.v_exit],
        r.period,
        &ShootingSettings::default().with_segments(5).unwrap(),
    )
    .unwrap();
    assert_eq!(multi.states.len(), 5);
    assert!((multi.period - single.period).abs() < 1e-11);
    let (a, b) = (single.max_abs_multiplier(), multi.max_abs_multiplier());
    assert!((a - b).abs() < 1e-10, "{a} vs {b}");
}

/// [`common::with_stop`] as a family in the stop position `c`.
struct Stop;

impl Family for Stop {
    type System = AffineSystem;
    fn system(&self, c: f64) -> Result<AffineSystem, Box<dyn std::error::Error + Send + Sync>> {
        if c <= 1.0 {
            return Err("c must exceed 1".into());
        }
        Ok(common::with_stop(ZI, ZO, c, 3.0))
    }
    fn symmetry(&self) -> Option<Mat<f64>> {
        Some(Mat::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 }))
    }
}

#[test]
fn grazing_is_located_where_the_orbit_touches_the_stop() {
    // For c above the free orbit's largest x the stop is never reached and the orbit does
    // not depend on c; it grazes the stop at c* = x_max.
    let r = common::reference(ZI, ZO);
    let settings = ContinuationSettings::new(1.6 * r.x_max, 1.05, 400).unwrap();
    let start = Start {
        parameter: 1.5 * r.x_max,
        state: vec![1.0, r.v_exit],
        period: r.period,
        segments: vec![],
    };
    let ex = explore(&Stop, &start, &settings).unwrap();
    let g: Vec<_> = ex
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Grazing)
        .collect();
    assert_eq!(
        g.len(),
        1,
        "{:?}",
        ex.bifurcations
            .iter()
            .map(|b| (b.kind, b.value))
            .collect::<Vec<_>>()
    );
    assert!(
        (g[0].value - r.x_max).abs() < 1e-8,
        "{} vs {}",
        g[0].value,
        r.x_max
    );
    assert!(g[0].uncertainty < 1e-8);
    assert!(g[0].detail.contains("4 -> 8"), "{}", g[0].detail);
    // Above c*, every point is the free orbit; below, the stop shortens the period.
    let b = &ex.branches[0];
    for p in &b.points {
        if p.value > r.x_max + 1e-6 {
            assert!((p.orbit.period - r.period).abs() < 1e-9 * r.period);
            assert_eq!(p.orbit.switchings(), 4);
        } else if p.value < r.x_max - 1e-6 {
            assert_eq!(p.orbit.switchings(), 8);
            assert!(p.orbit.period < r.period);
        }
        assert!(p.symmetric);
        assert!(p.orbit.trivial_multiplier_error() < 1e-9);
    }
}

/// Three damping zones, in the middle zone's (negative) damping `−p`.
struct Zones;

impl Family for Zones {
    type System = AffineSystem;
    fn system(&self, p: f64) -> Result<AffineSystem, Box<dyn std::error::Error + Send + Sync>> {
        Ok(common::three_zones(0.05, -p, 0.2, 3.0))
    }
}

fn zones_start() -> Start {
    // A time run from a large state settles on the outer (stable) LCO at p = 0.3.
    use henon::{ExactAffine, Integrator, Settings};
    let sys = Zones.system(0.3).unwrap();
    let out = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &[3.5, 0.0], &Settings::new(0.05, 400.0).unwrap(), &[])
        .unwrap();
    Start {
        parameter: 0.3,
        state: out.x,
        period: 2.0 * std::f64::consts::PI,
        segments: vec![],
    }
}

#[test]
fn non_smooth_fold_at_grazing_joins_the_stable_and_unstable_lco() {
    // The stable LCO crosses |x| = a; the unstable one inside it does not. They meet where
    // the unstable orbit of the two inner zones alone grazes |x| = a: the branch turns back
    // at a grazing point, not at a smooth fold (no multiplier passes +1 there: it jumps).
    let settings = ContinuationSettings::new(0.3, 0.0, 400).unwrap();
    let ex = explore(&Zones, &zones_start(), &settings).unwrap();
    let kinds: Vec<_> = ex
        .bifurcations
        .iter()
        .map(|b| (b.kind, b.value, b.detail.clone()))
        .collect();
    let g: Vec<_> = ex
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Grazing)
        .collect();
    assert_eq!(g.len(), 1, "{kinds:?}");
    assert!(g[0].detail.contains("turns back"), "{kinds:?}");
    assert!(
        !ex.bifurcations
            .iter()
            .any(|b| b.kind == BifurcationKind::Fold),
        "{kinds:?}"
    );
    // Independent: the damping parameter at which the closed-form unstable LCO of
    // ζ = 0.05 inside |x| < 1 and −p outside reaches x = 3.
    let x_max = |p: f64| common::reference(0.05, -p).x_max;
    let (mut lo, mut hi) = (0.01, 0.2);
    assert!(x_max(lo) > 3.0 && x_max(hi) < 3.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if x_max(mid) > 3.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p_g = 0.5 * (lo + hi);
    assert!((g[0].value - p_g).abs() < 1e-8, "{} vs {p_g}", g[0].value);
    // Both sides exist at p = 0.3: one stable, one unstable.
    let b = &ex.branches[0];
    let ends: Vec<_> = b
        .points
        .iter()
        .filter(|p| (p.value - 0.3).abs() < 1e-12)
        .collect();
    assert_eq!(ends.len(), 2);
    assert_ne!(ends[0].orbit.is_stable(), ends[1].orbit.is_stable());
    for p in &b.points {
        assert!(p.orbit.trivial_multiplier_error() < 1e-9);
        assert!(p.value >= g[0].value - 1e-8);
    }
}

#[test]
fn parallel_continuation_equals_serial() {
    let settings = ContinuationSettings::new(0.3, 0.0, 60).unwrap();
    let a = explore(
        &Zones,
        &zones_start(),
        &settings.clone().with_parallel(true),
    )
    .unwrap();
    let b = explore(&Zones, &zones_start(), &settings.with_parallel(false)).unwrap();
    assert_eq!(a.branches.len(), b.branches.len());
    for (x, y) in a.branches.iter().zip(&b.branches) {
        assert_eq!(x.points.len(), y.points.len());
        for (p, q) in x.points.iter().zip(&y.points) {
            assert_eq!(p.value.to_bits(), q.value.to_bits());
            assert_eq!(p.orbit.period.to_bits(), q.orbit.period.to_bits());
            assert_eq!(p.orbit.states, q.orbit.states);
        }
    }
    let kv = |e: &orbits::Exploration| {
        e.bifurcations
            .iter()
            .map(|b| (b.kind, b.value.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(kv(&a), kv(&b));
}
