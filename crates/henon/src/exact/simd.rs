//! The kernels of the exact propagator: a cache-line-aligned `f64` buffer, square matrices with
//! rows padded to whole SIMD vectors, the mat-vec `y = A x` and the Taylor series of
//! `e^{M δ} z`, run under faer's runtime SIMD dispatch (pulp). Separate from the propagator
//! because it is the only SIMD code of the crate and is tested on its own for every vector
//! width (scalar, the dispatched one, 8 lanes): tests/exact.rs compiles this file into the test
//! binary, so it imports nothing of the crate (only faer).

use faer::traits::pulp::{Simd, WithSimd};
use faer::MatRef;

/// Rows of the cached matrices are padded to a multiple of this (the AVX2 `f64` width), so
/// that a column is a whole number of SIMD vectors on the usual target.
pub(super) const ROW_PAD: usize = 4;

/// A `f64` buffer whose first element is 64-byte aligned (a cache line), so that SIMD loads of
/// padded columns never straddle two lines. `Vec` only guarantees the alignment of `f64`: from
/// a 16-byte boundary every other 32-byte load would be split.
#[derive(Debug)]
pub(super) struct Aligned {
    pub(super) buf: Vec<f64>,
    pub(super) off: usize,
    pub(super) len: usize,
}

impl Aligned {
    pub(super) fn zeros(len: usize) -> Self {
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
pub(super) struct Dense {
    /// Leading dimension (padded row count).
    pub(super) ld: usize,
    /// Column-major entries, `ld × ncols`.
    pub(super) data: Aligned,
}

impl Dense {
    pub(super) fn new(m: MatRef<'_, f64>) -> Self {
        let ld = m.nrows().div_ceil(ROW_PAD) * ROW_PAD;
        let mut data = Aligned::zeros(ld * m.ncols());
        for (j, col) in data.chunks_exact_mut(ld).enumerate() {
            match m.col(j).try_as_col_major() {
                Some(c) => col[..m.nrows()].copy_from_slice(c.as_slice()),
                None => {
                    for (i, v) in col.iter_mut().take(m.nrows()).enumerate() {
                        *v = m[(i, j)];
                    }
                }
            }
        }
        Self { ld, data }
    }

    #[inline]
    pub(super) fn col(&self, j: usize) -> &[f64] {
        &self.data[j * self.ld..(j + 1) * self.ld]
    }
}

/// `y = A x` (`y` of length `A.ld`, `x` of length at least the column count).
pub(super) struct MatVec<'a> {
    pub(super) a: &'a Dense,
    pub(super) x: &'a [f64],
    pub(super) y: &'a mut [f64],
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
pub(super) struct TaylorOp<'a> {
    pub(super) aug: &'a Dense,
    pub(super) delta: f64,
    pub(super) weights: &'a [f64],
    pub(super) z: &'a mut [f64],
    pub(super) term: &'a mut [f64],
    pub(super) next: &'a mut [f64],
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
pub(super) fn plain_weights(n: usize, ld: usize) -> Aligned {
    let mut w = Aligned::zeros(ld);
    w[..=n].fill(1.0);
    w
}

/// `y = A x` for a matrix view (the rate before [`Integrator::prepare`]).
pub(super) fn mat_vec_ref(a: faer::MatRef<'_, f64>, x: &[f64], y: &mut [f64]) {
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
