//! HB3 (src/hb3.rs, §4.2.1, Eq. 17–19, App. C Eq. 45–48): the Fourier coefficients, the
//! crossing angles, the analytic Jacobian and the continuation of the universal curves.

use std::f64::consts::{FRAC_PI_2, PI};

use freqdomain::elt::uniform_p;
use freqdomain::hb3::{crossing_angles, fourier_coefficients, jacobian, residual};
use freqdomain::{stiffness_ratio, universal_curves, NewtonSettings, NewtonStop};

/// Eq. 47–48 against a direct quadrature of Eq. 40 with the freeplay law Eq. 1.
#[test]
fn eq47_48_match_quadrature() {
    for &(u1, u3) in &[
        (1.6, 0.1),
        (1.4, 0.35),
        (2.5, -0.2),
        (1.2, 0.0),
        (1.05, 0.3),
    ] {
        let Some(a) = crossing_angles(u1, u3) else {
            continue;
        };
        let (f1, f3) = fourier_coefficients(u1, u3, a.theta1, a.theta2);
        let n = 400_000;
        let (mut q1, mut q3) = (0.0, 0.0);
        for i in 0..n {
            let t = 2.0 * PI * (i as f64 + 0.5) / n as f64;
            let u = u1 * t.sin() + u3 * (3.0 * t).sin();
            let f = if u > 1.0 {
                u - 1.0
            } else if u < -1.0 {
                u + 1.0
            } else {
                0.0
            };
            q1 += f * t.sin();
            q3 += f * (3.0 * t).sin();
        }
        let h = 2.0 / n as f64;
        assert!(
            (q1 * h - f1).abs() < 1e-7,
            "({u1},{u3}) F1 {f1} vs {}",
            q1 * h
        );
        assert!(
            (q3 * h - f3).abs() < 1e-7,
            "({u1},{u3}) F3 {f3} vs {}",
            q3 * h
        );
    }
}

#[test]
fn crossing_angles_solve_eq18() {
    let a = crossing_angles(1.3, 0.35).unwrap();
    assert_eq!(a.n_roots, 2);
    // Eq. 18, `−1 + Ū₁ sin θ + Ū₃ sin 3θ = 0`, at the returned angles.
    for t in [a.theta1, a.theta2] {
        assert!((-1.0 + 1.3 * t.sin() + 0.35 * (3.0 * t).sin()).abs() < 1e-14);
    }
    let a = crossing_angles(2.0, 0.0).unwrap();
    assert_eq!(a.n_roots, 1);
    assert!((a.theta1 - (0.5f64).asin()).abs() < 1e-15);
    assert_eq!(a.theta2, FRAC_PI_2);
    assert!(crossing_angles(0.8, 0.0).is_none());
}

/// Issue 4: with Ū₃ forced to 0, the first equation of Eq. 17 is the classic DF (Eq. 16).
#[test]
fn zero_third_harmonic_reduces_to_classic_df() {
    for &u1 in &[1.01, 1.3, 2.0, 5.0, 40.0] {
        let a = crossing_angles(u1, 0.0).unwrap();
        let (f1, _) = fourier_coefficients(u1, 0.0, a.theta1, a.theta2);
        assert!((f1 / u1 - stiffness_ratio(u1).unwrap()).abs() < 1e-13);
        // The first residual vanishes at the classic p.
        let r = residual([u1, 0.0], stiffness_ratio(u1).unwrap()).unwrap();
        assert!(r[0].abs() < 1e-12 * u1);
    }
}

/// The analytic Jacobian matches central differences of F (including the angles' motion).
#[test]
fn jacobian_matches_central_differences() {
    for &(u1, u3, p) in &[
        (1.6, 0.1, 0.4),
        (1.4, 0.35, 0.3),
        (3.0, -0.2, 0.7),
        (1.3, 0.05, 0.2),
    ] {
        let j = jacobian([u1, u3], p).unwrap();
        let h = 1e-6;
        for m in 0..2 {
            let mut zp = [u1, u3];
            let mut zm = [u1, u3];
            zp[m] += h;
            zm[m] -= h;
            let (rp, rm) = (residual(zp, p).unwrap(), residual(zm, p).unwrap());
            for n in 0..2 {
                let fd = (rp[n] - rm[n]) / (2.0 * h);
                assert!(
                    (fd - j[n][m]).abs() < 1e-7,
                    "dF{n}/dz{m}: {} vs {fd}",
                    j[n][m]
                );
            }
        }
    }
}

/// Issue 4: the Newton residual at every continuation point is below 1e-10.
#[test]
fn continuation_converges_everywhere() {
    let ps = uniform_p(99);
    let pts = universal_curves(&ps, &NewtonSettings::default()).unwrap();
    for q in &pts {
        assert_eq!(q.stop, NewtonStop::Converged, "{q:?}");
        assert!(q.residual < 1e-10, "{q:?}");
        assert!(q.u1 > 1.0 && q.u3 > 0.0 && q.u3 < q.u1, "{q:?}");
    }
}
