//! The aerodynamic matrices of the typical section (src/matrices.rs, App. A.2).

use std::f64::consts::PI;

use aeromodel::{theodorsen, AeroMatrices, HingeGeometry};
use num_complex::Complex64;

fn a1() -> HingeGeometry {
    HingeGeometry {
        b: 0.15,
        a: -0.4,
        c: Some(0.6),
        d: None,
    }
}

/// The 3-DOF matrices are the leading 3×3 blocks of the 4-DOF ones (App. A.2).
#[test]
fn three_dof_is_leading_block_of_four_dof() {
    let g3 = a1();
    let g4 = HingeGeometry { d: Some(0.8), ..g3 };
    let m3 = AeroMatrices::new(&g3);
    let m4 = AeroMatrices::new(&g4);
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(m3.M_nc[(i, j)], m4.M_nc[(i, j)]);
            assert_eq!(m3.D_nc[(i, j)], m4.D_nc[(i, j)]);
            assert_eq!(m3.K_nc[(i, j)], m4.K_nc[(i, j)]);
        }
        assert_eq!(m3.R[(i, 0)], m4.R[(i, 0)]);
        assert_eq!(m3.S1[(0, i)], m4.S1[(0, i)]);
    }
}

/// Classical pitch–plunge limit: the lift on a flat plate in steady pitch is
/// `L = 2πρV² b α` upward, i.e. `q Q_a[0,1](0) α = −2π ρ V² b α` with h positive down.
#[test]
fn steady_lift_slope_is_two_pi() {
    let m = AeroMatrices::new(&a1());
    let q0 = m.qa(0.0);
    let b = 0.15;
    // q·Q = (ρV²/2)·2·R0·S1[1] = ρV²·(−2π)·b
    assert!((q0[(0, 1)].re - (-4.0 * PI * b)).abs() < 1e-14);
    assert_eq!(q0[(0, 1)].im, 0.0);
}

/// The 2-DOF section's `q Q_a(ik)` is Theodorsen's classical lift and moment
/// (Bisplinghoff, Ashley & Halfman 1955, Eq. 5-308; Fung 1955, §6.9) written out here
/// independently, for harmonic motion `h, α ∝ e^{iωt}`, `h` down and the lift `L` up:
/// `L = πρb²(ḧ + Vα̇ − baα̈) + 2πρVbC(k)[ḣ + Vα + b(½ − a)α̇]`,
/// `M_α = πρb²[baḧ − Vb(½ − a)α̇ − b²(⅛ + a²)α̈] + 2πρVb²(a + ½)C(k)[ḣ + Vα + b(½ − a)α̇]`,
/// and the generalized forces on `{h, α}` are `{−L, M_α}`.
#[test]
fn two_dof_block_is_theodorsens_classical_lift_and_moment() {
    let (b, a) = (0.37, -0.3);
    let g = HingeGeometry {
        b,
        a,
        c: None,
        d: None,
    };
    let m = AeroMatrices::new(&g);
    assert_eq!(m.n_dof(), 2);
    // Independent of c: the 3-DOF section's leading block is the same numbers.
    let m3 = AeroMatrices::new(&HingeGeometry { c: Some(0.6), ..g });
    let (rho, v) = (1.1, 23.0);
    let q = 0.5 * rho * v * v;
    for k in [0.0, 0.05, 0.3, 1.0, 2.5] {
        let w = k * v / b;
        let s = Complex64::new(0.0, w);
        let ck = theodorsen(k);
        // Columns: unit h (ḣ = s, ḧ = s²) and unit α.
        let lift = |h: f64, al: f64| {
            let (hd, hdd, ad, add) = (s * h, s * s * h, s * al, s * s * al);
            PI * rho * b * b * (hdd + v * ad - b * a * add)
                + 2.0 * PI * rho * v * b * ck * (hd + v * al + b * (0.5 - a) * ad)
        };
        let moment = |h: f64, al: f64| {
            let (hd, hdd, ad, add) = (s * h, s * s * h, s * al, s * s * al);
            PI * rho
                * b
                * b
                * (b * a * hdd - v * b * (0.5 - a) * ad - b * b * (0.125 + a * a) * add)
                + 2.0 * PI * rho * v * b * b * (a + 0.5) * ck * (hd + v * al + b * (0.5 - a) * ad)
        };
        let want = [
            [-lift(1.0, 0.0), -lift(0.0, 1.0)],
            [moment(1.0, 0.0), moment(0.0, 1.0)],
        ];
        let (got, got3) = (m.qa(k), m3.qa(k));
        for i in 0..2 {
            for j in 0..2 {
                let x = got[(i, j)] * q;
                let scale = want[i][j].norm().max(q * b);
                assert!(
                    (x - want[i][j]).norm() < 1e-13 * scale,
                    "k = {k} [{i},{j}]: {x} vs {}",
                    want[i][j]
                );
                assert_eq!(got[(i, j)], got3[(i, j)]);
            }
        }
    }
}

/// shared/SPEC-NOTES.md: D_nc and K_nc are not symmetric in the 4-DOF section.
#[test]
fn four_dof_cross_terms_are_not_symmetric() {
    let g4 = HingeGeometry {
        d: Some(0.8),
        c: Some(0.5),
        ..a1()
    };
    let m = AeroMatrices::new(&g4);
    assert!((m.D_nc[(2, 3)] - m.D_nc[(3, 2)]).abs() > 1e-6);
    assert!((m.K_nc[(2, 3)] - m.K_nc[(3, 2)]).abs() > 1e-6);
    // ... while M_nc is symmetric.
    assert_eq!(m.M_nc[(2, 3)], m.M_nc[(3, 2)]);
}
