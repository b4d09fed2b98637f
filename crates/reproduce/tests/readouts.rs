//! The read-outs shared by the `ch3` and `ch5` targets: runs, monotonicity, fractions, flags.

use reproduce::readouts::{flag, fraction, longest_run, monotone};

#[test]
fn runs_monotonicity_and_fractions() {
    assert_eq!(
        longest_run(&[true, false, true, true, false, true, true]),
        Some(2..4)
    );
    assert_eq!(longest_run(&[false, false]), None);
    assert_eq!(longest_run(&[true, true]), Some(0..2));
    assert!(monotone(&[3.0, 2.0, 2.0, 1.0], true, 0.0));
    assert!(!monotone(&[3.0, 2.0, 2.5], true, 0.1));
    assert!(monotone(&[1.0, 2.0], false, 0.0));
    assert!(!monotone(&[1.0], false, 0.0));
    assert_eq!(fraction([true, false, true, true]), 0.75);
    assert_eq!(fraction(std::iter::empty()), 0.0);
    assert_eq!(flag(true), 1.0);
}
