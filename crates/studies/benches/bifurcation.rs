//! Benchmarks of one bifurcation point (issue 5): what a sweep of §3.3 spends per parameter
//! value — the run to LCO detection (Eq. 15) or to the 70 s limit, the extremes, the spectrum
//! and the harmonics — with the reproduction's settings (exact propagator, Δt = 2e-3 s).
//!
//! - `A1_V30_lco`: A1, δ = 0.5° symmetric, V = 30 m/s from β⁰ = 1° (Fig. 11; detected LCO).
//! - `A3_iii_V13_70s`: A3, δ^β = 0.2° and δ^γ = 0.4° (chapter 5 scenario iii), V = 13 m/s from
//!   γ⁰ = 0.5°: a point that runs the full 70 s (4-DOF, 36 states, two freeplays).

use std::hint::black_box;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use criterion::{criterion_group, criterion_main, Criterion};
use dynsys::{AeroelasticModel, Freeplay, Nonlinearities};
use studies::sweep::{run_point, Case, RunSettings};

fn model(p: Preset) -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(p.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let s = RunSettings {
        dt: 2e-3,
        sample_dt: 2e-3,
        t_max: 70.0,
        ..Default::default()
    };
    let mut g = c.benchmark_group("bifurcation_point");
    g.sample_size(10);

    let a1 = Case {
        model: model(Preset::A1),
        speed: 30.0,
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
            ..Default::default()
        },
        observe: vec![2],
    };
    let mut x0 = vec![0.0; a1.model.n_states()];
    x0[a1.model.displacement_index(2).unwrap()] = 1f64.to_radians();
    g.bench_function("A1_V30_lco", |b| {
        b.iter(|| run_point(black_box(&a1), 30.0, &x0, &s).unwrap())
    });

    let a3 = Case {
        model: model(Preset::A3),
        speed: 13.0,
        nonlinearities: Nonlinearities {
            freeplays: vec![
                Freeplay::symmetric(2, 0.2f64.to_radians()),
                Freeplay::symmetric(3, 0.4f64.to_radians()),
            ],
            ..Default::default()
        },
        observe: vec![3, 2],
    };
    let mut x0 = vec![0.0; a3.model.n_states()];
    x0[a3.model.displacement_index(3).unwrap()] = 0.5f64.to_radians();
    g.bench_function("A3_iii_V13_70s", |b| {
        b.iter(|| run_point(black_box(&a3), 13.0, &x0, &s).unwrap())
    });
    g.finish();
}

criterion_group!(b, benches);
criterion_main!(b);
