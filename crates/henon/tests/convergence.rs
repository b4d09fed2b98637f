//! Convergence order of RK + Hénon against exact piecewise solutions (thesis §3.1 Fig. 4,
//! App. B "Convergence of methods", Fig. 50): a freeplay oscillator (continuous force with a
//! kink), a relay oscillator (force with a jump in x) and a Coulomb-friction oscillator
//! (force with a jump in ẋ, Eq. 2).

use crate::common::{slope, Freeplay, Relay};
use henon::{
    intervals, ButcherTableau, EventKind, EventLocation, ExactAffine, Integrator, PiecewiseSystem,
    Rhs, RkHenon, Settings, StopReason, Surface,
};

const FP: Freeplay = Freeplay {
    omega: 2.0,
    delta: 0.3,
    v0: 1.0,
};
const RELAY: Relay = Relay {
    omega: 1.5,
    force: 0.8,
    v0: 1.0,
};
const T_END: f64 = 12.0;

/// A test problem with its exact solution.
struct Problem {
    name: &'static str,
    system: PiecewiseSystem,
    x0: [f64; 2],
    exact: Box<dyn Fn(f64) -> [f64; 2]>,
    crossings: Vec<(f64, usize)>,
}

fn freeplay() -> Problem {
    Problem {
        name: "freeplay",
        system: FP.system(),
        x0: FP.x0(),
        exact: Box::new(|t| FP.exact(t)),
        crossings: FP.crossings(T_END),
    }
}

fn relay() -> Problem {
    Problem {
        name: "relay",
        system: RELAY.system(),
        x0: RELAY.x0(),
        exact: Box::new(|t| RELAY.exact(t)),
        crossings: RELAY.crossings(T_END),
    }
}

/// `ẍ + ω² x = −F sign(ẋ)` (Coulomb friction, Eq. 2, state `[x, ẋ]`, surface `ẋ = 0`):
/// harmonic half-cycles about `∓F/ω²` (centre `c_k`), turning point `x_{k+1} = 2c_k − x_k`,
/// until the amplitude falls inside `|x| ≤ F/ω²` (stick; `T_END` ends before that).
struct Coulomb {
    omega: f64,
    force: f64,
    v0: f64,
}

impl Coulomb {
    fn system(&self) -> PiecewiseSystem {
        let (w2, f) = (self.omega * self.omega, self.force);
        let backward = move |_t: f64, x: &[f64], d: &mut [f64]| {
            d[0] = x[1];
            d[1] = -w2 * x[0] + f;
        };
        let forward = move |_t: f64, x: &[f64], d: &mut [f64]| {
            d[0] = x[1];
            d[1] = -w2 * x[0] - f;
        };
        let regions: Vec<Box<dyn Rhs + Send + Sync>> = vec![Box::new(backward), Box::new(forward)];
        PiecewiseSystem::new(
            2,
            regions,
            vec![Surface::coordinate(1, 0.0).unwrap()],
            intervals(),
        )
        .unwrap()
    }

    /// Turning times and positions `(t_k, x_k)`; slip sign before `t_1` is `+`.
    fn turns(&self, t_end: f64) -> Vec<(f64, f64)> {
        let (w, c) = (self.omega, self.force / (self.omega * self.omega));
        let t1 = (self.v0 * w).atan2(self.force) / w;
        let x1 = -c + c * (w * t1).cos() + self.v0 / w * (w * t1).sin();
        let mut out = vec![(t1, x1)];
        let mut sign = -1.0; // slip direction after the first turn
        while let Some(&(t, x)) = out.last() {
            // Half-cycle about the centre −sign·c from rest at x.
            let centre = -sign * c;
            let next = (t + std::f64::consts::PI / w, 2.0 * centre - x);
            assert!(
                next.1.abs() > c,
                "the test must end before the oscillator sticks"
            );
            if next.0 > t_end {
                break;
            }
            out.push(next);
            sign = -sign;
        }
        out
    }

    fn exact(&self, t: f64) -> [f64; 2] {
        let (w, c) = (self.omega, self.force / (self.omega * self.omega));
        let turns = self.turns(T_END + 10.0);
        if t <= turns[0].0 {
            let x = -c + c * (w * t).cos() + self.v0 / w * (w * t).sin();
            let v = -c * w * (w * t).sin() + self.v0 * (w * t).cos();
            return [x, v];
        }
        let k = turns.iter().rposition(|&(tk, _)| tk <= t).unwrap();
        let (tk, xk) = turns[k];
        // After turn k (0-based) the slip sign is − for even k, + for odd k.
        let sign = if k % 2 == 0 { -1.0 } else { 1.0 };
        let centre = -sign * c;
        let tau = t - tk;
        [
            centre + (xk - centre) * (w * tau).cos(),
            -(xk - centre) * w * (w * tau).sin(),
        ]
    }
}

