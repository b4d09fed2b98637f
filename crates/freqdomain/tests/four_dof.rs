//! The classic ELT on the 4-DOF section A3 (thesis §4.1.2 applied to Table 2's A3, §5.3.3) with
//! freeplay on the tab γ (DOF 3): it runs on a 4-DOF model, every point maps to an amplitude
//! by Eq. 16, and as `p → 1` the linear equivalent system tends to the nominal one, so the
//! destabilising crossing of the flutter mode tends to the nominal flutter speed (Table 5:
//! 24.81 m/s).

use aeromodel::{AeroConfig, Preset, TypicalSection};
use dynsys::{AeroelasticModel, Direction, SweepSettings};
use freqdomain::{amplitude_ratio, classic_elt, EltSettings};

#[test]
fn a3_tab_freeplay_elt_recovers_the_nominal_flutter_speed_as_p_tends_to_1() {
    let m = AeroelasticModel::from_section(
        &TypicalSection::new(Preset::A3.params()).unwrap(),
        &AeroConfig::default(),
    )
    .unwrap();
    assert_eq!(m.n_phys(), 4);
    let sweep = SweepSettings::new(0.5, 35.0, 70);
    let nominal = m.flutter_analysis(&sweep, 1e-6).unwrap();
    let vf = nominal.flutter().unwrap();
    assert!((vf.speed - 24.81).abs() < 0.05, "A3 V_F = {}", vf.speed);
    let ps = vec![0.3, 0.6, 0.9, 0.99, 0.999];
    let elt = classic_elt(
        &m,
        &EltSettings {
            p_values: ps.clone(),
            parallel: false,
            ..EltSettings::new(3, sweep)
        },
    )
    .unwrap();
    assert_eq!(elt.per_p.len(), ps.len());
    assert!(!elt.branches.is_empty());
    for q in elt.points() {
        assert_eq!(q.u1_over_delta, amplitude_ratio(q.p).unwrap());
        assert!(q.speed.is_finite() && q.freq_hz > 0.0 && q.dg_dp.is_finite());
    }
    // The destabilising crossing of the flutter mode (nearest V_F in speed and frequency) at
    // each p near 1: its distance to V_F falls with 1 − p and is tiny at p = 0.999.
    let gap: Vec<f64> = elt.per_p[2..]
        .iter()
        .map(|pts| {
            pts.iter()
                .filter(|q| {
                    q.direction == Direction::Destabilising
                        && (q.freq_hz - vf.freq_hz).abs() < 0.1 * vf.freq_hz
                })
                .map(|q| (q.speed - vf.speed).abs())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    assert!(gap[0] > gap[1] && gap[1] > gap[2], "{gap:?}");
    assert!(gap[2] < 0.02, "|V(p = 0.999) − V_F| = {} m/s", gap[2]);
}
