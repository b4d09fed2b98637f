//! Theodorsen's function C(k) (src/theodorsen_fn.rs, Eq. 6).

use aeromodel::theodorsen;
use num_complex::Complex64;

/// Independent reference: Bessel functions from their power series (Abramowitz & Stegun
/// 9.1.10, 9.1.11), accurate for small arguments, written here without libm.
fn bessel_series(x: f64) -> (f64, f64, f64, f64) {
    let euler = 0.577_215_664_901_532_9_f64;
    let q = -x * x / 4.0;
    // J0, J1
    let (mut j0, mut j1) = (0.0, 0.0);
    let mut term0 = 1.0; // (−x²/4)^m / (m!)²
    let mut term1 = x / 2.0; // (x/2)(−x²/4)^m / (m!(m+1)!)
                             // Y0 = (2/π)[(ln(x/2)+γ)J0 − Σ_{m≥1} (−x²/4)^m/(m!)² H_m]
    let mut hsum = 0.0;
    let mut harm = 0.0;
    // Y1 = −2/(πx) + (2/π) ln(x/2) J1 − (1/π)(x/2) Σ (ψ(m+1)+ψ(m+2)) (−x²/4)^m/(m!(m+1)!)
    let mut psi_sum = 0.0;
    for m in 0..60 {
        let mf = m as f64;
        if m > 0 {
            term0 *= q / (mf * mf);
            term1 *= q / (mf * (mf + 1.0));
            harm += 1.0 / mf;
        }
        j0 += term0;
        j1 += term1;
        if m > 0 {
            hsum += term0 * harm;
        }
        // ψ(m+1) = −γ + H_m, ψ(m+2) = −γ + H_{m+1}
        let psi1 = -euler + harm;
        let psi2 = -euler + harm + 1.0 / (mf + 1.0);
        psi_sum += (psi1 + psi2) * term1 / (x / 2.0);
    }
    let pi = std::f64::consts::PI;
    let lx = (x / 2.0).ln();
    let y0 = 2.0 / pi * ((lx + euler) * j0 - hsum);
    let y1 = -2.0 / (pi * x) + 2.0 / pi * lx * j1 - (x / 2.0) / pi * psi_sum;
    (j0, j1, y0, y1)
}

fn c_from_series(k: f64) -> Complex64 {
    let (j0, j1, y0, y1) = bessel_series(k);
    let h1 = Complex64::new(j1, -y1);
    let h0 = Complex64::new(j0, -y0);
    h1 / (h1 + Complex64::i() * h0)
}

#[test]
fn steady_limit_is_one() {
    assert_eq!(theodorsen(0.0), Complex64::new(1.0, 0.0));
    let c = theodorsen(1e-9);
    assert!((c - Complex64::new(1.0, 0.0)).norm() < 1e-7, "{c}");
}

#[test]
fn high_frequency_limit_is_one_half() {
    let c = theodorsen(1e4);
    assert!((c - Complex64::new(0.5, 0.0)).norm() < 1e-4, "{c}");
    // C(k) − 1/2 ~ −i/(8k) asymptotically: check the rate too.
    let c = theodorsen(1e3);
    assert!((c.im + 1.0 / 8e3).abs() < 1e-6, "{c}");
}

/// Two interior points to 1e-6 against the independent power-series Bessel evaluation,
/// and four digits against the classical table (Bisplinghoff, Ashley & Halfman 1955,
/// Table 5-1: F(0.1) = 0.8319, G(0.1) = −0.1723; F(0.5) = 0.5979, G(0.5) = −0.1507).
#[test]
fn interior_values_match_independent_series_and_tables() {
    for (k, f_tab, g_tab) in [(0.1, 0.8319, -0.1723), (0.5, 0.5979, -0.1507)] {
        let c = theodorsen(k);
        let r = c_from_series(k);
        assert!((c - r).norm() < 1e-6, "k={k}: {c} vs series {r}");
        assert!((c.re - f_tab).abs() < 1e-4, "k={k}: F={}", c.re);
        assert!((c.im - g_tab).abs() < 1e-4, "k={k}: G={}", c.im);
    }
}

#[test]
fn negative_frequency_is_conjugate_and_nan_propagates() {
    assert_eq!(theodorsen(-0.3), theodorsen(0.3).conj());
    assert!(theodorsen(f64::NAN).re.is_nan());
}
