//! The exact propagator of piecewise-affine systems (thesis §3.1): the dyadic propagation
//! against fresh exponentials at any offset, balancing of badly scaled systems, landings on
//! the exact solution, and the SIMD kernels for every vector width.

use faer::traits::pulp::{Arch, Simd, WithSimd};
use faer::Mat;
use henon::{
    expm, intervals, norm1, AffineSystem, ExactAffine, Integrator, LandingProblem, PiecewiseAffine,
    Surface, Switching, AUTO_BALANCE_MIN_SAVING,
};

/// The exact propagator's SIMD kernels: the library's own source compiled into this binary.
/// They are private to the library, and their instantiations for the vector widths that the
/// runtime dispatch does not pick on this machine (no SIMD; 8 lanes, the AVX-512 layout) are
/// reachable through no public entry point, so they are checked on the source itself.
#[allow(dead_code)]
#[path = "../src/exact/simd.rs"]
mod simd;

use simd::{plain_weights, Dense, MatVec, TaylorOp, ROW_PAD};

/// SplitMix64 in `[-1, 1)`.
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

/// A random system whose norm (`~scale`) far exceeds its slowest rates, like the
/// aeroelastic models: several dyadic levels and Taylor terms are exercised.
fn random_system(n: usize, scale: f64, seed: u64) -> AffineSystem {
    let mut rng = Rng(seed);
    let a = Mat::from_fn(n, n, |i, j| {
        scale * rng.unit() / n as f64 - if i == j { 0.6 * scale } else { 0.0 }
    });
    let b = (0..n).map(|_| rng.unit()).collect();
    AffineSystem::new(vec![(a, b)], vec![], intervals()).unwrap()
}

/// `e^{M τ} [x; 1]` from a fresh `expm` (no cache, no Taylor series).
fn reference(ex: &ExactAffine<'_, AffineSystem>, x: &[f64], tau: f64) -> Vec<f64> {
    let m = ex.augmented(0);
    let e = expm(Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * tau).as_ref()).unwrap();
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| e[(i, j)] * x[j]).sum::<f64>() + e[(i, n)])
        .collect()
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    got.iter()
        .zip(want)
        .fold(0.0f64, |m, (g, w)| m.max((g - w).abs()))
        / scale
}

/// Undamped oscillators `ẍ = −ω² x` in `[x, v]` coordinates: `A = diag([[0, 1], [−ω², 0]])`.
fn oscillators(omegas: &[f64]) -> Mat<f64> {
    let n = 2 * omegas.len();
    let mut a = Mat::<f64>::zeros(n, n);
    for (k, w) in omegas.iter().enumerate() {
        a[(2 * k, 2 * k + 1)] = 1.0;
        a[(2 * k + 1, 2 * k)] = -w * w;
    }
    a
}

