//! Piecewise systems: the sign-table classifiers and the affine right-hand side `A x + b`.

use faer::Mat;
use henon::{intervals, sign_table, AffineSystem, HenonError, PiecewiseRhs, Side, Surface};

#[test]
fn interval_and_sign_table_classifiers() {
    let c = intervals();
    assert_eq!(c(&[Side::Below, Side::Below]), 0);
    assert_eq!(c(&[Side::Above, Side::Below]), 1);
    assert_eq!(c(&[Side::Above, Side::Above]), 2);
    let t = sign_table(vec![5, 6, 7, 8]);
    assert_eq!(t(&[Side::Below, Side::Above]), 7);
    assert_eq!(t(&[Side::Above, Side::Above]), 8);
}

#[test]
fn affine_rhs_is_a_x_plus_b_and_bad_shapes_are_errors() {
    let a = Mat::from_fn(2, 2, |i, j| (1 + i + 2 * j) as f64);
    let sys = AffineSystem::new(vec![(a, vec![1.0, -1.0])], vec![], intervals()).unwrap();
    let mut f = [0.0; 2];
    sys.rhs(0, 0.0, &[1.0, 2.0], &mut f);
    assert_eq!(f, [1.0 + 1.0 + 6.0, -1.0 + 2.0 + 8.0]);
    let err =
        AffineSystem::new(vec![(Mat::zeros(2, 3), vec![0.0; 2])], vec![], intervals()).unwrap_err();
    assert!(matches!(err, HenonError::DimensionMismatch { .. }));
    let err = AffineSystem::new(
        vec![(Mat::zeros(2, 2), vec![0.0; 2])],
        vec![Surface::coordinate(2, 0.0).unwrap()],
        intervals(),
    )
    .unwrap_err();
    assert!(matches!(err, HenonError::IndexOutOfRange { value: 2, .. }));
}
