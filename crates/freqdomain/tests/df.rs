//! The freeplay and friction describing functions (src/df.rs, Eq. 16, 20, 43–44).

use std::f64::consts::PI;

use freqdomain::{amplitude_ratio, friction_damping, stiffness_ratio, FreeplayDf, FreqError};

/// Eq. 16 evaluated literally, for comparison.
fn literal(u: f64) -> f64 {
    let t = (1.0 / u).asin();
    (PI - 2.0 * t - (2.0 * t).sin()) / PI
}

#[test]
fn matches_the_literal_formula() {
    for &u in &[1.0, 1.001, 1.1, 1.5, 2.0, 5.0, 30.0, 1e4] {
        let p = stiffness_ratio(u).unwrap();
        assert!(
            (p - literal(u)).abs() < 1e-13,
            "U={u}: {p} vs {}",
            literal(u)
        );
    }
}

/// Issue 4 acceptance: forward and inverse round-trip to 1e-12.
#[test]
fn round_trips_to_1e_12() {
    for i in 0..=1000 {
        let p = i as f64 / 1000.0 * 0.999_999;
        let u = amplitude_ratio(p).unwrap();
        let back = stiffness_ratio(u).unwrap();
        assert!((back - p).abs() < 1e-12, "p={p}: back {back}");
    }
    for i in 0..=1000 {
        let u = 1.0 + 10f64.powf(-6.0 + 12.0 * i as f64 / 1000.0);
        let back = amplitude_ratio(stiffness_ratio(u).unwrap()).unwrap();
        // Near Ū₁ = 1 the inverse is ill-conditioned (p ∝ (Ū₁ − 1)^{3/2}, so
        // dŪ₁/dp ∝ (Ū₁ − 1)^{-1/2}); the bound scales with the condition number.
        // Near p = 1, Ū₁ ≈ 4/(π(1 − p)): a rounding of p costs a relative Ū₁·ε.
        let cond = (1.0 / (u - 1.0).sqrt()).max(1.0).max(u / 100.0);
        assert!((back - u).abs() < 1e-12 * u * cond, "U={u}: back {back}");
    }
}

#[test]
fn limits_and_monotonicity() {
    assert_eq!(stiffness_ratio(1.0).unwrap(), 0.0);
    assert_eq!(amplitude_ratio(0.0).unwrap(), 1.0);
    assert!(amplitude_ratio(1e-9).unwrap() - 1.0 < 1e-5);
    assert!(amplitude_ratio(1.0 - 1e-9).unwrap() > 1e8);
    let mut last = 0.0;
    for i in 1..2000 {
        let u = 1.0 + i as f64 * 0.01;
        let p = stiffness_ratio(u).unwrap();
        assert!(p > last);
        last = p;
    }
}

#[test]
fn bad_input_names_the_field() {
    assert!(matches!(
        stiffness_ratio(0.5),
        Err(FreqError::OutOfRange {
            field: "u1_over_delta",
            ..
        })
    ));
    assert!(matches!(
        amplitude_ratio(1.0),
        Err(FreqError::OutOfRange { field: "p", .. })
    ));
    assert!(matches!(
        amplitude_ratio(-0.1),
        Err(FreqError::OutOfRange { field: "p", .. })
    ));
    assert!(matches!(
        amplitude_ratio(f64::NAN),
        Err(FreqError::OutOfRange { field: "p", .. })
    ));
    assert!(matches!(
        FreeplayDf::new(0.0, 1.0),
        Err(FreqError::OutOfRange { field: "delta", .. })
    ));
    assert!(matches!(
        friction_damping(1e-3, 0.001, 0.0, 0.0),
        Err(FreqError::OutOfRange { field: "omega", .. })
    ));
    assert!(matches!(
        friction_damping(1e-3, 0.001, 1.0, 0.01),
        Err(FreqError::OutOfRange { field: "u1", .. })
    ));
}

/// Eq. 43 and 44 against a direct quadrature of Eq. 40 for the pure sine.
#[test]
fn first_harmonics_match_quadrature() {
    let (delta, k, c, u1) = (0.3, 2.0, 0.7, 1.1);
    let n = 200_000;
    let (mut fs, mut fc) = (0.0, 0.0);
    for i in 0..n {
        let th = 2.0 * PI * (i as f64 + 0.5) / n as f64;
        let u = u1 * th.sin();
        let ud = th.cos();
        let fd = if u > delta {
            k * (u - delta)
        } else if u < -delta {
            k * (u + delta)
        } else {
            0.0
        };
        let ff = if u.abs() > delta {
            c * ud.signum()
        } else {
            0.0
        };
        fs += fd * th.sin();
        fc += ff * th.cos();
    }
    let h = 2.0 * PI / n as f64 / PI;
    let df = FreeplayDf::new(delta, k).unwrap();
    assert!((fs * h / u1 - df.equivalent_stiffness(u1).unwrap()).abs() < 1e-8);
    let omega = 3.0;
    let d = friction_damping(c, u1, omega, delta).unwrap();
    assert!(
        (fc * h / (omega * u1) - d).abs() < 1e-4,
        "{} vs {d}",
        fc * h / (omega * u1)
    );
}
