//! Exact propagation of piecewise-affine systems (thesis §3.1: sub-linear regions,
//! `ẋ = A_r x + b_r` between switching points).
//!
//! Within a region the flow is `z(t) = e^{M t} z(0)` with the augmented matrix
//! `M = [[A_r, b_r], [0, 0]]` and `z = [x; 1]`, so a singular `A_r` needs no inverse. For a
//! fixed step `Δt` the driver's evaluations are mat-vecs with cached exponentials: per region
//! `E_m = e^{M Δt / 2^m}`, `m = 0..=L`, so `e^{M τ}` for any `τ ∈ [0, Δt]` is the product of
//! the `E_m` of the binary digits of `τ/Δt` times a short Taylor series for the remainder
//! `δ < Δt/2^L` (`‖M‖₁ δ ≤ 1/4`). Crossings are solved on `s(τ) = w·x(τ) − c` by safeguarded
//! Newton with `ṡ = w·(A x + b)`, to machine precision.
//!
//! Cost. Everything is mat-vecs with `(N+1)²` entries (A1: 28×28; a 20 s run does ~40 000 of
//! them: 2 per step, ~25 per crossing for two dyadic products, Taylor warm starts and rates).
//! So the one kernel that matters is the mat-vec, run under faer's runtime SIMD dispatch (pulp;
//! AVX2 + FMA here, where the default target compiles Rust loops to SSE2 without FMA) on
//! cache-line-aligned, row-padded copies of the matrices, with whole Taylor series inside one
//! dispatch. Beyond that: a full step that is `Δt` up to round-off takes its first-order
//! correction from the start rate the driver already has, so it stays one mat-vec; `ṡ` during
//! Newton is one dot product with `Mᵀw`; and the halvings `E_m` come from one scaling and
//! squaring chain where they can. A per-region eigendecomposition to iterate Newton on a modal `s(τ)` was
//! considered and not done: a landing needs only ~5 mat-vecs besides its one dyadic product,
//! which is about what the `O(N)` complex exponentials per iterate and the `O(N²)` modal
//! projection of `z₀` cost, while its accuracy would hinge on the eigenvector conditioning.

use faer::traits::pulp::{Arch, Simd, WithSimd};
use faer::{Mat, MatRef};

use crate::driver::{
    bracketed_root, bracketed_root_from, hermite, hermite_slope, Integrator, Landed, LandingProblem,
};
use crate::error::HenonError;
use crate::expm::expm_halvings;
use crate::system::{check_matrix_finite, PiecewiseAffine};

/// Fewest cached dyadic levels (the norm alone decides; small `‖M‖ Δt` needs only `E(Δt)`).
const MIN_LEVELS: usize = 0;
/// Most cached dyadic levels.
const MAX_LEVELS: usize = 60;
/// Default bound on `‖M‖₁ δ` of the Taylor remainder (about 13 terms to reach `2^-53`).
pub const DEFAULT_TAYLOR_NORM: f64 = 0.25;
/// Largest bound [`ExactAffine::with_taylor_norm`] accepts: at `‖M δ‖₁ = 2` the 40-term
/// series is converged far below `2^-53` and its largest term (`2²/2!`) costs at most a few
/// units of round-off.
pub const MAX_TAYLOR_NORM: f64 = 2.0;
/// Rows of the cached matrices are padded to a multiple of this (the AVX2 `f64` width), so
/// that a column is a whole number of SIMD vectors on the usual target.
const ROW_PAD: usize = 4;

/// A `f64` buffer whose first element is 64-byte aligned (a cache line), so that SIMD loads of
/// padded columns never straddle two lines. `Vec` only guarantees the alignment of `f64`: from
/// a 16-byte boundary every other 32-byte load would be split.
#[derive(Debug)]
struct Aligned {
    buf: Vec<f64>,
    off: usize,
    len: usize,
}

impl Aligned {
    fn zeros(len: usize) -> Self {
        let buf = vec![0.0; len + 8];
        let off = buf.as_ptr().align_offset(64);
        Self {
            buf,
            off: if off <= 8 { off } else { 0 },
            len,
        }
    }
}

impl std::ops::Deref for Aligned {
    type Target = [f64];
    #[inline]
    fn deref(&self) -> &[f64] {
        &self.buf[self.off..self.off + self.len]
    }
}

impl std::ops::DerefMut for Aligned {
    #[inline]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.buf[self.off..self.off + self.len]
    }
}

/// A square column-major matrix with rows padded by zeros to a multiple of [`ROW_PAD`].
///
/// Why not faer's `Mat` and `matmul`: at `N + 1 ≈ 28–38` faer's general matmul costs more in
/// dispatch than the product, and a plain Rust axpy loop compiles to 2-wide SSE2 without FMA
/// (the default target). The kernel below runs under faer's own runtime SIMD dispatch (pulp,
/// AVX2 + FMA here) on this layout: about 3× faster than the scalar loop.
#[derive(Debug)]
struct Dense {
    /// Leading dimension (padded row count).
    ld: usize,
    /// Column-major entries, `ld × ncols`.
    data: Aligned,
}

impl Dense {
    fn new(m: MatRef<'_, f64>) -> Self {
        let ld = m.nrows().div_ceil(ROW_PAD) * ROW_PAD;
        let mut data = Aligned::zeros(ld * m.ncols());
        for (j, col) in data.chunks_exact_mut(ld).enumerate() {
            for (i, v) in col.iter_mut().take(m.nrows()).enumerate() {
                *v = m[(i, j)];
            }
        }
        Self { ld, data }
    }

    #[inline]
    fn col(&self, j: usize) -> &[f64] {
        &self.data[j * self.ld..(j + 1) * self.ld]
    }
}

/// `y = A x` (`y` of length `A.ld`, `x` of length at least the column count).
struct MatVec<'a> {
    a: &'a Dense,
    x: &'a [f64],
    y: &'a mut [f64],
}

impl WithSimd for MatVec<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let ld = self.a.ld;
        let (y, y_tail) = S::as_mut_simd_f64s(&mut self.y[..ld]);
        let nv = y.len();
        // Row blocks of at most 8 vectors, of near-equal size (e.g. 7 = 7, 10 = 5 + 5), each
        // held in registers over all columns.
        let n_blocks = nv.div_ceil(8);
        let mut r0 = 0;
        for k in 0..n_blocks {
            let nb = (nv - r0) / (n_blocks - k);
            let data = &self.a.data;
            let out = &mut y[r0..r0 + nb];
            match nb {
                8 => out.copy_from_slice(&block::<S, 8>(simd, data, ld, self.x, r0)),
                7 => out.copy_from_slice(&block::<S, 7>(simd, data, ld, self.x, r0)),
                6 => out.copy_from_slice(&block::<S, 6>(simd, data, ld, self.x, r0)),
                5 => out.copy_from_slice(&block::<S, 5>(simd, data, ld, self.x, r0)),
                4 => out.copy_from_slice(&block::<S, 4>(simd, data, ld, self.x, r0)),
                3 => out.copy_from_slice(&block::<S, 3>(simd, data, ld, self.x, r0)),
                2 => out.copy_from_slice(&block::<S, 2>(simd, data, ld, self.x, r0)),
                _ => out.copy_from_slice(&block::<S, 1>(simd, data, ld, self.x, r0)),
            }
            r0 += nb;
        }
        // Rows past the last whole vector (only when the SIMD width exceeds `ROW_PAD`).
        let t0 = ld - y_tail.len();
        for (i, yi) in y_tail.iter_mut().enumerate() {
            *yi = self
                .a
                .data
                .chunks_exact(ld)
                .zip(self.x)
                .map(|(col, &xj)| col[t0 + i] * xj)
                .sum();
        }
    }
}

