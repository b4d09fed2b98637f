//! The assumed modes' closed forms (src/wing/modes.rs): the Gauss–Legendre rule of the
//! span-wise integrals and the roots of the clamped–free beam.

use std::f64::consts::PI;

use aeromodel::wing::{cantilever_root, gauss_legendre, GAUSS_POINTS};

/// Gauss–Legendre with n points integrates x^(2n−1) and x^(2n−2) exactly.
#[test]
fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
    let (x, w) = gauss_legendre(GAUSS_POINTS);
    for deg in 0..2 * GAUSS_POINTS {
        let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
        let exact = if deg % 2 == 0 {
            2.0 / (deg as f64 + 1.0)
        } else {
            0.0
        };
        assert!((q - exact).abs() < 1e-14, "degree {deg}: {q} vs {exact}");
    }
}

/// βL of the clamped–free beam (Blevins, Formulas for Natural Frequency, Table 8-1:
/// 1.87510407, 4.69409113, 7.85475744, 10.99554073) and the asymptote (i − ½)π.
#[test]
fn cantilever_roots_match_tables() {
    for (i, r) in [1.87510407, 4.69409113, 7.85475744, 10.99554073]
        .iter()
        .enumerate()
    {
        assert!((cantilever_root(i + 1) - r).abs() < 1e-8);
    }
    assert!((cantilever_root(30) - 29.5 * PI).abs() < 1e-12);
}