/// Balancing (`with_balancing`) on undamped oscillators `ẍ = −ω² x` with ω from 10 to
/// 10⁴ rad/s in `[x, v]` coordinates: `‖M‖₁ = ω_max²` while the spectral radius is
/// `ω_max`, so the balanced depth is at least 8 levels shallower, and the balanced flow
/// matches the closed form `x = x₀ cos ωτ + (v₀/ω) sin ωτ`, `v = −x₀ ω sin ωτ + v₀ cos ωτ`
/// to 1e-11 of each oscillator's amplitude `√(x₀²ω² + v₀²)`, on and between the dyadic
/// grid — more accurately than without balancing (whose error on the fastest oscillator
/// is ~1e-8 here: the Padé and squaring errors scale with the inflated norm).
#[test]
fn balancing_cuts_the_depth_of_badly_scaled_systems_and_keeps_the_flow() {
    let omegas = [10.0, 100.0, 1000.0, 1e4];
    let (a, n) = (oscillators(&omegas), 2 * omegas.len());
    let sys = AffineSystem::new(vec![(a, vec![0.0; n])], vec![], intervals()).unwrap();
    let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7 + 0.3).sin()).collect();
    let dt = 2e-3;
    let mut plain = ExactAffine::new(&sys).unwrap();
    plain.prepare(dt).unwrap();
    let mut bal = ExactAffine::new(&sys).unwrap().with_balancing();
    bal.prepare(dt).unwrap();
    assert!(
        bal.levels() + 8 <= plain.levels(),
        "levels {} (balanced) vs {}",
        bal.levels(),
        plain.levels()
    );
    let mut worst = [0.0f64; 2];
    // A state of order 1 and one far below the affine component's 1 (a decayed motion:
    // the balanced Taylor series once stopped after one term there, 3 % off).
    let mut tiny = [0.0f64; 2];
    let mut z = vec![0.0; n];
    for size in [1.0, 1e-40] {
        let x0: Vec<f64> = x0.iter().map(|v| v * size).collect();
        for tau in [dt / 1024.0, dt / 3.0, 0.5 * dt, 0.7 * dt, dt] {
            for (e, ex) in [&mut plain, &mut bal].into_iter().enumerate() {
                ex.flow(0, &x0, tau, &mut z);
                for (k, w) in omegas.iter().enumerate() {
                    let (x, v) = (x0[2 * k], x0[2 * k + 1]);
                    let (c, s) = ((w * tau).cos(), (w * tau).sin());
                    let amp = (x * x * w * w + v * v).sqrt();
                    let ex_ = (z[2 * k] - (x * c + v / w * s)).abs() * w / amp;
                    let ev = (z[2 * k + 1] - (-x * w * s + v * c)).abs() / amp;
                    let slot = if size == 1.0 { &mut worst } else { &mut tiny };
                    slot[e] = slot[e].max(ex_).max(ev);
                }
            }
        }
    }
    assert!(tiny[1] < 1e-11, "balanced, tiny state {:e}", tiny[1]);
    assert!(
        worst[1] < 1e-11,
        "balanced {:e}, plain {:e}",
        worst[1],
        worst[0]
    );
    assert!(
        worst[1] <= worst[0],
        "balanced {:e}, plain {:e}",
        worst[1],
        worst[0]
    );
}

/// `with_auto_balancing` chooses the balanced halvings where they save at least
/// [`AUTO_BALANCE_MIN_SAVING`] levels (the badly scaled oscillators above: its flow is then
/// bit for bit `with_balancing`'s) and the plain ones otherwise (a random, well-scaled
/// system: bit for bit `new`'s), on and between the dyadic grid.
#[test]
fn auto_balancing_balances_only_where_it_saves_levels() {
    let omegas = [10.0, 100.0, 1000.0, 1e4];
    let (a, n) = (oscillators(&omegas), 2 * omegas.len());
    let stiff = AffineSystem::new(vec![(a, vec![0.0; n])], vec![], intervals()).unwrap();
    let tame = random_system(6, 50.0, 3);
    let dt = 2e-3;
    for (label, sys, want_balanced) in [("stiff", &stiff, true), ("tame", &tame, false)] {
        let n = Switching::n_states(sys);
        let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7 + 0.3).sin()).collect();
        let mut auto = ExactAffine::new(sys).unwrap().with_auto_balancing();
        auto.prepare(dt).unwrap();
        let mut twin = if want_balanced {
            ExactAffine::new(sys).unwrap().with_balancing()
        } else {
            ExactAffine::new(sys).unwrap()
        };
        twin.prepare(dt).unwrap();
        let mut plain = ExactAffine::new(sys).unwrap();
        plain.prepare(dt).unwrap();
        let mut bal = ExactAffine::new(sys).unwrap().with_balancing();
        bal.prepare(dt).unwrap();
        assert_eq!(auto.balanced(), want_balanced, "{label}");
        assert_eq!(
            plain.levels() >= bal.levels() + AUTO_BALANCE_MIN_SAVING,
            want_balanced,
            "{label}: levels {} plain, {} balanced",
            plain.levels(),
            bal.levels()
        );
        assert_eq!(auto.levels(), twin.levels(), "{label}");
        for tau in [dt / 1024.0, dt / 3.0, 0.7 * dt, dt] {
            let bits = |ex: &mut ExactAffine<'_, AffineSystem>| -> Vec<u64> {
                let mut z = vec![0.0; n];
                ex.flow(0, &x0, tau, &mut z);
                z.iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(&mut auto), bits(&mut twin), "{label} at {tau}");
        }
    }
}

