//! The exact (Theodorsen determinant) flutter points against the RFA state space.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{exact_flutter_points, AeroelasticModel, SweepSettings};

/// The RFA state-space flutter speed of A1 agrees with the exact determinant to the fit's
/// accuracy (both independent code paths: Roger + eigenvalues vs. exact C(k) + V-g).
#[test]
fn exact_and_rfa_flutter_speeds_agree_for_a1() {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    let exact = exact_flutter_points(&s, 1.225, &s.stiffness(), 0.01, 50.0, 400).unwrap();
    let m = AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap();
    let rfa = m
        .flutter_analysis(&SweepSettings::new(1.0, 60.0, 120), 1e-6)
        .unwrap();
    let vr = rfa.flutter().unwrap();
    assert_eq!(exact.len(), 1, "{exact:?}");
    let vf = &exact[0];
    assert!(
        (vf.speed - vr.speed).abs() / vf.speed < 2e-3,
        "exact {} vs RFA {}",
        vf.speed,
        vr.speed
    );
    assert!((vf.freq_hz - vr.freq_hz).abs() / vf.freq_hz < 2e-3);
    assert!(vf.k > 0.0 && vf.k < 2.0);
}
