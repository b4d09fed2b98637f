//! V-g-f sweeps with MAC mode tracking (thesis §4.1.2) and their settings' typed errors.

use dynsys::{vgf_sweep, DynError, SweepSettings};
use faer::Mat;

/// Two uncoupled damped oscillators whose frequencies cross at V = 5:
/// ω₁ = 10 (g < 0 fixed), ω₂ = 5 + V (g growing). Sorting by frequency would swap them at
/// V = 5; MAC tracking must keep each branch's damping smooth.
#[test]
fn tracking_survives_a_frequency_crossing() {
    let system = |v: f64| -> Result<Mat<f64>, DynError> {
        let mut a = Mat::<f64>::zeros(4, 4);
        let (w1, z1) = (10.0, 0.05);
        let (w2, z2) = (5.0 + v, 0.02 - 0.004 * v);
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -w1 * w1;
        a[(1, 1)] = -2.0 * z1 * w1;
        a[(2, 3)] = 1.0;
        a[(3, 2)] = -w2 * w2;
        a[(3, 3)] = -2.0 * z2 * w2;
        Ok(a)
    };
    let sweep = vgf_sweep(system, &SweepSettings::new(0.0, 10.0, 41)).unwrap();
    assert_eq!(
        sweep.branches.len(),
        2,
        "{:?}",
        sweep
            .branches
            .iter()
            .map(|b| b.points.len())
            .collect::<Vec<_>>()
    );
    for b in &sweep.branches {
        assert_eq!(b.points.first().unwrap().speed, 0.0);
        assert_eq!(b.points.last().unwrap().speed, 10.0);
        let f0 = b.points[0].freq_hz;
        let constant = b.points.iter().all(|p| (p.freq_hz - f0).abs() < 1e-9);
        if constant {
            assert!(b.points.iter().all(|p| (p.g + 0.05).abs() < 1e-9));
        } else {
            // The moving mode: damping follows ζ₂(V) all along, through the crossing.
            for p in &b.points {
                let z2 = 0.02 - 0.004 * p.speed;
                assert!(
                    (p.g + z2).abs() < 1e-9,
                    "V={} g={} expected {}",
                    p.speed,
                    p.g,
                    -z2
                );
            }
        }
    }
}

#[test]
fn bad_settings_name_their_field() {
    let s = SweepSettings::new(5.0, 1.0, 10);
    assert!(matches!(s.validate(), Err(DynError::OutOfRange { field, .. }) if field == "v_max"));
    let s = SweepSettings::new(-1.0, 1.0, 10);
    assert!(matches!(s.validate(), Err(DynError::OutOfRange { field, .. }) if field == "v_min"));
    let s = SweepSettings::new(0.0, 1.0, 1);
    assert!(matches!(s.validate(), Err(DynError::OutOfRange { field, .. }) if field == "n_points"));
}
