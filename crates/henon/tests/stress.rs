//! Stress test of event location (thesis §3.1.1, App. B "single freeplay" and "multiple
//! freeplay"): random piecewise-affine 2-state systems with two freeplay-like surfaces
//! `x_0 = −δ_L`, `x_0 = δ_R` and one oblique surface `w·x = c` (6 regions), observed
//! extremes of `x_0` and an oblique Poincaré section. Cases include near-grazing extremes
//! (both crossings inside one step), crossings placed exactly on a step boundary, and
//! generic motion. The ordered crossing lists of RK4 + Hénon and of the exact propagator at
//! the same step must match a fine-step exact reference: no crossing missed, none misordered.

use crate::common::Rng;
use faer::Mat;
use henon::{
    sign_table, AffineSystem, ButcherTableau, Direction, Event, EventKind, ExactAffine, Integrator,
    Observer, PiecewiseAffine, RkHenon, Settings, Side, StopReason, Surface, Switching,
};

const H: f64 = 0.01;
const T_END: f64 = 5.0;
/// Cases per test function (two functions run in parallel).
const CASES: usize = 5_000;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Generic,
    /// Extreme of `x_0` at distance `d = ±10^-u` from `x_0 = δ_R`.
    Grazing,
    /// First crossing of `x_0 = δ_R` exactly at a step boundary.
    Boundary,
}

struct Params {
    delta_l: f64,
    w: [f64; 2],
    c: f64,
    /// (k, damping, x_r, F) per region.
    regions: Vec<(f64, f64, f64, f64)>,
}

fn params(rng: &mut Rng) -> Params {
    let theta = rng.range(0.0, std::f64::consts::TAU);
    let regions = (0..6)
        .map(|r| {
            let zone = r / 2;
            let k = if zone == 1 {
                rng.range(0.0, 0.3)
            } else {
                rng.range(0.5, 4.0)
            };
            (
                k,
                rng.range(-0.1, 0.3),
                rng.range(-0.5, 0.5),
                rng.range(-0.3, 0.3),
            )
        })
        .collect();
    Params {
        delta_l: rng.range(0.2, 1.0),
        w: [theta.cos(), theta.sin()],
        c: rng.range(-1.0, 1.0),
        regions,
    }
}

fn build(p: &Params, delta_r: f64) -> AffineSystem {
    let regions = p
        .regions
        .iter()
        .map(|&(k, damp, xr, f)| {
            let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => 1.0,
                (1, 0) => -k,
                (1, 1) => -damp,
                _ => 0.0,
            });
            (a, vec![0.0, k * xr + f])
        })
        .collect();
    let surfaces = vec![
        Surface::coordinate(0, -p.delta_l).unwrap(),
        Surface::coordinate(0, delta_r).unwrap(),
        Surface::linear(p.w.to_vec(), p.c).unwrap(),
    ];
    // Bits: 0 = above −δ_L, 1 = above δ_R, 2 = above the oblique surface.
    let table = (0..8)
        .map(|pat: usize| {
            let zone = match (pat & 1 != 0, pat & 2 != 0) {
                (false, _) => 0,
                (true, false) => 1,
                (true, true) => 2,
            };
            2 * zone + (pat >> 2)
        })
        .collect();
    AffineSystem::new(regions, surfaces, sign_table(table)).unwrap()
}

fn observers() -> Vec<Observer> {
    vec![
        Observer::extremes(0, 1),
        Observer::section(
            Surface::linear(vec![0.6, -0.8], 0.05).unwrap(),
            Direction::Increasing,
        ),
    ]
}

/// A comparable event: (which surface, new side), time, |ṡ| there.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    id: (bool, usize, Side),
    t: f64,
    rate: f64,
}

fn crossings(
    sys: &AffineSystem,
    obs: &[Observer],
    region0: usize,
    events: &[Event],
) -> Vec<Crossing> {
    let mut region = region0;
    events
        .iter()
        .map(|e| {
            let (id, surf, r) = match e.kind {
                EventKind::Switch {
                    surface,
                    from,
                    to,
                    side,
                } => {
                    region = to;
                    ((true, surface, side), &sys.surfaces()[surface], from)
                }
                EventKind::Observed { observer, side } => {
                    ((false, observer, side), obs[observer].surface(), region)
                }
            };
            let (a, b) = (sys.matrix(r), sys.offset(r));
            let f: Vec<f64> = (0..2)
                .map(|i| a[(i, 0)] * e.x[0] + a[(i, 1)] * e.x[1] + b[i])
                .collect();
            Crossing {
                id,
                t: e.t,
                rate: surf.rate(&f).abs(),
            }
        })
        .collect()
}

