//! HB3: the describing function with first and third harmonics (thesis §4.2.1, Eq. 17–19;
//! App. C Eq. 45–48, Table 8; Fig. 22, 29).
//!
//! The motion `û = U₁ sin θ + U₃ sin 3θ` crosses the gap boundary `û = δ` at the angles
//! `θ_δ1 < θ_δ2` of Eq. 18 in `(0, π/2]`; by the symmetries `û(π − θ) = û(θ)` and
//! `û(θ + π) = −û(θ)` of odd harmonics these give all crossings of `[0, 2π]` (Table 8). When
//! only one root lies in `(0, π/2]` the motion stays outside the gap across `θ = π/2`, and
//! `θ_δ2 = π/2` with the same formulas (shared/SPEC-NOTES.md). The roots are found by a scan of
//! `(0, π/2]` and a bracketed Newton iteration on each sign change (§4.2.1 "Solution procedure").
//!
//! The first and third sine coefficients of the freeplay torque (Eq. 47, 48, non-dimensional
//! `F̄_n = F_n/(kδ)`) enter the harmonic balance `F(z) = {Ū₁p − F̄₁, Ū₃p − F̄₃} = 0` (Eq. 17)
//! with `z = (Ū₁, Ū₃)`, `Ū_n = U_n/δ`. It is solved by Newton's method (Eq. 19; stop when
//! `|δz| < ε`, ε = 1e-10 as in the thesis) with natural continuation in `p` (`z_{j,0} = z_{j−1}`).
//!
//! **Analytic Jacobian.** `F̄_n = (1/π)∫ f(θ) sin nθ dθ` over the regions where `|û| > δ`, whose
//! ends are the crossing angles. The integrand `k(û − δ)` vanishes at every such end, so by
//! Leibniz' rule the dependence of `θ_δi` on `z` contributes nothing, and
//! `∂F̄_n/∂Ū_m = (1/π)∫ sin mθ sin nθ dθ` over the same regions: the partial derivatives of
//! Eq. 47–48 at fixed angles. (With `θ_δ2 = π/2` fixed the same holds: `π/2` is then an interior
//! point of one region.) The tests check this against central differences of `F`.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::df::amplitude_ratio;
use crate::error::{out_of_range, FreqError};

/// Number of scan intervals of `(0, π/2]` for the roots of Eq. 18.
pub const SCAN_POINTS: usize = 256;

/// The crossing angles of Eq. 18 for `z = (Ū₁, Ū₃)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CrossingAngles {
    /// `θ_δ1` \[rad\].
    pub theta1: f64,
    /// `θ_δ2` \[rad\] (`π/2` when Eq. 18 has one root in `(0, π/2]`).
    pub theta2: f64,
    /// Number of roots of Eq. 18 found in `(0, π/2]` (1 or 2).
    pub n_roots: usize,
}

fn eq18(u1: f64, u3: f64, t: f64) -> f64 {
    -1.0 + u1 * t.sin() + u3 * (3.0 * t).sin()
}

fn eq18_dt(u1: f64, u3: f64, t: f64) -> f64 {
    u1 * t.cos() + 3.0 * u3 * (3.0 * t).cos()
}

/// Newton on `g(θ) = 0` kept inside the bracket `[lo, hi]` with `g(lo)·g(hi) ≤ 0`.
fn refine_root(u1: f64, u3: f64, mut lo: f64, mut hi: f64) -> f64 {
    let g_lo = eq18(u1, u3, lo);
    let rising = g_lo < 0.0;
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let g = eq18(u1, u3, x);
        if g == 0.0 {
            return x;
        }
        if (g < 0.0) == rising {
            lo = x;
        } else {
            hi = x;
        }
        let d = eq18_dt(u1, u3, x);
        let newton = x - g / d;
        let next = if d != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs() {
            return next;
        }
        x = next;
    }
    x
}