#[test]
fn propagation_matches_a_fresh_exponential_at_any_offset() {
    // ‖M‖₁ Δt ≈ 30: eight dyadic levels; offsets on and between the dyadic grid, and full
    // steps off by round-off (the first-order correction, with and without the start rate).
    let n = 9;
    let sys = random_system(n, 1000.0, 3);
    let mut ex = ExactAffine::new(&sys).unwrap();
    let dt = 0.03;
    ex.prepare(dt).unwrap();
    assert!(ex.levels() >= 6, "levels {}", ex.levels());
    let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
    let mut fx = vec![0.0; n];
    ex.rate(0, 0.0, &x, &mut fx);
    let mut out = vec![0.0; n];
    for tau in [
        0.0,
        1e-9,
        dt / 1024.0,
        dt / 3.0,
        0.5 * dt,
        0.7 * dt,
        dt * (1.0 - 1e-7),
        dt * (1.0 - 1e-12),
        dt,
        dt * (1.0 + 1e-12),
    ] {
        let want = reference(&ex, &x, tau);
        ex.advance(0, 0.0, &x, &fx, tau, &mut out);
        let e1 = max_rel(&out, &want);
        ex.flow(0, &x, tau, &mut out);
        let e2 = max_rel(&out, &want);
        assert!(e1 < 1e-13 && e2 < 1e-13, "τ = {tau:e}: {e1:e}, {e2:e}");
    }
    // The rate is A x + b.
    let a = sys.matrix(0);
    for i in 0..n {
        let want: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() + sys.offset(0)[i];
        assert!((fx[i] - want).abs() < 1e-12 * want.abs().max(1.0));
    }
}

#[test]
fn landing_on_an_oblique_surface_finds_the_root_of_the_exact_solution() {
    // ṡ from the precomputed Mᵀw: the landed τ must be the root of w·x(τ) − c for the
    // exact solution, found here independently by bisection on fresh exponentials.
    let n = 5;
    let sys = random_system(n, 200.0, 11);
    let mut ex = ExactAffine::new(&sys).unwrap();
    let dt = 0.02;
    ex.prepare(dt).unwrap();
    let x0: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * i as f64).collect();
    let w: Vec<f64> = (0..n).map(|i| 1.0 - 0.4 * i as f64).collect();
    let s_of = |x: &[f64], c: f64| w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() - c;
    // Put the surface at the value s takes at 0.37 Δt, so the bracket is [0, Δt].
    let c = s_of(&reference(&ex, &x0, 0.37 * dt), 0.0);
    let surf = Surface::linear(w.clone(), c).unwrap();
    let mut f0 = vec![0.0; n];
    ex.rate(0, 0.0, &x0, &mut f0);
    let x_end = reference(&ex, &x0, dt);
    let mut f_end = vec![0.0; n];
    ex.rate(0, dt, &x_end, &mut f_end);
    let (s_lo, s_hi) = (surf.value(&x0), surf.value(&x_end));
    assert!(s_lo * s_hi < 0.0, "no sign change: {s_lo} {s_hi}");
    let p = LandingProblem {
        region: 0,
        t0: 0.0,
        x0: &x0,
        f0: &f0,
        surface: &surf,
        lo: 0.0,
        hi: dt,
        x_lo: &x0,
        f_lo: &f0,
        s_hi,
        d_hi: surf.rate(&f_end),
    };
    let mut out = vec![0.0; n];
    let landed = ex.land(&p, &mut out);
    let (mut a, mut b) = (0.0, dt);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if (s_of(&reference(&ex, &x0, m), c) < 0.0) == (s_lo < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    assert!((landed.tau - a).abs() < 1e-14, "τ {} vs {a}", landed.tau);
    assert!(max_rel(&out, &reference(&ex, &x0, landed.tau)) < 1e-13);
    assert!(surf.value(&out).abs() < 1e-14 * c.abs().max(1.0));
}

