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

/// The implementation before the halvings shared their powers and the work buffers (Higham
/// 2005, Algorithm 2.3, one call per level), kept as the bit-for-bit reference of
/// [`expm`] and [`expm_halvings`].
mod reference {
    use faer::linalg::solvers::Solve;
    use faer::{Mat, MatRef};
    use henon::norm1;

    const THETA: [(usize, f64); 5] = [
        (3, 1.495585217958292e-2),
        (5, 2.53939833006323e-1),
        (7, 9.504178996162932e-1),
        (9, 2.097847961257068e0),
        (13, 5.371920351148152e0),
    ];

    fn b(m: usize) -> Vec<f64> {
        match m {
            3 => vec![120.0, 60.0, 12.0, 1.0],
            5 => vec![30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
            7 => vec![
                17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
            ],
            9 => vec![
                17643225600.0,
                8821612800.0,
                2075673600.0,
                302702400.0,
                30270240.0,
                2162160.0,
                110880.0,
                3960.0,
                90.0,
                1.0,
            ],
            _ => vec![
                64764752532480000.0,
                32382376266240000.0,
                7771770303897600.0,
                1187353796428800.0,
                129060195264000.0,
                10559470521600.0,
                670442572800.0,
                33522128640.0,
                1323241920.0,
                40840800.0,
                960960.0,
                16380.0,
                182.0,
                1.0,
            ],
        }
    }

    /// `Σ c_i M_i` term by term (`None` = identity): one multiply and one add per entry.
    fn combine(n: usize, terms: &[(f64, Option<&Mat<f64>>)]) -> Mat<f64> {
        let mut out = Mat::<f64>::zeros(n, n);
        for &(c, m) in terms {
            match m {
                Some(m) => {
                    for j in 0..n {
                        for i in 0..n {
                            out[(i, j)] += c * m[(i, j)];
                        }
                    }
                }
                None => {
                    for i in 0..n {
                        out[(i, i)] += c;
                    }
                }
            }
        }
        out
    }

    fn solve_pade(u: &Mat<f64>, v: &Mat<f64>) -> Mat<f64> {
        let p = v + u;
        let q = v - u;
        q.partial_piv_lu().solve(&p)
    }

    pub fn expm(a: MatRef<'_, f64>) -> Mat<f64> {
        let n = a.nrows();
        let norm = norm1(a);
        let a = a.to_owned();
        let a2 = &a * &a;
        for &(m, theta) in &THETA[..4] {
            if norm <= theta {
                let b = b(m);
                let mut powers = vec![a2.clone()];
                for _ in 1..m / 2 {
                    let next = powers.last().map(|p| p * &a2).unwrap();
                    powers.push(next);
                }
                let mut u_terms: Vec<(f64, Option<&Mat<f64>>)> = vec![(b[1], None)];
                let mut v_terms: Vec<(f64, Option<&Mat<f64>>)> = vec![(b[0], None)];
                for (k, p) in powers.iter().enumerate() {
                    u_terms.push((b[2 * k + 3], Some(p)));
                    v_terms.push((b[2 * k + 2], Some(p)));
                }
                let u = &a * combine(n, &u_terms);
                let v = combine(n, &v_terms);
                return solve_pade(&u, &v);
            }
        }
        let theta13 = THETA[4].1;
        let s = if norm > theta13 {
            (norm / theta13).log2().ceil().max(0.0) as i32
        } else {
            0
        };
        let scale = 2f64.powi(-s);
        let a1 = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale);
        let a2 = Mat::from_fn(n, n, |i, j| a2[(i, j)] * scale * scale);
        let a4 = &a2 * &a2;
        let a6 = &a2 * &a4;
        let b = b(13);
        let inner_u = combine(
            n,
            &[(b[13], Some(&a6)), (b[11], Some(&a4)), (b[9], Some(&a2))],
        );
        let tail_u = combine(
            n,
            &[
                (b[7], Some(&a6)),
                (b[5], Some(&a4)),
                (b[3], Some(&a2)),
                (b[1], None),
            ],
        );
        let u = &a1 * (&a6 * &inner_u + &tail_u);
        let inner_v = combine(
            n,
            &[(b[12], Some(&a6)), (b[10], Some(&a4)), (b[8], Some(&a2))],
        );
        let tail_v = combine(
            n,
            &[
                (b[6], Some(&a6)),
                (b[4], Some(&a4)),
                (b[2], Some(&a2)),
                (b[0], None),
            ],
        );
        let v = &a6 * &inner_v + &tail_v;
        let mut r = solve_pade(&u, &v);
        for _ in 0..s {
            r = &r * &r;
        }
        r
    }
}

/// A deterministic pseudo-random matrix (xorshift), entries in `[-1, 1)` times `scale`, with
/// a stronger diagonal `diag` (a damped system) and every `zero_every`-th entry zero (the
/// sparsity of an augmented matrix).
fn sample(n: usize, seed: u64, scale: f64, diag: f64, zero_every: usize) -> Mat<f64> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    Mat::from_fn(n, n, |i, j| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let u = (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
        if zero_every > 0 && (i * n + j).is_multiple_of(zero_every) && i != j {
            0.0
        } else {
            u * scale + if i == j { diag } else { 0.0 }
        }
    })
}

fn assert_same_bits(got: &Mat<f64>, want: &Mat<f64>, what: &str) {
    assert_eq!(
        (got.nrows(), got.ncols()),
        (want.nrows(), want.ncols()),
        "{what}"
    );
    for j in 0..want.ncols() {
        for i in 0..want.nrows() {
            assert_eq!(
                got[(i, j)].to_bits(),
                want[(i, j)].to_bits(),
                "{what}: entry ({i}, {j}): {} against {}",
                got[(i, j)],
                want[(i, j)]
            );
        }
    }
}

#[test]
fn expm_and_halvings_equal_the_reference_bit_for_bit() {
    // Sizes of the models here (a few states, A1's 28 augmented, a wing's ~40), norms over
    // every Padé degree and 0–8 squarings, levels past the squarings down to degree 3.
    let mut cases = 0;
    for (k, &n) in [1usize, 2, 5, 9, 27, 28, 37].iter().enumerate() {
        for (l, &norm) in [1e-3, 0.2, 0.8, 1.9, 3.0, 5.0, 9.0, 40.0, 300.0, 600.0]
            .iter()
            .enumerate()
        {
            for rep in 0..2 {
                let seed = (k * 31 + l + 1000 * rep) as u64;
                let raw = sample(n, seed, 1.0, -0.5, 5);
                let f = norm / norm1(raw.as_ref()).max(f64::MIN_POSITIVE);
                let a = Mat::from_fn(n, n, |i, j| raw[(i, j)] * f);
                assert_same_bits(
                    &expm(a.as_ref()).unwrap(),
                    &reference::expm(a.as_ref()),
                    "expm",
                );
                let levels = ((norm1(a.as_ref()) / 0.25).log2().ceil().max(0.0) as usize).min(14);
                for lv in [0, levels / 2, levels] {
                    let all = expm_halvings(a.as_ref(), lv).unwrap();
                    assert_eq!(all.len(), lv + 1);
                    for (m, e) in all.iter().enumerate() {
                        let scale = 2f64.powi(-(m as i32));
                        let am = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale);
                        let what = format!("n = {n}, ‖A‖₁ = {norm}, levels {lv}, level {m}");
                        assert_same_bits(e, &reference::expm(am.as_ref()), &what);
                        cases += 1;
                    }
                }
            }
        }
    }
    assert!(cases > 300, "{cases}");
}
