//! Theodorsen's T and Y constants (src/theodorsen.rs, Eq. 35–36).

use aeromodel::{TConstants, YConstants};

/// shared/SPEC-NOTES.md: with d = c the Y constants reduce to T constants.
#[test]
fn y_constants_reduce_to_t_constants_when_tab_hinge_meets_cs_hinge() {
    for &(a, c) in &[(-0.4, 0.6), (-0.42609, 0.64783), (0.1, -0.3), (-0.4, 0.5)] {
        let t = TConstants::new(a, c);
        for eps in [0.0, 1e-7] {
            let y = YConstants::new(a, c, c + eps);
            let tol = 1e-12 + 50.0 * eps;
            assert!((y.y6 - t.t3).abs() < tol, "Y6 {} vs T3 {}", y.y6, t.t3);
            assert!((y.y9 - t.t18).abs() < tol);
            assert!((y.y17 - t.t18).abs() < tol);
            assert!((y.y10 - t.t19).abs() < tol);
            assert!((y.y18 - t.t19).abs() < tol);
            assert!((y.y1 - t.t5).abs() < tol);
            assert!((y.y3 - t.t2).abs() < tol);
            assert!((y.y4 - t.t2).abs() < tol);
        }
    }
}

/// At the trailing edge (c = 1) the flap has zero chord and every T constant vanishes.
#[test]
fn t_constants_vanish_for_zero_chord_flap() {
    let t = TConstants::new(-0.4, 1.0);
    for v in [
        t.t1, t.t2, t.t3, t.t4, t.t5, t.t7, t.t8, t.t9, t.t10, t.t11, t.t12, t.t13, t.t15, t.t16,
        t.t17, t.t18, t.t19,
    ] {
        assert!(v.abs() < 1e-15, "{v}");
    }
}

/// A hinge at mid-chord (c = 0): s_c = 1, o_c = π/2, so Eq. 35 gives closed forms.
#[test]
fn t_constants_for_midchord_hinge_match_closed_forms() {
    use std::f64::consts::FRAC_PI_2 as H;
    let t = TConstants::new(0.0, 0.0);
    assert!((t.t1 + 2.0 / 3.0).abs() < 1e-15);
    assert!((t.t4 + H).abs() < 1e-15);
    assert!((t.t10 - (1.0 + H)).abs() < 1e-15);
    assert!((t.t11 - (2.0 + H)).abs() < 1e-15);
    assert!((t.t12 - (2.0 - H)).abs() < 1e-15);
    assert!((t.t5 - (-1.0 - H * H)).abs() < 1e-15);
    assert!((t.t3 - (-0.5 - H * H / 8.0)).abs() < 1e-15);
}
