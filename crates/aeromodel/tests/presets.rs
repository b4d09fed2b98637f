//! The airfoils of Table 2 (src/presets.rs): the presets round to the printed stiffnesses.

use aeromodel::{ParamError, Preset};

/// Table 2 stiffnesses are the presets cut to the digits printed there. Every entry but
/// one is correctly rounded; A1/A3 `k_h = 2669.12` is the truncation of
/// `7.5122·(6π)² = 2669.1279`, so the check allows one unit in the last printed digit.
#[test]
fn presets_round_to_table2_stiffnesses() {
    for p in Preset::ALL {
        let k = p.params().stiffness();
        for (i, (&ours, &printed)) in k.iter().zip(p.table2_stiffness()).enumerate() {
            // One unit in the last printed digit: 2669.12 → 0.01, 1.0312 → 0.0001.
            let s = format!("{printed}");
            let decimals = s.split('.').nth(1).map_or(0, |d| d.len());
            let ulp = 10f64.powi(-(decimals as i32));
            assert!(
                (ours - printed).abs() < ulp,
                "{} k[{i}] = {ours} does not round to {printed}",
                p.name()
            );
        }
    }
}

#[test]
fn presets_are_valid_and_named() {
    for p in Preset::ALL {
        p.params().validate().unwrap();
        assert_eq!(Preset::from_name(&p.name().to_lowercase()).unwrap(), p);
    }
    assert!(matches!(
        Preset::from_name("A9"),
        Err(ParamError::UnknownPreset { .. })
    ));
}
