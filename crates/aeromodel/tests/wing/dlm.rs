//! The strip wing's doublet-lattice GAFs (src/wing/dlm.rs): the lattice's box edges and
//! modes, its settings' validation, and the two-dimensional limit.

use aeromodel::wing::{goland_aileron, Wing, WingParams, WingSegment, GOLAND_SEGMENT};
use aeromodel::{DlmSettings, ParamError};

use super::{Bending, Torsion};

/// Boxes are shared in proportion, at least one per interval, summing to n: the spanwise
/// strip edges of the Goland wing with its aileron (edges 0, 3.6576, 5.1816, 6.096 m: root,
/// aileron, tip) and the chordwise box edges of a wing without a hinge line (edges 0, 1).
#[test]
fn boxes_are_shared_in_proportion() {
    let wing = Wing::new(WingParams::goland_with_aileron(2, 2)).unwrap();
    let a = goland_aileron();
    let e = [0.0, a.y_start, a.y_end, GOLAND_SEGMENT.length];
    let s = wing.lattice(8, 24).unwrap().span_stations;
    assert_eq!(s.len(), 25);
    for x in e {
        assert!(s.contains(&x), "{x} is an edge");
    }
    assert!(s.windows(2).all(|w| w[1] > w[0]));
    assert!(
        matches!(wing.lattice(8, 2), Err(ParamError::OutOfRange { field, .. }) if field == "boxes.spanwise")
    );
    assert_eq!(wing.lattice(8, 3).unwrap().span_stations.len(), 4);
    let plain = Wing::new(WingParams::goland(2, 2)).unwrap();
    assert_eq!(plain.lattice(5, 4).unwrap().chord_fractions.len(), 6);
}

/// The lattice's modes are the assumed modes: the bending columns are φᵢ(y) with zero
/// slope, the torsion columns x ψⱼ(y) with slope ψⱼ(y) (elastic axis on x = 0), and the
/// aileron's column is `x − x_hinge` with unit slope on exactly the boxes behind the hinge
/// within the aileron's span, zero elsewhere.
#[test]
fn lattice_modes_are_the_assumed_modes() {
    let wing = Wing::new(WingParams::goland_with_aileron(2, 2)).unwrap();
    let a = goland_aileron();
    let lat = wing.lattice(8, 24).unwrap();
    assert_eq!(lat.len(), 8 * 24);
    let c = GOLAND_SEGMENT.chord;
    let x_ea = GOLAND_SEGMENT.elastic_axis * c;
    let x_hinge = a.hinge * c - x_ea;
    // Hinge and aileron edges are box edges.
    assert!(lat
        .chord_fractions
        .iter()
        .any(|&f| (f - a.hinge).abs() < 1e-14));
    for y in [a.y_start, a.y_end] {
        assert!(lat.span_stations.iter().any(|&s| (s - y).abs() < 1e-12));
    }
    // The assumed modes in closed form: φ₁, φ₂ and ψ₁, ψ₂ of the 6.096 m cantilever.
    let span = GOLAND_SEGMENT.length;
    let bending = [Bending::new(1, span), Bending::new(2, span)];
    let torsion = [Torsion::new(1, span), Torsion::new(2, span)];
    let mut on_aileron = 0;
    for (b, p) in lat.mesh.panels.iter().enumerate() {
        let [x, y, _] = p.collocation;
        let m = &lat.modes;
        for (i, phi) in bending.iter().enumerate() {
            assert!((m.displacement[(b, i)] - phi.value(y)).abs() < 1e-12);
            assert_eq!(m.slope[(b, i)], 0.0);
        }
        for (t, psi) in torsion.iter().enumerate() {
            let j = 2 + t;
            assert!((m.displacement[(b, j)] - x * psi.value(y)).abs() < 1e-12);
            assert!((m.slope[(b, j)] - psi.value(y)).abs() < 1e-12);
        }
        let inside = y > a.y_start && y < a.y_end && x > x_hinge;
        if inside {
            on_aileron += 1;
            assert!((m.displacement[(b, 4)] - (x - x_hinge)).abs() < 1e-12);
            assert!((m.slope[(b, 4)] - 1.0).abs() < 1e-12);
            let xf = p.force_point[0];
            assert!((m.force_displacement[(b, 4)] - (xf - x_hinge)).abs() < 1e-12);
        } else {
            assert_eq!(m.displacement[(b, 4)], 0.0);
            assert_eq!(m.slope[(b, 4)], 0.0);
        }
    }
    // 25 % chord of 8 boxes: 2 behind the hinge, on the 6 strips of the aileron's span.
    assert_eq!(on_aileron, 2 * 6);
}