/// Rows `r0..r0 + B` (in SIMD vectors) of `A x`. Small blocks keep two accumulator sets
/// (even and odd columns) so that the chain of dependent FMAs is half as long.
#[inline(always)]
fn block<S: Simd, const B: usize>(
    simd: S,
    data: &[f64],
    ld: usize,
    x: &[f64],
    r0: usize,
) -> [S::f64s; B] {
    let zero = simd.splat_f64s(0.0);
    let mut acc = [zero; B];
    let cols = data.chunks_exact(ld).zip(x);
    if B > 4 {
        for (col, &xj) in cols {
            let c: &[S::f64s; B] = S::as_simd_f64s(col).0[r0..r0 + B].try_into().unwrap();
            let xs = simd.splat_f64s(xj);
            for (a, c) in acc.iter_mut().zip(c) {
                *a = simd.mul_add_f64s(*c, xs, *a);
            }
        }
        return acc;
    }
    let mut acc2 = [zero; B];
    let mut pairs = data.chunks_exact(2 * ld).zip(x.chunks_exact(2));
    for (cols2, x2) in pairs.by_ref() {
        let (c0, c1) = cols2.split_at(ld);
        let c0: &[S::f64s; B] = S::as_simd_f64s(c0).0[r0..r0 + B].try_into().unwrap();
        let c1: &[S::f64s; B] = S::as_simd_f64s(c1).0[r0..r0 + B].try_into().unwrap();
        let (x0, x1) = (simd.splat_f64s(x2[0]), simd.splat_f64s(x2[1]));
        for i in 0..B {
            acc[i] = simd.mul_add_f64s(c0[i], x0, acc[i]);
            acc2[i] = simd.mul_add_f64s(c1[i], x1, acc2[i]);
        }
    }
    let ncols = data.len() / ld;
    if ncols % 2 == 1 && ncols <= x.len() {
        let j = ncols - 1;
        let c: &[S::f64s; B] = S::as_simd_f64s(&data[j * ld..(j + 1) * ld]).0[r0..r0 + B]
            .try_into()
            .unwrap();
        let xs = simd.splat_f64s(x[j]);
        for i in 0..B {
            acc[i] = simd.mul_add_f64s(c[i], xs, acc[i]);
        }
    }
    for i in 0..B {
        acc[i] = simd.add_f64s(acc[i], acc2[i]);
    }
    acc
}

/// `z ← e^{M δ} z` by the Taylor series, summed until a term is below `ε/4` of `z`, both in
/// the weighted max norm `maxᵢ |wᵢ vᵢ|` (without balancing all `wᵢ = 1`: the plain max norm).
/// `term` and `next` are scratch vectors of the same length as `z`.
///
/// Why weights: with balancing, `δ` is bounded by the balanced norm `‖D⁻¹ M D‖₁ δ`, far
/// above what `‖M‖₁ δ` allows, so the series needs its terms measured where they converge
/// uniformly: in balanced coordinates, `wᵢ = 1/dᵢ`. The affine component (`z_N = 1`) gets
/// weight 0 there, so that the test is relative to the state however small it is: a state
/// decayed far below 1 would otherwise stop the series after one term, relative error
/// `(‖M̃‖δ)²/2` per use (with balancing up to 3 %; without, `‖M‖₁δ ≤ 1/4` overstates the
/// flow's rates of the models here so much that the plain test stays at round-off).
struct TaylorOp<'a> {
    aug: &'a Dense,
    delta: f64,
    weights: &'a [f64],
    z: &'a mut [f64],
    term: &'a mut [f64],
    next: &'a mut [f64],
}

impl WithSimd for TaylorOp<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let ld = self.aug.ld;
        let (z, term, next, weights) = (
            &mut self.z[..ld],
            &mut self.term[..ld],
            &mut self.next[..ld],
            &self.weights[..ld],
        );
        term.copy_from_slice(z);
        let mut k = 1.0;
        for _ in 0..40 {
            MatVec {
                a: self.aug,
                x: term,
                y: next,
            }
            .with_simd(simd);
            let f = self.delta / k;
            let fs = simd.splat_f64s(f);
            let (tv, tt) = S::as_mut_simd_f64s(term);
            let (nv, nt) = S::as_simd_f64s(next);
            let (zv, zt) = S::as_mut_simd_f64s(z);
            let (wv, wt) = S::as_simd_f64s(weights);
            let zero = simd.splat_f64s(0.0);
            let (mut tn, mut zn) = (zero, zero);
            for (((t, nx), zi), w) in tv.iter_mut().zip(nv).zip(zv.iter_mut()).zip(wv) {
                *t = simd.mul_f64s(fs, *nx);
                *zi = simd.add_f64s(*zi, *t);
                tn = simd.max_f64s(tn, simd.abs_f64s(simd.mul_f64s(*t, *w)));
                zn = simd.max_f64s(zn, simd.abs_f64s(simd.mul_f64s(*zi, *w)));
            }
            let (mut tn, mut zn) = (simd.reduce_max_f64s(tn), simd.reduce_max_f64s(zn));
            for (((t, nx), zi), w) in tt.iter_mut().zip(nt).zip(zt.iter_mut()).zip(wt) {
                *t = f * nx;
                *zi += *t;
                tn = tn.max((*t * w).abs());
                zn = zn.max((*zi * w).abs());
            }
            if tn <= f64::EPSILON * 0.25 * zn {
                break;
            }
            k += 1.0;
        }
    }
}

/// The Taylor weights without balancing: 1 on the state and the affine component (the plain
/// max norm; multiplying by 1 is exact), 0 on the padding up to `ld`.
fn plain_weights(n: usize, ld: usize) -> Aligned {
    let mut w = Aligned::zeros(ld);
    w[..=n].fill(1.0);
    w
}

/// Default bound on the cached region data, 2 GiB (see [`ExactAffine::with_cache_limit`]).
pub const DEFAULT_CACHE_LIMIT: usize = 2 << 30;

#[derive(Debug)]
struct RegionCache {
    /// `e^{M Δt / 2^m}`, `m = 0..=levels`.
    powers: Vec<Dense>,
    /// The augmented matrix `M`.
    aug: Dense,
}

