//! Observer events located with the Hénon step (thesis §3.3 "Hénon's technique to locate
//! extremes"), Poincaré sections with a direction, general linear surfaces, several events in
//! one step (App. B "multiple freeplay").

use crate::common::Freeplay;
use henon::{
    intervals, ButcherTableau, Direction, EventKind, ExactAffine, Integrator, Observer,
    PiecewiseSystem, Rhs, RkHenon, Settings, Side, StopReason, Surface,
};

const FP: Freeplay = Freeplay {
    omega: 2.0,
    delta: 0.3,
    v0: 1.0,
};

/// Analytic maxima of the freeplay oscillator: the middle of each right excursion.
fn maxima(t_end: f64) -> Vec<f64> {
    let t0 = FP.delta / FP.v0 + std::f64::consts::FRAC_PI_2 / FP.omega;
    (0..)
        .map(|k| t0 + k as f64 * FP.period())
        .take_while(|t| *t < t_end)
        .collect()
}

#[test]
fn extremes_are_located_exactly_with_full_state() {
    let obs = [Observer::extremes(0, 1)];
    let t_end = 20.0;
    let amplitude = FP.delta + FP.v0 / FP.omega;
    let sys = FP.system();
    let affine = FP.affine();
    let rk = RkHenon::new(&sys, ButcherTableau::rk4())
        .integrate(0.0, &FP.x0(), &Settings::new(0.01, t_end).unwrap(), &obs)
        .unwrap();
    let ex = ExactAffine::new(&affine)
        .unwrap()
        .integrate(0.0, &FP.x0(), &Settings::new(0.1, t_end).unwrap(), &obs)
        .unwrap();
    // RK4 at Δt = 0.01 (ωΔt = 0.02): state error ~4e-9 after one period.
    for (out, tol) in [(&rk, 1e-7), (&ex, 1e-13)] {
        let max: Vec<_> = out
            .events
            .iter()
            .filter(|e| {
                matches!(
                    e.kind,
                    EventKind::Observed {
                        observer: 0,
                        side: Side::Below
                    }
                )
            })
            .collect();
        let want = maxima(t_end);
        assert_eq!(max.len(), want.len());
        for (e, t) in max.iter().zip(&want) {
            assert!((e.t - t).abs() < tol, "maximum at {} instead of {t}", e.t);
            assert_eq!(e.x[1], 0.0, "landed exactly on ẋ = 0");
            assert!((e.x[0] - amplitude).abs() < tol);
        }
        let minima = out
            .events
            .iter()
            .filter(|e| {
                matches!(
                    e.kind,
                    EventKind::Observed {
                        side: Side::Above,
                        ..
                    }
                )
            })
            .count();
        assert!(minima.abs_diff(max.len()) <= 1);
    }
}

#[test]
fn poincare_section_reports_only_the_requested_direction() {
    // x = 0 crossed upwards once per period (at t = k T; the start itself is not a crossing).
    let up = Observer::section(Surface::coordinate(0, 0.0).unwrap(), Direction::Increasing);
    let down = Observer::section(Surface::coordinate(0, 0.0).unwrap(), Direction::Decreasing);
    let sys = FP.system();
    let t_end = 4.25 * FP.period();
    let out = RkHenon::new(&sys, ButcherTableau::rk4())
        .integrate(
            0.0,
            &FP.x0(),
            &Settings::new(0.01, t_end).unwrap(),
            &[up, down],
        )
        .unwrap();
    let ups: Vec<f64> = out
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Observed { observer: 0, .. }))
        .map(|e| e.t)
        .collect();
    assert_eq!(ups.len(), 4);
    for (k, t) in ups.iter().enumerate() {
        assert!((t - (k + 1) as f64 * FP.period()).abs() < 1e-7, "{t}");
    }
    let downs = out
        .events
        .iter()
        .filter(|e| {
            matches!(
                e.kind,
                EventKind::Observed {
                    observer: 1,
                    side: Side::Below
                }
            )
        })
        .count();
    assert_eq!(downs, 4);
    assert!(out.events.iter().all(|e| !matches!(
        e.kind,
        EventKind::Observed {
            observer: 0,
            side: Side::Below
        }
    )));
}

#[test]
fn linear_surfaces_give_the_same_events_as_coordinate_surfaces() {
    // Hénon's variable s = w·x with w = (1, 0) must reproduce Eq. (13) with x_k = x_0; with
    // w = (2, 0) and c = 2δ the same surface is scaled, and the landing must not change either.
    let (w2, d) = (FP.omega * FP.omega, FP.delta);
    let build = |surfaces: Vec<Surface>| {
        let left = move |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = -w2 * (x[0] + d);
        };
        let gap = |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = 0.0;
        };
        let right = move |_t: f64, x: &[f64], f: &mut [f64]| {
            f[0] = x[1];
            f[1] = -w2 * (x[0] - d);
        };
        let regions: Vec<Box<dyn Rhs + Send + Sync>> =
            vec![Box::new(left), Box::new(gap), Box::new(right)];
        PiecewiseSystem::new(2, regions, surfaces, intervals()).unwrap()
    };
    let coord = FP.system();
    let unit = build(vec![
        Surface::linear(vec![1.0, 0.0], -d).unwrap(),
        Surface::linear(vec![1.0, 0.0], d).unwrap(),
    ]);
    let scaled = build(vec![
        Surface::linear(vec![2.0, 0.0], -2.0 * d).unwrap(),
        Surface::linear(vec![2.0, 0.0], 2.0 * d).unwrap(),
    ]);
    let settings = Settings::new(0.0731, 12.0).unwrap();
    let run = |sys: &PiecewiseSystem| {
        RkHenon::new(sys, ButcherTableau::rk4())
            .integrate(0.0, &FP.x0(), &settings, &[])
            .unwrap()
    };
    let (a, b, c) = (run(&coord), run(&unit), run(&scaled));
    assert_eq!(a.events.len(), FP.crossings(12.0).len());
    for ((ea, eb), ec) in a.events.iter().zip(&b.events).zip(&c.events) {
        assert_eq!(ea.kind, eb.kind);
        assert_eq!(ea.kind, ec.kind);
        assert!((ea.t - eb.t).abs() < 1e-14 && (ea.t - ec.t).abs() < 1e-13);
    }
    assert!((a.x[0] - c.x[0]).abs() < 1e-12);
}

