//! The in-step crossing search of the driver (thesis §3.1.1 step 2, App. B "single freeplay"):
//! per surface, the sign of `s = w·x − c` and of its cubic Hermite interpolant between the ends
//! of an interval decide between a crossing, none, and a bisection; and the safeguarded Newton
//! root finder on a bracketed sign change that both integrators' landings use. Separate from
//! the step loop because it is pure numerics on one interval, with no run state.

use super::Integrator;
use crate::surface::Surface;

/// Safeguarded Newton on a bracketed sign change: `g(τ) = (s(τ), ṡ(τ))`, `s(lo)` and `s(hi)`
/// of opposite signs. Converges to the last few ulps of `τ`; never leaves `[lo, hi]` (a Newton
/// iterate outside the current bracket is replaced by its midpoint).
///
/// The landing step of thesis §3.1.1 (step 2) solved in time: both built-in integrators land
/// with it ([`RkHenon`](crate::RkHenon) on its dense solution when the Hénon step is
/// ill-conditioned, [`ExactAffine`](crate::ExactAffine) on the exact solution), and an own
/// [`Integrator::land`] can too. Returns `lo` when `s(lo) = 0` and `hi` when `s(hi) = 0` or
/// the ends have the same sign.
pub fn bracketed_root(
    g: impl FnMut(f64) -> (f64, f64),
    lo: f64,
    hi: f64,
    s_lo: f64,
    s_hi: f64,
) -> f64 {
    bracketed_root_from(g, lo, hi, s_lo, s_hi, None)
}

/// [`bracketed_root`] started from `guess` (e.g. the root of a cubic Hermite interpolant,
/// [`hermite`]) instead of the secant; a guess outside `(lo, hi)` starts at the midpoint.
pub fn bracketed_root_from(
    mut g: impl FnMut(f64) -> (f64, f64),
    lo: f64,
    hi: f64,
    s_lo: f64,
    s_hi: f64,
    guess: Option<f64>,
) -> f64 {
    if s_lo == 0.0 {
        return lo;
    }
    if s_hi == 0.0 || (s_lo < 0.0) == (s_hi < 0.0) {
        return hi;
    }
    let (mut a, mut b, mut sa) = (lo, hi, s_lo);
    let mut x = guess.unwrap_or(a - sa * (b - a) / (s_hi - sa));
    for _ in 0..200 {
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let (s, d) = g(x);
        if s == 0.0 || !s.is_finite() {
            return x;
        }
        if (s < 0.0) == (sa < 0.0) {
            a = x;
            sa = s;
        } else {
            b = x;
        }
        let step = s / d;
        let res = 2.0 * f64::EPSILON * x.abs().max(hi - lo);
        if step.abs() <= res || b - a <= res {
            return (x - step).clamp(a, b);
        }
        let xn = x - step;
        x = if xn.is_finite() && xn > a && xn < b {
            xn
        } else {
            0.5 * (a + b)
        };
    }
    x
}

/// Verdict on one interval of the in-step crossing search.
pub(super) enum Verdict {
    /// Sign change with a monotone Hermite interpolant: one transversal crossing.
    Crossing,
    /// Sign change but possibly several crossings: bisect.
    CrossingUnclear,
    /// No crossing.
    Clear,
    /// Same side at both ends, but the interpolant dips to or near the surface: bisect.
    Unclear,
}

/// How close to the surface (relative to the interpolant's dip below its end values) an
/// interior extreme may come before the interval is bisected. With a cubic Hermite error of
/// order `(ω h)²/200` of the dip, `1` leaves a wide margin while bisecting only near-grazing
/// steps.
const GRAZING_RATIO: f64 = 1.0;

/// Critical points in `(0, 1)` of the cubic Hermite interpolant [`hermite`] with values
/// `ya, yb` and derivatives (per unit of the normalised variable) `ga, gb`: the roots of the
/// quadratic [`hermite_slope`] inside the interval (`None` for a root outside it or absent).
///
/// The driver's in-step crossing search (thesis §3.1.1 step 2) bisects a step whose
/// interpolant of `s` has an interior extreme at or near the surface, so that a motion that
/// dips through a surface and back within one step is not missed.
pub fn hermite_critical_points(ya: f64, ga: f64, yb: f64, gb: f64) -> [Option<f64>; 2] {
    let a2 = 6.0 * (ya - yb) + 3.0 * (ga + gb);
    let a1 = -6.0 * (ya - yb) - (4.0 * ga + 2.0 * gb);
    let a0 = ga;
    let inside = |u: f64| if u > 0.0 && u < 1.0 { Some(u) } else { None };
    let scale = a2.abs().max(a1.abs()).max(a0.abs());
    if scale == 0.0 {
        return [None, None];
    }
    if a2.abs() <= 1e-12 * scale {
        if a1 == 0.0 {
            return [None, None];
        }
        return [inside(-a0 / a1), None];
    }
    let disc = a1 * a1 - 4.0 * a2 * a0;
    if disc < 0.0 {
        return [None, None];
    }
    let q = -0.5 * (a1 + a1.signum() * disc.sqrt());
    let r1 = q / a2;
    let r2 = if q != 0.0 { a0 / q } else { r1 };
    [inside(r1), inside(r2)]
}

