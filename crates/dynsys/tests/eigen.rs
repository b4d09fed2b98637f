//! Eigenpairs of the dynamic matrix at machine precision, and the MAC.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{eigenpairs, mac, AeroelasticModel};
use num_complex::Complex64;

/// ‖A v − λ v‖ ≤ c·ε·‖A‖ for every eigenpair of A3's dynamic matrix.
#[test]
fn eigenpair_residuals_are_at_machine_precision() {
    for p in [Preset::A1, Preset::A3] {
        let s = TypicalSection::new(p.params()).unwrap();
        let m = AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap();
        let a = m.dynamic_matrix(20.0).unwrap();
        let n = a.nrows();
        let norm_a = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        for mode in eigenpairs(&a, 20.0).unwrap() {
            let mut r = 0.0f64;
            for i in 0..n {
                let av: Complex64 = (0..n).map(|j| a[(i, j)] * mode.vector[j]).sum();
                r = r.max((av - mode.lambda * mode.vector[i]).norm());
            }
            assert!(
                r < 1e3 * f64::EPSILON * norm_a,
                "residual {r}, |A| {norm_a}"
            );
        }
    }
}

#[test]
fn mac_is_one_for_scaled_vectors_and_zero_for_orthogonal() {
    let a = vec![Complex64::new(1.0, 2.0), Complex64::new(0.5, -1.0)];
    let b: Vec<_> = a.iter().map(|z| z * Complex64::new(0.0, 3.0)).collect();
    assert!((mac(&a, &b) - 1.0).abs() < 1e-15);
    let c = vec![Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)];
    let d = vec![Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0)];
    assert_eq!(mac(&c, &d), 0.0);
}
