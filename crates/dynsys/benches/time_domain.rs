//! Benchmarks of one 20 s time-domain run of A1 (V = 30 m/s, δ = 0.5°, β⁰ = 1°; issue 3):
//! RK4 + Hénon at Δt = 1e-3; RK4 + Hénon and RK5 + Hénon at the step that reaches the accuracy
//! of a scipy DOP853 script with events (max |β error| ≈ 1.2e-7°: RK4 needs Δt ≈ 9.5e-5,
//! RK5 ≈ 2.5e-4, measured against the exact propagator); and the exact propagator
//! (exact for any step; Δt = 5e-3 only sets how finely crossings are bracketed).

use std::hint::black_box;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use criterion::{criterion_group, criterion_main, Criterion};
use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Nonlinearities};
use henon::{ButcherTableau, ExactAffine, Integrator, Settings};

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, 0.5f64.to_radians())],
        ..Default::default()
    };
    let sys = AeroPiecewise::new(&m, 30.0, &nl).unwrap();
    let mut x0 = vec![0.0; m.n_states()];
    x0[m.displacement_index(2).unwrap()] = 1f64.to_radians();
    let run = |dt: f64| Settings::new(dt, 20.0).unwrap().with_event_recording(false);
    let mut g = c.benchmark_group("A1_20s_V30");
    g.sample_size(10);
    for (name, tab, dt) in [
        ("rk4_henon_dt1e-3", ButcherTableau::rk4(), 1e-3),
        (
            "rk4_henon_dt9.5e-5_dop853_accuracy",
            ButcherTableau::rk4(),
            9.5e-5,
        ),
        (
            "rk5_henon_dt2.5e-4_dop853_accuracy",
            ButcherTableau::rk5(),
            2.5e-4,
        ),
    ] {
        let s = run(dt);
        g.bench_function(name, |b| {
            b.iter(|| {
                henon::RkHenon::new(&sys, tab.clone())
                    .integrate(0.0, black_box(&x0), &s, &[])
                    .unwrap()
            })
        });
    }
    let s = run(5e-3);
    let mut ex = ExactAffine::new(&sys).unwrap();
    g.bench_function("exact_dt5e-3_cached", |b| {
        b.iter(|| ex.integrate(0.0, black_box(&x0), &s, &[]).unwrap())
    });
    g.bench_function("exact_dt5e-3_with_setup", |b| {
        b.iter(|| {
            ExactAffine::new(&sys)
                .unwrap()
                .integrate(0.0, black_box(&x0), &s, &[])
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(time_domain, benches);
criterion_main!(time_domain);
