//! The harmonics of sampled periodic signals (src/fourier.rs).

use freqdomain::fourier::{harmonic, harmonic_amplitude};

#[test]
fn recovers_a_trigonometric_polynomial_exactly() {
    let n = 300;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let th = 2.0 * std::f64::consts::PI * 3.0 * i as f64 / n as f64;
            0.2 + 1.5 * (th + 0.3).sin() + 0.25 * (3.0 * th).sin() - 0.1 * (5.0 * th).cos()
        })
        .collect();
    assert!((harmonic_amplitude(&x, 3, 1).unwrap() - 1.5).abs() < 1e-13);
    assert!((harmonic_amplitude(&x, 3, 3).unwrap() - 0.25).abs() < 1e-13);
    assert!((harmonic_amplitude(&x, 3, 5).unwrap() - 0.1).abs() < 1e-13);
    assert!(harmonic_amplitude(&x, 3, 2).unwrap() < 1e-13);
    assert!(harmonic(&x, 0, 1).is_err());
}
