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

use faer::Mat;

use crate::driver::{bracketed_root_from, Integrator, Landed, LandingProblem};
use crate::error::HenonError;
use crate::expm::{expm, norm1};
use crate::system::{check_matrix_finite, PiecewiseAffine};

/// Fewest cached dyadic levels (the norm alone decides; small `‖M‖ Δt` needs only `E(Δt)`).
const MIN_LEVELS: usize = 0;
/// Most cached dyadic levels.
const MAX_LEVELS: usize = 60;
/// Bound on `‖M‖₁ δ` of the Taylor remainder (about 13 terms to reach `2^-53`).
const TAYLOR_NORM: f64 = 0.25;

#[derive(Debug, Clone)]
struct RegionCache {
    /// `e^{M Δt / 2^m}`, `m = 0..=levels`.
    powers: Vec<Mat<f64>>,
    /// The augmented matrix `M`.
    aug: Mat<f64>,
}

/// Exact propagator of a [`PiecewiseAffine`] system.
#[derive(Debug)]
pub struct ExactAffine<'s, S: PiecewiseAffine + ?Sized> {
    sys: &'s S,
    n: usize,
    dt: f64,
    levels: usize,
    cache: Vec<RegionCache>,
    z: Vec<f64>,
    z2: Vec<f64>,
    term: Vec<f64>,
    xt: Vec<f64>,
    ft: Vec<f64>,
    xp: Vec<f64>,
    /// Largest `‖M_r‖₁` over the regions (bounds the Taylor warm-start reach).
    aug_norm: f64,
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
        Ok(Self {
            sys,
            n,
            dt: f64::NAN,
            levels: 0,
            cache: Vec::new(),
            z: vec![0.0; n + 1],
            z2: vec![0.0; n + 1],
            term: vec![0.0; n + 1],
            xt: vec![0.0; n],
            ft: vec![0.0; n],
            xp: vec![0.0; n],
            aug_norm: 0.0,
        })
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

    /// `out = x(τ)` from `x(0) = x` in region `r`, for `τ ∈ [0, Δt]` of the prepared step.
    fn eval(&mut self, r: usize, x: &[f64], tau: f64, out: &mut [f64]) {
        let n = self.n;
        let cache = &self.cache[r];
        self.z[..n].copy_from_slice(x);
        self.z[n] = 1.0;
        // Full steps: the driver's step length `t0 + iΔt − (t0 + (i−1)Δt)` differs from Δt by
        // round-off, which must not send every step down the dyadic path below (≈ 5× slower).
        // The remainder is applied to first order: |δ|·‖M‖ ≲ 1e-9·‖M‖Δt keeps it at round-off.
        let delta_full = tau - self.dt;
        if delta_full.abs() <= 1e-9 * self.dt {
            mat_vec(&cache.powers[0], &self.z, &mut self.z2);
            if delta_full != 0.0 {
                mat_vec(&cache.aug, &self.z2, &mut self.term);
                for (y, d) in self.z2.iter_mut().zip(&self.term) {
                    *y += delta_full * d;
                }
            }
            out.copy_from_slice(&self.z2[..n]);
            return;
        }
        let levels = self.levels;
        let unit = self.dt / (1u64 << levels) as f64;
        let q = ((tau / unit).floor().max(0.0) as u64).min(1u64 << levels);
        let delta = tau - q as f64 * unit;
        for bit in 0..=levels {
            if q & (1u64 << bit) != 0 {
                // Bit `bit` stands for τ-part 2^bit·unit = Δt/2^(levels−bit).
                mat_vec(&cache.powers[levels - bit], &self.z, &mut self.z2);
                std::mem::swap(&mut self.z, &mut self.z2);
            }
        }
        if delta > 0.0 {
            // Taylor series of e^{M δ} z; ‖M δ‖₁ ≤ 1/4 makes the terms shrink at least 4k-fold.
            self.term.copy_from_slice(&self.z);
            let mut k = 1.0;
            for _ in 0..30 {
                mat_vec(&cache.aug, &self.term, &mut self.z2);
                let f = delta / k;
                let mut tn: f64 = 0.0;
                let mut zn: f64 = 0.0;
                for ((t, z2), z) in self.term.iter_mut().zip(&self.z2).zip(self.z.iter_mut()) {
                    *t = f * z2;
                    *z += *t;
                    tn = tn.max(t.abs());
                    zn = zn.max(z.abs());
                }
                if tn <= f64::EPSILON * 0.25 * zn {
                    break;
                }
                k += 1.0;
            }
        }
        out.copy_from_slice(&self.z[..n]);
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
    let p = |u: f64| {
        let (u2, u3) = (u * u, u * u * u);
        let v = (2.0 * u3 - 3.0 * u2 + 1.0) * s_a
            + (u3 - 2.0 * u2 + u) * ga
            + (-2.0 * u3 + 3.0 * u2) * s_b
            + (u3 - u2) * gb;
        let dv = (6.0 * u2 - 6.0 * u) * s_a
            + (3.0 * u2 - 4.0 * u + 1.0) * ga
            + (-6.0 * u2 + 6.0 * u) * s_b
            + (3.0 * u2 - 2.0 * u) * gb;
        (v, dv)
    };
    let (mut a, mut b, mut va) = (0.0, 1.0, s_a);
    let mut u = s_a / (s_a - s_b);
    for _ in 0..30 {
        let (v, dv) = p(u);
        if (v < 0.0) == (va < 0.0) {
            a = u;
            va = v;
        } else {
            b = u;
        }
        let un = u - v / dv;
        let next = if un.is_finite() && un > a && un < b {
            un
        } else {
            0.5 * (a + b)
        };
        if (next - u).abs() <= 1e-15 {
            u = next;
            break;
        }
        u = next;
    }
    Some(lo + u * h)
}