/// Bad settings name their field.
#[test]
fn bad_settings_name_the_field() {
    let wing = Wing::new(WingParams::goland_with_aileron(2, 2)).unwrap();
    let ok = DlmSettings {
        mach: 0.3,
        chordwise: 4,
        spanwise: 8,
        k_values: vec![0.0, 0.1, 0.5],
    };
    let field = |s: DlmSettings| match wing.dlm_modal_model(&s) {
        Err(ParamError::OutOfRange { field, .. })
        | Err(ParamError::NotFinite { field, .. })
        | Err(ParamError::BadLength { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(DlmSettings {
            mach: 1.0,
            ..ok.clone()
        }),
        "mach"
    );
    assert_eq!(
        field(DlmSettings {
            mach: f64::NAN,
            ..ok.clone()
        }),
        "mach"
    );
    assert_eq!(
        field(DlmSettings {
            chordwise: 0,
            ..ok.clone()
        }),
        "boxes.chordwise"
    );
    assert_eq!(
        field(DlmSettings {
            spanwise: 0,
            ..ok.clone()
        }),
        "boxes.spanwise"
    );
    // One box cannot have an edge on the hinge line; two strips cannot cover three pieces.
    assert_eq!(
        field(DlmSettings {
            chordwise: 1,
            ..ok.clone()
        }),
        "boxes.chordwise"
    );
    assert_eq!(
        field(DlmSettings {
            spanwise: 2,
            ..ok.clone()
        }),
        "boxes.spanwise"
    );
    assert_eq!(
        field(DlmSettings {
            k_values: vec![-0.1, 0.2],
            ..ok.clone()
        }),
        "k_values[0]"
    );
    assert_eq!(
        field(DlmSettings {
            k_values: vec![0.0, 0.3, 0.2],
            ..ok.clone()
        }),
        "k_values[2]"
    );
    assert_eq!(
        field(DlmSettings {
            k_values: vec![],
            ..ok.clone()
        }),
        "k_values"
    );
    let (mm, _) = wing.dlm_modal_model(&ok).unwrap();
    mm.validate().unwrap();
    assert_eq!(mm.k, ok.k_values);
    assert_eq!(mm.names, wing.coordinate_names());
}

/// The two-dimensional limit: the steady generalized forces of long wings tend to strip
/// theory's (Theodorsen at k = 0, lift slope 2π), from below (tip loss), with a deficit of
/// order c/s — the tip region where the load falls to zero is a few chords wide whatever
/// the span (a lifting-surface result; Prandtl's lifting line, singular at a tip loaded as
/// these tip-heavy modes load it, is no reference here). Lift on the first bending mode
/// due to the first torsion mode, and the first torsion mode's moment on itself, for
/// semi-span / chord 5, 20, 40: below 1, rising, the deficit times s/c bounded (1 to 5
/// chords), and the Richardson limit of the last two for s → ∞ (deficit ∝ 1/s),
/// `2 r(40) − r(20)`, within 3 % of 1.
#[test]
fn long_wings_tend_to_strip_theory_at_k0() {
    let mut ratios = Vec::new();
    for s_over_c in [5.0, 20.0, 40.0] {
        let seg = WingSegment {
            length: s_over_c * GOLAND_SEGMENT.chord,
            ..GOLAND_SEGMENT
        };
        let wing = Wing::new(WingParams::uniform(seg, 1, 1)).unwrap();
        let lat = wing.lattice(4, 40).unwrap();
        let q = wing.dlm_gaf(&lat, 0.0, 0.0).unwrap();
        let qs = wing.gaf(0.0);
        let lift = q[(0, 1)].re / qs[(0, 1)].re;
        let moment = q[(1, 1)].re / qs[(1, 1)].re;
        ratios.push((s_over_c, lift, moment));
    }
    for w in ratios.windows(2) {
        assert!(w[1].1 > w[0].1 && w[1].2 > w[0].2, "{ratios:?}");
    }
    for &(s_over_c, lift, moment) in &ratios {
        for r in [lift, moment] {
            assert!(r > 0.0 && r < 1.0, "{ratios:?}");
            if s_over_c >= 20.0 {
                let chords = (1.0 - r) * s_over_c;
                assert!((1.0..5.0).contains(&chords), "{ratios:?}");
            }
        }
    }
    let (r20, r40) = (ratios[1], ratios[2]);
    for limit in [2.0 * r40.1 - r20.1, 2.0 * r40.2 - r20.2] {
        assert!((limit - 1.0).abs() < 0.03, "limit {limit}: {ratios:?}");
    }
}
