//! Karpel's minimum-state approximation (src/minstate.rs).

use aeromodel::{
    AeroMatrices, FitReport, HingeGeometry, MinStateOptions, MinStateRfa, MinStateStart,
    RfaSettings,
};
use faer::Mat;

/// A target that is exactly of minimum-state form: known `A`, `D`, `E`, lags.
fn exact(n: usize, lags: &[f64]) -> MinStateRfa {
    let nms = lags.len();
    let f = |s: usize, i: usize, j: usize| ((s * 13 + i * 5 + j * 3 + 1) as f64).sin();
    MinStateRfa {
        A: (0..3)
            .map(|s| Mat::from_fn(n, n, |i, j| f(s, i, j)))
            .collect(),
        D: Mat::from_fn(n, nms, |i, m| {
            f(7, i, m) + if i == m % n { 1.0 } else { 0.0 }
        }),
        E: Mat::from_fn(nms, n, |m, j| f(11, m, j)),
        lags: lags.to_vec(),
        report: FitReport {
            k: vec![],
            rel_max_error: Mat::zeros(0, 0),
            rel_rms_error: Mat::zeros(0, 0),
        },
        iterations: 0,
        weighted_error: 0.0,
        converged: true,
    }
}

/// An exactly representable Q is recovered (as a function: `D`, `E` are unique only up to
/// `D diag(s)`, `diag(s)⁻¹ E`) from either start, with and without the `k = 0` constraint.
#[test]
fn recovers_an_exactly_representable_target() {
    let lags = [0.1, 0.4, 0.9, 1.6];
    for n in [2, 3, 5] {
        let truth = exact(n, &lags);
        for with_zero in [true, false] {
            let ks: Vec<f64> = (0..50)
                .map(|u| 2.0 * (u as f64 + if with_zero { 0.0 } else { 0.5 }) / 49.0)
                .collect();
            let targets: Vec<_> = ks.iter().map(|&k| truth.eval(k)).collect();
            for start in [MinStateStart::Roger, MinStateStart::UnitBlocks] {
                let fit = MinStateRfa::fit_samples(
                    &ks,
                    &targets,
                    &lags,
                    &MinStateOptions {
                        start,
                        max_iterations: 5000,
                        ..Default::default()
                    },
                );
                assert!(
                    fit.report.worst() < 1e-10,
                    "n {n}, zero {with_zero}, {start:?}: worst {:.2e} after {} sweeps",
                    fit.report.worst(),
                    fit.iterations
                );
                // Off the grid too (the function, not just the samples).
                for k in [0.05, 0.77, 3.0] {
                    let (a, b) = (fit.eval(k), truth.eval(k));
                    for i in 0..n {
                        for j in 0..n {
                            assert!((a[(i, j)] - b[(i, j)]).norm() < 1e-8);
                        }
                    }
                }
            }
        }
    }
}

/// With `k = 0` on the grid, `A₀ = Q(0)` exactly.
#[test]
fn static_aerodynamics_are_matched_exactly() {
    let g = HingeGeometry {
        b: 0.15,
        a: -0.4,
        c: Some(0.6),
        d: None,
    };
    let aero = AeroMatrices::new(&g);
    let s = RfaSettings {
        lags: vec![0.1, 0.3, 0.6, 1.0],
        ..Default::default()
    };
    let fit = MinStateRfa::fit(&aero, &s, &MinStateOptions::default()).unwrap();
    let q0 = aero.qa(0.0);
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(fit.A[0][(i, j)], q0[(i, j)].re);
        }
    }
    assert!(fit.converged);
    assert!(fit.report.worst() < 0.05, "worst {}", fit.report.worst());
}