/// `y = A x` for the small dense matrices of this module. A column-major axpy loop: at
/// N ≈ 28–37 the dispatch of a general matmul costs more than the product (measured: the
/// exact 20 s A1 run went from 16.6 ms to the figure in the benches).
impl<S: PiecewiseAffine + ?Sized> ExactAffine<'_, S> {
    /// `out = e^{A δ}·x` (affine part included) by the Taylor series alone, for
    /// `‖M‖₁ |δ|` small: the Newton iterates of a landing are close to each other, so each
    /// new one is reached from the previous in a few terms instead of the dyadic product.
    fn taylor_from(&mut self, r: usize, x: &[f64], delta: f64, out: &mut [f64]) {
        let n = self.n;
        let cache = &self.cache[r];
        self.z[..n].copy_from_slice(x);
        self.z[n] = 1.0;
        self.term.copy_from_slice(&self.z);
        let mut k = 1.0;
        for _ in 0..40 {
            mat_vec(&cache.aug, &self.term, &mut self.z2);
            let f = delta / k;
            let mut tn: f64 = 0.0;
            let mut zn: f64 = 0.0;
            for ((t, z2), z) in self.term.iter_mut().zip(&self.z2).zip(self.z.iter_mut()) {
                *t = f * z2;
                *z += *t;
                tn = tn.max(t.abs());
                zn = zn.max(z.abs());
            }
            if tn <= f64::EPSILON * 0.25 * zn {
                break;
            }
            k += 1.0;
        }
        out.copy_from_slice(&self.z[..n]);
    }
}

fn mat_vec(a: &Mat<f64>, x: &[f64], y: &mut [f64]) {
    mat_vec_ref(a.as_ref(), x, y);
}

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
        let augs: Vec<Mat<f64>> = (0..self.sys.n_regions())
            .map(|r| self.augmented(r))
            .collect();
        let norm = augs.iter().map(|m| norm1(m.as_ref())).fold(0.0, f64::max);
        self.aug_norm = norm;
        let levels = ((norm * dt / TAYLOR_NORM).log2().ceil().max(0.0) as usize)
            .clamp(MIN_LEVELS, MAX_LEVELS);
        let mut cache = Vec::with_capacity(augs.len());
        for aug in augs {
            let mut powers = Vec::with_capacity(levels + 1);
            for m in 0..=levels {
                let h = dt / (1u64 << m) as f64;
                let scaled = Mat::from_fn(aug.nrows(), aug.ncols(), |i, j| aug[(i, j)] * h);
                powers.push(expm(scaled.as_ref())?);
            }
            cache.push(RegionCache { powers, aug });
        }
        self.cache = cache;
        self.levels = levels;
        self.dt = dt;
        Ok(())
    }

    fn rate(&mut self, region: usize, _t: f64, x: &[f64], dxdt: &mut [f64]) {
        mat_vec_ref(self.sys.matrix(region), x, dxdt);
        for (d, b) in dxdt.iter_mut().zip(self.sys.offset(region)) {
            *d += b;
        }
    }

    fn advance(
        &mut self,
        region: usize,
        _t: f64,
        x: &[f64],
        _fx: &[f64],
        tau: f64,
        out: &mut [f64],
    ) {
        self.eval(region, x, tau, out);
    }

    fn land(&mut self, p: &LandingProblem<'_>, out: &mut [f64]) -> Landed {
        let region = p.region;
        let s_lo = p.surface.value(p.x_lo);
        let mut xt = std::mem::take(&mut self.xt);
        let mut ft = std::mem::take(&mut self.ft);
        let s_hi = p.s_hi;
        // Warm start: each Newton iterate from the previous one when they are close
        // (‖M‖₁|Δτ| ≤ 1/4), from x0 by the dyadic product otherwise.
        let reach = TAYLOR_NORM / self.aug_norm.max(f64::MIN_POSITIVE);
        let mut prev: Option<f64> = None;
        let mut xp = std::mem::take(&mut self.xp);
        // Start Newton at the root of the cubic Hermite interpolant of s on the bracket
        // (from s, ṡ at both ends; O(h⁴) accurate), so that one dyadic evaluation and one or
        // two Taylor warm starts usually finish the landing.
        let d_lo = p.surface.rate(p.f_lo);
        let guess = hermite_root(p.lo, p.hi, s_lo, d_lo, s_hi, p.d_hi);
        let tau = bracketed_root_from(
            |tau| {
                match prev {
                    Some(tp) if (tau - tp).abs() <= reach => {
                        xp.copy_from_slice(&xt);
                        self.taylor_from(region, &xp, tau - tp, &mut xt);
                    }
                    _ => self.eval(region, p.x0, tau, &mut xt),
                }
                prev = Some(tau);
                self.rate(region, 0.0, &xt, &mut ft);
                (p.surface.value(&xt), p.surface.rate(&ft))
            },
            p.lo,
            p.hi,
            s_lo,
            s_hi,
            guess,
        );
        if prev == Some(tau) {
            out.copy_from_slice(&xt);
        } else {
            self.eval(region, p.x0, tau, out);
        }
        p.surface.project(out);
        self.xt = xt;
        self.ft = ft;
        self.xp = xp;
        Landed {
            tau,
            fallback: false,
        }
    }
}
