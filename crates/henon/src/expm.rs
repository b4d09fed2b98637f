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
    let (mut chain, _) = expm_chain(a)?;
    chain.truncate(1);
    Ok(chain.pop().unwrap_or_else(|| Mat::zeros(0, 0)))
}

/// Smallest nonzero `|A_ij| 2^-m` for which a level `m` takes its even powers from the
/// chain's by scaling: every intermediate of the products up to `A⁸` is then a multiple of
/// at least `(2^-75 · 2^-52)⁸ = 2^-1016`, a normal number, so no product rounds differently
/// at the finer scale (a scaling by a power of two is exact away from the subnormals).
const MIN_SCALED_ENTRY: f64 = 2.646977960169689e-23; // 2^-75

/// `e^{A/2^m}` for `m = 0..=levels`, each equal bit for bit to [`expm`]`(A/2^m)` (Higham
/// 2005, Algorithm 2.3), at a fraction of the cost of separate calls.
///
/// # Errors
/// As [`expm`]: a non-square or non-finite `A`, or an exponential that overflows.
///
/// Why: the exact propagator caches all these halvings, and separate calls repeat the same
/// work. For `‖A/2^m‖₁ > θ₁₃`, Algorithm 2.3 applied to `A/2^m` scales by `2^-(s−m)` to the
/// same Padé argument `A/2^s` (powers of two scale exactly), so those levels are the
/// intermediate squarings of `expm(A)`. Level `s` is the chain's unsquared Padé value
/// itself where a separate call takes the same degree 13 (`θ₉ < ‖A/2^s‖₁ ≤ θ₁₃`). The
/// levels past it (small norms, low degrees) need their own Padé approximant, but not their
/// own powers: `(A/2^m)^{2k}` is the chain's `(A/2^s)^{2k}` times `2^{-2k(m−s)}`, exactly,
/// so only the products that combine the powers and the solve are per level. A1 (28×28,
/// ‖M Δt‖₁ ≈ 40, levels 0–5, three shared): 15 matrix products and 3 solves per region
/// instead of 26 and 4.
pub fn expm_halvings(a: MatRef<'_, f64>, levels: usize) -> Result<Vec<Mat<f64>>, HenonError> {
    let (mut chain, mut powers) = expm_chain(a)?;
    let n = a.nrows();
    // `chain[s]` is the unsquared Padé value.
    let s = chain.len().saturating_sub(1);
    let amin = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .map(|(i, j)| a[(i, j)].abs())
        .filter(|v| *v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let scaled_ok = |m: usize| amin * 2f64.powi(-(m as i32)) >= MIN_SCALED_ENTRY;
    if s <= levels {
        let keep = n > 0 && scaled_ok(s) && {
            // A separate call at level s: the same degree and no squaring.
            let ns = norm1(a) * 2f64.powi(-(s as i32));
            s == 0 || (ns > THETA[3].1 && ns <= THETA[4].1)
        };
        if !keep {
            chain.truncate(s);
        }
    } else {
        chain.truncate(levels + 1);
    }
    for m in chain.len()..=levels {
        let scale = 2f64.powi(-(m as i32));
        let am = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale);
        let e = match powers.as_mut() {
            Some(p) if m >= p.s && scaled_ok(m) => level_expm(am.as_ref(), p, m - p.s)?,
            _ => expm(am.as_ref())?,
        };
        chain.push(e);
    }
    Ok(chain)
}

/// The even powers of the chain's Padé argument `B = A/2^s`, each computed by the same
/// products, in the same order, as a separate [`expm`] of `B` computes its own: `a2 = B²`,
/// `a4 = a2 a2`, and `a6 = a2 a4` for degree 13 but `a6 = a4 a2`, `a8 = a6 a2` for the lower
/// degrees (the order of a product's factors changes its rounding).
struct Powers {
    s: usize,
    a2: Mat<f64>,
    a4: Option<Mat<f64>>,
    a6_13: Option<Mat<f64>>,
    a6: Option<Mat<f64>>,
    a8: Option<Mat<f64>>,
}

impl Powers {
    /// Computes the powers degree `m` needs (13 or a lower one).
    fn ensure(&mut self, m: usize) {
        if m >= 5 && self.a4.is_none() {
            self.a4 = Some(&self.a2 * &self.a2);
        }
        let a4 = self.a4.as_ref();
        if m == 13 {
            if self.a6_13.is_none() {
                self.a6_13 = a4.map(|a4| &self.a2 * a4);
            }
            return;
        }
        if m >= 7 && self.a6.is_none() {
            self.a6 = a4.map(|a4| a4 * &self.a2);
        }
        if m >= 9 && self.a8.is_none() {
            self.a8 = self.a6.as_ref().map(|a6| a6 * &self.a2);
        }
    }
}

/// `p` times `f` entry by entry (`f` a power of two: exact).
fn scaled(p: &Mat<f64>, f: f64) -> Mat<f64> {
    Mat::from_fn(p.nrows(), p.ncols(), |i, j| p[(i, j)] * f)
}

