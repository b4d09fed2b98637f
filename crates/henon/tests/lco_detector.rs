//! The LCO detector on given sequences of extremes (thesis Eq. 15): packages a multiple of the
//! detected number of extremes per period, no false LCO on decaying motion.

use henon::{package_distance, HenonError, LcoDetector, LcoReport, LcoSettings};

fn feed(det: &mut LcoDetector, pattern: &[f64], dt: f64, n: usize) -> Option<(usize, LcoReport)> {
    for i in 0..n {
        if let Some(r) = det.push(i as f64 * dt, pattern[i % pattern.len()]) {
            return Some((i, r));
        }
    }
    None
}

#[test]
fn two_extremes_per_period_detected_after_four_packages() {
    let mut det = LcoDetector::new(LcoSettings::new(0, 0));
    let (i, r) = feed(&mut det, &[1.0, -1.0], 0.5, 1000).unwrap();
    assert_eq!(i + 1, 4 * 50);
    assert_eq!(r.extremes_per_period, 2);
    assert_eq!(r.package_len, 50);
    assert!((r.period - 1.0).abs() < 1e-12 && (r.frequency - 1.0).abs() < 1e-12);
    assert_eq!((r.max, r.min), (1.0, -1.0));
}

#[test]
fn period_of_three_extremes_uses_a_package_multiple_of_three() {
    // 50 is not a multiple of 3: naive 50-packages of this periodic sequence never agree.
    let pattern = [0.9, -0.4, 0.6];
    let naive: Vec<f64> = (0..200).map(|i| pattern[i % 3]).collect();
    assert!(package_distance(&naive[0..50], &naive[50..100]) > 1.0);
    let mut det = LcoDetector::new(LcoSettings::new(0, 0));
    let (i, r) = feed(&mut det, &pattern, 1.0, 1000).unwrap();
    assert_eq!(r.extremes_per_period, 3);
    assert_eq!(r.package_len, 51);
    assert_eq!(i + 1, 4 * 51);
    assert!((r.period - 3.0).abs() < 1e-12);
}

#[test]
fn period_doubled_sequence_is_not_reported_with_half_the_period() {
    let pattern = [1.0, -1.0, 0.8, -0.8];
    let mut det = LcoDetector::new(LcoSettings::new(0, 0));
    let (_, r) = feed(&mut det, &pattern, 1.0, 2000).unwrap();
    assert_eq!(r.extremes_per_period, 4);
    assert_eq!(r.package_len, 52);
}

#[test]
fn decaying_or_vanishing_extremes_are_not_an_lco() {
    let mut det = LcoDetector::new(LcoSettings::new(0, 0));
    for i in 0..5000 {
        let a = 0.99f64.powi(i);
        let v = if i % 2 == 0 { a } else { -a };
        assert!(
            det.push(i as f64, v).is_none(),
            "false LCO at extreme {i} (amplitude {a:e})"
        );
    }
    let mut det = LcoDetector::new(LcoSettings::new(0, 0));
    assert!(feed(&mut det, &[1e-12, -1e-12], 1.0, 1000).is_none());
}

#[test]
fn invalid_settings_name_the_field() {
    let s = LcoSettings::new(0, 0);
    assert!(matches!(
        s.clone().with_package_len(0),
        Err(HenonError::IndexOutOfRange {
            field: "package_len",
            ..
        })
    ));
    assert!(matches!(
        s.clone().with_tolerance(f64::NAN),
        Err(HenonError::OutOfRange {
            field: "lco tolerance",
            ..
        })
    ));
    assert!(s.with_identical_packages(1).is_err());
}
