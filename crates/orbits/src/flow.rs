//! The flow map `φ(x₀, t)` of a piecewise-affine system and its exact Jacobian.
//!
//! Inside region `r` the flow is affine, `ẋ = A_r x + b_r`, so its Jacobian over a segment of
//! length `τ` is `e^{A_r τ}`. At a located crossing of a switching surface `w·x = c` from
//! region `r⁻` (rate `f⁻`) into `r⁺` (rate `f⁺`) the perturbed trajectories cross at slightly
//! different times, which the saltation matrix
//!
//! `S = I + (f⁺ − f⁻) wᵀ / (wᵀ f⁻)`
//!
//! accounts for. `S = I` where the vector field is continuous across the surface (a freeplay
//! boundary: the restoring force has a kink, not a jump); it is not the identity where the
//! rate jumps (a Coulomb friction sign change, the entry into or exit from a stick phase).
//! The Jacobian of the whole flow is the product `e^{A_{r_m} τ_m} S_m ⋯ S_1 e^{A_{r_0} τ_0}`.
//!
//! **Stick phases** need nothing special: entering stick is a crossing of `u̇ = 0` into a region
//! whose rate `P(A x + b)` has a zero `u̇` row, so `S` maps every perturbation to `δu̇ = 0`
//! (the state loses that dimension, and the monodromy gets a zero multiplier), and leaving it is
//! a crossing of the linear surface `f_hold = ±C`.
//!
//! The trajectory itself comes from `henon`'s exact propagator with every crossing located, so
//! the flow never crosses a surface it does not switch on.

#![allow(non_snake_case)]

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use henon::{
    EventKind, ExactAffine, Integrator, PiecewiseAffine, Settings, Side, StopReason,
    SurfaceHandling,
};

use crate::error::{invalid, OrbitError};

/// A located crossing of a switching surface along a flow.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Time from the start of the flow.
    pub t: f64,
    /// State on the surface.
    pub x: Vec<f64>,
    /// Switching surface index.
    pub surface: usize,
    /// Region before.
    pub from: usize,
    /// Region after.
    pub to: usize,
    /// `wᵀ f⁻`: the rate of the surface function just before the crossing (near 0: grazing).
    pub normal_rate: f64,
}

/// The result of one flow evaluation.
#[derive(Debug, Clone)]
pub struct Flow {
    /// `φ(x₀, t)`.
    pub x: Vec<f64>,
    /// Region of `x₀`.
    pub start_region: usize,
    /// Region at the end.
    pub end_region: usize,
    /// Every crossing in time order.
    pub crossings: Vec<Crossing>,
    /// `∂φ/∂x₀` when requested.
    pub jacobian: Option<Mat<f64>>,
    /// `∂φ/∂t = f(φ)` in the end region.
    pub rate_end: Vec<f64>,
}

/// Flow evaluations of one piecewise-affine system (one parameter value).
pub struct FlowMap<'s, S: PiecewiseAffine + ?Sized> {
    sys: &'s S,
    exact: ExactAffine<'s, S>,
    dt: f64,
    divergence_bound: f64,
    n: usize,
    /// Segment exponentials `e^{A_r τ₀}` computed by [`henon::expm`], kept for the next
    /// Jacobians of this system (see [`SegmentCache`]).
    segments: SegmentCache,
    /// The propagator's balancing `D` when it balances (a badly scaled model): the segment
    /// exponentials are then taken of `D⁻¹ A_r D` and scaled back, as its halvings are.
    scale: Option<Vec<f64>>,
}

/// Bases `(r, τ₀, e^{A_r τ₀})` for segment Jacobians.
///
/// Why: Newton's iterates at one parameter value cross the same surfaces at times that differ
/// by less and less, so a segment `τ` of the next flow lies next to one `τ₀` already
/// exponentiated. `e^{A τ} = e^{A τ₀} e^{A (τ − τ₀)}` exactly (A commutes with itself), and for
/// `‖A (τ − τ₀)‖₁` small the second factor takes a low-degree Padé approximant without
/// squarings (Higham 2005, Table 2.3) instead of degree 13 after `s` squarings: on an A3
/// two-freeplay orbit (36 states, `s ≈ 6`) about a third of the matrix products. A new factor
/// is always taken from a base computed afresh, never from another product, so rounding does
/// not accumulate over iterations.
#[derive(Debug, Default)]
struct SegmentCache {
    bases: Vec<(usize, f64, Mat<f64>)>,
}

/// Reuse a base when `‖A_r (τ − τ₀)‖₁` is at most this (the `θ₅` of Higham 2005's Table 2.3:
/// a `[5/5]` Padé approximant, three matrix products and one solve).
const SEGMENT_REUSE_NORM: f64 = 2.53939833006323e-1;

/// Bases kept per system (a period crosses a few dozen surfaces at most; older entries go).
const SEGMENT_CACHE_LEN: usize = 64;