/// [`expm`]`(am)` for `am = A/2^m`, `k = m − s` levels past the chain's Padé argument, its
/// powers scaled from `p`: bit for bit a separate call (the same degree from the same norm,
/// the same combinations and solve), without the separate call's products for the powers.
fn level_expm(am: MatRef<'_, f64>, p: &mut Powers, k: usize) -> Result<Mat<f64>, HenonError> {
    // The separate call's own copy (its layout, whatever the view's strides).
    let am = am.to_owned();
    let norm = norm1(am.as_ref());
    let f2 = 2f64.powi(-2 * k as i32);
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            p.ensure(m);
            let b = pade_coefficients(m);
            let src = [Some(&p.a2), p.a4.as_ref(), p.a6.as_ref(), p.a8.as_ref()];
            let powers: Vec<Mat<f64>> = (0..m / 2)
                .map(|i| scaled(src[i].expect("ensured"), f2.powi(i as i32 + 1)))
                .collect();
            return pade_low(am.as_ref(), &powers, b, norm);
        }
    }
    if norm > THETA[4].1 {
        // A separate call would scale and square: it is the reference.
        return expm(am.as_ref());
    }
    p.ensure(13);
    let a2 = scaled(&p.a2, f2);
    let a4 = scaled(p.a4.as_ref().expect("ensured"), f2 * f2);
    let a6 = scaled(p.a6_13.as_ref().expect("ensured"), f2 * f2 * f2);
    pade13(&am, &a2, &a4, &a6, norm)
}

/// `r_m(A)` of degree `m ≤ 9` from `A` and its even powers `A², A⁴, …` (`m/2` of them).
fn pade_low(
    a: MatRef<'_, f64>,
    powers: &[Mat<f64>],
    b: &[f64],
    norm: f64,
) -> Result<Mat<f64>, HenonError> {
    let n = a.nrows();
    // Odd powers go to U, even powers to V: r_m = (V − U)^{-1}(V + U).
    let mut u_terms: Vec<(f64, Option<&Mat<f64>>)> = vec![(b[1], None)];
    let mut v_terms: Vec<(f64, Option<&Mat<f64>>)> = vec![(b[0], None)];
    for (k, p) in powers.iter().enumerate() {
        u_terms.push((b[2 * k + 3], Some(p)));
        v_terms.push((b[2 * k + 2], Some(p)));
    }
    let u = a * combine(n, &u_terms);
    let v = combine(n, &v_terms);
    solve_pade(&u, &v, norm)
}

/// `r_13(A)` from `A` (already scaled) and `A², A⁴, A⁶`.
fn pade13(
    a1: &Mat<f64>,
    a2: &Mat<f64>,
    a4: &Mat<f64>,
    a6: &Mat<f64>,
    norm: f64,
) -> Result<Mat<f64>, HenonError> {
    let n = a1.nrows();
    let b = pade_coefficients(13);
    let inner_u = combine(n, &[(b[13], Some(a6)), (b[11], Some(a4)), (b[9], Some(a2))]);
    let tail_u = combine(
        n,
        &[
            (b[7], Some(a6)),
            (b[5], Some(a4)),
            (b[3], Some(a2)),
            (b[1], None),
        ],
    );
    let u = a1 * (a6 * &inner_u + &tail_u);
    let inner_v = combine(n, &[(b[12], Some(a6)), (b[10], Some(a4)), (b[8], Some(a2))]);
    let tail_v = combine(
        n,
        &[
            (b[6], Some(a6)),
            (b[4], Some(a4)),
            (b[2], Some(a2)),
            (b[0], None),
        ],
    );
    let v = a6 * &inner_v + &tail_v;
    solve_pade(&u, &v, norm)
}

/// `[e^A, e^{A/2}, …, e^{A/2^s}]` of Algorithm 2.3 (`s` = number of squarings; one element
/// when `A` needs no scaling), and the even powers of the Padé argument `A/2^s` (none for
/// the empty matrix).
fn expm_chain(a: MatRef<'_, f64>) -> Result<(Vec<Mat<f64>>, Option<Powers>), HenonError> {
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
        return Ok((vec![Mat::zeros(0, 0)], None));
    }
    let norm = norm1(a);
    let a = a.to_owned();
    let a2 = &a * &a;
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            let mut p = Powers {
                s: 0,
                a2,
                a4: None,
                a6_13: None,
                a6: None,
                a8: None,
            };
            p.ensure(m);
            let src = [Some(&p.a2), p.a4.as_ref(), p.a6.as_ref(), p.a8.as_ref()];
            let powers: Vec<Mat<f64>> = (0..m / 2)
                .map(|i| src[i].expect("ensured").clone())
                .collect();
            let r = pade_low(a.as_ref(), &powers, pade_coefficients(m), norm)?;
            return Ok((vec![r], Some(p)));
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
    let mut chain = vec![pade13(&a1, &a2, &a4, &a6, norm)?];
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
    let p = Powers {
        s: s as usize,
        a2,
        a4: Some(a4),
        a6_13: Some(a6),
        a6: None,
        a8: None,
    };
    Ok((chain, Some(p)))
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
