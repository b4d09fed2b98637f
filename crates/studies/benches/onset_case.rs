//! Benchmark of one case of an A1 onset map (issue 28, performance): the library calls an
//! inner `lco-continuation` makes in a `map` case of examples/a1-onset-map.json (β freeplay
//! δ = 0.5°, β Coulomb friction C = 0.002 N m/m, airspeed continuation 5–50 m/s from a 60 s
//! time run at 30 m/s started 2° off, branch switching on, at most 8 branches of 200 points,
//! report_at 10, 20, 30, 40 m/s), each phase on its own:
//!
//! - `onset_case/start`: the time run to the LCO detector (Eq. 15) and the Newton solve of
//!   the start orbit with its Floquet multipliers;
//! - `onset_case/explore`: the continuation both ways from the start (shooting Newton per step,
//!   `∂H/∂p`, Floquet multipliers, bifurcation location, branch switching), serial;
//! - `onset_case/extremes`: the min/max of β over one period of every branch point (the
//!   branch table's and the envelope's amplitudes);
//! - `onset_case/report_at`: the exact orbits at the four `report_at` speeds;
//! - `onset_case/whole`: all four, as a case runs them;
//! - `onset_case/explore_switching`: the continuation, serial as a map's case runs it, of a
//!   case whose primary branch has two period doublings (case 2671 of
//!   scenarios/performance/a1-onset-map-10k.json: mean gap 0.64°, p_R = 0.70,
//!   C = 0.0027 N m/m; three branches), where branch switching walks two more branches.
//!
//! Measured (docs/theory/freeplay-envelopes.md, performance): the continuation is ~80 % of a
//! case, the start ~3 %.

use std::hint::black_box;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use criterion::{criterion_group, criterion_main, Criterion};
use dynsys::{AeroelasticModel, Freeplay, Friction, Nonlinearities};
use orbits::{
    explore_with, solve_on_branch, ContinuationSettings, Exploration, ShootingSettings, Silent,
    Start,
};
use studies::continuation::{orbit_extremes, solve_start, start_from_time_run, AeroFamily};
use studies::sweep::{Case, Parameter};

const REPORT_AT: [f64; 4] = [10.0, 20.0, 30.0, 40.0];

fn family() -> AeroFamily {
    family_with(Freeplay::symmetric(2, 0.5f64.to_radians()), 0.002)
}

/// A1 with a β freeplay and a β Coulomb friction torque \[N m/m\].
fn family_with(freeplay: Freeplay, torque: f64) -> AeroFamily {
    let model = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    AeroFamily {
        case: Case {
            model,
            speed: 30.0,
            nonlinearities: Nonlinearities {
                freeplays: vec![freeplay],
                frictions: vec![Friction { dof: 2, torque }],
                ..Default::default()
            },
            observe: vec![2],
        },
        parameter: Parameter::Airspeed,
    }
}

fn start(f: &AeroFamily, sh: &ShootingSettings) -> Start {
    let m = &f.case.model;
    let mut x0 = vec![0.0; m.n_states()];
    x0[m.displacement_index(2).unwrap()] = 2f64.to_radians();
    let st = start_from_time_run(f, 30.0, &x0, 60.0, 1e-3).unwrap();
    solve_start(f, &st, sh).unwrap().start
}

fn explore(f: &AeroFamily, st: &Start, s: &ContinuationSettings) -> Exploration {
    explore_with(f, st, s, &Silent).unwrap()
}

fn extremes(f: &AeroFamily, ex: &Exploration) -> usize {
    let mut n = 0;
    for b in &ex.branches {
        for p in &b.points {
            n += orbit_extremes(f, p.value, &p.orbit).unwrap().len();
        }
    }
    n
}

fn report(f: &AeroFamily, ex: &Exploration, sh: &ShootingSettings) -> usize {
    let mut n = 0;
    for v in REPORT_AT {
        for b in &ex.branches {
            n += solve_on_branch(f, b, v, sh).map_or(0, |o| o.len());
        }
    }
    n
}

/// What an exploration holds, on stderr: the benchmarked work.
fn describe(what: &str, ex: &Exploration) {
    eprintln!(
        "{what}: {} branch(es), {} points, {} bifurcations",
        ex.branches.len(),
        ex.branches.iter().map(|b| b.points.len()).sum::<usize>(),
        ex.bifurcations.len()
    );
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let f = family();
    let sh = ShootingSettings::default();
    let settings = ContinuationSettings::new(5.0, 50.0, 200)
        .unwrap()
        .with_shooting(sh.clone())
        .with_parallel(false);
    let st = start(&f, &sh);
    let ex = explore(&f, &st, &settings);
    describe("onset case", &ex);
    let mut g = c.benchmark_group("onset_case");
    g.sample_size(10);
    g.bench_function("start", |b| b.iter(|| black_box(start(&f, &sh))));
    g.bench_function("explore", |b| {
        b.iter(|| black_box(explore(&f, &st, &settings)))
    });
    g.bench_function("extremes", |b| b.iter(|| black_box(extremes(&f, &ex))));
    g.bench_function("report_at", |b| b.iter(|| black_box(report(&f, &ex, &sh))));
    g.bench_function("whole", |b| {
        b.iter(|| {
            let st = start(&f, &sh);
            let ex = explore(&f, &st, &settings);
            black_box((extremes(&f, &ex), report(&f, &ex, &sh)))
        })
    });
    // Case 2671 of the 10⁴ map: mean gap 0.25 + 1.75·2/9°, p_R = 0.05 + 0.9·71/99,
    // C = 0.004·6/9 N m/m.
    let (total, p_r) = (
        2.0 * (0.25 + 1.75 * 2.0 / 9.0_f64),
        0.05 + 0.9 * 71.0 / 99.0,
    );
    let fs = family_with(
        Freeplay {
            dof: 2,
            delta_left: ((1.0 - p_r) * total).to_radians(),
            delta_right: (p_r * total).to_radians(),
        },
        0.004 * 6.0 / 9.0,
    );
    let sts = start(&fs, &sh);
    let exs = explore(&fs, &sts, &settings);
    describe("switching case", &exs);
    g.bench_function("explore_switching", |b| {
        b.iter(|| black_box(explore(&fs, &sts, &settings)))
    });
    g.finish();
}

criterion_group!(onset, benches);
criterion_main!(onset);