/// When [`ExactAffine`] balances its matrices before building the halvings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Balancing {
    Off,
    On,
    Auto,
}

/// Levels [`ExactAffine::with_auto_balancing`] must save to balance: a factor `2^10` in the
/// norm. Balancing is exact in floating point but changes the halvings at round-off, so a
/// run's last bits; below this saving (at most ten mat-vecs per landing and ten matrices per
/// region) keeping the plain halvings' bits is worth more. For scale: a typical section's
/// balancing saves 5–8 levels (the thesis' A1–A3 at their speeds and steps), a strip-theory
/// wing with 6 + 6 modes 12–13 and with 20 + 20 modes 17.
pub const AUTO_BALANCE_MIN_SAVING: usize = 10;

/// Exact propagator of a [`PiecewiseAffine`] system.
#[derive(Debug)]
pub struct ExactAffine<'s, S: PiecewiseAffine + ?Sized> {
    sys: &'s S,
    n: usize,
    dt: f64,
    levels: usize,
    /// Per region, built on its first visit ([`Integrator::enter`]): a run through a few of
    /// many regions (3^k for k freeplays) builds only those.
    cache: Vec<Option<RegionCache>>,
    /// Bytes held by `cache`, and the bound it may not exceed.
    cache_bytes: usize,
    cache_limit: usize,
    arch: Arch,
    /// Working state `z = [x; 1]` (padded): evaluations propagate it in place.
    z: Aligned,
    z2: Aligned,
    term: Aligned,
    /// `Mᵀ w` of the surface being landed on: `ṡ = w·(A x + b) = (Mᵀ w)·z`.
    grad: Vec<f64>,
    /// Largest `‖M_r‖₁` over the regions (bounds the Taylor warm-start reach); with
    /// balancing, of the balanced `D⁻¹ M_r D`.
    aug_norm: f64,
    /// Bound on `‖M‖₁ δ` of a Taylor remainder ([`Self::with_taylor_norm`]).
    taylor_norm: f64,
    /// Whether to balance: never, always ([`ExactAffine::with_balancing`]) or when it pays
    /// ([`ExactAffine::with_auto_balancing`]).
    balancing: Balancing,
    /// Whether the halvings and the dyadic depth of this step come from the balanced matrices
    /// (decided by [`Integrator::prepare`] from `balancing`).
    balance: bool,
    /// The balancing `D` (powers of two, one per augmented state; all 1 without balancing).
    scale: Vec<f64>,
    /// The Taylor series' weights ([`TaylorOp`]): with balancing `1/dᵢ` of the state and 0 for
    /// the affine component, without it 1 for both; 0 on the padding.
    weights: Aligned,
}

/// Diagonal balancing by powers of two (Parlett & Reinsch 1969; LAPACK `dgebal` without
/// permutations) of the nonnegative matrix `b` (`N × N`, diagonal ignored): `d` such that
/// every row and column of `D⁻¹ b D` has comparable 1-norms. Powers of two make the
/// similarity exact in floating point. Each `dᵢ` stays within `2^±400`.
fn balancing(b: &Mat<f64>) -> Vec<f64> {
    let n = b.nrows();
    let mut d = vec![1.0f64; n];
    for _sweep in 0..100 {
        let mut done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for k in 0..n {
                if k != i {
                    c += b[(k, i)] * d[i] / d[k];
                    r += b[(i, k)] * d[k] / d[i];
                }
            }
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            while c < r / 2.0 && d[i] * f < 2f64.powi(400) {
                c *= 2.0;
                r /= 2.0;
                f *= 2.0;
            }
            while c >= 2.0 * r && d[i] * f > 2f64.powi(-400) {
                c /= 2.0;
                r *= 2.0;
                f /= 2.0;
            }
            if c + r < 0.95 * total {
                d[i] *= f;
                done = false;
            }
        }
        if done {
            break;
        }
    }
    d
}

impl<'s, S: PiecewiseAffine + ?Sized> ExactAffine<'s, S> {
    /// Propagator for `sys`; checks every `A_r` is `N × N`, `b_r` of length `N`, all finite.
    pub fn new(sys: &'s S) -> Result<Self, HenonError> {
        let n = sys.n_states();
        for r in 0..sys.n_regions() {
            let a = sys.matrix(r);
            if a.nrows() != n || a.ncols() != n {
                return Err(HenonError::DimensionMismatch {
                    field: "A_r",
                    expected: n,
                    found: if a.nrows() != n { a.nrows() } else { a.ncols() },
                });
            }
            check_matrix_finite("A_r", a)?;
            crate::error::check_len("b_r", sys.offset(r), n)?;
            crate::error::check_finite("b_r", sys.offset(r))?;
        }
        let ld = (n + 1).div_ceil(ROW_PAD) * ROW_PAD;
        Ok(Self {
            sys,
            n,
            dt: f64::NAN,
            levels: 0,
            cache: Vec::new(),
            cache_bytes: 0,
            cache_limit: DEFAULT_CACHE_LIMIT,
            arch: Arch::new(),
            z: Aligned::zeros(ld),
            z2: Aligned::zeros(ld),
            term: Aligned::zeros(ld),
            grad: vec![0.0; n + 1],
            aug_norm: 0.0,
            taylor_norm: DEFAULT_TAYLOR_NORM,
            balancing: Balancing::Off,
            balance: false,
            scale: vec![1.0; n + 1],
            weights: plain_weights(n, ld),
        })
    }

    /// Bound on `‖M‖₁ δ` of the Taylor remainders (`0 < norm ≤` [`MAX_TAYLOR_NORM`]; default
    /// [`DEFAULT_TAYLOR_NORM`]), which sets how many dyadic halvings `e^{M Δt/2^m}` each region
    /// caches: `⌈log₂(‖M‖₁ Δt / norm)⌉`.
    ///
    /// Why a choice: a larger bound caches fewer halvings — each one past the Padé chain's
    /// squarings is its own matrix exponential, about two thirds of a region's build — at the
    /// price of longer Taylor series (about 28 terms at 2, 13 at 1/4) at every landing. Long
    /// runs land thousands of times and build once: keep the default. A periodic-orbit flow
    /// lands a few times per build (one build per parameter value): a large bound halves its
    /// cost. The trajectory is exact either way, to round-off.
    pub fn with_taylor_norm(mut self, norm: f64) -> Result<Self, HenonError> {
        if !(norm > 0.0 && norm <= MAX_TAYLOR_NORM) {
            return Err(HenonError::InvalidValue {
                field: "Taylor norm",
                value: norm,
                allowed: format!("(0, {MAX_TAYLOR_NORM}]"),
            });
        }
        self.taylor_norm = norm;
        // Levels depend on the bound: the next `prepare` rebuilds.
        self.cache.clear();
        self.cache_bytes = 0;
        Ok(self)
    }

