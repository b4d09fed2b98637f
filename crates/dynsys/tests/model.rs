//! The state-space model of thesis Eq. 22–24: the assembly against its literal form, the
//! hinge-stiffness update, state indices, and the typed errors of bad speeds.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, DynError};
use faer::linalg::solvers::Solve;

fn a1() -> AeroelasticModel {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap()
}

#[test]
fn zero_speed_is_finite_and_structural() {
    let m = a1();
    let a = m.dynamic_matrix(0.0).unwrap();
    let n = m.n();
    for i in 0..m.n_states() {
        for j in 0..m.n_states() {
            assert!(a[(i, j)].is_finite());
        }
    }
    // Lag rows decouple: only the identity coupling to u̇ remains.
    for lag in 0..m.n_lag() {
        let r = (2 + lag) * n;
        assert_eq!(a[(r, r)], 0.0);
    }
}

#[test]
fn negative_or_nan_speed_is_rejected() {
    let m = a1();
    assert!(matches!(
        m.dynamic_matrix(-1.0),
        Err(DynError::OutOfRange { .. })
    ));
    assert!(matches!(
        m.dynamic_matrix(f64::NAN),
        Err(DynError::OutOfRange { .. })
    ));
}

/// Issue 24 item 12: `V = 1e308` is finite, but ρV²/2 is not; A(V) was returned with
/// infinite and NaN entries.
#[test]
fn dynamic_matrix_refuses_a_speed_at_which_it_overflows() {
    let m = a1();
    for v in [1e308, 1e200] {
        match m.dynamic_matrix(v) {
            Err(DynError::OutOfRange { field, value, .. }) => {
                assert_eq!((field.as_str(), value), ("speed", v))
            }
            other => panic!("V = {v}: {other:?}"),
        }
    }
    // Any speed whose matrix is finite is still a matrix.
    let a = m.dynamic_matrix(1e100).unwrap();
    assert!((0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].is_finite())));
}

/// The cached rank-one update equals rebuilding the model with the new stiffness.
#[test]
fn stiffness_override_equals_rebuilt_model() {
    let mut p = Preset::A1.params();
    p.k_beta = Some(1.234);
    let s = TypicalSection::new(p).unwrap();
    let rebuilt = AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap();
    let updated = a1().with_hinge_stiffness(2, 1.234).unwrap();
    let (x, y) = (
        rebuilt.dynamic_matrix(30.0).unwrap(),
        updated.dynamic_matrix(30.0).unwrap(),
    );
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            assert!((x[(i, j)] - y[(i, j)]).abs() < 1e-9 * (1.0 + x[(i, j)].abs()));
        }
    }
    assert!(matches!(
        a1().with_hinge_stiffness(3, 1.0),
        Err(DynError::OutOfRange { .. })
    ));
    assert!(matches!(
        a1().with_hinge_stiffness(2, -1.0),
        Err(DynError::OutOfRange { .. })
    ));
}

/// The cached assembly equals Eq. 22–23 built literally from `M_a, D_a, K_a` of Eq. 24.
#[test]
fn cached_assembly_equals_literal_eq22() {
    let m = a1();
    let v = 25.0;
    let (ma, da, ka) = m.aeroelastic_matrices(v).unwrap();
    let lu = ma.partial_piv_lu();
    let mda = lu.solve(&da);
    let mka = lu.solve(&ka);
    let a = m.dynamic_matrix(v).unwrap();
    let n = m.n();
    let q = 0.5 * m.rho() * v * v;
    for i in 0..n {
        for j in 0..n {
            assert!((a[(i, j)] + mda[(i, j)]).abs() < 1e-9 * (1.0 + mda[(i, j)].abs()));
            assert!((a[(i, n + j)] + mka[(i, j)]).abs() < 1e-9 * (1.0 + mka[(i, j)].abs()));
        }
    }
    let q3 = lu.solve(&m.roger()[3]);
    for i in 0..n {
        for j in 0..n {
            assert!((a[(i, 2 * n + j)] - q * q3[(i, j)]).abs() < 1e-9 * (1.0 + q3[(i, j)].abs()));
        }
    }
    assert_eq!(a[(2 * n, 2 * n)], -(v / m.b()) * 0.05);
}

#[test]
fn state_indices_of_a_physical_model() {
    let m = a1();
    assert_eq!(m.velocity_index(2), Some(2));
    assert_eq!(m.displacement_index(2), Some(5));
    assert_eq!(m.n_states(), 27);
}
