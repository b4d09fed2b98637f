//! Modal models in the state space: an exported section gives the same model, combination
//! hinges are states, and the hinge reduction with every mode keeps the eigenvalues.

use aeromodel::{
    AeroConfig, CoordinateUnit, Hinge, HingeKind, ModalModel, Preset, RfaMethod, TypicalSection,
};
use dynsys::{eigenpairs, AeroelasticModel, HingeReduction};
use faer::Mat;

fn section(p: Preset) -> (TypicalSection, AeroConfig) {
    (
        TypicalSection::new(p.params()).unwrap(),
        AeroConfig::default(),
    )
}

fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let mut w = 0.0f64;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            w = w.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    w
}

/// The modal route of an exported section builds the very same state space, with
/// Roger's fit and with the minimum-state fit (the same fit on the same samples).
#[test]
fn exported_section_gives_the_same_dynamic_matrix() {
    for method in [RfaMethod::Roger, RfaMethod::MinimumState] {
        for p in [Preset::A1, Preset::A3] {
            let (s, mut aero) = section(p);
            aero.rfa.method = method;
            let direct = AeroelasticModel::from_section(&s, &aero).unwrap();
            let modal = ModalModel::from_section(&s, &aero).unwrap();
            let (m, report) =
                AeroelasticModel::from_modal_with(&modal, aero.rho, &aero.rfa.lags, method)
                    .unwrap();
            assert_eq!(m.n_states(), direct.n_states(), "{p:?} {method:?}");
            assert_eq!(m.fit_summary(), direct.fit_summary(), "{p:?} {method:?}");
            for v in [0.0, 17.0, 40.0] {
                let a = direct.dynamic_matrix(v).unwrap();
                let b = m.dynamic_matrix(v).unwrap();
                assert_eq!(max_diff(&a, &b), 0.0, "{p:?} {method:?} at {v}");
            }
            // Roger's fit of Theodorsen's Q is within 1 %; the minimum-state form (7
            // shared states) within a few per cent.
            let bound = if method == RfaMethod::Roger {
                1e-2
            } else {
                0.1
            };
            assert!(
                report.worst() < bound,
                "{p:?} {method:?}: {}",
                report.worst()
            );
            assert_eq!(m.dof_names(), direct.dof_names());
        }
    }
}

/// A combination hinge `u = α − β`-like with its own spring is a state, and removing its
/// spring equals building the model without that spring.
#[test]
fn combination_hinge_is_a_state_and_its_spring_is_removable() {
    let (s, aero) = section(Preset::A1);
    let mut modal = ModalModel::from_section(&s, &aero).unwrap();
    let c = [0.0, 0.3, 1.0];
    let kh = 5.0;
    let with_spring = {
        let mut m = modal.clone();
        for i in 0..3 {
            for j in 0..3 {
                m.stiffness[(i, j)] += kh * c[i] * c[j];
            }
        }
        m
    };
    modal.hinges.push(Hinge {
        name: "link".into(),
        kind: HingeKind::Combination {
            vector: c.to_vec(),
            stiffness: kh,
            damping: 0.0,
            unit: CoordinateUnit::Rad,
        },
    });
    let mut full = with_spring.clone();
    full.hinges = modal.hinges.clone();
    let (m, _) = AeroelasticModel::from_modal(&full, aero.rho, &aero.rfa.lags).unwrap();
    assert_eq!(m.n_phys(), 4);
    let k = m.displacement_index(3).expect("the hinge is a state");
    let x: Vec<f64> = (0..m.n_states()).map(|i| (0.3 * i as f64).cos()).collect();
    let u = m.physical_displacements(&x);
    let cq: f64 = (0..3).map(|i| c[i] * u[i]).sum();
    assert!((x[k] - cq).abs() < 1e-12 * (1.0 + cq.abs()));
    // Without the spring: the same eigenvalues as the model built without it.
    let gap = m.with_hinge_stiffness(3, 0.0).unwrap();
    let (plain, _) = {
        let mut p = modal.clone();
        p.hinges.truncate(1);
        AeroelasticModel::from_modal(&p, aero.rho, &aero.rfa.lags).unwrap()
    };
    for v in [5.0, 30.0] {
        let a: Vec<_> = eigenpairs(&gap.dynamic_matrix(v).unwrap(), v)
            .unwrap()
            .into_iter()
            .map(|m| m.lambda)
            .collect();
        let b: Vec<_> = eigenpairs(&plain.dynamic_matrix(v).unwrap(), v)
            .unwrap()
            .into_iter()
            .map(|m| m.lambda)
            .collect();
        for z in &b {
            let d = a
                .iter()
                .map(|w| (w - z).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(d < 1e-7 * (1.0 + z.norm()), "V={v}: {z} unmatched ({d})");
        }
    }
}

/// With every locked mode retained the reduced model has the full model's eigenvalues,
/// and the kept hinge is a state; with either fit (the minimum-state coefficients are
/// carried into the reduced basis exactly, so they keep their `n_lag` states).
#[test]
fn full_reduction_keeps_the_eigenvalues() {
    for method in [RfaMethod::Roger, RfaMethod::MinimumState] {
        full_reduction_keeps_the_eigenvalues_with(method);
    }
}

fn full_reduction_keeps_the_eigenvalues_with(method: RfaMethod) {
    let (s, aero) = section(Preset::A3);
    let modal = ModalModel::from_section(&s, &aero).unwrap();
    let (full, _) =
        AeroelasticModel::from_modal_with(&modal, aero.rho, &aero.rfa.lags, method).unwrap();
    let red = HingeReduction {
        n_modes: 3,
        keep: vec![1],
    };
    let (m, _, info) =
        AeroelasticModel::from_modal_reduced_with(&modal, aero.rho, &aero.rfa.lags, method, &red)
            .unwrap();
    assert_eq!(info.hinge_dofs, [3]);
    assert_eq!(m.displacement_index(3), Some(4 + 3));
    assert_eq!(m.n_states(), full.n_states(), "{method:?}");
    assert_eq!(m.fit_summary(), full.fit_summary(), "{method:?}");
    for v in [0.0, 20.0] {
        let a = eigenpairs(&full.dynamic_matrix(v).unwrap(), v).unwrap();
        let b = eigenpairs(&m.dynamic_matrix(v).unwrap(), v).unwrap();
        for x in &a {
            let d = b
                .iter()
                .map(|y| (y.lambda - x.lambda).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                d < 1e-8 * (1.0 + x.lambda.norm()),
                "V={v}: {} ({d})",
                x.lambda
            );
        }
    }
    let too_many = HingeReduction {
        n_modes: 4,
        keep: vec![],
    };
    assert!(
        AeroelasticModel::from_modal_reduced(&modal, aero.rho, &aero.rfa.lags, &too_many).is_err()
    );
}
