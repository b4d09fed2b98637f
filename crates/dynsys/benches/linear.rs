//! Benchmarks of the linear layer (issue 2): `A(V)` assembly, one eigen-analysis, and a
//! 200-point V-g-f sweep with refined crossings, for A1 (N = 27) and A3 (N = 36).

use std::hint::black_box;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use criterion::{criterion_group, criterion_main, Criterion};
use dynsys::{eigenpairs, AeroelasticModel, SweepSettings};
use faer::Mat;

fn model(p: Preset) -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(p.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    for (p, v_max) in [(Preset::A1, 60.0), (Preset::A3, 40.0)] {
        let m = model(p);
        let n = m.n_states();
        let name = p.name();
        let mut a = Mat::<f64>::zeros(n, n);
        c.bench_function(&format!("{name}/assemble_A(V) N={n}"), |b| {
            b.iter(|| m.fill_dynamic_matrix(black_box(30.0), &mut a))
        });
        let a = m.dynamic_matrix(30.0).unwrap();
        c.bench_function(&format!("{name}/eigen N={n}"), |b| {
            b.iter(|| eigenpairs(black_box(&a), 30.0).unwrap())
        });
        let s = SweepSettings::new(0.5, v_max, 200);
        c.bench_function(&format!("{name}/vgf_sweep_200_with_crossings"), |b| {
            b.iter(|| m.flutter_analysis(black_box(&s), 1e-6).unwrap())
        });
        c.bench_function(&format!("{name}/build_model_with_rfa_fit"), |b| {
            b.iter(|| model(black_box(p)))
        });
    }
}

criterion_group! {
    name = linear;
    config = Criterion::default().sample_size(20);
    targets = benches
}
criterion_main!(linear);