/// Eq. 18: the crossing angles of `Ū₁ sin θ + Ū₃ sin 3θ = 1` in `(0, π/2]`, or `None` when the
/// motion never leaves the gap.
pub fn crossing_angles(u1: f64, u3: f64) -> Option<CrossingAngles> {
    let mut roots = Vec::with_capacity(2);
    let mut t0 = 0.0;
    let mut g0 = eq18(u1, u3, t0);
    for i in 1..=SCAN_POINTS {
        let t1 = FRAC_PI_2 * i as f64 / SCAN_POINTS as f64;
        let g1 = eq18(u1, u3, t1);
        if g1 == 0.0 && i == SCAN_POINTS {
            roots.push(t1);
        } else if g0 * g1 < 0.0 || (g1 == 0.0) {
            roots.push(if g1 == 0.0 {
                t1
            } else {
                refine_root(u1, u3, t0, t1)
            });
        }
        t0 = t1;
        g0 = g1;
    }
    roots.dedup();
    match roots.len() {
        0 => None,
        1 => Some(CrossingAngles {
            theta1: roots[0],
            theta2: FRAC_PI_2,
            n_roots: 1,
        }),
        // `û − δ = (Ū₁ + 3Ū₃)s − 4Ū₃s³ − 1` (s = sin θ) has at most two roots in (0, 1].
        _ => Some(CrossingAngles {
            theta1: roots[0],
            theta2: roots[1],
            n_roots: 2,
        }),
    }
}

/// Eq. 47 and 48: `(F̄₁, F̄₃)` for `z = (Ū₁, Ū₃)` and crossing angles `θ_δ1, θ_δ2`.
pub fn fourier_coefficients(u1: f64, u3: f64, th1: f64, th2: f64) -> (f64, f64) {
    let s = |k: f64, t: f64| (k * t).sin();
    let c = |k: f64, t: f64| (k * t).cos();
    let f1 = -(4.0 * c(1.0, th1) - 4.0 * c(1.0, th2)
        + u1 * (2.0 * th1 - 2.0 * th2 - s(2.0, th1) + s(2.0, th2))
        + u3 * (s(2.0, th1) - 0.5 * s(4.0, th1) - s(2.0, th2) + 0.5 * s(4.0, th2)))
        / PI;
    let f3 = -(8.0 * c(3.0, th1) - 8.0 * c(3.0, th2)
        + u1 * (6.0 * s(2.0, th1) - 3.0 * s(4.0, th1) - 6.0 * s(2.0, th2) + 3.0 * s(4.0, th2))
        + u3 * (12.0 * th1 - 12.0 * th2 - 2.0 * s(6.0, th1) + 2.0 * s(6.0, th2)))
        / (6.0 * PI);
    (f1, f3)
}

/// `∂(F̄₁, F̄₃)/∂(Ū₁, Ū₃)` at fixed angles (see the module doc: the exact total derivative).
fn coefficient_jacobian(th1: f64, th2: f64) -> [[f64; 2]; 2] {
    let s = |k: f64, t: f64| (k * t).sin();
    let d11 = -(2.0 * th1 - 2.0 * th2 - s(2.0, th1) + s(2.0, th2)) / PI;
    let d13 = -(s(2.0, th1) - 0.5 * s(4.0, th1) - s(2.0, th2) + 0.5 * s(4.0, th2)) / PI;
    let d33 = -(12.0 * th1 - 12.0 * th2 - 2.0 * s(6.0, th1) + 2.0 * s(6.0, th2)) / (6.0 * PI);
    [[d11, d13], [d13, d33]]
}

/// Eq. 17: `F(z; p) = {Ū₁p − F̄₁, Ū₃p − F̄₃}`; `None` when the motion never leaves the gap
/// (then `F̄ = 0` and only `z = 0` balances).
pub fn residual(z: [f64; 2], p: f64) -> Option<[f64; 2]> {
    let a = crossing_angles(z[0], z[1])?;
    let (f1, f3) = fourier_coefficients(z[0], z[1], a.theta1, a.theta2);
    Some([z[0] * p - f1, z[1] * p - f3])
}

/// The analytic Jacobian `∂F/∂z` of Eq. 17 (used in Eq. 19).
pub fn jacobian(z: [f64; 2], p: f64) -> Option<[[f64; 2]; 2]> {
    let a = crossing_angles(z[0], z[1])?;
    let d = coefficient_jacobian(a.theta1, a.theta2);
    Some([[p - d[0][0], -d[0][1]], [-d[1][0], p - d[1][1]]])
}

/// Why a Newton solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NewtonStop {
    /// `|δz| < ε`.
    Converged,
    /// The iteration limit was reached.
    MaxIterations,
    /// The Jacobian was singular.
    SingularJacobian,
    /// An iterate left the region where the motion reaches the gap boundary.
    LeftDomain,
}

/// Settings of the Newton solve (Eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NewtonSettings {
    /// `ε` of the stop criterion `|δz| < ε` (thesis: 1e-10).
    pub tol: f64,
    /// Iteration limit.
    pub max_iter: usize,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iter: 50,
        }
    }
}

