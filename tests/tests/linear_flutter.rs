//! Linear flutter results of the thesis through the public API (issue 2 acceptance):
//! A1 (Fig. 20), A2 (§4.3), A3 and its sub-linear systems (Table 5, §5.3.3).
//!
//! Tolerances: 0.5 % of the thesis value, except where shared/SPEC-NOTES.md documents why the
//! thesis' number is not reachable (Table 5's V_F2^γ; see docs/reproduction.md).

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Direction, FlutterAnalysis, SweepSettings};

fn model(p: Preset) -> AeroelasticModel {
    AeroelasticModel::from_section(
        &TypicalSection::new(p.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap()
}

fn analyse(m: &AeroelasticModel, v_max: f64) -> FlutterAnalysis {
    m.flutter_analysis(
        &SweepSettings::new(0.1, v_max, (v_max * 10.0) as usize),
        1e-6,
    )
    .unwrap()
}

fn close(ours: f64, thesis: f64, rel: f64, what: &str) {
    let d = (ours - thesis) / thesis;
    assert!(
        d.abs() <= rel,
        "{what}: ours {ours} vs thesis {thesis} ({:+.3} %)",
        100.0 * d
    );
}

#[test]
fn a1_flutter_matches_fig20() {
    let fa = analyse(&model(Preset::A1), 80.0);
    let f = fa.flutter().unwrap();
    close(f.speed, 47.09, 0.005, "A1 V_F");
    close(f.freq_hz, 5.62, 0.005, "A1 f_F");
    // With the default k ∈ [0, 2] grid there is no spurious low-speed crossing.
    assert_eq!(fa.crossings.len(), 1, "{:?}", fa.crossings);
    assert!(f.bracket <= 1e-6);
}

/// shared/SPEC-NOTES.md: A2's V_F comes out ≈ 0.3 % above 18.70 m/s even without RFA; 0.5 %.
#[test]
fn a2_flutter_matches_section_4_3() {
    let f = analyse(&model(Preset::A2), 40.0).flutter().unwrap().clone();
    close(f.speed, 18.70, 0.005, "A2 V_F");
    close(f.freq_hz, 4.99, 0.005, "A2 f_F");
}

#[test]
fn a3_and_its_sub_linear_systems_match_table5() {
    let a3 = model(Preset::A3);
    let f = analyse(&a3, 40.0).flutter().unwrap().clone();
    close(f.speed, 24.81, 0.005, "A3 V_F");
    close(f.freq_hz, 25.9, 0.005, "A3 f_F");
    let vf = f.speed;
    let sub = |d: &[usize]| {
        a3.with_zero_stiffness(d)
            .unwrap()
            .flutter_analysis(&SweepSettings::new(0.1, vf, 250), 1e-6)
            .unwrap()
    };
    // Inner of both: "–", no crossing (the system is unstable at every speed).
    let both = sub(&[2, 3]);
    assert!(both.crossings.is_empty(), "{:?}", both.crossings);
    assert!(both
        .sweep
        .branches
        .iter()
        .any(|b| b.points.iter().all(|p| p.g > 0.0)));
    let cs = sub(&[2]);
    assert_eq!(cs.crossings.len(), 1);
    close(cs.crossings[0].speed, 5.17, 0.005, "V_F1^beta");
    let tab = sub(&[3]);
    let dirs: Vec<_> = tab.crossings.iter().map(|c| c.direction).collect();
    assert_eq!(
        dirs,
        [
            Direction::Destabilising,
            Direction::Destabilising,
            Direction::Stabilising
        ]
    );
    close(tab.crossings[0].speed, 2.13, 0.005, "V_F1^gamma");
    close(tab.crossings[2].speed, 13.73, 0.005, "V_F3^gamma");
    // V_F2^γ sits at k ≈ 4, outside the fit grid; SPEC-NOTES: k_max = 2 puts it near 5.56.
    let v2 = tab.crossings[1].speed;
    assert!((v2 - 5.56).abs() < 0.01, "V_F2^gamma = {v2}");
    close(v2, 5.47, 0.02, "V_F2^gamma (grid-dependent)");
}

/// MGCS (§3.1.3) gives the same flutter speed as the physical model for n_tru = n_dof.
#[test]
fn mgcs_model_has_the_same_flutter_speed() {
    let phys = model(Preset::A1);
    let (mg, _) = phys.to_mgcs(2, 3, None).unwrap();
    let a = analyse(&phys, 60.0).flutter().unwrap().speed;
    let b = analyse(&mg, 60.0).flutter().unwrap().speed;
    assert!((a - b).abs() < 1e-5, "{a} vs {b}");
}

/// The exact Theodorsen flutter determinant (no RFA) confirms the stable Table 5 numbers and
/// shows that V_F2^γ is an artefact of the fit's grid: the same 23.8 Hz mode crosses at
/// ≈ 3.07 m/s with exact aerodynamics, and the RFA value walks towards it as k_max grows.
#[test]
fn exact_determinant_confirms_table5_except_vf2_gamma() {
    let s = TypicalSection::new(Preset::A3.params()).unwrap();
    let exact = |zero: &[usize]| {
        let mut k = s.stiffness();
        zero.iter().for_each(|&l| k[l] = 0.0);
        dynsys::exact_flutter_points(&s, 1.225, &k, 1e-3, 300.0, 4000).unwrap()
    };
    let near = |pts: &[dynsys::ExactFlutterPoint], f: f64| {
        pts.iter()
            .filter(|p| (p.freq_hz - f).abs() < 0.05 * f)
            .map(|p| p.speed)
            .collect::<Vec<_>>()
    };
    let nominal = exact(&[]);
    close(near(&nominal, 25.9)[0], 24.81, 0.005, "exact V_F");
    let cs = exact(&[2]);
    assert!(near(&cs, 2.88)
        .iter()
        .any(|&v| (v - 5.17).abs() / 5.17 < 0.005));
    let tab = exact(&[3]);
    assert!(near(&tab, 2.93)
        .iter()
        .any(|&v| (v - 2.13).abs() / 2.13 < 0.005));
    assert!(near(&tab, 3.36)
        .iter()
        .any(|&v| (v - 13.73).abs() / 13.73 < 0.005));
    let v2: Vec<_> = near(&tab, 23.7).into_iter().filter(|&v| v < 24.8).collect();
    assert_eq!(v2.len(), 1, "{v2:?}");
    assert!(v2[0] > 2.9 && v2[0] < 3.2, "exact V_F2^gamma = {}", v2[0]);
}