impl SegmentCache {
    /// `e^{A τ}` of region `r` (`a` = `A_r`, `a_norm` = `‖A_r‖₁`).
    fn exp(
        &mut self,
        r: usize,
        a: faer::MatRef<'_, f64>,
        a_norm: f64,
        tau: f64,
    ) -> Result<Mat<f64>, OrbitError> {
        let near = self
            .bases
            .iter()
            .filter(|(rb, _, _)| *rb == r)
            .map(|(_, t0, e0)| ((tau - t0).abs(), *t0, e0))
            .min_by(|x, y| x.0.total_cmp(&y.0));
        if let Some((d, t0, e0)) = near {
            if d == 0.0 {
                return Ok(e0.clone());
            }
            if d * a_norm <= SEGMENT_REUSE_NORM {
                let delta = tau - t0;
                let scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * delta);
                let step = henon::expm(scaled.as_ref())?;
                let mut out = Mat::<f64>::zeros(a.nrows(), a.ncols());
                matmul(
                    out.as_mut(),
                    Accum::Replace,
                    e0.as_ref(),
                    step.as_ref(),
                    1.0,
                    Par::Seq,
                );
                return Ok(out);
            }
        }
        let scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * tau);
        let e = henon::expm(scaled.as_ref())?;
        if self.bases.len() == SEGMENT_CACHE_LEN {
            self.bases.remove(0);
        }
        self.bases.push((r, tau, e.clone()));
        Ok(e)
    }
}

impl<S: PiecewiseAffine + ?Sized> std::fmt::Debug for FlowMap<'_, S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FlowMap")
            .field("n", &self.n)
            .field("dt", &self.dt)
            .finish_non_exhaustive()
    }
}