fn run<I: Integrator>(
    integ: &mut I,
    x0: &[f64],
    dt: f64,
    obs: &[Observer],
    sampling: bool,
) -> henon::Outcome {
    let settings = Settings::new(dt, T_END)
        .unwrap()
        .with_divergence_bound(1e6)
        .unwrap()
        .with_sampling(usize::from(sampling));
    integ.integrate(0.0, x0, &settings, obs).unwrap()
}

#[derive(Default, Debug)]
struct Tally {
    cases: [usize; 3],
    skipped: usize,
    /// Time in the reference, the exact and the RK4 runs.
    seconds: [f64; 3],
    crossings: usize,
    double_in_one_step: usize,
    on_boundary: usize,
    exact: Subject,
    rk4: Subject,
}

/// Agreement of one integrator with the reference.
#[derive(Default, Debug)]
struct Subject {
    /// Cases whose crossing count differs from the reference.
    missed_or_extra: usize,
    /// Cases with the same count but a different surface/direction sequence.
    misordered: usize,
    /// Crossings later or earlier than the time tolerance.
    late: usize,
    /// Largest crossing-time difference.
    max_dt: f64,
    /// Largest `|Δt|·|ṡ|`, the equivalent error in the surface function.
    max_ds: f64,
}

/// Compares `got` against the reference; returns whether they match and the largest time
/// difference.
fn compare(reference: &[Crossing], got: &[Crossing], time_tol: f64, tally: &mut Subject) -> bool {
    if reference.len() != got.len() {
        tally.missed_or_extra += 1;
        return false;
    }
    let mut ok = true;
    for (r, g) in reference.iter().zip(got) {
        if r.id != g.id {
            tally.misordered += 1;
            return false;
        }
        let dt = (r.t - g.t).abs();
        tally.max_dt = tally.max_dt.max(dt);
        tally.max_ds = tally.max_ds.max(dt * r.rate);
        if dt > time_tol {
            tally.late += 1;
            ok = false;
        }
    }
    ok
}

#[test]
fn rk4_henon_and_exact_find_the_same_crossings_as_a_fine_exact_reference_batch_1() {
    stress(0x5EED_2024);
}

#[test]
fn rk4_henon_and_exact_find_the_same_crossings_as_a_fine_exact_reference_batch_2() {
    stress(0xC0FF_EE11);
}

