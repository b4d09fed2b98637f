//! The describing function's mean term against a converged LCO with a preload, a band offset
//! and a steady angle of attack (issue 29 item 3; A1 at 30 m/s as in examples/a1-preload.json).
//!
//! Averaged over a period the linear terms vanish, so the orbit satisfies the mean balance
//! `U₀ = g − d ⟨f^δ⟩` exactly (freqdomain::bias); checked here by quadrature over one period.
//! The DF replaces `⟨f^δ⟩` by `N₀(U₀, U₁)`. With `φ(x) = x + d N₀(x, U₁)` (slope ≥ 1) the DF's
//! `U₀'` and the orbit's `U₀` satisfy `|U₀' − U₀| ≤ d |N₀(U₀, U₁) − ⟨f^δ⟩| ≤ d k ⟨|r|⟩`, `r` the
//! orbit's hinge motion minus its mean and first harmonic (`f^δ` is `k`-Lipschitz): the
//! accuracy the DF can claim, computed from the orbit itself.
//!
//! Below, the biased describing function `(N₀, N₁)` itself (src/bias.rs): against a midpoint
//! quadrature of Eq. 1 over the motion, and its reduction to Eq. 16 without a bias.

use std::f64::consts::PI;

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Nonlinearities, SteadyLoads};
use freqdomain::{biased_freeplay, mean_balance, mean_deflection, FreeplayDf};
use henon::{ExactAffine, Integrator, LcoSettings, Observer, Settings, StopReason};

#[test]
fn df_mean_term_matches_the_lco_mean_within_its_own_bound() {
    let base = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A1.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    let m = base
        .with_steady_loads(SteadyLoads {
            constant: vec![(2, 0.01)],
            aero_deflection: vec![(1, 0.5f64.to_radians())],
        })
        .unwrap();
    let fp = Freeplay::symmetric(2, 0.5f64.to_radians()).shifted(0.2f64.to_radians());
    let v = 30.0;
    let sys = AeroPiecewise::new(
        &m,
        v,
        &Nonlinearities {
            freeplays: vec![fp],
            ..Default::default()
        },
    )
    .unwrap();
    let k_idx = m.displacement_index(2).unwrap();
    let mut x0 = vec![0.0; m.n_states()];
    x0[k_idx] = 1.0f64.to_radians();
    let st = Settings::new(1e-3, 200.0)
        .unwrap()
        .with_lco(LcoSettings::new(0, k_idx))
        .with_event_recording(false);
    let obs = [Observer::extremes(k_idx, m.velocity_index(2).unwrap())];
    let out = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &x0, &st, &obs)
        .unwrap();
    let StopReason::Lco(lco) = out.stop else {
        panic!("no LCO: {:?}", out.stop)
    };
    // One period from the settled state, 8192 steps.
    let period = 1.0 / lco.frequency;
    let n = 8192;
    let one = Settings::new(period / n as f64, period)
        .unwrap()
        .with_sampling(1)
        .with_event_recording(false);
    let run = ExactAffine::new(&sys)
        .unwrap()
        .integrate(0.0, &out.x, &one, &[])
        .unwrap();
    let u: Vec<f64> = run.samples.iter().take(n).map(|s| s.x[k_idx]).collect();
    assert_eq!(u.len(), n);
    let mean = u.iter().sum::<f64>() / n as f64;
    let th = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / n as f64;
    let (a, b) = u.iter().enumerate().fold((0.0, 0.0), |(a, b), (i, x)| {
        (a + x * th(i).cos(), b + x * th(i).sin())
    });
    let (a, b) = (2.0 * a / n as f64, 2.0 * b / n as f64);
    let u1 = a.hypot(b);
    let k = m.hinge_stiffness()[2];
    let f_mean = u.iter().map(|&x| fp.force(x, k)).sum::<f64>() / n as f64;
    let resid = u
        .iter()
        .enumerate()
        .map(|(i, &x)| (x - mean - a * th(i).cos() - b * th(i).sin()).abs())
        .sum::<f64>()
        / n as f64;
    let mb = mean_balance(&m, &fp, v).unwrap();
    // The exact mean balance, to the quadrature's accuracy (8192 points on a kinked waveform).
    let balance = mean - (mb.g - mb.d * f_mean);
    assert!(
        balance.abs() < 1e-6 * mean.abs(),
        "mean balance off by {balance} (mean {mean})"
    );
    // The DF's mean at the orbit's U₁, within the bound d k ⟨|r|⟩.
    let u0_df = mean_deflection(&m, &fp, v, u1).unwrap();
    let bound = mb.d * k * resid;
    let (n0, _) = biased_freeplay(&fp, k, mean, u1).unwrap();
    eprintln!(
        "LCO mean {:.6} deg, U1 {:.6} deg, <|r|> {:.3e} deg; DF mean {:.6} deg (bound {:.3e} deg); <f> {:.4e}, N0 {:.4e}",
        mean.to_degrees(),
        u1.to_degrees(),
        resid.to_degrees(),
        u0_df.to_degrees(),
        bound.to_degrees(),
        f_mean,
        n0
    );
    assert!(
        (u0_df - mean).abs() <= bound,
        "DF mean {u0_df} vs LCO mean {mean}, bound {bound}"
    );
    // The load matters: the mean is far from zero on the scale of the gap.
    assert!(mean.abs() > 0.1 * fp.delta_right.abs());
}

/// `(N₀, N₁)` by a midpoint quadrature of Eq. 1 over the motion.
fn quadrature(fp: &Freeplay, k: f64, u0: f64, u1: f64) -> (f64, f64) {
    let n = 400_000;
    let (mut m, mut s) = (0.0, 0.0);
    for i in 0..n {
        let th = 2.0 * PI * (i as f64 + 0.5) / n as f64;
        let f = fp.force(u0 + u1 * th.sin(), k);
        m += f;
        s += f * th.sin();
    }
    (m / n as f64, 2.0 * s / n as f64 / u1)
}

#[test]
fn matches_quadrature_for_offset_bands_and_biased_motions() {
    let k = 2.5;
    let bands = [
        Freeplay::symmetric(2, 0.3),
        Freeplay::symmetric(2, 0.3).shifted(0.5),
        Freeplay {
            dof: 2,
            delta_left: 0.1,
            delta_right: 0.7,
        },
    ];
    for fp in &bands {
        for &(u0, u1) in &[(0.0, 1.0), (0.2, 0.6), (-0.4, 0.9), (0.5, 0.15), (3.0, 0.5)] {
            let (n0, n1) = biased_freeplay(fp, k, u0, u1).unwrap();
            let (q0, q1) = quadrature(fp, k, u0, u1);
            assert!(
                (n0 - q0).abs() < 1e-8 && (n1 - q1).abs() < 1e-8,
                "{fp:?} {u0} {u1}: ({n0}, {n1}) vs ({q0}, {q1})"
            );
        }
    }
}

/// `U₀ = 0` in a symmetric gap: no mean, and Eq. 16's `k̂`.
#[test]
fn reduces_to_eq16_without_bias() {
    let df = FreeplayDf::new(0.3, 2.5).unwrap();
    for &u1 in &[0.3, 0.31, 0.5, 1.0, 10.0] {
        let (n0, n1) = biased_freeplay(&Freeplay::symmetric(2, 0.3), 2.5, 0.0, u1).unwrap();
        assert!(n0.abs() < 1e-15 * u1);
        assert!((n1 - df.equivalent_stiffness(u1).unwrap()).abs() < 1e-14);
    }
}
