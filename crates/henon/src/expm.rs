//! Matrix exponential by scaling and squaring with Padé approximants (Higham 2005), used by the
//! exact piecewise-linear propagator (thesis §3.1: each sub-linear region is affine,
//! `ẋ = A_r x + b_r`, so within a region `x(t) = e^{A t}` of the augmented matrix).
//!
//! faer 0.24 has no `expm`; this is Algorithm 2.3 of N. J. Higham, "The scaling and squaring
//! method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26 (2005):
//! Padé degree `m ∈ {3, 5, 7, 9, 13}` chosen from the 1-norm, `[13/13]` after scaling by `2^-s`,
//! then `s` squarings. The only dense kernels are faer's matmul and partial-pivoting LU.
//!
//! The intermediate matrices live in a per-thread work space ([`Work`], one per matrix size),
//! and the products, the LU factorisation and the solve write into it through faer's in-place
//! kernels (`matmul`, `lu_in_place`, `solve_in_place_with_conj`) with the arguments faer's
//! operators and `PartialPivLu` pass them (the global parallelism, the same layouts): the same
//! arithmetic, without the ~20 allocations of `n × n` matrices per call, which were about a
//! sixth of a continuation's time (glibc's `memalign` and its consolidations included).

use std::cell::RefCell;

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::linalg::matmul::matmul;
use faer::traits::pulp::{Arch, Simd, WithSimd};
use faer::{get_global_parallelism, Accum, Conj, Mat, MatRef};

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