const COULOMB: Coulomb = Coulomb {
    omega: 1.5,
    force: 0.05,
    v0: 1.0,
};

fn coulomb() -> Problem {
    Problem {
        name: "coulomb",
        system: COULOMB.system(),
        x0: [0.0, COULOMB.v0],
        exact: Box::new(|t| COULOMB.exact(t)),
        crossings: COULOMB
            .turns(T_END)
            .into_iter()
            .map(|(t, _)| (t, 0))
            .collect(),
    }
}

/// (max state error over all step ends, max crossing-time error) for one step size. The max
/// over the trajectory (rather than the error at one instant, which can cancel by chance)
/// follows App. B's comparison "time by time".
fn errors(p: &Problem, tableau: ButcherTableau, h: f64, location: EventLocation) -> (f64, f64) {
    let mut integ = RkHenon::new(&p.system, tableau);
    let settings = Settings::new(h, T_END)
        .unwrap()
        .with_location(location)
        .with_sampling(1);
    let out = integ.integrate(0.0, &p.x0, &settings, &[]).unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    // Every crossing here is transversal: all landings must be true Hénon steps (Eq. 13).
    assert_eq!(out.stats.landing_fallbacks, 0, "{} h = {h}", p.name);
    let state_err = out
        .samples
        .iter()
        .map(|s| {
            let e = (p.exact)(s.t);
            (s.x[0] - e[0]).abs().max((s.x[1] - e[1]).abs())
        })
        .fold(0.0, f64::max);
    let numeric: Vec<(f64, usize)> = out
        .events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Switch { surface, .. } => Some((e.t, surface)),
            EventKind::Observed { .. } => None,
        })
        .collect();
    if location == EventLocation::Henon {
        assert_eq!(
            numeric.len(),
            p.crossings.len(),
            "{} h = {h}: crossings {numeric:?}",
            p.name
        );
    } else {
        // The drifting baseline may gain or lose the last crossing before T_END.
        assert!(
            numeric.len().abs_diff(p.crossings.len()) <= 1,
            "{} h = {h}: {numeric:?}",
            p.name
        );
    }
    let mut time_err: f64 = 0.0;
    for (num, ex) in numeric.iter().zip(&p.crossings) {
        assert_eq!(num.1, ex.1, "{} h = {h}: wrong surface order", p.name);
        time_err = time_err.max((num.0 - ex.0).abs());
    }
    (state_err, time_err)
}

/// Fitted slopes (state, crossing time) and the errors at the finest step.
fn study(
    p: &Problem,
    tableau: fn() -> ButcherTableau,
    steps: &[f64],
    location: EventLocation,
) -> (f64, f64, f64) {
    let (mut es, mut et) = (Vec::new(), Vec::new());
    for &h in steps {
        let (s, t) = errors(p, tableau(), h, location);
        eprintln!(
            "{} {location:?} RK{}: h = {h:.5}  state err {s:.3e}  crossing-time err {t:.3e}",
            p.name,
            tableau().order()
        );
        es.push(s);
        et.push(t);
    }
    (slope(steps, &es), slope(steps, &et), es[es.len() - 1])
}

fn halvings(h0: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| h0 / f64::from(1u32 << k)).collect()
}

#[test]
fn rk4_with_henon_converges_at_order_4_in_state_and_crossing_time() {
    // Step sizes incommensurate with the crossing times.
    let steps = halvings(0.0731, 5);
    for p in [freeplay(), relay(), coulomb()] {
        let (ps, pt, _) = study(&p, ButcherTableau::rk4, &steps, EventLocation::Henon);
        eprintln!(
            "{} RK4 + Hénon slopes: state {ps:.3}, crossing time {pt:.3}",
            p.name
        );
        assert!((3.8..=4.2).contains(&ps), "{}: state slope {ps}", p.name);
        assert!(
            (3.8..=4.2).contains(&pt),
            "{}: crossing-time slope {pt}",
            p.name
        );
    }
}