    /// Builds the halvings `e^{M Δt/2^m}` of the **balanced** `D⁻¹ M D` (`D` diagonal, powers
    /// of two, from the element-wise largest `|M_r|` over the regions, Parlett–Reinsch) and takes
    /// the dyadic depth from the balanced norm `max_r ‖D⁻¹ M_r D‖₁`, then scales the halvings
    /// back (`E_m = D Ẽ_m D⁻¹`, exact in floating point). The flow is the same map; only the
    /// depth and the Padé arguments change. For models whose coordinates differ widely in
    /// scale — a wing with 20 bending modes has `‖M‖₁ Δt ≈ 10⁷` from `ω²` entries while its
    /// spectral radius times `Δt` is ~10² — this removes most dyadic levels: fewer matrices
    /// per region (memory) and fewer mat-vecs per landing. Off by default, so that existing
    /// results stay bit for bit.
    pub fn with_balancing(mut self) -> Self {
        self.balancing = Balancing::On;
        // Forces `prepare` to redo the depth and drops any region built without balancing.
        self.cache = Vec::new();
        self.cache_bytes = 0;
        self
    }

    /// [`Self::with_balancing`] only where it pays: the step's halvings are balanced when that
    /// makes the dyadic depth at least [`AUTO_BALANCE_MIN_SAVING`] levels shallower, and are
    /// the plain ones otherwise — bit for bit what [`Self::new`] alone gives. So a
    /// moderately scaled model (a typical section) keeps its results to the last bit, and a
    /// badly scaled one (a wing with many bending modes) gets the shallow, smaller cache and
    /// the cheaper landings. [`Self::balanced`] tells which was chosen.
    pub fn with_auto_balancing(mut self) -> Self {
        self.balancing = Balancing::Auto;
        self.cache = Vec::new();
        self.cache_bytes = 0;
        self
    }

    /// Whether this step's halvings are balanced (after the run's first `prepare`; see
    /// [`Self::with_auto_balancing`]).
    pub fn balanced(&self) -> bool {
        self.balance
    }

    /// The balancing `D` of the states (`x̃ = D⁻¹ x`; powers of two) when this step's
    /// halvings are balanced, `None` otherwise (after the run's first `prepare`). For callers
    /// that exponentiate the same regions themselves (a periodic orbit's segment Jacobians)
    /// and want the same well-scaled coordinates.
    pub fn balancing_scale(&self) -> Option<&[f64]> {
        self.balance.then(|| &self.scale[..self.n])
    }

    /// The number of cached dyadic levels `L` (after the run's first `prepare`).
    pub fn levels(&self) -> usize {
        self.levels
    }

