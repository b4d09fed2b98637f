//! Hinge nonlinearities: freeplay (thesis Eq. 1), friction (Eq. 2) and the affine region
//! form of the freeplay forcing (Eq. 10).

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Freeplay, Friction};

#[test]
fn freeplay_force_is_eq1() {
    let fp = Freeplay {
        dof: 2,
        delta_left: 0.2,
        delta_right: 0.5,
    };
    assert_eq!(fp.force(0.0, 3.0), 0.0);
    assert_eq!(fp.force(0.49, 3.0), 0.0);
    assert!((fp.force(1.0, 3.0) - 1.5).abs() < 1e-15);
    assert!((fp.force(-1.0, 3.0) + 2.4).abs() < 1e-15);
    assert!(Freeplay::symmetric(2, -0.1).validate().is_err());
}

#[test]
fn friction_is_eq2_and_absent_in_the_gap() {
    let fr = Friction {
        dof: 2,
        torque: 0.005,
    };
    let fp = Freeplay::symmetric(2, 0.01);
    assert_eq!(fr.force(0.0, 1.0, Some(&fp)), 0.0);
    assert_eq!(fr.force(0.02, 1.0, Some(&fp)), 0.005);
    assert_eq!(fr.force(0.02, -1.0, Some(&fp)), -0.005);
    assert_eq!(fr.force(0.0, -1.0, None), -0.005);
}

/// Outside the gap, `A_l x − b^δ(u) = A x + b̄` for every state (the region form of
/// shared/SPEC-NOTES.md).
#[test]
fn affine_region_form_matches_eq10() {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    let nominal = AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap();
    let inner = nominal.with_zero_stiffness(&[2]).unwrap();
    let fp = Freeplay {
        dof: 2,
        delta_left: 0.004,
        delta_right: 0.009,
    };
    let v = 30.0;
    let (a, al) = (
        nominal.dynamic_matrix(v).unwrap(),
        inner.dynamic_matrix(v).unwrap(),
    );
    let n = a.nrows();
    for &beta in &[0.02, -0.03] {
        let x: Vec<f64> = (0..n)
            .map(|i| {
                if i == 5 {
                    beta
                } else {
                    0.01 * (i as f64).sin()
                }
            })
            .collect();
        let bd = nominal.freeplay_forcing(&fp, beta).unwrap();
        let bbar = nominal.freeplay_affine_forcing(&fp, fp.zone(beta)).unwrap();
        for i in 0..n {
            let lhs: f64 = (0..n).map(|j| al[(i, j)] * x[j]).sum::<f64>() - bd[i];
            let rhs: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() + bbar[i];
            assert!(
                (lhs - rhs).abs() < 1e-9 * (1.0 + lhs.abs()),
                "{lhs} vs {rhs}"
            );
        }
    }
}
