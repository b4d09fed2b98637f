//! Switching and observed surfaces `x_k = c` and `w·x = c`: value, rate, projection and the
//! typed errors of bad surfaces.

use henon::{HenonError, Surface};

#[test]
fn coordinate_and_linear_surfaces_agree_for_unit_normal() {
    let a = Surface::coordinate(1, 0.5).unwrap();
    let b = Surface::linear(vec![0.0, 1.0, 0.0], 0.5).unwrap();
    let x = [3.0, 0.25, -1.0];
    assert_eq!(a.value(&x), b.value(&x));
    assert_eq!(a.rate(&x), b.rate(&x));
    let mut y = [1.0, 2.0, 3.0];
    b.project(&mut y);
    assert!(b.value(&y).abs() < 1e-15);
    assert_eq!(y[0], 1.0);
}

#[test]
fn bad_surfaces_are_rejected_with_the_field() {
    assert!(matches!(
        Surface::coordinate(0, f64::NAN),
        Err(HenonError::OutOfRange {
            field: "surface offset c",
            ..
        })
    ));
    assert!(Surface::linear(vec![0.0, 0.0], 1.0).is_err());
    let s = Surface::coordinate(3, 0.0).unwrap();
    assert!(matches!(
        s.check_dimension("surface", 2),
        Err(HenonError::IndexOutOfRange { value: 3, .. })
    ));
}