/// One solution of Eq. 17.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Hb3Point {
    /// `p = k̂/k`.
    pub p: f64,
    /// `Ū₁ = U₁/δ`.
    pub u1: f64,
    /// `Ū₃ = U₃/δ`.
    pub u3: f64,
    /// Crossing angles at the solution.
    pub angles: Option<CrossingAngles>,
    /// `|F(z)|` at the returned `z`.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Why Newton stopped.
    pub stop: NewtonStop,
}

/// Newton's method (Eq. 19) for Eq. 17 at `p` from `z0`.
pub fn solve(p: f64, z0: [f64; 2], s: &NewtonSettings) -> Hb3Point {
    let mut z = z0;
    let norm = |r: [f64; 2]| r[0].hypot(r[1]);
    let mut stop = NewtonStop::MaxIterations;
    let mut it = 0;
    while it < s.max_iter {
        let (Some(r), Some(j)) = (residual(z, p), jacobian(z, p)) else {
            stop = NewtonStop::LeftDomain;
            break;
        };
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det == 0.0 || !det.is_finite() {
            stop = NewtonStop::SingularJacobian;
            break;
        }
        let dz = [
            -(j[1][1] * r[0] - j[0][1] * r[1]) / det,
            -(-j[1][0] * r[0] + j[0][0] * r[1]) / det,
        ];
        z = [z[0] + dz[0], z[1] + dz[1]];
        it += 1;
        if norm(dz) < s.tol {
            stop = NewtonStop::Converged;
            break;
        }
    }
    let res = residual(z, p).map(norm).unwrap_or(f64::INFINITY);
    Hb3Point {
        p,
        u1: z[0],
        u3: z[1],
        angles: crossing_angles(z[0], z[1]),
        residual: res,
        iterations: it,
        stop,
    }
}

/// Natural continuation in `p` (§4.2.1): Newton at each `p_j` from the previous solution
/// (`z_{j,0} = z_{j−1}`), the first from `z0`. Points after a failed solve restart from the
/// classic DF guess `(Ū₁(p_j), Ū₁(p_j)/3)` (see [`universal_curves`]).
///
/// # Errors
/// [`FreqError::OutOfRange`] for `p` values outside `(0, 1)` or a bad tolerance.
pub fn continuation(
    p_values: &[f64],
    z0: [f64; 2],
    s: &NewtonSettings,
) -> Result<Vec<Hb3Point>, FreqError> {
    if !(s.tol.is_finite() && s.tol > 0.0) {
        return Err(out_of_range("tol", s.tol, "finite tol > 0"));
    }
    let mut out: Vec<Hb3Point> = Vec::with_capacity(p_values.len());
    let mut z = z0;
    for &p in p_values {
        if !(p.is_finite() && p > 0.0 && p < 1.0) {
            return Err(out_of_range("p_values", p, "0 < p < 1"));
        }
        let pt = solve(p, z, s);
        z = if pt.stop == NewtonStop::Converged {
            [pt.u1, pt.u3]
        } else {
            let u1 = amplitude_ratio(p)?;
            [u1, u1 / 3.0]
        };
        out.push(pt);
    }
    Ok(out)
}

/// The universal curves `Ū₁(p)`, `Ū₃(p)` of Fig. 29 on `p_values` (increasing), by natural
/// continuation from the largest `p` downwards, started there from `(Ū₁, Ū₁/3)` with `Ū₁` the
/// classic DF; returned in the order of `p_values`.
///
/// Eq. 17 has several solutions at each `p` (a scan of starting points finds three on
/// `p ∈ [0.1, 0.8]`). The branch followed here is the one that continues the classic DF: as
/// `p → 1` the motion grows and the torque tends to `k(û − δ sgn û)`, whose square-wave part
/// gives `Ū₃/Ū₁ → 1/3` and `Ū₁ →` the classic value; hence the start at the largest `p`. The
/// other two have `Ū₃ < 0` with `Ū₁ < Ū₁^DF`, or `Ū₃ > Ū₁` (a motion dipping back into the
/// gap at `θ = π/2`); see docs/theory/describing-functions.md.
///
/// # Errors
/// As [`continuation`].
pub fn universal_curves(p_values: &[f64], s: &NewtonSettings) -> Result<Vec<Hb3Point>, FreqError> {
    let last = *p_values
        .last()
        .ok_or_else(|| out_of_range("p_values", 0.0, "at least one p value"))?;
    if !(last > 0.0 && last < 1.0) {
        return Err(out_of_range("p_values", last, "0 < p < 1"));
    }
    let u1 = amplitude_ratio(last)?;
    let down: Vec<f64> = p_values.iter().rev().copied().collect();
    let mut out = continuation(&down, [u1, u1 / 3.0], s)?;
    out.reverse();
    Ok(out)
}
