//! The modal model (src/modal.rs): the exported section reproduces its fits; bad fields are named.

#![allow(non_snake_case)]

use aeromodel::{
    AeroConfig, AeroMatrices, CoordinateUnit, Hinge, HingeKind, MinStateOptions, MinStateRfa,
    ModalError, ModalModel, Preset, Rfa, RfaMethod, RogerRfa, TypicalSection,
};
use faer::Mat;

fn a1() -> ModalModel {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    ModalModel::from_section(&s, &AeroConfig::default()).unwrap()
}

/// The exported section's fit is the section's own Roger fit (the same least-squares
/// problem on the same samples).
#[test]
fn section_export_reproduces_the_section_fit() {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    let aero = AeroConfig::default();
    let own = RogerRfa::fit(&AeroMatrices::new(&s.geometry()), &aero.rfa).unwrap();
    let m = a1();
    m.validate().unwrap();
    let fit = m.fit_roger(&aero.rfa.lags).unwrap();
    for (a, b) in own.Q.iter().zip(&fit.Q) {
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(a[(i, j)], b[(i, j)]);
            }
        }
    }
    assert_eq!(m.dof_names(), ["h", "alpha", "beta"]);
    assert_eq!(m.hinge_dofs(), [2]);
}

/// The same holds for Karpel's minimum-state fit: the exported table is the section's grid
/// and samples, so the alternation makes the same sweeps to the same `A`, `D`, `E`.
#[test]
fn section_export_reproduces_the_section_minimum_state_fit() {
    let s = TypicalSection::new(Preset::A1.params()).unwrap();
    let mut aero = AeroConfig::default();
    aero.rfa.method = RfaMethod::MinimumState;
    let own = MinStateRfa::fit(
        &AeroMatrices::new(&s.geometry()),
        &aero.rfa,
        &MinStateOptions::default(),
    )
    .unwrap();
    let m = ModalModel::from_section(&s, &aero).unwrap();
    let Rfa::MinimumState(fit) = m.fit(&aero.rfa.lags, RfaMethod::MinimumState).unwrap() else {
        panic!("a minimum-state fit was asked for");
    };
    assert_eq!(fit.iterations, own.iterations);
    for (a, b) in own.A.iter().zip(&fit.A).chain([(&own.D, &fit.D)]) {
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                assert_eq!(a[(i, j)], b[(i, j)]);
            }
        }
    }
    for i in 0..own.E.nrows() {
        for j in 0..own.E.ncols() {
            assert_eq!(own.E[(i, j)], fit.E[(i, j)]);
        }
    }
    assert_eq!(fit.report.worst(), own.report.worst());
    // Bad lags are the same typed error as Roger's.
    assert!(matches!(
        m.fit(&[], RfaMethod::MinimumState),
        Err(ModalError::Fit(_))
    ));
}

#[test]
fn bad_fields_are_named() {
    let mut m = a1();
    m.mass[(0, 1)] += 1e-3;
    assert!(matches!(
        m.validate(),
        Err(ModalError::NotSymmetric { i: 0, j: 1, .. })
    ));
    let mut m = a1();
    m.mass[(2, 2)] = -1.0;
    assert!(matches!(
        m.validate(),
        Err(ModalError::NotPositiveDefinite { .. })
    ));
    let mut m = a1();
    m.k[5] = m.k[4];
    assert!(
        matches!(m.validate(), Err(ModalError::NotIncreasing { field, .. }) if field == "k[5]")
    );
    let mut m = a1();
    m.gaf[3][(1, 2)].im = f64::NAN;
    assert!(
        matches!(m.validate(), Err(ModalError::NotFinite { field, .. }) if field == "gaf[3][1][2].im")
    );
    let mut m = a1();
    m.stiffness = Mat::zeros(2, 3);
    assert!(matches!(m.validate(), Err(ModalError::Size { field, .. }) if field == "stiffness"));
    let mut m = a1();
    m.hinges.push(Hinge {
        name: "tab".into(),
        kind: HingeKind::Combination {
            vector: vec![0.0; 3],
            stiffness: 1.0,
            damping: 0.0,
            unit: CoordinateUnit::Rad,
        },
    });
    assert!(
        matches!(m.validate(), Err(ModalError::ZeroHinge { field }) if field == "hinges[1].vector")
    );
}

/// A combination hinge becomes a coordinate: `cᵀ P` is the pivot's unit row.
#[test]
fn combination_hinge_becomes_a_coordinate() {
    let mut m = a1();
    m.hinges.push(Hinge {
        name: "rel".into(),
        kind: HingeKind::Combination {
            vector: vec![0.0, -1.0, 1.0],
            stiffness: 2.0,
            damping: 0.0,
            unit: CoordinateUnit::Rad,
        },
    });
    m.validate().unwrap();
    let (P, pivots) = m.hinge_coordinates().unwrap();
    assert_eq!(pivots, [2, 1]);
    let t = m.readout() * &P;
    for j in 0..3 {
        let want = if j == 1 { 1.0 } else { 0.0 };
        assert!((t[(3, j)] - want).abs() < 1e-15);
    }
    assert_eq!(m.dof_names(), ["h", "alpha", "beta", "rel"]);
    assert_eq!(m.nominal_stiffness()[3], 2.0);
    // Dependent: alpha + beta again as a second combination over a taken pivot set.
    m.hinges.push(Hinge {
        name: "rel2".into(),
        kind: HingeKind::Combination {
            vector: vec![0.0, 0.0, 1.0],
            stiffness: 1.0,
            damping: 0.0,
            unit: CoordinateUnit::Rad,
        },
    });
    assert!(matches!(
        m.validate(),
        Err(ModalError::DependentHinges { .. })
    ));
}
