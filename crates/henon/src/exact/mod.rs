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
//! squaring chain where they can. A per-region eigendecomposition to iterate Newton on a modal
//! `s(τ)` was considered and not done: a landing needs only ~5 mat-vecs besides its one dyadic
//! product, which is about what the `O(N)` complex exponentials per iterate and the `O(N²)` modal
//! projection of `z₀` cost, while its accuracy would hinge on the eigenvector conditioning.
//!
//! Layout: this module holds [`ExactAffine`], its settings, the per-region cache of the
//! halvings and the dyadic propagation; `simd` the mat-vec and Taylor kernels on aligned,
//! row-padded matrices (the one place with SIMD code, tested against plain sums for every
//! vector width); `integrator` the driver's side ([`Integrator`](crate::Integrator): step
//! preparation, rates, dense output and Newton landings on the exact solution).

mod integrator;
mod simd;

use faer::traits::pulp::Arch;
use faer::Mat;

use simd::{plain_weights, Aligned, Dense, MatVec, TaylorOp, ROW_PAD};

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
    /// Per region, built on its first visit ([`Integrator::enter`](crate::Integrator::enter)): a
    /// run through a few of many regions (3^k for k freeplays) builds only those.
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
    /// (decided by [`Integrator::prepare`](crate::Integrator::prepare) from `balancing`).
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
            return Err(HenonError::OutOfRange {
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
            return Err(HenonError::IndexOutOfRange {
                field: "cache limit",
                value: 0,
                allowed: "> 0 bytes".into(),
            });
        }
        self.cache_limit = limit;
        Ok(self)
    }

    /// Bytes of region data cached so far (matrices of the regions visited since the last
    /// [`Integrator::prepare`](crate::Integrator::prepare) with a new step).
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

    /// Builds region `r`'s halvings `e^{M Δt/2^m}` (after
    /// [`Integrator::prepare`](crate::Integrator::prepare)).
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

    /// Region `r`'s data, built now when the caller skipped
    /// [`Integrator::enter`](crate::Integrator::enter) (direct calls of `advance`/`land`; the
    /// driver always enters first, which also enforces the cache limit and reports an overflowing
    /// exponential as an error).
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

    /// The exact solution of region `r` from `x` after `τ ∈ [0, Δt]` of the prepared step,
    /// written to `out`: `x(τ) = [e^{M τ} [x; 1]]_{0..N}` (thesis §3.1, sub-linear region
    /// `ẋ = A_r x + b_r`), the dyadic product of the cached halvings times the Taylor
    /// remainder. The same flow as [`Integrator::advance`](crate::Integrator::advance) without
    /// its start rate: a `τ` that is `Δt` up to round-off takes its first-order correction from
    /// `A_r x + b_r` computed here. Call after [`Integrator::prepare`](crate::Integrator::prepare)
    /// (a region not yet built is built now; one whose halvings overflow gives NaN states).
    pub fn flow(&mut self, r: usize, x: &[f64], tau: f64, out: &mut [f64]) {
        self.load(x);
        self.propagate(r, tau, None);
        out.copy_from_slice(&self.z[..self.n]);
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
