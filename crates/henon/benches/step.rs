//! Cost of one step (thesis App. B, Fig. 50b: running time per time step) for random stable
//! affine systems of the sizes of the thesis models (N = 27: 3-DOF airfoil with lag states;
//! N = 36): one RK4 step (Eq. 38), one exact step `E(Δt)·[x; 1]`, and the matrix exponential.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::Mat;
use henon::{expm, intervals, AffineSystem, ButcherTableau, ExactAffine, Integrator, RkHenon};
use std::hint::black_box;

/// SplitMix64, so the bench needs no extra crate.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// `A = R − (‖R‖₁ + 0.1) I`: every Gershgorin disc lies in the left half plane.
fn stable_system(n: usize) -> AffineSystem {
    let mut rng = Rng(n as u64);
    let r = Mat::from_fn(n, n, |_, _| rng.unit());
    let shift = henon::norm1(r.as_ref()) + 0.1;
    let a = Mat::from_fn(n, n, |i, j| r[(i, j)] - if i == j { shift } else { 0.0 });
    let b: Vec<f64> = (0..n).map(|_| rng.unit()).collect();
    AffineSystem::new(vec![(a, b)], vec![], intervals()).unwrap()
}

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let dt = 1e-3;
    let mut group = c.benchmark_group("step");
    for n in [27, 36] {
        let sys = stable_system(n);
        let x: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut f = vec![0.0; n];
        let mut out = vec![0.0; n];

        let mut rk = RkHenon::new(&sys, ButcherTableau::rk4());
        rk.rate(0, 0.0, &x, &mut f);
        group.bench_function(BenchmarkId::new("rk4", n), |bch| {
            bch.iter(|| {
                // The driver reuses f(x) at the step end as k1, so a step costs s − 1 new
                // evaluations plus the end-rate: measure that pair.
                rk.advance(0, 0.0, black_box(&x), &f, dt, &mut out);
                rk.rate(0, dt, &out, &mut f);
                black_box(&out);
            })
        });

        let mut ex = ExactAffine::new(&sys).unwrap();
        ex.prepare(dt).unwrap();
        group.bench_function(BenchmarkId::new("exact", n), |bch| {
            bch.iter(|| {
                ex.advance(0, 0.0, black_box(&x), &f, dt, &mut out);
                ex.rate(0, dt, &out, &mut f);
                black_box(&out);
            })
        });
        group.bench_function(BenchmarkId::new("exact_inside_step", n), |bch| {
            // Dense evaluation at an arbitrary τ (used only when locating an event).
            bch.iter(|| {
                ex.advance(0, 0.0, black_box(&x), &f, 0.3711 * dt, &mut out);
                black_box(&out);
            })
        });

        let aug = ex.augmented(0);
        group.bench_function(BenchmarkId::new("expm", n + 1), |bch| {
            bch.iter(|| black_box(expm(black_box(aug.as_ref())).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
