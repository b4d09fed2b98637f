//! Stability polynomials of explicit RK methods and their step limits on a mode.

use faer::c64;
use henon::stability::GROWTH_TOL;
use henon::{mode_step_limit, stability_polynomial, ButcherTableau};

/// `R(z)` of the coefficients `[1, c_1, …]` by Horner's rule.
fn eval(coef: &[f64], z: c64) -> c64 {
    coef.iter()
        .rev()
        .fold(c64::new(0.0, 0.0), |acc, &c| acc * z + c)
}

/// Known answers: RK4's polynomial is the Taylor series of `e^z` to degree 4; its real-axis
/// limit is `|hλ| = 2.785293563…` and its imaginary-axis limit `2√2`.
#[test]
fn rk4_limits_are_the_classical_ones() {
    let c = stability_polynomial(&ButcherTableau::rk4());
    let taylor = [1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0];
    for (a, b) in c.iter().zip(taylor) {
        assert!((a - b).abs() < 1e-15, "{c:?}");
    }
    // Real axis: |R(-x)| = 1 at x = 2.785293563405282 (root of 1 - x + x²/2 - x³/6 + x⁴/24 = 1).
    let h = mode_step_limit(&c, c64::new(-1.0, 0.0));
    assert!((h - 2.785293563405282).abs() < 1e-6, "{h}");
    // Imaginary axis: |R(iy)|² = 1 − y⁶/72 + y⁸/576 = 1 at y = 2√2; a neutral mode is
    // allowed the growth rate GROWTH_TOL·|λ| beyond it, where ln|R(iy)| = 1e-3·y, i.e. at
    // y = 2.8296 (|R|² − 1 ≈ 0.43·(y − 2√2) there, 2·1e-3·2.83 = 5.7e-3).
    let h = mode_step_limit(&c, c64::new(0.0, 1.0));
    let y = h;
    let r = eval(&c, c64::new(0.0, y)).norm();
    assert!(h > 8f64.sqrt() && h < 8f64.sqrt() + 2e-3, "{h}");
    assert!((r.ln() - GROWTH_TOL * y).abs() < 1e-9, "{h}: {r}");
    assert_eq!(mode_step_limit(&c, c64::new(0.5, 3.0)), f64::INFINITY);
}

/// RK5's polynomial has degree 6 with the Taylor coefficients up to 1/120 (order 5).
#[test]
fn rk5_polynomial_matches_its_order() {
    let c = stability_polynomial(&ButcherTableau::rk5());
    let mut f = 1.0;
    for (k, ck) in c.iter().enumerate().take(6) {
        if k > 0 {
            f *= k as f64;
        }
        assert!((ck - 1.0 / f).abs() < 1e-12, "{k}: {ck}");
    }
    let h = mode_step_limit(&c, c64::new(-1.0, 0.0));
    assert!(h > 2.5 && h < 6.0, "{h}");
}
