//! The MGCS transform (thesis §3.1.3, Eq. 14): physical eigenvalues for the full basis,
//! mass-normalised modes, and the nonlinear DOF kept physical when truncated.

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{eigenpairs, inverse_sqrt, AeroelasticModel, DynError, Mgcs};

fn model(p: Preset) -> AeroelasticModel {
    let s = TypicalSection::new(p.params()).unwrap();
    AeroelasticModel::from_section(&s, &AeroConfig::default()).unwrap()
}

/// §3.1.3: for n_tru = n_dof the MGCS eigenvalues are the physical ones, and u_l is a state.
#[test]
fn full_mgcs_has_the_physical_eigenvalues() {
    for (p, l) in [(Preset::A1, 2), (Preset::A3, 3), (Preset::A3, 2)] {
        let phys = model(p);
        let n = phys.n();
        let (mg_model, mg) = phys.to_mgcs(l, n, None).unwrap();
        for j in 0..n {
            assert_eq!(mg.psi[(l, j)], if j == mg.r { 1.0 } else { 0.0 });
        }
        assert_eq!(mg_model.displacement_index(l), Some(n + mg.r));
        for v in [0.0, 10.0, 30.0] {
            let mut a: Vec<_> = eigenpairs(&phys.dynamic_matrix(v).unwrap(), v)
                .unwrap()
                .into_iter()
                .map(|m| m.lambda)
                .collect();
            let mut b: Vec<_> = eigenpairs(&mg_model.dynamic_matrix(v).unwrap(), v)
                .unwrap()
                .into_iter()
                .map(|m| m.lambda)
                .collect();
            let key = |z: &num_complex::Complex64| (z.re, z.im);
            a.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            b.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            let scale = a.iter().map(|z| z.norm()).fold(1.0, f64::max);
            // Pair each physical eigenvalue with the nearest transformed one.
            for z in &a {
                let d = b
                    .iter()
                    .map(|w| (w - z).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(d < 1e-8 * scale, "V={v}: {z} has no match (d={d})");
            }
        }
    }
}

/// `M^{-1/2} M M^{-1/2} = I` to round-off, and a mass matrix that is not positive
/// definite is the typed error.
#[test]
fn inverse_sqrt_inverts_and_refuses_singular_masses() {
    for p in [Preset::A1, Preset::A3] {
        let m = model(p);
        let (mm, _, _) = m.structural();
        let n = mm.nrows();
        let r = inverse_sqrt(mm).unwrap();
        let g = &r * mm * &r;
        let scale = (0..n).map(|i| mm[(i, i)]).fold(0.0, f64::max)
            / (0..n).map(|i| mm[(i, i)]).fold(f64::INFINITY, f64::min);
        for i in 0..n {
            for j in 0..n {
                let e = (g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs();
                assert!(e < 1e3 * f64::EPSILON * scale, "{p:?} ({i},{j}): {e}");
            }
        }
        let mut bad = mm.clone();
        bad[(0, 0)] = -1.0;
        assert!(matches!(inverse_sqrt(&bad), Err(DynError::SingularMass)));
    }
}

#[test]
fn modes_are_mass_normalised() {
    let m = model(Preset::A1);
    let (mm, _, kk) = m.structural();
    let mg = Mgcs::new(mm, kk, 2, 3, None).unwrap();
    let g = mg.phi.transpose() * mm * &mg.phi;
    for i in 0..3 {
        for j in 0..3 {
            assert!((g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs() < 1e-10);
        }
    }
    assert!(mg.omega.windows(2).all(|w| w[0] <= w[1]));
    assert!(matches!(
        Mgcs::new(mm, kk, 5, 3, None),
        Err(DynError::OutOfRange { .. })
    ));
}

/// A truncated MGCS keeps u_l physical: the hinge displacement read from the state equals
/// the physical reconstruction `u = Ψ u_ψ`.
#[test]
fn truncated_mgcs_keeps_the_nonlinear_dof_physical() {
    let phys = model(Preset::A3);
    let (mg_model, mg) = phys.to_mgcs(3, 3, None).unwrap();
    let x: Vec<f64> = (0..mg_model.n_states())
        .map(|i| (i as f64 * 0.37).sin())
        .collect();
    let u = mg_model.physical_displacements(&x);
    let k = mg_model.displacement_index(3).unwrap();
    assert_eq!(u[3], x[k]);
    assert_eq!(mg.psi.ncols(), 3);
}
