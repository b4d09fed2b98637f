//! The helpers of the `integration` target: admissible steps, the log-log slope, the step for
//! an error, the relative RMS difference and upward zero crossings.

use reproduce::integration::{
    admissible, dt_for_error, loglog_slope, rms_rel, upward_zero_crossings, Run,
};

#[test]
fn admissible_steps_divide_the_sample_spacing() {
    assert_eq!(admissible(1e-3), 1e-3);
    assert_eq!(admissible(5.6e-4), 5e-4);
    assert_eq!(admissible(1e-5), 1e-5);
    assert!((admissible(5.6e-3) - 5e-3).abs() < 1e-15);
    assert!((admissible(3.16e-3) - 4e-3).abs() < 1e-15);
}

#[test]
fn slope_and_crossing_helpers() {
    let pts: Vec<(f64, f64)> = [1e-3, 5e-4, 1e-4]
        .iter()
        .map(|&d| (d, 3.0 * d * d))
        .collect();
    assert!((loglog_slope(&pts).unwrap() - 2.0).abs() < 1e-12);
    let (d, extra) = dt_for_error(&pts, 3.0 * 2.5e-4 * 2.5e-4).unwrap();
    assert!(!extra && (d / 2.5e-4 - 1.0).abs() < 1e-12);
    let (d, extra) = dt_for_error(&pts, 3.0 * 5e-5 * 5e-5).unwrap();
    assert!(extra && (d / 5e-5 - 1.0).abs() < 1e-12);
    let run = |s: Vec<(f64, f64)>| Run {
        samples: s,
        seconds: 0.0,
        steps: 0,
        stopped_early: false,
    };
    let a = run(vec![(0.0, 1.0), (1e-3, 2.0), (2e-3, 0.0)]);
    let b = run(vec![(0.0, 1.0), (2e-3, 1.0)]);
    assert!((rms_rel(&a, &b).unwrap() - 0.5f64.sqrt()).abs() < 1e-15);
    let s = [(0.0, -1.0), (1.0, 1.0), (2.0, -1.0), (3.0, 3.0)];
    assert_eq!(upward_zero_crossings(&s), vec![0.5, 2.25]);
}
