//! The matrix exponential (Higham 2005, Algorithm 2.3) against closed forms, and its halvings
//! against separate calls.

use faer::Mat;
use henon::{expm, expm_halvings, norm1, HenonError};

/// `θ₁₃` of Higham (2005), Table 2.3: the largest 1-norm the `[13/13]` Padé approximant takes
/// without scaling (a matrix above `4 θ₁₃` needs at least two squarings).
const THETA_13: f64 = 5.371920351148152;

fn max_rel_err(got: &Mat<f64>, want: &Mat<f64>) -> f64 {
    let scale = norm1(want.as_ref()).max(f64::MIN_POSITIVE);
    let mut e: f64 = 0.0;
    for j in 0..want.ncols() {
        for i in 0..want.nrows() {
            e = e.max((got[(i, j)] - want[(i, j)]).abs());
        }
    }
    e / scale
}

#[test]
fn rotation_generator_gives_rotation_for_all_pade_degrees() {
    // e^{[[0, θ], [−θ, 0]]} = [[cos θ, sin θ], [−sin θ, cos θ]]; θ spans every branch.
    for &theta in &[1e-3, 0.1, 0.5, 1.5, 4.0, 30.0, 200.0] {
        let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => theta,
            (1, 0) => -theta,
            _ => 0.0,
        });
        let e = expm(a.as_ref()).unwrap();
        let want = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 0) | (1, 1) => theta.cos(),
            (0, 1) => theta.sin(),
            _ => -theta.sin(),
        });
        // Relative error grows like θ·u for the rotation (conditioning of e^A at large θ).
        let tol = 1e-14 * theta.max(1.0);
        let err = max_rel_err(&e, &want);
        assert!(err < tol, "θ = {theta}: error {err:e}");
    }
}

#[test]
fn nilpotent_matrix_gives_finite_taylor_sum() {
    // Strictly upper triangular N (N^4 = 0): e^N = I + N + N²/2 + N³/6.
    let nmat = Mat::from_fn(
        4,
        4,
        |i, j| if j > i { (1 + i + j) as f64 * 0.7 } else { 0.0 },
    );
    let n2 = &nmat * &nmat;
    let n3 = &n2 * &nmat;
    let want = Mat::from_fn(4, 4, |i, j| {
        (if i == j { 1.0 } else { 0.0 }) + nmat[(i, j)] + n2[(i, j)] / 2.0 + n3[(i, j)] / 6.0
    });
    let err = max_rel_err(&expm(nmat.as_ref()).unwrap(), &want);
    assert!(err < 1e-14, "error {err:e}");
}

#[test]
fn diagonal_matrix_gives_scalar_exponentials() {
    let d = [-20.0, -1.0, 0.0, 1e-4, 0.3, 2.5, 7.0];
    let a = Mat::from_fn(d.len(), d.len(), |i, j| if i == j { d[i] } else { 0.0 });
    let e = expm(a.as_ref()).unwrap();
    for (i, di) in d.iter().enumerate() {
        let rel = (e[(i, i)] - di.exp()).abs() / di.exp();
        // The relative condition number of e^x is |x|: allow a few ulps times max(1, |x|).
        let tol = 1e-14 * di.abs().max(1.0);
        assert!(rel < tol, "d = {di}: relative error {rel:e}");
        for j in 0..d.len() {
            if j != i {
                assert_eq!(e[(i, j)], 0.0);
            }
        }
    }
}

#[test]
fn singular_augmented_matrix_gives_affine_flow() {
    // ẋ = b (A = 0): e^{[[0, b], [0, 0]] t} = [[1, b t], [0, 1]], no inverse of A needed.
    let t = 3.0;
    let aug = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 2.0 * t } else { 0.0 });
    let e = expm(aug.as_ref()).unwrap();
    assert!((e[(0, 0)] - 1.0).abs() < 1e-15 && (e[(1, 1)] - 1.0).abs() < 1e-15);
    assert!((e[(0, 1)] - 6.0).abs() < 6.0 * 1e-15);
    assert_eq!(e[(1, 0)], 0.0);
}

#[test]
fn halvings_equal_separate_calls_bit_for_bit() {
    // Several squarings: shared levels, the recomputed Padé level and separate
    // small-norm levels.
    let a = Mat::from_fn(6, 6, |i, j| {
        ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { -20.0 } else { 0.0 }
    });
    assert!(norm1(a.as_ref()) > 4.0 * THETA_13);
    let levels = 9;
    let all = expm_halvings(a.as_ref(), levels).unwrap();
    assert_eq!(all.len(), levels + 1);
    for (m, e) in all.iter().enumerate() {
        let scale = 2f64.powi(-(m as i32));
        let am = Mat::from_fn(6, 6, |i, j| a[(i, j)] * scale);
        let want = expm(am.as_ref()).unwrap();
        for j in 0..6 {
            for i in 0..6 {
                assert_eq!(e[(i, j)].to_bits(), want[(i, j)].to_bits(), "level {m}");
            }
        }
    }
}

#[test]
fn non_square_and_non_finite_arguments_are_errors() {
    assert!(matches!(
        expm(Mat::<f64>::zeros(2, 3).as_ref()),
        Err(HenonError::DimensionMismatch { .. })
    ));
    let a = Mat::from_fn(2, 2, |i, _| if i == 0 { f64::NAN } else { 0.0 });
    assert!(matches!(
        expm(a.as_ref()),
        Err(HenonError::NonFinite { .. })
    ));
    let big = Mat::from_fn(1, 1, |_, _| 1e6);
    assert!(matches!(
        expm(big.as_ref()),
        Err(HenonError::ExpmNotFinite { .. })
    ));
}