#[test]
fn several_events_in_one_step_are_taken_in_time_order() {
    // Δt = 1.3 is longer than the gap transit 2δ/V = 0.6 and longer than an excursion π/ω ≈ 1.57
    // minus the transit: steps contain up to three events (two switches and an extreme).
    let obs = [Observer::extremes(0, 1)];
    let affine = FP.affine();
    let t_end = 30.0;
    let out = ExactAffine::new(&affine)
        .unwrap()
        .integrate(0.0, &FP.x0(), &Settings::new(1.3, t_end).unwrap(), &obs)
        .unwrap();
    assert_eq!(out.stop, StopReason::EndTime);
    let switches: Vec<(f64, usize)> = out
        .events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Switch { surface, .. } => Some((e.t, surface)),
            EventKind::Observed { .. } => None,
        })
        .collect();
    let want = FP.crossings(t_end);
    assert_eq!(switches.len(), want.len());
    for (got, w) in switches.iter().zip(&want) {
        assert_eq!(got.1, w.1);
        assert!((got.0 - w.0).abs() < 1e-12);
    }
    assert!(out.events.windows(2).all(|w| w[0].t <= w[1].t));
    assert!(out.stats.events > out.stats.steps, "{:?}", out.stats);
}

/// App. B "single freeplay": a weak spring in the gap (`ẍ = −x`, `|x| < δ = 1`) carries the
/// motion to a turning point just beyond `δ`; outside, a constant deceleration `ẍ = −a` turns
/// it back within `2 v_e / a`. Both ends of the step around the excursion lie inside the gap.
fn short_excursion(depth: f64) -> (henon::AffineSystem, [f64; 2], [f64; 3]) {
    use faer::Mat;
    let (delta, a) = (1.0, 1.0);
    let v_e = (2.0 * a * depth).sqrt();
    let v0 = (delta * delta + v_e * v_e).sqrt();
    let spring = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 0) => -1.0,
        _ => 0.0,
    });
    let push = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
    let sys = henon::AffineSystem::new(
        vec![(spring, vec![0.0, 0.0]), (push, vec![0.0, -a])],
        vec![Surface::coordinate(0, delta).unwrap()],
        intervals(),
    )
    .unwrap();
    // Gap: x = v0 sin t reaches δ at t1; outside: parabola of depth v_e²/(2a) = depth.
    let t1 = (delta / v0).asin();
    (sys, [0.0, v0], [t1, t1 + v_e / a, t1 + 2.0 * v_e / a])
}

#[test]
fn extreme_outside_the_gap_between_two_in_gap_step_ends_is_not_missed() {
    let obs = [Observer::extremes(0, 1)];
    for depth in [1e-4, 1e-5, 1e-6] {
        let (sys, x0, [t_in, t_max, t_out]) = short_excursion(depth);
        for dt in [0.1, 0.07] {
            // The whole excursion lies inside one step: no sign change at the step ends.
            assert_eq!(
                (t_in / dt).floor(),
                (t_out / dt).floor(),
                "depth {depth}, dt {dt}"
            );
            let settings = Settings::new(dt, 2.0).unwrap();
            let rk = RkHenon::new(&sys, ButcherTableau::rk4())
                .integrate(0.0, &x0, &settings, &obs)
                .unwrap();
            let ex = ExactAffine::new(&sys)
                .unwrap()
                .integrate(0.0, &x0, &settings, &obs)
                .unwrap();
            // (event-time tolerance, extreme-value tolerance): RK4 at ωΔt ≤ 0.1 carries a state
            // error ~1e-7 into the excursion; the exact propagator only round-off.
            let v_e = (2.0 * depth).sqrt();
            for (out, tol, tol_x) in [(&rk, 1e-6 / v_e, 1e-6), (&ex, 1e-9, 1e-12)] {
                let kinds: Vec<EventKind> = out.events.iter().map(|e| e.kind).collect();
                assert_eq!(
                    kinds,
                    vec![
                        EventKind::Switch {
                            surface: 0,
                            from: 0,
                            to: 1,
                            side: Side::Above
                        },
                        EventKind::Observed {
                            observer: 0,
                            side: Side::Below
                        },
                        EventKind::Switch {
                            surface: 0,
                            from: 1,
                            to: 0,
                            side: Side::Below
                        },
                    ],
                    "depth {depth}, dt {dt}"
                );
                for (e, t) in out.events.iter().zip([t_in, t_max, t_out]) {
                    // Near-tangent crossings: time error ≈ state error / |ẋ| with |ẋ| = √(2 a d).
                    assert!(
                        (e.t - t).abs() < tol,
                        "depth {depth}, dt {dt}: {} vs {t}",
                        e.t
                    );
                }
                let err = (out.events[1].x[0] - 1.0 - depth).abs();
                assert!(
                    err < tol_x,
                    "depth {depth}, dt {dt}: extreme off by {err:e}"
                );
                assert!(out.stats.subdivisions > 0);
            }
        }
    }
}
