//! Runge–Kutta integration with Hénon's technique (thesis §3.1.1, Eq. 12–13; App. B).
//!
//! A crossing bracketed in a step is reached by one RK step of the transformed system with the
//! surface function `s = w·x` as independent variable (Eq. 13 for `w = e_k`):
//! `dx/ds = f/(w·f)`, `dt/ds = 1/(w·f)`, with the step `Δs = c − w·x` (§3.1.1 step 1). The
//! time to the crossing is the `t` component of the result (step 2); the driver then switches
//! region and finishes the step in time (step 3).
//!
//! Instead of replacing `x_k` by `t` in the state as in Eq. (13), `t` is appended as an extra
//! component; for `w = e_k` the `x_k` component integrates `dx_k/ds = 1` exactly, so both forms
//! give the same numbers, and the appended form also serves general linear surfaces.

use crate::driver::{bracketed_root, Integrator, Landed, LandingProblem};
use crate::error::HenonError;
use crate::system::PiecewiseRhs;
use crate::tableau::{ButcherTableau, RkWork};

/// Largest relative change `κ = |ṡ(hi) − ṡ(lo)| / min(|ṡ(lo)|, |ṡ(hi)|)` of the rate across the
/// bracket for which the Hénon step is used.
///
/// The step integrates `x(s)`, `t(s)` with an RK step of size `Δs`; near an extreme of `s`
/// these have a square-root branch point at distance `D` with `κ ≈ Δs/(2D)`, and the RK error
/// in `s` grows like `(Δs/D)^{p+1}`, i.e. like `κ^{p+1}` where the time-domain RK error grows
/// like `(ω Δt)^{p+1}`. Transversal crossings have `κ ~ ω Δt` (`≈ 0.05` for the
/// `Δt ≈ 1/(20 ω_max)` of App. B), so they keep the Hénon step; above `0.3` (a crossing right
/// after an extreme of `s`, or near-grazing) the crossing is solved in time instead, on the
/// RK dense solution `x(τ) = Φ_τ(x_0)`, which has no singularity there.
pub const HENON_MAX_RATE_CHANGE: f64 = 0.3;

/// Relative slack, as a fraction of the bracket width, within which a Hénon landing time is
/// accepted: a safety net on top of [`HENON_MAX_RATE_CHANGE`].
const HENON_BRACKET_SLACK: f64 = 0.01;

/// Explicit RK integration of a [`PiecewiseRhs`] with Hénon event location.
#[derive(Debug)]
pub struct RkHenon<'s, S: PiecewiseRhs + ?Sized> {
    sys: &'s S,
    tableau: ButcherTableau,
    work: RkWork,
    work_s: RkWork,
    y: Vec<f64>,
    y_out: Vec<f64>,
    k1: Vec<f64>,
    xt: Vec<f64>,
    ft: Vec<f64>,
}

impl<'s, S: PiecewiseRhs + ?Sized> RkHenon<'s, S> {
    /// Integrator for `sys` with the given method (e.g. [`ButcherTableau::rk4`], Eq. 38).
    pub fn new(sys: &'s S, tableau: ButcherTableau) -> Self {
        let n = sys.n_states();
        let s = tableau.stages();
        Self {
            sys,
            work: RkWork::new(s, n),
            work_s: RkWork::new(s, n + 1),
            tableau,
            y: vec![0.0; n + 1],
            y_out: vec![0.0; n + 1],
            k1: vec![0.0; n + 1],
            xt: vec![0.0; n],
            ft: vec![0.0; n],
        }
    }

    /// The method.
    pub fn tableau(&self) -> &ButcherTableau {
        &self.tableau
    }

    /// Eq. (13): one RK step of size `Δs = −s(x_lo)` in the variable `s = w·x`, from `x_lo`.
    /// Returns the time offset of the landing from `x_lo` (the state is left in `y_out`).
    fn henon_step(&mut self, p: &LandingProblem<'_>) -> f64 {
        let n = p.x0.len();
        let sys = self.sys;
        let region = p.region;
        let surface = p.surface;
        let d_lo = surface.rate(p.f_lo);
        let t_lo = p.t0 + p.lo;
        self.y[..n].copy_from_slice(p.x_lo);
        self.y[n] = t_lo;
        for (k, f) in self.k1[..n].iter_mut().zip(p.f_lo) {
            *k = f / d_lo;
        }
        self.k1[n] = 1.0 / d_lo;
        let ds = -surface.value(p.x_lo);
        self.tableau.step(
            |_s, y: &[f64], dy: &mut [f64]| {
                let (dx, dt) = dy.split_at_mut(n);
                sys.rhs(region, y[n], &y[..n], dx);
                let d = surface.rate(dx);
                for v in dx.iter_mut() {
                    *v /= d;
                }
                dt[0] = 1.0 / d;
            },
            0.0,
            &self.y,
            ds,
            Some(&self.k1),
            &mut self.work_s,
            &mut self.y_out,
        );
        self.y_out[n] - t_lo
    }
}

impl<S: PiecewiseRhs + ?Sized> Integrator for RkHenon<'_, S> {
    type System = S;

    fn system(&self) -> &S {
        self.sys
    }

    fn prepare(&mut self, _dt: f64) -> Result<(), HenonError> {
        Ok(())
    }

    fn rate(&mut self, region: usize, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.sys.rhs(region, t, x, dxdt);
    }

    fn advance(&mut self, region: usize, t: f64, x: &[f64], fx: &[f64], tau: f64, out: &mut [f64]) {
        let sys = self.sys;
        self.tableau.step(
            |t, x, dx| sys.rhs(region, t, x, dx),
            t,
            x,
            tau,
            Some(fx),
            &mut self.work,
            out,
        );
    }

    fn land(&mut self, p: &LandingProblem<'_>, out: &mut [f64]) -> Landed {
        let n = p.x0.len();
        let d_lo = p.surface.rate(p.f_lo);
        let kappa = (p.d_hi - d_lo).abs() / d_lo.abs().min(p.d_hi.abs());
        if kappa <= HENON_MAX_RATE_CHANGE {
            let dt_tilde = self.henon_step(p);
            let tau = p.lo + dt_tilde;
            let slack = HENON_BRACKET_SLACK * (p.hi - p.lo);
            let finite = self.y_out.iter().all(|v| v.is_finite());
            if finite && tau >= p.lo - slack && tau <= p.hi + slack {
                out.copy_from_slice(&self.y_out[..n]);
                p.surface.project(out);
                return Landed {
                    tau,
                    fallback: false,
                };
            }
        }
        // Ill-conditioned change of variable: solve s(Φ_τ(x0)) = 0 on the bracket in time.
        let (region, t0) = (p.region, p.t0);
        let s_lo = p.surface.value(p.x_lo);
        let s_hi = p.s_hi;
        let mut xt = std::mem::take(&mut self.xt);
        let mut ft = std::mem::take(&mut self.ft);
        let tau = bracketed_root(
            |tau| {
                self.advance(region, t0, p.x0, p.f0, tau, &mut xt);
                self.sys.rhs(region, t0 + tau, &xt, &mut ft);
                (p.surface.value(&xt), p.surface.rate(&ft))
            },
            p.lo,
            p.hi,
            s_lo,
            s_hi,
        );
        self.advance(region, t0, p.x0, p.f0, tau, out);
        p.surface.project(out);
        self.xt = xt;
        self.ft = ft;
        Landed {
            tau,
            fallback: true,
        }
    }
}
