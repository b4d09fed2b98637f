//! Benchmarks of the frequency-domain methods on airfoil A1 (thesis §4.1.2 Fig. 20, §4.2.1
//! Fig. 29, §4.2.2 Fig. 33): the full classic ELT (100 p values, crossings refined to 1e-6 m/s;
//! issue 4 target < 1 s), the HB3 continuation, and one iterative-ELT run.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use criterion::{criterion_group, criterion_main, Criterion};
use dynsys::{AeroelasticModel, SweepSettings};
use freqdomain::elt::uniform_p;
use freqdomain::{
    classic_elt, iterative_elt, universal_curves, EltSettings, IterativeSettings, NewtonSettings,
};

fn a1() -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let m = a1();
    let mut g = c.benchmark_group("freqdomain");
    g.sample_size(10);
    // 0.5–55 m/s in 1.5 m/s steps (MAC tracking subdivides where needed), 100 p values.
    let s = EltSettings::new(2, SweepSettings::new(0.5, 55.0, 37));
    g.bench_function("a1_classic_elt_100p", |b| {
        b.iter(|| classic_elt(&m, &s).unwrap())
    });
    let serial = EltSettings {
        parallel: false,
        ..s.clone()
    };
    g.bench_function("a1_classic_elt_100p_serial", |b| {
        b.iter(|| classic_elt(&m, &serial).unwrap())
    });
    let ps = uniform_p(100);
    g.bench_function("hb3_continuation_100p", |b| {
        b.iter(|| universal_curves(&ps, &NewtonSettings::default()).unwrap())
    });
    let it = IterativeSettings::new(2, 0.5f64.to_radians(), 1.25e-3, 0.5, 55.0, 1.5);
    g.bench_function("a1_iterative_elt_100p_C1.25e-3", |b| {
        b.iter(|| iterative_elt(&m, &it).unwrap())
    });
    g.finish();
}

criterion_group!(freqdomain_benches, benches);
criterion_main!(freqdomain_benches);