#[test]
fn rk5_with_henon_converges_at_order_5_in_state_and_crossing_time() {
    // Coarse enough that the finest error (~5e-11) stays well above round-off.
    let steps = halvings(0.1231, 5);
    for p in [freeplay(), relay(), coulomb()] {
        let (ps, pt, _) = study(&p, ButcherTableau::rk5, &steps, EventLocation::Henon);
        eprintln!(
            "{} RK5 + Hénon slopes: state {ps:.3}, crossing time {pt:.3}",
            p.name
        );
        assert!((4.8..=5.2).contains(&ps), "{}: state slope {ps}", p.name);
        // At least order 5. The Coulomb turning times converge faster than the state (measured
        // slope ≈ 5.9 with the state at 4.98); the cause is not analysed, so only the upper
        // bound is relaxed, and only for that problem.
        let upper = if p.name == "coulomb" { 6.2 } else { 5.2 };
        assert!(
            (4.8..=upper).contains(&pt),
            "{}: crossing-time slope {pt}",
            p.name
        );
    }
}

#[test]
fn rk4_without_henon_loses_order() {
    let steps = halvings(0.0731, 5);
    // Jump in the force: a partial step with the wrong region costs O(h) in velocity → order 1.
    let (ps, pt, fine_plain) = study(
        &relay(),
        ButcherTableau::rk4,
        &steps,
        EventLocation::StepEnd,
    );
    eprintln!("relay plain RK4 slopes: state {ps:.3}, crossing time {pt:.3}");
    assert!(ps < 2.0, "relay state slope {ps}");
    assert!(pt < 2.0, "relay crossing-time slope {pt}");
    let (_, _, fine_henon) = study(&relay(), ButcherTableau::rk4, &steps, EventLocation::Henon);
    assert!(fine_plain > 1e4 * fine_henon);
    // Freeplay force is continuous (zero at the boundary): the wrong region costs only O(h²) in
    // velocity per crossing, so plain RK4 drops to order ≈ 2 — still far from 4.
    let (ps, pt, fine_plain) = study(
        &freeplay(),
        ButcherTableau::rk4,
        &steps,
        EventLocation::StepEnd,
    );
    eprintln!("freeplay plain RK4 slopes: state {ps:.3}, crossing time {pt:.3}");
    assert!(ps < 2.6, "freeplay state slope {ps}");
    assert!(pt < 2.0, "freeplay crossing-time slope {pt}");
    let (_, _, fine_henon) = study(
        &freeplay(),
        ButcherTableau::rk4,
        &steps,
        EventLocation::Henon,
    );
    assert!(fine_plain > 1e4 * fine_henon);
    // Coulomb friction: the force jumps with the sign of ẋ at every turning point.
    let (ps, pt, fine_plain) = study(
        &coulomb(),
        ButcherTableau::rk4,
        &steps,
        EventLocation::StepEnd,
    );
    eprintln!("coulomb plain RK4 slopes: state {ps:.3}, crossing time {pt:.3}");
    assert!(ps < 2.0, "coulomb state slope {ps}");
    assert!(pt < 2.0, "coulomb crossing-time slope {pt}");
    let (_, _, fine_henon) = study(
        &coulomb(),
        ButcherTableau::rk4,
        &steps,
        EventLocation::Henon,
    );
    assert!(fine_plain > 1e3 * fine_henon);
}

#[test]
fn exact_propagator_equals_the_analytic_solution() {
    let sys = FP.affine();
    let mut integ = ExactAffine::new(&sys).unwrap();
    for &h in &[0.0731, 0.25, 1.3] {
        let settings = Settings::new(h, T_END).unwrap().with_sampling(1);
        let out = integ.integrate(0.0, &FP.x0(), &settings, &[]).unwrap();
        let mut max_err: f64 = 0.0;
        for s in &out.samples {
            let e = FP.exact(s.t);
            max_err = max_err
                .max((s.x[0] - e[0]).abs())
                .max((s.x[1] - e[1]).abs());
        }
        let crossings = FP.crossings(T_END);
        let times: Vec<f64> = out.events.iter().map(|e| e.t).collect();
        assert_eq!(times.len(), crossings.len());
        let t_err = times
            .iter()
            .zip(&crossings)
            .map(|(a, b)| (a - b.0).abs())
            .fold(0.0, f64::max);
        eprintln!("exact, h = {h}: state err {max_err:.2e}, crossing-time err {t_err:.2e}");
        assert!(max_err < 1e-12, "h = {h}: state error {max_err:e}");
        assert!(t_err < 1e-12, "h = {h}: crossing-time error {t_err:e}");
    }
}