    /// The augmented matrix `[[A_r, b_r], [0, 0]]` of region `r`.
    pub fn augmented(&self, r: usize) -> Mat<f64> {
        let n = self.n;
        let a = self.sys.matrix(r);
        let b = self.sys.offset(r);
        Mat::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => b[i],
            _ => 0.0,
        })
    }

    /// Bound on the bytes of cached region data (`limit > 0`; default
    /// [`DEFAULT_CACHE_LIMIT`]). A run whose next region would exceed it stops with
    /// [`HenonError::CacheLimit`] instead of exhausting memory.
    pub fn with_cache_limit(mut self, limit: usize) -> Result<Self, HenonError> {
        if limit == 0 {
            return Err(HenonError::InvalidIndex {
                field: "cache limit",
                value: 0,
                allowed: "> 0 bytes".into(),
            });
        }
        self.cache_limit = limit;
        Ok(self)
    }

    /// Bytes of region data cached so far (matrices of the regions visited since the last
    /// [`Integrator::prepare`] with a new step).
    pub fn cache_bytes(&self) -> usize {
        self.cache_bytes
    }

    /// The bound of [`Self::with_cache_limit`].
    pub fn cache_limit(&self) -> usize {
        self.cache_limit
    }

    /// Number of regions whose data is built.
    pub fn regions_built(&self) -> usize {
        self.cache.iter().filter(|c| c.is_some()).count()
    }

    /// Bytes one region's data takes: `levels + 1` halvings and the augmented matrix, each
    /// `ld × (N + 1)` doubles.
    fn region_bytes(&self) -> usize {
        let ld = (self.n + 1).div_ceil(ROW_PAD) * ROW_PAD;
        (self.levels + 2) * ld * (self.n + 1) * std::mem::size_of::<f64>()
    }

    /// Parlett–Reinsch scale `D` of the element-wise largest `|M_r|` over the regions.
    fn compute_balancing(&self) -> Vec<f64> {
        let n = self.n;
        let mut b = Mat::<f64>::zeros(n + 1, n + 1);
        for r in 0..self.sys.n_regions() {
            let (a, off) = (self.sys.matrix(r), self.sys.offset(r));
            for j in 0..n {
                for i in 0..n {
                    b[(i, j)] = b[(i, j)].max(a[(i, j)].abs());
                }
            }
            for i in 0..n {
                b[(i, n)] = b[(i, n)].max(off[i].abs());
            }
        }
        balancing(&b)
    }

    /// The largest `‖M_r‖₁` over the regions, or of `D⁻¹ M_r D` with `d` given. The norms need
    /// no matrix copy: column sums of `A_r` and `‖b_r‖₁`.
    fn max_norm(&self, d: Option<&[f64]>) -> f64 {
        let n = self.n;
        (0..self.sys.n_regions())
            .map(|r| {
                let a = self.sys.matrix(r);
                if let Some(d) = d {
                    // Column sums of D⁻¹ M_r D.
                    let off = self.sys.offset(r);
                    let cols = (0..n)
                        .map(|j| (0..n).map(|i| a[(i, j)].abs() * d[j] / d[i]).sum::<f64>())
                        .fold(0.0, f64::max);
                    return cols.max((0..n).map(|i| off[i].abs() * d[n] / d[i]).sum::<f64>());
                }
                let cols = (0..a.ncols())
                    .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
                    .fold(0.0, f64::max);
                cols.max(self.sys.offset(r).iter().map(|v| v.abs()).sum::<f64>())
            })
            .fold(0.0, f64::max)
    }

    /// Builds region `r`'s halvings `e^{M Δt/2^m}` (after [`Integrator::prepare`]).
    fn build(&mut self, r: usize) -> Result<(), HenonError> {
        if self.cache[r].is_some() {
            return Ok(());
        }
        let aug = self.augmented(r);
        let dt = self.dt;
        let powers = if self.balance {
            let d = &self.scale;
            let scaled = Mat::from_fn(aug.nrows(), aug.ncols(), |i, j| {
                aug[(i, j)] * dt * d[j] / d[i]
            });
            expm_halvings(scaled.as_ref(), self.levels)?
                .iter()
                .map(|e| {
                    let back = Mat::from_fn(e.nrows(), e.ncols(), |i, j| e[(i, j)] * d[i] / d[j]);
                    Dense::new(back.as_ref())
                })
                .collect()
        } else {
            let scaled = Mat::from_fn(aug.nrows(), aug.ncols(), |i, j| aug[(i, j)] * dt);
            expm_halvings(scaled.as_ref(), self.levels)?
                .iter()
                .map(|e| Dense::new(e.as_ref()))
                .collect()
        };
        self.cache[r] = Some(RegionCache {
            powers,
            aug: Dense::new(aug.as_ref()),
        });
        self.cache_bytes += self.region_bytes();
        Ok(())
    }

    /// Region `r`'s data, built now when the caller skipped [`Integrator::enter`] (direct
    /// calls of `advance`/`land`; the driver always enters first, which also enforces the
    /// cache limit and reports an overflowing exponential as an error).
    fn region(&mut self, r: usize) -> &RegionCache {
        if self.cache[r].is_none() {
            // `new` checked every matrix finite, but the halvings of a finite matrix can
            // still overflow, which only `enter` can report: a direct caller gets NaN states,
            // never a silently wrong finite one.
            if self.build(r).is_err() {
                let aug = self.augmented(r);
                let nan = Mat::from_fn(aug.nrows(), aug.ncols(), |_, _| f64::NAN);
                self.cache[r] = Some(RegionCache {
                    powers: (0..=self.levels)
                        .map(|_| Dense::new(nan.as_ref()))
                        .collect(),
                    aug: Dense::new(aug.as_ref()),
                });
            }
        }
        self.cache[r].as_ref().expect("built above")
    }

    /// `z = [x; 1]`.
    fn load(&mut self, x: &[f64]) {
        let n = self.n;
        self.z[..n].copy_from_slice(x);
        self.z[n] = 1.0;
    }

    /// `z2 = a z`.
    #[inline]
    fn mul(arch: Arch, a: &Dense, z: &[f64], z2: &mut [f64]) {
        arch.dispatch(MatVec { a, x: z, y: z2 });
    }

    /// `z ← e^{M τ} z` in region `r` for `τ ∈ [0, Δt]`; `fx = A x + b` at the start if known.
    fn propagate(&mut self, r: usize, tau: f64, fx: Option<&[f64]>) {
        let n = self.n;
        let arch = self.arch;
        self.region(r);
        let cache = self.cache[r].as_ref().expect("built");
        // Full steps: the driver's step length `t0 + iΔt − (t0 + (i−1)Δt)` differs from Δt by
        // round-off, which must not send every step down the dyadic path below (≈ 5× slower).
        // The remainder δ is applied to first order, `e^{M(Δt+δ)} z ≈ E(Δt)(z + δ M z)`
        // (|δ|·‖M‖ ≲ 1e-9·‖M‖Δt keeps the neglected term at round-off). Applied before `E`,
        // `M z` is the start rate the driver already has, so a step stays one mat-vec.
        let delta_full = tau - self.dt;
        if delta_full.abs() <= 1e-9 * self.dt {
            if delta_full != 0.0 {
                match fx {
                    Some(f) => {
                        for (zi, fi) in self.z[..n].iter_mut().zip(f) {
                            *zi += delta_full * fi;
                        }
                    }
                    None => {
                        Self::mul(arch, &cache.aug, &self.z, &mut self.term);
                        for (zi, d) in self.z[..n].iter_mut().zip(self.term.iter()) {
                            *zi += delta_full * d;
                        }
                    }
                }
            }
            Self::mul(arch, &cache.powers[0], &self.z, &mut self.z2);
            std::mem::swap(&mut self.z, &mut self.z2);
            return;
        }
        let levels = self.levels;
        let unit = self.dt / (1u64 << levels) as f64;
        let q = ((tau / unit).floor().max(0.0) as u64).min(1u64 << levels);
        let delta = tau - q as f64 * unit;
        for bit in 0..=levels {
            if q & (1u64 << bit) != 0 {
                // Bit `bit` stands for τ-part 2^bit·unit = Δt/2^(levels−bit).
                Self::mul(arch, &cache.powers[levels - bit], &self.z, &mut self.z2);
                std::mem::swap(&mut self.z, &mut self.z2);
            }
        }
        if delta > 0.0 {
            self.taylor(r, delta);
        }
    }

    /// `z ← e^{M δ} z` by the Taylor series alone, for `‖M‖₁ |δ| ≤ 1/4`: the terms shrink at
    /// least 4k-fold. Also the warm start of a landing: the Newton iterates are close to each
    /// other, so each new one is reached from the previous in a few terms instead of the
    /// dyadic product.
    fn taylor(&mut self, r: usize, delta: f64) {
        self.region(r);
        self.arch.dispatch(TaylorOp {
            aug: &self.cache[r].as_ref().expect("built").aug,
            delta,
            weights: &self.weights,
            z: &mut self.z,
            term: &mut self.term,
            next: &mut self.z2,
        });
    }
}

/// Root in `(lo, hi)` of the cubic Hermite interpolant with values `s_a, s_b` and slopes
/// `d_a, d_b` at the ends (which bracket a sign change), by safeguarded Newton on the cubic.
fn hermite_root(lo: f64, hi: f64, s_a: f64, d_a: f64, s_b: f64, d_b: f64) -> Option<f64> {
    let h = hi - lo;
    if h.is_nan() || h <= 0.0 || (s_a < 0.0) == (s_b < 0.0) || !(d_a.is_finite() && d_b.is_finite())
    {
        return None;
    }
    let (ga, gb) = (d_a * h, d_b * h);
    // The driver's safeguarded Newton on the cubic itself (cheap: scalar polynomial).
    let u = bracketed_root(
        |u| {
            (
                hermite(s_a, ga, s_b, gb, u),
                hermite_slope(s_a, ga, s_b, gb, u),
            )
        },
        0.0,
        1.0,
        s_a,
        s_b,
    );
    Some(lo + u * h)
}

/// `y = A x` for a matrix view (the rate before [`Integrator::prepare`]).
fn mat_vec_ref(a: faer::MatRef<'_, f64>, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (j, &xj) in x.iter().enumerate() {
        if xj == 0.0 {
            continue;
        }
        let col = a.col(j);
        match col.try_as_col_major() {
            Some(c) => {
                for (yi, aij) in y.iter_mut().zip(c.as_slice()) {
                    *yi += aij * xj;
                }
            }
            None => {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi += col[i] * xj;
                }
            }
        }
    }
}