impl<'s, S: PiecewiseAffine + ?Sized> FlowMap<'s, S> {
    /// Flows of `sys` with the propagator's fixed step `dt` (the trajectory is exact for any
    /// step; `dt` only bounds how far apart two crossings of one surface may be noticed) and a
    /// divergence bound on `max |x_i|`. Every switching surface must be
    /// [`SurfaceHandling::Located`].
    pub fn new(sys: &'s S, dt: f64, divergence_bound: f64) -> Result<Self, OrbitError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(invalid("dt", dt, "finite and > 0"));
        }
        if divergence_bound.is_nan() || divergence_bound <= 0.0 {
            return Err(invalid("divergence_bound", divergence_bound, "> 0"));
        }
        for surface in 0..sys.surfaces().len() {
            let h = sys.handling(surface);
            if h != SurfaceHandling::Located {
                return Err(OrbitError::UnlocatedSurface {
                    surface,
                    handling: format!("{h:?}"),
                });
            }
        }
        // One build per parameter value and a few landings per flow: fewer cached halvings
        // and longer Taylor series are the cheaper side of the trade
        // (`ExactAffine::with_taylor_norm`). Badly scaled models (many bending modes) get
        // balanced halvings, the others keep their bits (`with_auto_balancing`).
        let mut exact = ExactAffine::new(sys)?
            .with_taylor_norm(henon::MAX_TAYLOR_NORM)?
            .with_auto_balancing();
        exact.prepare(dt)?;
        let scale = exact.balancing_scale().map(<[f64]>::to_vec);
        Ok(Self {
            sys,
            exact,
            dt,
            divergence_bound,
            n: sys.n_states(),
            segments: SegmentCache::default(),
            scale,
        })
    }

    /// The system.
    pub fn system(&self) -> &'s S {
        self.sys
    }

    /// State dimension `N`.
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// `f_r(x) = A_r x + b_r`.
    pub fn rate(&self, region: usize, x: &[f64]) -> Vec<f64> {
        rate(self.sys, region, x)
    }

    /// The region `x` starts in (the integrator's own classification).
    pub fn region_of(&self, x: &[f64]) -> usize {
        let sides: Vec<Side> = self
            .sys
            .surfaces()
            .iter()
            .map(|s| Side::of(s.value(x)))
            .collect();
        self.sys.initial_region(0.0, x, &sides)
    }

    /// `φ(x₀, t)` for `t > 0`, with its Jacobian when `jacobian` is set.
    pub fn flow(&mut self, x0: &[f64], t: f64, jacobian: bool) -> Result<Flow, OrbitError> {
        if !(t > 0.0 && t.is_finite()) {
            return Err(invalid("flow time", t, "finite and > 0"));
        }
        let settings = Settings::new(self.dt, t)?
            .with_divergence_bound(self.divergence_bound)?
            .with_event_recording(true)
            .with_switch_recording(true)
            // The start sample carries the region the driver chose, which for a state on a
            // surface follows the rate (or the system's logic), not the raw sign.
            .with_sampling(usize::MAX);
        let out = self.exact.integrate(0.0, x0, &settings, &[])?;
        match &out.stop {
            StopReason::EndTime => {}
            other => {
                return Err(OrbitError::FlowStopped {
                    t: out.t,
                    t_end: t,
                    reason: match other {
                        StopReason::Diverged { norm, .. } => {
                            format!("diverged (max |x| = {norm:.3e})")
                        }
                        StopReason::TooManyEvents { count, surface, .. } => {
                            format!("chattering: {count} events at {surface:?}")
                        }
                        _ => format!("{other:?}"),
                    },
                });
            }
        }
        let n = self.n;
        let start_region = out
            .samples
            .first()
            .map_or_else(|| self.region_of(x0), |s| s.region);
        let mut crossings = Vec::new();
        for e in &out.events {
            if let EventKind::Switch {
                surface, from, to, ..
            } = e.kind
            {
                let w = self.sys.surfaces()[surface].normal(n);
                let f_minus = self.rate(from, &e.x);
                let normal_rate = dot(&w, &f_minus);
                crossings.push(Crossing {
                    t: e.t,
                    x: e.x.clone(),
                    surface,
                    from,
                    to,
                    normal_rate,
                });
            }
        }
        let jac = if jacobian {
            let mut J = Mat::<f64>::identity(n, n);
            let mut t_prev = 0.0;
            let mut region = start_region;
            for c in &crossings {
                self.propagate_jacobian(region, c.t - t_prev, &mut J)?;
                if c.from != c.to {
                    saltation(self.sys, c, &mut J);
                }
                t_prev = c.t;
                region = c.to;
            }
            self.propagate_jacobian(region, t - t_prev, &mut J)?;
            Some(J)
        } else {
            None
        };
        let rate_end = self.rate(out.region, &out.x);
        Ok(Flow {
            x: out.x,
            start_region,
            end_region: out.region,
            crossings,
            jacobian: jac,
            rate_end,
        })
    }

    /// `J ← e^{A_r τ} J`.
    fn propagate_jacobian(
        &mut self,
        region: usize,
        tau: f64,
        J: &mut Mat<f64>,
    ) -> Result<(), OrbitError> {
        if tau <= 0.0 {
            return Ok(());
        }
        let a = self.sys.matrix(region);
        let E = match &self.scale {
            None => self
                .segments
                .exp(region, a.as_ref(), henon::norm1(a.as_ref()), tau)?,
            Some(d) => {
                // Why: unbalanced, a wing's ω² entries make ‖A τ‖₁ ~10⁵ for a segment, so
                // ~17 more squarings, each amplifying the Padé error by the inflated norm.
                // Powers of two: the similarity is exact.
                let ab = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * d[j] / d[i]);
                let eb = self
                    .segments
                    .exp(region, ab.as_ref(), henon::norm1(ab.as_ref()), tau)?;
                Mat::from_fn(eb.nrows(), eb.ncols(), |i, j| eb[(i, j)] * d[i] / d[j])
            }
        };
        let mut out = Mat::<f64>::zeros(J.nrows(), J.ncols());
        matmul(
            out.as_mut(),
            Accum::Replace,
            E.as_ref(),
            J.as_ref(),
            1.0,
            Par::Seq,
        );
        *J = out;
        Ok(())
    }
}

/// `f_r(x) = A_r x + b_r`.
pub(crate) fn rate<S: PiecewiseAffine + ?Sized>(sys: &S, region: usize, x: &[f64]) -> Vec<f64> {
    let a = sys.matrix(region);
    let b = sys.offset(region);
    (0..x.len())
        .map(|i| b[i] + (0..x.len()).map(|j| a[(i, j)] * x[j]).sum::<f64>())
        .collect()
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `J ← S J` with `S = I + (f⁺ − f⁻) wᵀ / (wᵀ f⁻)` (a rank-one update).
fn saltation<S: PiecewiseAffine + ?Sized>(sys: &S, c: &Crossing, J: &mut Mat<f64>) {
    let n = J.nrows();
    let w = sys.surfaces()[c.surface].normal(n);
    let f_minus = rate(sys, c.from, &c.x);
    let f_plus = rate(sys, c.to, &c.x);
    let jump: Vec<f64> = f_plus.iter().zip(&f_minus).map(|(p, m)| p - m).collect();
    if jump.iter().all(|d| *d == 0.0) || c.normal_rate == 0.0 {
        return;
    }
    // wᵀ J, one row.
    let wJ: Vec<f64> = (0..J.ncols())
        .map(|j| (0..n).map(|i| w[i] * J[(i, j)]).sum::<f64>())
        .collect();
    for i in 0..n {
        let g = jump[i] / c.normal_rate;
        if g == 0.0 {
            continue;
        }
        for j in 0..J.ncols() {
            J[(i, j)] += g * wJ[j];
        }
    }
}
