//! The exact propagator's side of the driver ([`Integrator`] for [`ExactAffine`]): the step
//! preparation (dyadic depth, balancing decision, halvings), rates, the dense solution inside
//! a step, and landings by safeguarded Newton on the exact solution, warm-started by the root
//! of the driver's cubic Hermite interpolant. Separate from the cache and propagation because
//! it is the contract with the driver, tested against bisection on fresh exponentials.

use super::simd::{mat_vec_ref, plain_weights};
use super::{Balancing, ExactAffine, AUTO_BALANCE_MIN_SAVING, MAX_LEVELS, MIN_LEVELS};
use crate::driver::{
    bracketed_root, bracketed_root_from, hermite, hermite_slope, Integrator, Landed, LandingProblem,
};
use crate::error::HenonError;
use crate::system::PiecewiseAffine;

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
        // Auto balancing saves at most the plain depth itself (the balanced one is at least
        // `MIN_LEVELS`): below the saving it asks for, it cannot pay, so its scale is not
        // computed (the same decision, without the Parlett–Reinsch sweep over every region on
        // every build of a periodic-orbit flow).
        let hopeless = self.balancing == Balancing::Auto
            && depth(plain) < MIN_LEVELS + AUTO_BALANCE_MIN_SAVING;
        let (balance, norm) = match self.balancing {
            Balancing::Off => (false, plain),
            Balancing::Auto if hopeless => {
                self.scale.fill(1.0);
                self.weights = plain_weights(self.n, self.weights.len());
                (false, plain)
            }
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