/// `out = Σ_i coef_i M_i` for matrices of equal size (`None` = identity), term by term in
/// order. By columns rather than `Mat::from_fn` with a closure per entry: the exact
/// propagator's setup calls this dozens of times, and the closure form was 5 % of an A1 run.
fn combine_into(out: &mut Mat<f64>, terms: &[(f64, Option<&Mat<f64>>)]) {
    out.fill(0.0);
    // Under the runtime SIMD dispatch: plain (baseline SSE2) loops run right after faer's
    // AVX-512 kernels were measured 5–10× slower than the same loop compiled for the wider
    // instruction set (an A1 orbit spent 17 % of its time here). The arithmetic per entry is
    // the same (one multiply, one add, in term order), so the result is bit for bit the same.
    Arch::new().dispatch(Combine {
        n: out.nrows(),
        terms,
        out,
    });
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

/// `out = a b`: the call `&a * &b` makes, into `out` (faer's `Replace` does not read it).
fn mul_into(out: &mut Mat<f64>, a: &Mat<f64>, b: &Mat<f64>) {
    matmul(
        out.as_mut(),
        Accum::Replace,
        a.as_ref(),
        b.as_ref(),
        1.0,
        get_global_parallelism(),
    );
}

/// `out = f a` entry by entry.
fn scaled_into(out: &mut Mat<f64>, a: MatRef<'_, f64>, f: f64) {
    for j in 0..a.ncols() {
        let dst = out.col_as_slice_mut(j);
        match a.col(j).try_as_col_major() {
            Some(c) => {
                for (o, v) in dst.iter_mut().zip(c.as_slice()) {
                    *o = v * f;
                }
            }
            None => {
                for (i, o) in dst.iter_mut().enumerate() {
                    *o = a[(i, j)] * f;
                }
            }
        }
    }
}

/// The smallest nonzero `|a_ij|` (infinity for a zero matrix).
fn min_nonzero(a: MatRef<'_, f64>) -> f64 {
    let mut amin = f64::INFINITY;
    for j in 0..a.ncols() {
        let col = a.col(j);
        for i in 0..a.nrows() {
            let v = col[i].abs();
            if v > 0.0 && v < amin {
                amin = v;
            }
        }
    }
    amin
}

/// Whether an entry is infinite or NaN (without a branch per entry: the check runs on every
/// Padé value and squaring).
fn any_non_finite(a: &Mat<f64>) -> bool {
    (0..a.ncols()).any(|j| {
        a.col_as_slice(j)
            .iter()
            .fold(false, |bad, v| bad | !v.is_finite())
    })
}

/// The even powers of the Padé argument `B` (`A/2^s` of the chain), each computed by the same
/// products, in the same order, as a separate [`expm`] of `B` computes its own: `a2 = B²`,
/// `a4 = a2 a2`, and `a6_13 = a2 a4` for degree 13 but `a6 = a4 a2`, `a8 = a6 a2` for the
/// lower degrees (the order of a product's factors changes its rounding). Kept for the levels
/// past `s` of [`expm_halvings`], whose powers are these times powers of two.
struct Powers {
    s: usize,
    /// `B` itself.
    a1: Mat<f64>,
    a2: Mat<f64>,
    a4: Mat<f64>,
    a6_13: Mat<f64>,
    a6: Mat<f64>,
    a8: Mat<f64>,
    /// Which of `a4`, `a6_13`, `a6`, `a8` hold this argument's powers.
    have: [bool; 4],
}

impl Powers {
    /// Computes the powers degree `m` needs (13 or a lower one).
    fn ensure(&mut self, m: usize) {
        if m >= 5 && !self.have[0] {
            mul_into(&mut self.a4, &self.a2, &self.a2);
            self.have[0] = true;
        }
        if m == 13 {
            if !self.have[1] {
                mul_into(&mut self.a6_13, &self.a2, &self.a4);
                self.have[1] = true;
            }
            return;
        }
        if m >= 7 && !self.have[2] {
            mul_into(&mut self.a6, &self.a4, &self.a2);
            self.have[2] = true;
        }
        if m >= 9 && !self.have[3] {
            mul_into(&mut self.a8, &self.a6, &self.a2);
            self.have[3] = true;
        }
    }
}

/// The scratch matrices of one Padé evaluation and its solve.
struct Scratch {
    c1: Mat<f64>,
    c2: Mat<f64>,
    t: Mat<f64>,
    u: Mat<f64>,
    v: Mat<f64>,
    lu: Mat<f64>,
    lower: Mat<f64>,
    upper: Mat<f64>,
    /// A level's argument `A/2^m` and its scaled powers.
    am: Mat<f64>,
    l2: Mat<f64>,
    l4: Mat<f64>,
    l6: Mat<f64>,
    l8: Mat<f64>,
    /// The squarings of [`expm`] (only the last is returned).
    r: Mat<f64>,
    r2: Mat<f64>,
    fwd: Vec<usize>,
    bwd: Vec<usize>,
    mem: MemBuffer,
}

/// Every intermediate matrix of one size.
struct Work {
    n: usize,
    p: Powers,
    x: Scratch,
}

impl Work {
    fn new(n: usize) -> Self {
        let z = || Mat::<f64>::zeros(n, n);
        let par = get_global_parallelism();
        let req = StackReq::any_of(&[
            factor::lu_in_place_scratch::<usize, f64>(n, n, par, Default::default()),
            solve::solve_in_place_scratch::<usize, f64>(n, n, par),
        ]);
        Self {
            n,
            p: Powers {
                s: 0,
                a1: z(),
                a2: z(),
                a4: z(),
                a6_13: z(),
                a6: z(),
                a8: z(),
                have: [false; 4],
            },
            x: Scratch {
                c1: z(),
                c2: z(),
                t: z(),
                u: z(),
                v: z(),
                lu: z(),
                lower: z(),
                upper: z(),
                am: z(),
                l2: z(),
                l4: z(),
                l6: z(),
                l8: z(),
                r: z(),
                r2: z(),
                fwd: vec![0; n],
                bwd: vec![0; n],
                mem: MemBuffer::new(req),
            },
        }
    }
}

/// Work spaces kept per thread: the sizes of the matrices one thread exponentiates (the
/// exact propagator's `N + 1`, a Jacobian's `N`).
const MAX_WORKS: usize = 4;

thread_local! {
    static WORKS: RefCell<Vec<Work>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on this thread's work space of size `n` (a fresh one if it is in use).
fn with_work<R>(n: usize, f: impl FnOnce(&mut Work) -> R) -> R {
    WORKS.with(|cell| match cell.try_borrow_mut() {
        Ok(mut works) => {
            let i = match works.iter().position(|w| w.n == n) {
                Some(i) => i,
                None => {
                    if works.len() == MAX_WORKS {
                        works.remove(0);
                    }
                    works.push(Work::new(n));
                    works.len() - 1
                }
            };
            f(&mut works[i])
        }
        Err(_) => f(&mut Work::new(n)),
    })
}

/// `e^A` of a square, finite matrix `A` (Higham 2005, Algorithm 2.3).
pub fn expm(a: MatRef<'_, f64>) -> Result<Mat<f64>, HenonError> {
    check_argument(a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    with_work(n, |w| w.expm(a))
}

/// A square, finite argument.
fn check_argument(a: MatRef<'_, f64>) -> Result<(), HenonError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(HenonError::DimensionMismatch {
            field: "expm argument (columns)",
            expected: n,
            found: a.ncols(),
        });
    }
    check_matrix_finite("expm argument", a)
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
    check_argument(a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok((0..=levels).map(|_| Mat::zeros(0, 0)).collect());
    }
    with_work(n, |w| {
        let norm = padé_argument(w, a);
        let mut first = Mat::zeros(n, n);
        padé(&mut w.p, &mut w.x, norm, &mut first)?;
        // `[e^A, e^{A/2}, …, e^{A/2^s}]`: the Padé value and its squarings.
        let s = w.p.s;
        let mut chain = vec![first];
        for _ in 0..s {
            let last = chain.last().expect("non-empty");
            let mut r = Mat::zeros(n, n);
            mul_into(&mut r, last, last);
            if any_non_finite(&r) {
                return Err(HenonError::ExpmNotFinite { norm });
            }
            chain.push(r);
        }
        chain.reverse();
        let amin = min_nonzero(a);
        let scaled_ok = |m: usize| amin * 2f64.powi(-(m as i32)) >= MIN_SCALED_ENTRY;
        if s <= levels {
            let keep = scaled_ok(s) && {
                // A separate call at level s: the same degree and no squaring.
                let ns = norm * 2f64.powi(-(s as i32));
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
            let mut out = Mat::zeros(n, n);
            if m >= s && scaled_ok(m) {
                level(&mut w.p, &mut w.x, a, m, &mut out)?;
            } else {
                let am = Mat::from_fn(n, n, |i, j| a[(i, j)] * scale);
                // Rare (a subnormal-scaled entry): a separate call in its own work space.
                out = Work::separate(am.as_ref())?;
            }
            chain.push(out);
        }
        Ok(chain)
    })
}

impl Work {
    /// [`expm`] of a checked, nonempty `a` of this work space's size: the Padé value in `r`,
    /// squared in place (`r`, `r2` in turn).
    fn expm(&mut self, a: MatRef<'_, f64>) -> Result<Mat<f64>, HenonError> {
        let norm = padé_argument(self, a);
        let x = &mut self.x;
        let mut r = std::mem::replace(&mut x.r, Mat::zeros(0, 0));
        let squarings = padé(&mut self.p, x, norm, &mut r);
        x.r = r;
        if squarings? {
            for _ in 0..self.p.s {
                mul_into(&mut x.r2, &x.r, &x.r);
                if any_non_finite(&x.r2) {
                    return Err(HenonError::ExpmNotFinite { norm });
                }
                std::mem::swap(&mut x.r, &mut x.r2);
            }
        }
        Ok(x.r.clone())
    }

    /// [`expm`] in a fresh work space (this thread's is in use).
    fn separate(a: MatRef<'_, f64>) -> Result<Mat<f64>, HenonError> {
        Work::new(a.nrows()).expm(a)
    }
}

/// Loads `A` (the call's own copy, whatever the view's strides) and `A²` into the work space
/// and returns `‖A‖₁`.
fn padé_argument(w: &mut Work, a: MatRef<'_, f64>) -> f64 {
    let norm = norm1(a);
    w.p.a1.copy_from(a);
    // `a2 = &a * &a` of the owned copy.
    mul_into(&mut w.p.a2, &w.p.a1, &w.p.a1);
    w.p.have = [false; 4];
    w.p.s = 0;
    norm
}

/// The Padé value of Algorithm 2.3 for `A` (loaded by [`padé_argument`]): the degree from
/// `norm`, or degree 13 of `A/2^s`, with `p` left holding `B = A/2^s` and its powers and `s`.
/// Returns whether squarings follow (`s > 0`).
fn padé(
    p: &mut Powers,
    x: &mut Scratch,
    norm: f64,
    out: &mut Mat<f64>,
) -> Result<bool, HenonError> {
    for &(m, theta) in &THETA[..4] {
        if norm <= theta {
            p.ensure(m);
            let powers = [&p.a2, &p.a4, &p.a6, &p.a8];
            pade_low(&p.a1, &powers[..m / 2], m, norm, x, out)?;
            return Ok(false);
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
    // In place: `a1 · scale`, `(a2 · scale) · scale`, entry by entry.
    for j in 0..p.a1.ncols() {
        for v in p.a1.col_as_slice_mut(j) {
            *v *= scale;
        }
        for v in p.a2.col_as_slice_mut(j) {
            *v = *v * scale * scale;
        }
    }
    p.s = s as usize;
    p.ensure(13);
    pade13(&p.a1, &p.a2, &p.a4, &p.a6_13, norm, x, out)?;
    Ok(s > 0)
}

/// [`expm`]`(A/2^m)` for `m ≥ s` levels past the chain's Padé argument into `out`, its powers
/// scaled from `p`: bit for bit a separate call (the same degree from the same norm, the same
/// combinations and solve), without the separate call's products for the powers.
fn level(
    p: &mut Powers,
    x: &mut Scratch,
    a: MatRef<'_, f64>,
    m: usize,
    out: &mut Mat<f64>,
) -> Result<(), HenonError> {
    let k = m - p.s;
    // The separate call's argument and its own copy.
    let mut am = std::mem::replace(&mut x.am, Mat::zeros(0, 0));
    scaled_into(&mut am, a, 2f64.powi(-(m as i32)));
    let norm = norm1(am.as_ref());
    let f2 = 2f64.powi(-2 * k as i32);
    let result = (|| {
        for &(d, theta) in &THETA[..4] {
            if norm <= theta {
                p.ensure(d);
                let src = [&p.a2, &p.a4, &p.a6, &p.a8];
                let mut ls = [
                    std::mem::replace(&mut x.l2, Mat::zeros(0, 0)),
                    std::mem::replace(&mut x.l4, Mat::zeros(0, 0)),
                    std::mem::replace(&mut x.l6, Mat::zeros(0, 0)),
                    std::mem::replace(&mut x.l8, Mat::zeros(0, 0)),
                ];
                for (i, l) in ls.iter_mut().enumerate().take(d / 2) {
                    scaled_into(l, src[i].as_ref(), f2.powi(i as i32 + 1));
                }
                let r = {
                    let refs = [&ls[0], &ls[1], &ls[2], &ls[3]];
                    pade_low(&am, &refs[..d / 2], d, norm, x, out)
                };
                [x.l2, x.l4, x.l6, x.l8] = ls;
                return r;
            }
        }
        if norm > THETA[4].1 {
            // A separate call would scale and square: it is the reference.
            *out = Work::separate(am.as_ref())?;
            return Ok(());
        }
        p.ensure(13);
        let mut l2 = std::mem::replace(&mut x.l2, Mat::zeros(0, 0));
        let mut l4 = std::mem::replace(&mut x.l4, Mat::zeros(0, 0));
        let mut l6 = std::mem::replace(&mut x.l6, Mat::zeros(0, 0));
        scaled_into(&mut l2, p.a2.as_ref(), f2);
        scaled_into(&mut l4, p.a4.as_ref(), f2 * f2);
        scaled_into(&mut l6, p.a6_13.as_ref(), f2 * f2 * f2);
        let r = pade13(&am, &l2, &l4, &l6, norm, x, out);
        (x.l2, x.l4, x.l6) = (l2, l4, l6);
        r
    })();
    x.am = am;
    result
}

/// `r_m(A)` of degree `m ≤ 9` from `A` and its even powers `A², A⁴, …` (`m/2` of them), into
/// `out`.
fn pade_low(
    a: &Mat<f64>,
    powers: &[&Mat<f64>],
    m: usize,
    norm: f64,
    x: &mut Scratch,
    out: &mut Mat<f64>,
) -> Result<(), HenonError> {
    let b = pade_coefficients(m);
    // Odd powers go to U, even powers to V: r_m = (V − U)^{-1}(V + U).
    let mut u_terms: [(f64, Option<&Mat<f64>>); 5] = [(0.0, None); 5];
    let mut v_terms: [(f64, Option<&Mat<f64>>); 5] = [(0.0, None); 5];
    u_terms[0] = (b[1], None);
    v_terms[0] = (b[0], None);
    for (k, p) in powers.iter().enumerate() {
        u_terms[k + 1] = (b[2 * k + 3], Some(*p));
        v_terms[k + 1] = (b[2 * k + 2], Some(*p));
    }
    let len = powers.len() + 1;
    combine_into(&mut x.c1, &u_terms[..len]);
    mul_into(&mut x.u, a, &x.c1);
    combine_into(&mut x.v, &v_terms[..len]);
    solve_pade(x, norm, out)
}

/// `r_13(A)` from `A` (already scaled) and `A², A⁴, A⁶`, into `out`.
fn pade13(
    a1: &Mat<f64>,
    a2: &Mat<f64>,
    a4: &Mat<f64>,
    a6: &Mat<f64>,
    norm: f64,
    x: &mut Scratch,
    out: &mut Mat<f64>,
) -> Result<(), HenonError> {
    let b = pade_coefficients(13);
    // u = a1 (a6 inner_u + tail_u)
    combine_into(
        &mut x.c1,
        &[(b[13], Some(a6)), (b[11], Some(a4)), (b[9], Some(a2))],
    );
    mul_into(&mut x.t, a6, &x.c1);
    combine_into(
        &mut x.c2,
        &[
            (b[7], Some(a6)),
            (b[5], Some(a4)),
            (b[3], Some(a2)),
            (b[1], None),
        ],
    );
    add_assign(&mut x.t, &x.c2);
    mul_into(&mut x.u, a1, &x.t);
    // v = a6 inner_v + tail_v
    combine_into(
        &mut x.c1,
        &[(b[12], Some(a6)), (b[10], Some(a4)), (b[8], Some(a2))],
    );
    mul_into(&mut x.v, a6, &x.c1);
    combine_into(
        &mut x.c2,
        &[
            (b[6], Some(a6)),
            (b[4], Some(a4)),
            (b[2], Some(a2)),
            (b[0], None),
        ],
    );
    add_assign(&mut x.v, &x.c2);
    solve_pade(x, norm, out)
}

/// `a += b` entry by entry (`&a * &b + &c` adds the product and `c` in this order).
fn add_assign(a: &mut Mat<f64>, b: &Mat<f64>) {
    for j in 0..a.ncols() {
        for (x, y) in a.col_as_slice_mut(j).iter_mut().zip(b.col_as_slice(j)) {
            *x += y;
        }
    }
}

/// `out = (V − U)^{-1}(V + U)` from `x.u`, `x.v`: what `(v − u).partial_piv_lu().solve(v + u)`
/// computes (the same factorisation into `L` and `U` copies, the same solve), in place.
fn solve_pade(x: &mut Scratch, norm: f64, out: &mut Mat<f64>) -> Result<(), HenonError> {
    let n = x.u.nrows();
    for j in 0..n {
        let (u, v) = (x.u.col_as_slice(j), x.v.col_as_slice(j));
        for (o, (vi, ui)) in out.col_as_slice_mut(j).iter_mut().zip(v.iter().zip(u)) {
            *o = vi + ui;
        }
        for (o, (vi, ui)) in x.lu.col_as_slice_mut(j).iter_mut().zip(v.iter().zip(u)) {
            *o = vi - ui;
        }
    }
    let par = get_global_parallelism();
    let stack = MemStack::new(&mut x.mem);
    let (_, perm) = factor::lu_in_place(
        x.lu.as_mut(),
        &mut x.fwd,
        &mut x.bwd,
        par,
        stack,
        Default::default(),
    );
    // `PartialPivLu`'s split: `L` unit lower, `U` upper with the diagonal.
    for j in 0..n {
        let lu = x.lu.col_as_slice(j);
        let (lower, upper) = (x.lower.col_as_slice_mut(j), x.upper.col_as_slice_mut(j));
        lower[..j].fill(0.0);
        lower[j] = 1.0;
        lower[j + 1..n].copy_from_slice(&lu[j + 1..n]);
        upper[..=j].copy_from_slice(&lu[..=j]);
        upper[j + 1..n].fill(0.0);
    }
    solve::solve_in_place_with_conj(
        x.lower.as_ref(),
        x.upper.as_ref(),
        perm,
        Conj::No,
        out.as_mut(),
        par,
        stack,
    );
    if any_non_finite(out) {
        return Err(HenonError::ExpmNotFinite { norm });
    }
    Ok(())
}