fn stress(seed: u64) {
    let mut rng = Rng(seed);
    let obs = observers();
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    let mut made = 0;
    let start = std::time::Instant::now();
    while made < CASES {
        let p = params(&mut rng);
        let kind = match made % 3 {
            0 => Kind::Generic,
            1 => Kind::Grazing,
            _ => Kind::Boundary,
        };
        let x0 = [rng.range(-p.delta_l + 0.05, 0.3), rng.range(0.2, 1.5)];
        let delta_r = match kind {
            Kind::Generic => rng.range(0.2, 1.0).max(x0[0] + 0.05),
            Kind::Grazing | Kind::Boundary => {
                // Probe run with δ_R out of reach: x_0 rises monotonically to its first maximum,
                // so placing δ_R below that maximum leaves the motion before it unchanged.
                let probe = build(&p, 50.0);
                let mut ex = ExactAffine::new(&probe).unwrap();
                let out = run(&mut ex, &x0, H, &obs, kind == Kind::Boundary);
                let Some(max) = out
                    .events
                    .iter()
                    .find(|e| matches!(e.kind, EventKind::Observed { observer: 0, .. }))
                else {
                    continue;
                };
                if !matches!(
                    max.kind,
                    EventKind::Observed {
                        side: Side::Below,
                        ..
                    }
                ) || max.t > T_END - 1.0
                {
                    continue;
                }
                if kind == Kind::Grazing {
                    let u = rng.range(1.0, 7.0);
                    let d = if rng.unit() < 0.5 { 1.0 } else { -1.0 } * 10f64.powf(-u);
                    max.x[0] - d
                } else {
                    // A step end strictly before the maximum, while x_0 still rises.
                    let m = (max.t / H).floor() as usize;
                    if m < 2 {
                        continue;
                    }
                    let m = 1 + (rng.next_u64() as usize) % (m - 1);
                    out.samples[m].x[0]
                }
            }
        };
        if delta_r <= x0[0] + 1e-3 {
            continue;
        }
        let sys = build(&p, delta_r);
        let region0 = {
            let sides: Vec<Side> = sys
                .surfaces()
                .iter()
                .map(|s| Side::of(s.value(&x0)))
                .collect();
            sys.initial_region(0.0, &x0, &sides)
        };
        let t_ref = std::time::Instant::now();
        let reference = {
            let mut ex = ExactAffine::new(&sys).unwrap();
            let out = run(&mut ex, &x0, H / 4.0, &obs, false);
            // Random regions may slide along the oblique surface (both vector fields point at
            // it: Filippov sliding, reported as too many events) or blow up; neither has a
            // well-defined crossing list, so such cases are replaced.
            if out.stop != StopReason::EndTime {
                tally.skipped += 1;
                continue;
            }
            crossings(&sys, &obs, region0, &out.events)
        };
        made += 1;
        tally.cases[kind as usize] += 1;
        tally.seconds[0] += t_ref.elapsed().as_secs_f64();
        let t_ex = std::time::Instant::now();
        let exact = {
            let mut ex = ExactAffine::new(&sys).unwrap();
            crossings(
                &sys,
                &obs,
                region0,
                &run(&mut ex, &x0, H, &obs, false).events,
            )
        };
        tally.seconds[1] += t_ex.elapsed().as_secs_f64();
        let t_rk = std::time::Instant::now();
        let rk = {
            let mut rk = RkHenon::new(&sys, ButcherTableau::rk4());
            crossings(
                &sys,
                &obs,
                region0,
                &run(&mut rk, &x0, H, &obs, false).events,
            )
        };
        tally.seconds[2] += t_rk.elapsed().as_secs_f64();
        tally.crossings += reference.len();
        let switches: Vec<&Crossing> = reference.iter().filter(|c| c.id.0).collect();
        for pair in switches.windows(2) {
            if pair[0].id.1 == pair[1].id.1 && (pair[0].t / H).floor() == (pair[1].t / H).floor() {
                tally.double_in_one_step += 1;
            }
        }
        tally.on_boundary += reference
            .iter()
            .filter(|c| c.id.0 && ((c.t / H) - (c.t / H).round()).abs() < 1e-7)
            .count();
        // A state error δx moves a crossing by δx/|ṡ|, and a near-grazing excursion of depth d
        // amplifies earlier errors by ~1/√d (d ≥ 1e-7 here). Exact at the coarse step differs
        // from the reference by accumulated round-off only (seen: ≤ 2e-9 s after amplification);
        // RK4 at h = 0.01 has a global state error ~1e-9 (seen: ≤ 1e-5 s after amplification).
        let ok_exact = compare(&reference, &exact, 1e-7, &mut tally.exact);
        let ok_rk = compare(&reference, &rk, 1e-4, &mut tally.rk4);
        if (!ok_exact || !ok_rk) && failures.len() < 3 {
            failures.push(format!(
                "case {made} {kind:?} δR = {delta_r}: x0 = {x0:?}\n ref   {reference:?}\n exact {exact:?}\n rk    {rk:?}"
            ));
        }
    }
    eprintln!("stress: {tally:#?}\n elapsed {:.2?}", start.elapsed());
    assert!(failures.is_empty(), "{tally:#?}\n{}", failures.join("\n"));
    for subject in [&tally.exact, &tally.rk4] {
        assert_eq!(
            subject.missed_or_extra + subject.misordered + subject.late,
            0,
            "{tally:#?}"
        );
    }
    // The generator must really produce the hard cases.
    assert!(tally.double_in_one_step > 200, "{tally:#?}");
    assert!(tally.skipped < CASES / 10, "{tally:#?}");
    assert!(tally.on_boundary > 1000, "{tally:#?}");
}