/// `A x` by [`MatVec`] under `simd`, checked against the plain sum for many sizes.
fn check_mat_vec<S: Simd>(simd: S, label: &str) {
    // Sizes cover one to nine vectors per column (every row-block split) and sizes that
    // are not a multiple of the padding.
    let mut rng = Rng(7);
    for size in [1, 2, 3, 4, 5, 7, 8, 9, 16, 28, 31, 33, 37, 41, 64, 70] {
        let m = Mat::from_fn(size, size, |_, _| rng.unit());
        let d = Dense::new(m.as_ref());
        assert_eq!(d.ld % ROW_PAD, 0);
        // Entries past the column count must not be read.
        let mut x = vec![f64::NAN; d.ld];
        for v in x.iter_mut().take(size) {
            *v = rng.unit();
        }
        let mut y = vec![f64::NAN; d.ld];
        MatVec {
            a: &d,
            x: &x,
            y: &mut y,
        }
        .with_simd(simd);
        for i in 0..size {
            let want: f64 = (0..size).map(|j| m[(i, j)] * x[j]).sum();
            let tol = 4.0 * f64::EPSILON * (0..size).map(|j| (m[(i, j)] * x[j]).abs()).sum::<f64>();
            assert!(
                (y[i] - want).abs() <= tol,
                "{label}, size {size}, row {i}: {} vs {want}",
                y[i]
            );
        }
        assert!(
            y[size..].iter().all(|v| *v == 0.0),
            "{label} {size}: padding"
        );
    }
}

#[test]
fn simd_mat_vec_matches_the_plain_product_for_all_block_shapes() {
    use faer::traits::pulp::{Scalar, Scalar512b};
    struct Dispatched;
    impl WithSimd for Dispatched {
        type Output = ();
        fn with_simd<S: Simd>(self, simd: S) {
            check_mat_vec(simd, "dispatched");
        }
    }
    Arch::new().dispatch(Dispatched);
    // The fallback without SIMD, and 8-lane vectors wider than the padding (the AVX-512
    // layout: the rows past the last whole vector take the scalar tail).
    check_mat_vec(Scalar, "scalar");
    check_mat_vec(Scalar512b, "8 lanes");
}

#[test]
fn taylor_series_is_the_same_for_every_simd_width() {
    use faer::traits::pulp::{Scalar, Scalar512b};
    let n = 6;
    let sys = random_system(n, 1000.0, 5);
    let ex = ExactAffine::new(&sys).unwrap();
    // The propagator's data of its one region without balancing: the augmented matrix in
    // the padded layout, `‖M‖₁` as the norm and the plain Taylor weights.
    let aug = Dense::new(ex.augmented(0).as_ref());
    let weights = plain_weights(n, aug.ld);
    let x: Vec<f64> = (0..n).map(|i| 0.3 + (i as f64).cos()).collect();
    let delta = 0.2 / norm1(ex.augmented(0).as_ref());
    let want = reference(&ex, &x, delta);
    let ld = aug.ld;
    let run = |f: &dyn Fn(TaylorOp<'_>)| {
        let mut z = vec![0.0; ld];
        z[..n].copy_from_slice(&x);
        z[n] = 1.0;
        let (mut term, mut next) = (vec![0.0; ld], vec![0.0; ld]);
        f(TaylorOp {
            aug: &aug,
            delta,
            weights: &weights,
            z: &mut z,
            term: &mut term,
            next: &mut next,
        });
        z
    };
    let arch = Arch::new();
    for (label, z) in [
        ("dispatched", run(&|op| arch.dispatch(op))),
        ("scalar", run(&|op| op.with_simd(Scalar))),
        ("8 lanes", run(&|op| op.with_simd(Scalar512b))),
    ] {
        let err = max_rel(&z[..n], &want);
        assert!(err < 1e-14, "{label}: {err:e}");
        assert_eq!(z[n], 1.0, "{label}");
    }
}
