//! Matrix exponential by scaling and squaring with Padé approximants (Higham 2005), used by the
//! exact piecewise-linear propagator (thesis §3.1: each sub-linear region is affine,
//! `ẋ = A_r x + b_r`, so within a region `x(t) = e^{A t}` of the augmented matrix).
//!
//! faer 0.24 has no `expm`; this is Algorithm 2.3 of N. J. Higham, "The scaling and squaring
//! method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005):
//! Padé degree `m ∈ {3, 5, 7, 9, 13}` chosen from the 1-norm, `[13/13]` after scaling by `2^-s`,
//! then `s` squarings. The only dense kernels are faer's matmul and partial-pivoting LU.

use faer::linalg::solvers::Solve;
use faer::traits::pulp::{Arch, Simd, WithSimd};
use faer::{Mat, MatRef};

use crate::error::HenonError;
use crate::system::check_matrix_finite;

/// `θ_m` of Higham (2005), Table 2.3: largest 1-norm for which the `[m/m]` Padé approximant
/// has backward error below the unit roundoff `2^-53`.
const THETA: [(usize, f64); 5] = [
    (3, 1.495585217958292e-2),
    (5, 2.53939833006323e-1),
    (7, 9.504178996162932e-1),
    (9, 2.097847961257068e0),
    (13, 5.371920351148152e0),
];

/// Padé coefficients `b_0..b_m` of Higham (2005), Eq. (2.4)–(2.5).
fn pade_coefficients(m: usize) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[
            17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0,
        ],
        9 => &[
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
        _ => &[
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

/// Operator 1-norm (largest column sum of absolute values).
pub fn norm1(a: MatRef<'_, f64>) -> f64 {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// `Σ_i coef_i M_i` for matrices of equal size (`None` = identity), term by term in order.
/// By columns rather than `Mat::from_fn` with a closure per entry: the exact propagator's
/// setup calls this dozens of times, and the closure form was 5 % of an A1 run.
fn combine(n: usize, terms: &[(f64, Option<&Mat<f64>>)]) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(n, n);
    // Under the runtime SIMD dispatch: plain (baseline SSE2) loops run right after faer's
    // AVX-512 kernels were measured 5–10× slower than the same loop compiled for the wider
    // instruction set (an A1 orbit spent 17 % of its time here). The arithmetic per entry is
    // the same (one multiply, one add, in term order), so the result is bit for bit the same.
    Arch::new().dispatch(Combine {
        n,
        terms,
        out: &mut out,
    });
    out
}

struct Combine<'a> {
    n: usize,
    terms: &'a [(f64, Option<&'a Mat<f64>>)],
    out: &'a mut Mat<f64>,
}

impl WithSimd for Combine<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) {
        let n = self.n;
        for &(c, m) in self.terms {
            match m {
                Some(m) => {
                    for j in 0..n {
                        let src = m.col_as_slice(j);
                        for (o, v) in self.out.col_as_slice_mut(j).iter_mut().zip(src) {
                            *o += c * v;
                        }
                    }
                }
                None => {
                    for i in 0..n {
                        self.out[(i, i)] += c;
                    }
                }
            }
        }
    }
}

/// `e^A` of a square, finite matrix `A` (Higham 2005, Algorithm 2.3).
pub fn expm(a: MatRef<'_, f64>) -> Result<Mat<f64>, HenonError> {
    let mut chain = expm_chain(a)?;
    chain.truncate(1);
    Ok(chain.pop().unwrap_or_else(|| Mat::zeros(0, 0)))
}

/// `e^{A/2^m}` for `m = 0..=levels`, each equal bit for bit to [`expm`]`(A/2^m)` (Higham
/// 2005, Algorithm 2.3), at a fraction of the cost of separate calls.
///
/// # Errors
/// As [`expm`]: a non-square or non-finite `A`, or an exponential that overflows.
///
/// Why: the exact propagator caches all these halvings, and separate calls repeat the same
/// work. For `‖A/2^m‖₁ > θ₁₃`, Algorithm 2.3 applied to `A/2^m` scales by `2^-(s−m)` to the
/// same Padé argument `A/2^s` (powers of two scale exactly), so those levels are the
/// intermediate squarings of `expm(A)`; only the levels past `s` (small norms, low degrees)
/// need their own call. A1 (28×28, 11 levels, five shared): about half the setup time.
pub fn expm_halvings(a: MatRef<'_, f64>, levels: usize) -> Result<Vec<Mat<f64>>, HenonError> {
    let mut chain = expm_chain(a)?;
    // `chain[s]` is the unsquared Padé value, which a separate call may evaluate at a lower
    // degree: recompute it too.
    let shared = chain.len().saturating_sub(1).min(levels + 1);
    chain.truncate(shared);
    for m in shared..=levels {
        let scale = 2f64.powi(-(m as i32));
        let am = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale);
        chain.push(expm(am.as_ref())?);
    }
    Ok(chain)
}

/// `[e^A, e^{A/2}, …, e^{A/2^s}]` of Algorithm 2.3 (`s` = number of squarings; one element
/// when `A` needs no scaling).
fn expm_chain(a: MatRef<'_, f64>) -> Result<Vec<Mat<f64>>, HenonError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(HenonError::DimensionMismatch {
            field: "expm argument (columns)",
            expected: n,
            found: a.ncols(),
        });
    }
    check_matrix_finite("expm argument", a)?;
    if n == 0 {
        return Ok(vec![Mat::zeros(0, 0)]);
    }
    let norm = norm1(a);
    let a = a.to_owned();
    let a2 = &a * &a;
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            let b = pade_coefficients(m);
            // Odd powers go to U, even powers to V: r_m = (V − U)^{-1}(V + U).
            let mut powers = vec![a2.clone()];
            for _ in 1..m / 2 {
                let next = powers.last().map(|p| p * &a2).unwrap_or_else(|| a2.clone());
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
            return Ok(vec![solve_pade(&u, &v, norm)?]);
        }
    }
    // [13/13] after scaling so that ‖A/2^s‖₁ ≤ θ_13.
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
    let b = pade_coefficients(13);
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
    let mut chain = vec![solve_pade(&u, &v, norm)?];
    for _ in 0..s {
        let r = chain
            .last()
            .map(|r| r * r)
            .unwrap_or_else(|| Mat::zeros(n, n));
        if r.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
            return Err(HenonError::ExpmNotFinite { norm });
        }
        chain.push(r);
    }
    chain.reverse();
    Ok(chain)
}

fn solve_pade(u: &Mat<f64>, v: &Mat<f64>, norm: f64) -> Result<Mat<f64>, HenonError> {
    let p = v + u;
    let q = v - u;
    let r = q.partial_piv_lu().solve(&p);
    if r.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(HenonError::ExpmNotFinite { norm });
    }
    Ok(r)
}