impl<S: PiecewiseAffine + ?Sized> Integrator for ExactAffine<'_, S> {
    type System = S;

    fn system(&self) -> &S {
        self.sys
    }

    fn prepare(&mut self, dt: f64) -> Result<(), HenonError> {
        if dt == self.dt && !self.cache.is_empty() {
            return Ok(());
        }
        // The step's dyadic depth from the largest ‖M_r‖₁ of all regions, so that every
        // region (built or not) shares one subdivision of Δt.
        let depth = |norm: f64| {
            ((norm * dt / self.taylor_norm).log2().ceil().max(0.0) as usize)
                .clamp(MIN_LEVELS, MAX_LEVELS)
        };
        let plain = self.max_norm(None);
        let (balance, norm) = match self.balancing {
            Balancing::Off => (false, plain),
            Balancing::On | Balancing::Auto => {
                let d = self.compute_balancing();
                let balanced = self.max_norm(Some(&d));
                let on = self.balancing == Balancing::On
                    || depth(plain) >= depth(balanced) + AUTO_BALANCE_MIN_SAVING;
                if on {
                    self.weights.fill(0.0);
                    for (w, di) in self.weights.iter_mut().zip(&d[..self.n]) {
                        *w = 1.0 / di;
                    }
                    self.scale = d;
                    (true, balanced)
                } else {
                    self.scale.fill(1.0);
                    self.weights = plain_weights(self.n, self.weights.len());
                    (false, plain)
                }
            }
        };
        self.balance = balance;
        self.aug_norm = norm;
        self.levels = depth(norm);
        self.dt = dt;
        self.cache = (0..self.sys.n_regions()).map(|_| None).collect();
        self.cache_bytes = 0;
        Ok(())
    }

    fn enter(&mut self, region: usize) -> Result<(), HenonError> {
        if self.cache.get(region).is_some_and(|c| c.is_none()) {
            let need = self.cache_bytes + self.region_bytes();
            if need > self.cache_limit {
                return Err(HenonError::CacheLimit {
                    region,
                    regions_built: self.regions_built(),
                    needed_bytes: need,
                    limit_bytes: self.cache_limit,
                });
            }
            self.build(region)?;
        }
        Ok(())
    }

    fn rate(&mut self, region: usize, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        let n = self.n;
        match self.cache.get(region).and_then(|c| c.as_ref()) {
            Some(c) => {
                // (M [x; 1])[..n] = A x + b in one SIMD mat-vec.
                self.term[..n].copy_from_slice(x);
                self.term[n] = 1.0;
                Self::mul(self.arch, &c.aug, &self.term, &mut self.z2);
                dxdt.copy_from_slice(&self.z2[..n]);
            }
            None => {
                mat_vec_ref(self.sys.matrix(region), x, dxdt);
                for (d, b) in dxdt.iter_mut().zip(self.sys.offset(region)) {
                    *d += b;
                }
            }
        }
    }

    fn advance(
        &mut self,
        region: usize,
        _t: f64,
        x: &[f64],
        fx: &[f64],
        tau: f64,
        out: &mut [f64],
    ) {
        self.load(x);
        self.propagate(region, tau, Some(fx));
        out.copy_from_slice(&self.z[..self.n]);
    }

    fn land(&mut self, p: &LandingProblem<'_>, out: &mut [f64]) -> Landed {
        let region = p.region;
        let n = self.n;
        let s_lo = p.surface.value(p.x_lo);
        let s_hi = p.s_hi;
        // ṡ = w·(A x + b) = (Mᵀ w)·z: one dot product per Newton iterate instead of a
        // mat-vec (a row of `M` for a coordinate surface).
        let mut grad = std::mem::take(&mut self.grad);
        let aug = &self.region(region).aug;
        for (j, g) in grad.iter_mut().enumerate() {
            *g = p.surface.rate(&aug.col(j)[..n]);
        }
        // Warm start: each Newton iterate from the previous one when they are close
        // (‖M‖₁|Δτ| ≤ 1/4), from x0 by the dyadic product otherwise. The iterate's state is
        // the working vector `z`.
        let reach = self.taylor_norm / self.aug_norm.max(f64::MIN_POSITIVE);
        let mut prev: Option<f64> = None;
        // Start Newton at the root of the cubic Hermite interpolant of s on the bracket
        // (from s, ṡ at both ends; O(h⁴) accurate), so that one dyadic evaluation and one or
        // two Taylor warm starts usually finish the landing.
        let d_lo = p.surface.rate(p.f_lo);
        let guess = hermite_root(p.lo, p.hi, s_lo, d_lo, s_hi, p.d_hi);
        let tau = bracketed_root_from(
            |tau| {
                self.move_to(region, p.x0, prev, tau, reach);
                prev = Some(tau);
                let z = &self.z[..=n];
                (
                    p.surface.value(&z[..n]),
                    grad.iter().zip(z).map(|(g, z)| g * z).sum(),
                )
            },
            p.lo,
            p.hi,
            s_lo,
            s_hi,
            guess,
        );
        // The root is usually the last iterate minus a last Newton correction.
        if prev != Some(tau) {
            self.move_to(region, p.x0, prev, tau, reach);
        }
        out.copy_from_slice(&self.z[..n]);
        p.surface.project(out);
        self.grad = grad;
        Landed {
            tau,
            fallback: false,
        }
    }
}