/// Cubic Hermite interpolant on `u ∈ [0, 1]` from end values `ya, yb` and end slopes `ga, gb`
/// (slopes per unit `u`, i.e. rates times the interval length): exact for cubics, `O(h⁴)`
/// for a smooth `s(t)` on a step of length `h`. The driver's model of `s = w·x − c` between
/// two evaluations (thesis §3.1.1 step 2), and a starting guess for [`bracketed_root_from`].
pub fn hermite(ya: f64, ga: f64, yb: f64, gb: f64, u: f64) -> f64 {
    let u2 = u * u;
    let u3 = u2 * u;
    ya * (2.0 * u3 - 3.0 * u2 + 1.0)
        + ga * (u3 - 2.0 * u2 + u)
        + yb * (-2.0 * u3 + 3.0 * u2)
        + gb * (u3 - u2)
}

/// `d/du` of [`hermite`] (same arguments).
pub fn hermite_slope(ya: f64, ga: f64, yb: f64, gb: f64, u: f64) -> f64 {
    let u2 = u * u;
    ya * (6.0 * u2 - 6.0 * u)
        + ga * (3.0 * u2 - 4.0 * u + 1.0)
        + yb * (-6.0 * u2 + 6.0 * u)
        + gb * (3.0 * u2 - 2.0 * u)
}

/// Classifies `[a, b]` for a surface on side `sigma` at `a` (`y = σ s` ≥ 0 on that side).
pub(super) fn verdict(sigma: f64, h: f64, s_a: f64, d_a: f64, s_b: f64, d_b: f64) -> Verdict {
    let (ya, yb) = (sigma * s_a, sigma * s_b);
    let (ga, gb) = (sigma * d_a * h, sigma * d_b * h);
    let crit = hermite_critical_points(ya, ga, yb, gb);
    if yb < 0.0 {
        if ga <= 0.0 && gb <= 0.0 && crit.iter().all(Option::is_none) {
            Verdict::Crossing
        } else {
            Verdict::CrossingUnclear
        }
    } else {
        let m = crit
            .iter()
            .flatten()
            .map(|&u| hermite(ya, ga, yb, gb, u))
            .fold(f64::INFINITY, f64::min);
        if m == f64::INFINITY {
            return Verdict::Clear;
        }
        if m < 0.0 {
            return Verdict::Unclear;
        }
        let dip = ya.max(0.0).min(yb) - m;
        if dip > 0.0 && m < GRAZING_RATIO * dip {
            Verdict::Unclear
        } else {
            Verdict::Clear
        }
    }
}

/// An interval `[a, b]` of the crossing search (offsets from the step start) with `s` and `ṡ`
/// at its ends and its bisection depth.
#[derive(Clone, Copy)]
pub(super) struct Node {
    pub(super) a: f64,
    pub(super) b: f64,
    pub(super) s_a: f64,
    pub(super) d_a: f64,
    pub(super) s_b: f64,
    pub(super) d_b: f64,
    pub(super) depth: usize,
}

/// Mutable context of the in-step crossing search.
pub(super) struct Scan<'a, I: Integrator + ?Sized> {
    pub(super) integ: &'a mut I,
    pub(super) region: usize,
    pub(super) t: f64,
    pub(super) x: &'a [f64],
    pub(super) f: &'a [f64],
    pub(super) xm: &'a mut [f64],
    pub(super) fm: &'a mut [f64],
    pub(super) max_depth: usize,
    pub(super) subdivisions: &'a mut usize,
}

impl<I: Integrator + ?Sized> Scan<'_, I> {
    /// Earliest bracket `[lo, hi]` of a crossing of `surf` (side `sigma` at the start) in the
    /// interval described by `root`.
    pub(super) fn first_crossing(
        &mut self,
        surf: &Surface,
        sigma: f64,
        root: Node,
    ) -> Option<Node> {
        // Fast path without allocation: most steps are decided at the root.
        match verdict(
            sigma,
            root.b - root.a,
            root.s_a,
            root.d_a,
            root.s_b,
            root.d_b,
        ) {
            Verdict::Crossing => return Some(root),
            Verdict::Clear => return None,
            Verdict::CrossingUnclear if self.max_depth == 0 => return Some(root),
            Verdict::Unclear if self.max_depth == 0 => return None,
            _ => {}
        }
        let mut stack = Vec::with_capacity(self.max_depth + 2);
        self.split(surf, root, &mut stack);
        while let Some(node) = stack.pop() {
            match verdict(
                sigma,
                node.b - node.a,
                node.s_a,
                node.d_a,
                node.s_b,
                node.d_b,
            ) {
                Verdict::Crossing => return Some(node),
                Verdict::Clear => {}
                Verdict::CrossingUnclear => {
                    if node.depth >= self.max_depth {
                        return Some(node);
                    }
                    self.split(surf, node, &mut stack);
                }
                Verdict::Unclear => {
                    if node.depth < self.max_depth {
                        self.split(surf, node, &mut stack);
                    }
                }
            }
        }
        None
    }

    fn split(&mut self, surf: &Surface, node: Node, stack: &mut Vec<Node>) {
        let m = 0.5 * (node.a + node.b);
        self.integ
            .advance(self.region, self.t, self.x, self.f, m, self.xm);
        self.integ.rate(self.region, self.t + m, self.xm, self.fm);
        *self.subdivisions += 1;
        let (s_m, d_m) = (surf.value(self.xm), surf.rate(self.fm));
        // Right half first so that the left (earlier) half is examined first.
        stack.push(Node {
            a: m,
            s_a: s_m,
            d_a: d_m,
            depth: node.depth + 1,
            ..node
        });
        stack.push(Node {
            b: m,
            s_b: s_m,
            d_b: d_m,
            depth: node.depth + 1,
            ..node
        });
    }
}
