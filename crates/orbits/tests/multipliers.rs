//! Period doubling and Neimark–Sacker points built on purpose: the closed-form LCO of
//! common/mod.rs's damping-switch oscillator with an uncoupled linear block
//! `ẏ = B(p) y`, `B = [[p, −ω], [ω, p]]`, added to every region.
//!
//! The orbit (`y = 0`) does not depend on `p`, and its monodromy is block diagonal: the
//! oscillator's `M_x` and `e^{B T} = e^{pT} R(ωT)`. So two multipliers are `e^{pT} e^{±iωT}`
//! exactly, and they reach the unit circle at `p = 0` — a Neimark–Sacker point for a generic
//! rotation `ωT`, and both at `−1` (a period doubling, here a double one) for `ωT = π`.

#![allow(non_snake_case)]

use crate::common;

use faer::Mat;
use henon::{intervals, AffineSystem, Surface};
use orbits::{explore, BifurcationKind, ContinuationSettings, Family, Start};

const ZI: f64 = -0.1;
const ZO: f64 = 0.3;

/// The oscillator's regions (|x| > 1, inside, |x| > 1) with the block appended.
fn system(p: f64, omega: f64) -> AffineSystem {
    let regions = [ZO, ZI, ZO]
        .iter()
        .map(|&z| {
            let (a, b) = common::region(z, 1.0, 0.0);
            let big = Mat::from_fn(4, 4, |i, j| match (i, j) {
                (0..=1, 0..=1) => a[(i, j)],
                (2, 2) | (3, 3) => p,
                (2, 3) => -omega,
                (3, 2) => omega,
                _ => 0.0,
            });
            (big, vec![b[0], b[1], 0.0, 0.0])
        })
        .collect();
    AffineSystem::new(
        regions,
        vec![
            Surface::coordinate(0, -1.0).unwrap(),
            Surface::coordinate(0, 1.0).unwrap(),
        ],
        intervals(),
    )
    .unwrap()
}

struct Block {
    omega: f64,
}

impl Family for Block {
    type System = AffineSystem;
    fn system(&self, p: f64) -> Result<AffineSystem, Box<dyn std::error::Error + Send + Sync>> {
        Ok(system(p, self.omega))
    }
}

/// Continues the orbit over `p ∈ [−0.1, 0.1]` for the rotation `ωT = turn`; returns the
/// exploration and the period.
fn run(turn: f64) -> (orbits::Exploration, f64) {
    let r = common::reference(ZI, ZO);
    let fam = Block {
        omega: turn / r.period,
    };
    let start = Start {
        parameter: -0.1,
        state: vec![1.0, r.v_exit, 0.0, 0.0],
        period: r.period,
        segments: vec![],
    };
    let settings = ContinuationSettings::new(-0.1, 0.1, 200)
        .unwrap()
        .with_branch_switching(false);
    (explore(&fam, &start, &settings).unwrap(), r.period)
}

/// Every point's block multipliers have modulus `e^{pT}` (closed form) and the orbit is the
/// oscillator's.
fn check_points(ex: &orbits::Exploration, period: f64) {
    for p in &ex.branches[0].points {
        assert!((p.orbit.period / period - 1.0).abs() < 1e-10);
        assert!(p.orbit.trivial_multiplier_error() < 1e-9);
        let want = (p.value * period).exp();
        let near = p
            .orbit
            .multipliers
            .iter()
            .filter(|m| !m.trivial && (m.value.norm() / want - 1.0).abs() < 1e-9)
            .count();
        assert_eq!(near, 2, "at p = {}: {:?}", p.value, p.orbit.multipliers);
    }
}

#[test]
fn neimark_sacker_is_located_where_the_pair_reaches_the_unit_circle() {
    let turn = 0.6 * std::f64::consts::PI;
    let (ex, period) = run(turn);
    check_points(&ex, period);
    let kinds: Vec<_> = ex.bifurcations.iter().map(|b| (b.kind, b.value)).collect();
    let ns: Vec<_> = ex
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::NeimarkSacker)
        .collect();
    assert_eq!(ns.len(), 1, "{kinds:?}");
    assert!(ns[0].value.abs() < 1e-8, "{kinds:?}");
    assert!(ns[0].uncertainty < 1e-8);
    let mu = ns[0].multiplier.expect("the critical multiplier");
    assert!((mu.re - turn.cos()).abs() < 1e-8, "{mu}");
    assert!((mu.im.abs() - turn.sin()).abs() < 1e-8, "{mu}");
    // Stable before the point, unstable after.
    for p in &ex.branches[0].points {
        if p.value < -1e-6 {
            assert!(p.orbit.is_stable(), "at {}", p.value);
        } else if p.value > 1e-6 {
            assert!(!p.orbit.is_stable(), "at {}", p.value);
        }
    }
    assert!(!kinds
        .iter()
        .any(|(k, _)| matches!(k, BifurcationKind::PeriodDoubling | BifurcationKind::Fold)));
}

#[test]
fn period_doubling_is_located_where_a_multiplier_reaches_minus_one() {
    let (ex, period) = run(std::f64::consts::PI);
    check_points(&ex, period);
    let kinds: Vec<_> = ex.bifurcations.iter().map(|b| (b.kind, b.value)).collect();
    let pd: Vec<_> = ex
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::PeriodDoubling)
        .collect();
    assert_eq!(pd.len(), 1, "{kinds:?}");
    assert!(pd[0].value.abs() < 1e-8, "{kinds:?}");
    let mu = pd[0].multiplier.expect("the critical multiplier");
    assert!((mu.re + 1.0).abs() < 1e-8 && mu.im.abs() < 1e-8, "{mu}");
    assert!(!kinds
        .iter()
        .any(|(k, _)| *k == BifurcationKind::NeimarkSacker));
}