impl<S: PiecewiseAffine + ?Sized> ExactAffine<'_, S> {
    /// `z = z(τ)` from `x(0) = x0`: by the Taylor series from the state at `prev` (already in
    /// `z`) when within `reach`, otherwise by the dyadic product from `x0`.
    fn move_to(&mut self, r: usize, x0: &[f64], prev: Option<f64>, tau: f64, reach: f64) {
        match prev {
            Some(tp) if (tau - tp).abs() <= reach => {
                if tau != tp {
                    self.taylor(r, tau - tp);
                }
            }
            _ => {
                self.load(x0);
                self.propagate(r, tau, None);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expm::expm;
    use crate::surface::Surface;
    use crate::system::{intervals, AffineSystem};

    /// SplitMix64 in `[-1, 1)`.
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// A random system whose norm (`~scale`) far exceeds its slowest rates, like the
    /// aeroelastic models: several dyadic levels and Taylor terms are exercised.
    fn random_system(n: usize, scale: f64, seed: u64) -> AffineSystem {
        let mut rng = Rng(seed);
        let a = Mat::from_fn(n, n, |i, j| {
            scale * rng.unit() / n as f64 - if i == j { 0.6 * scale } else { 0.0 }
        });
        let b = (0..n).map(|_| rng.unit()).collect();
        AffineSystem::new(vec![(a, b)], vec![], intervals()).unwrap()
    }

    /// `e^{M τ} [x; 1]` from a fresh `expm` (no cache, no Taylor series).
    fn reference(ex: &ExactAffine<'_, AffineSystem>, x: &[f64], tau: f64) -> Vec<f64> {
        let m = ex.augmented(0);
        let e = expm(Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * tau).as_ref()).unwrap();
        let n = x.len();
        (0..n)
            .map(|i| (0..n).map(|j| e[(i, j)] * x[j]).sum::<f64>() + e[(i, n)])
            .collect()
    }

    fn max_rel(got: &[f64], want: &[f64]) -> f64 {
        let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        got.iter()
            .zip(want)
            .fold(0.0f64, |m, (g, w)| m.max((g - w).abs()))
            / scale
    }

    /// Undamped oscillators `ẍ = −ω² x` in `[x, v]` coordinates: `A = diag([[0, 1], [−ω², 0]])`.
    fn oscillators(omegas: &[f64]) -> Mat<f64> {
        let n = 2 * omegas.len();
        let mut a = Mat::<f64>::zeros(n, n);
        for (k, w) in omegas.iter().enumerate() {
            a[(2 * k, 2 * k + 1)] = 1.0;
            a[(2 * k + 1, 2 * k)] = -w * w;
        }
        a
    }

    /// Balancing (`with_balancing`) on undamped oscillators `ẍ = −ω² x` with ω from 10 to
    /// 10⁴ rad/s in `[x, v]` coordinates: `‖M‖₁ = ω_max²` while the spectral radius is
    /// `ω_max`, so the balanced depth is at least 8 levels shallower, and the balanced flow
    /// matches the closed form `x = x₀ cos ωτ + (v₀/ω) sin ωτ`, `v = −x₀ ω sin ωτ + v₀ cos ωτ`
    /// to 1e-11 of each oscillator's amplitude `√(x₀²ω² + v₀²)`, on and between the dyadic
    /// grid — more accurately than without balancing (whose error on the fastest oscillator
    /// is ~1e-8 here: the Padé and squaring errors scale with the inflated norm).
    #[test]
    fn balancing_cuts_the_depth_of_badly_scaled_systems_and_keeps_the_flow() {
        let omegas = [10.0, 100.0, 1000.0, 1e4];
        let (a, n) = (oscillators(&omegas), 2 * omegas.len());
        let sys = AffineSystem::new(vec![(a, vec![0.0; n])], vec![], intervals()).unwrap();
        let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7 + 0.3).sin()).collect();
        let dt = 2e-3;
        let mut plain = ExactAffine::new(&sys).unwrap();
        plain.prepare(dt).unwrap();
        let mut bal = ExactAffine::new(&sys).unwrap().with_balancing();
        bal.prepare(dt).unwrap();
        assert!(
            bal.levels() + 8 <= plain.levels(),
            "levels {} (balanced) vs {}",
            bal.levels(),
            plain.levels()
        );
        let mut worst = [0.0f64; 2];
        // A state of order 1 and one far below the affine component's 1 (a decayed motion:
        // the balanced Taylor series once stopped after one term there, 3 % off).
        let mut tiny = [0.0f64; 2];
        for size in [1.0, 1e-40] {
            let x0: Vec<f64> = x0.iter().map(|v| v * size).collect();
            for tau in [dt / 1024.0, dt / 3.0, 0.5 * dt, 0.7 * dt, dt] {
                for (e, ex) in [&mut plain, &mut bal].into_iter().enumerate() {
                    ex.load(&x0);
                    ex.propagate(0, tau, None);
                    for (k, w) in omegas.iter().enumerate() {
                        let (x, v) = (x0[2 * k], x0[2 * k + 1]);
                        let (c, s) = ((w * tau).cos(), (w * tau).sin());
                        let amp = (x * x * w * w + v * v).sqrt();
                        let ex_ = (ex.z[2 * k] - (x * c + v / w * s)).abs() * w / amp;
                        let ev = (ex.z[2 * k + 1] - (-x * w * s + v * c)).abs() / amp;
                        let slot = if size == 1.0 { &mut worst } else { &mut tiny };
                        slot[e] = slot[e].max(ex_).max(ev);
                    }
                }
            }
        }
        assert!(tiny[1] < 1e-11, "balanced, tiny state {:e}", tiny[1]);
        assert!(
            worst[1] < 1e-11,
            "balanced {:e}, plain {:e}",
            worst[1],
            worst[0]
        );
        assert!(
            worst[1] <= worst[0],
            "balanced {:e}, plain {:e}",
            worst[1],
            worst[0]
        );
    }

    /// `with_auto_balancing` chooses the balanced halvings where they save at least
    /// [`AUTO_BALANCE_MIN_SAVING`] levels (the badly scaled oscillators above: its flow is then
    /// bit for bit `with_balancing`'s) and the plain ones otherwise (a random, well-scaled
    /// system: bit for bit `new`'s), on and between the dyadic grid.
    #[test]
    fn auto_balancing_balances_only_where_it_saves_levels() {
        let omegas = [10.0, 100.0, 1000.0, 1e4];
        let (a, n) = (oscillators(&omegas), 2 * omegas.len());
        let stiff = AffineSystem::new(vec![(a, vec![0.0; n])], vec![], intervals()).unwrap();
        let tame = random_system(6, 50.0, 3);
        let dt = 2e-3;
        for (label, sys, want_balanced) in [("stiff", &stiff, true), ("tame", &tame, false)] {
            let n = crate::system::Switching::n_states(sys);
            let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7 + 0.3).sin()).collect();
            let mut auto = ExactAffine::new(sys).unwrap().with_auto_balancing();
            auto.prepare(dt).unwrap();
            let mut twin = if want_balanced {
                ExactAffine::new(sys).unwrap().with_balancing()
            } else {
                ExactAffine::new(sys).unwrap()
            };
            twin.prepare(dt).unwrap();
            let mut plain = ExactAffine::new(sys).unwrap();
            plain.prepare(dt).unwrap();
            let mut bal = ExactAffine::new(sys).unwrap().with_balancing();
            bal.prepare(dt).unwrap();
            assert_eq!(auto.balanced(), want_balanced, "{label}");
            assert_eq!(
                plain.levels() >= bal.levels() + AUTO_BALANCE_MIN_SAVING,
                want_balanced,
                "{label}: levels {} plain, {} balanced",
                plain.levels(),
                bal.levels()
            );
            assert_eq!(auto.levels(), twin.levels(), "{label}");
            for tau in [dt / 1024.0, dt / 3.0, 0.7 * dt, dt] {
                for ex in [&mut auto, &mut twin] {
                    ex.load(&x0);
                    ex.propagate(0, tau, None);
                }
                let bits = |ex: &ExactAffine<'_, AffineSystem>| -> Vec<u64> {
                    ex.z[..n].iter().map(|v| v.to_bits()).collect()
                };
                assert_eq!(bits(&auto), bits(&twin), "{label} at {tau}");
            }
        }
    }

    /// `A x` by [`MatVec`] under `simd`, checked against the plain sum for many sizes.
    fn check_mat_vec<S: Simd>(simd: S, label: &str) {
        // Sizes cover one to nine vectors per column (every row-block split) and sizes that
        // are not a multiple of the padding.
        let mut rng = Rng(7);
        for size in [1, 2, 3, 4, 5, 7, 8, 9, 16, 28, 31, 33, 37, 41, 64, 70] {
            let m = Mat::from_fn(size, size, |_, _| rng.unit());
            let d = Dense::new(m.as_ref());
            assert_eq!(d.ld % ROW_PAD, 0);
            // Entries past the column count must not be read.
            let mut x = vec![f64::NAN; d.ld];
            for v in x.iter_mut().take(size) {
                *v = rng.unit();
            }
            let mut y = vec![f64::NAN; d.ld];
            MatVec {
                a: &d,
                x: &x,
                y: &mut y,
            }
            .with_simd(simd);
            for i in 0..size {
                let want: f64 = (0..size).map(|j| m[(i, j)] * x[j]).sum();
                let tol =
                    4.0 * f64::EPSILON * (0..size).map(|j| (m[(i, j)] * x[j]).abs()).sum::<f64>();
                assert!(
                    (y[i] - want).abs() <= tol,
                    "{label}, size {size}, row {i}: {} vs {want}",
                    y[i]
                );
            }
            assert!(
                y[size..].iter().all(|v| *v == 0.0),
                "{label} {size}: padding"
            );
        }
    }

    #[test]
    fn simd_mat_vec_matches_the_plain_product_for_all_block_shapes() {
        use faer::traits::pulp::{Scalar, Scalar512b};
        struct Dispatched;
        impl WithSimd for Dispatched {
            type Output = ();
            fn with_simd<S: Simd>(self, simd: S) {
                check_mat_vec(simd, "dispatched");
            }
        }
        Arch::new().dispatch(Dispatched);
        // The fallback without SIMD, and 8-lane vectors wider than the padding (the AVX-512
        // layout: the rows past the last whole vector take the scalar tail).
        check_mat_vec(Scalar, "scalar");
        check_mat_vec(Scalar512b, "8 lanes");
    }

    #[test]
    fn taylor_series_is_the_same_for_every_simd_width() {
        use faer::traits::pulp::{Scalar, Scalar512b};
        let n = 6;
        let sys = random_system(n, 1000.0, 5);
        let mut ex = ExactAffine::new(&sys).unwrap();
        ex.prepare(0.01).unwrap();
        let x: Vec<f64> = (0..n).map(|i| 0.3 + (i as f64).cos()).collect();
        let delta = 0.2 / ex.aug_norm;
        let want = reference(&ex, &x, delta);
        let ld = ex.region(0).aug.ld;
        let run = |f: &dyn Fn(TaylorOp<'_>)| {
            let mut z = vec![0.0; ld];
            z[..n].copy_from_slice(&x);
            z[n] = 1.0;
            let (mut term, mut next) = (vec![0.0; ld], vec![0.0; ld]);
            f(TaylorOp {
                aug: &ex.cache[0].as_ref().unwrap().aug,
                delta,
                weights: &ex.weights,
                z: &mut z,
                term: &mut term,
                next: &mut next,
            });
            z
        };
        let arch = ex.arch;
        for (label, z) in [
            ("dispatched", run(&|op| arch.dispatch(op))),
            ("scalar", run(&|op| op.with_simd(Scalar))),
            ("8 lanes", run(&|op| op.with_simd(Scalar512b))),
        ] {
            let err = max_rel(&z[..n], &want);
            assert!(err < 1e-14, "{label}: {err:e}");
            assert_eq!(z[n], 1.0, "{label}");
        }
    }

    #[test]
    fn propagation_matches_a_fresh_exponential_at_any_offset() {
        // ‖M‖₁ Δt ≈ 30: eight dyadic levels; offsets on and between the dyadic grid, and full
        // steps off by round-off (the first-order correction, with and without the start rate).
        let n = 9;
        let sys = random_system(n, 1000.0, 3);
        let mut ex = ExactAffine::new(&sys).unwrap();
        let dt = 0.03;
        ex.prepare(dt).unwrap();
        assert!(ex.levels >= 6, "levels {}", ex.levels);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut fx = vec![0.0; n];
        ex.rate(0, 0.0, &x, &mut fx);
        let mut out = vec![0.0; n];
        for tau in [
            0.0,
            1e-9,
            dt / 1024.0,
            dt / 3.0,
            0.5 * dt,
            0.7 * dt,
            dt * (1.0 - 1e-7),
            dt * (1.0 - 1e-12),
            dt,
            dt * (1.0 + 1e-12),
        ] {
            let want = reference(&ex, &x, tau);
            ex.advance(0, 0.0, &x, &fx, tau, &mut out);
            let e1 = max_rel(&out, &want);
            ex.load(&x);
            ex.propagate(0, tau, None);
            let e2 = max_rel(&ex.z[..n], &want);
            assert!(e1 < 1e-13 && e2 < 1e-13, "τ = {tau:e}: {e1:e}, {e2:e}");
        }
        // The rate is A x + b.
        let a = sys.matrix(0);
        for i in 0..n {
            let want: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() + sys.offset(0)[i];
            assert!((fx[i] - want).abs() < 1e-12 * want.abs().max(1.0));
        }
    }

    #[test]
    fn landing_on_an_oblique_surface_finds_the_root_of_the_exact_solution() {
        // ṡ from the precomputed Mᵀw: the landed τ must be the root of w·x(τ) − c for the
        // exact solution, found here independently by bisection on fresh exponentials.
        let n = 5;
        let sys = random_system(n, 200.0, 11);
        let mut ex = ExactAffine::new(&sys).unwrap();
        let dt = 0.02;
        ex.prepare(dt).unwrap();
        let x0: Vec<f64> = (0..n).map(|i| 1.0 + 0.3 * i as f64).collect();
        let w: Vec<f64> = (0..n).map(|i| 1.0 - 0.4 * i as f64).collect();
        let s_of = |x: &[f64], c: f64| w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() - c;
        // Put the surface at the value s takes at 0.37 Δt, so the bracket is [0, Δt].
        let c = s_of(&reference(&ex, &x0, 0.37 * dt), 0.0);
        let surf = Surface::linear(w.clone(), c).unwrap();
        let mut f0 = vec![0.0; n];
        ex.rate(0, 0.0, &x0, &mut f0);
        let x_end = reference(&ex, &x0, dt);
        let mut f_end = vec![0.0; n];
        ex.rate(0, dt, &x_end, &mut f_end);
        let (s_lo, s_hi) = (surf.value(&x0), surf.value(&x_end));
        assert!(s_lo * s_hi < 0.0, "no sign change: {s_lo} {s_hi}");
        let p = LandingProblem {
            region: 0,
            t0: 0.0,
            x0: &x0,
            f0: &f0,
            surface: &surf,
            lo: 0.0,
            hi: dt,
            x_lo: &x0,
            f_lo: &f0,
            s_hi,
            d_hi: surf.rate(&f_end),
        };
        let mut out = vec![0.0; n];
        let landed = ex.land(&p, &mut out);
        let (mut a, mut b) = (0.0, dt);
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if (s_of(&reference(&ex, &x0, m), c) < 0.0) == (s_lo < 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        assert!((landed.tau - a).abs() < 1e-14, "τ {} vs {a}", landed.tau);
        assert!(max_rel(&out, &reference(&ex, &x0, landed.tau)) < 1e-13);
        assert!(surf.value(&out).abs() < 1e-14 * c.abs().max(1.0));
    }
}
