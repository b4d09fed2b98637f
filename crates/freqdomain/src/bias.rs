//! The freeplay describing function with a mean term (a dual-input DF, issue 29 item 3): the
//! motion `u = U₀ + U₁ sin θ` through a band `[−δ_L, δ_R]` that need not be centred on `U₀`
//! (a preload, a band offset, a steady angle of attack: dynsys::steady, docs/theory/preload.md).
//! Eq. 16 is the case `U₀ = 0`, `δ_L = δ_R`.
//!
//! Per edge, with `a = (δ_R − U₀)/U₁` (right) or `a = (δ_L + U₀)/U₁` (left), `θ_a = arcsin a`
//! for `|a| < 1`, the spring acts over `θ ∈ (θ_a, π − θ_a)` and contributes
//!
//! - to the mean force `N₀`: `±(k U₁/2π)·[2 cos θ_a − a(π − 2θ_a)]` (`+` right, `−` left);
//! - to the equivalent stiffness `N₁ = F₁/U₁`: `(k/π)·[π/2 − θ_a − a √(1 − a²)]`;
//!
//! nothing for `a ≥ 1` (the motion never reaches the edge) and the linear spring for `a ≤ −1`
//! (`N₀ = ±k(U₀ ∓ δ)`, `N₁ = k`). Both are continuous in `(U₀, U₁)`.
//!
//! **The mean balance is exact.** Averaged over a period, `M ü`, `D u̇`, the aerodynamic
//! damping and the lag states (driven by `u̇`) vanish, so every periodic orbit satisfies
//! `K_{a,in}(V) ū + T_lᵀ ⟨f^δ(u_l)⟩ = F(V)` exactly, `K_{a,in}` the static aeroelastic
//! stiffness without the hinge spring. The DF's only approximation of the mean is
//! `⟨f^δ⟩ ≈ N₀(U₀, U₁)`; [`mean_deflection`] solves the balance for `U₀` with it, and
//! [`MeanBalance::amplitudes`] solves it together with the first harmonic `N₁ = p k` of the ELT
//! (the mean-term DF of the `describing-function` analysis; HB3's: [`crate::hb3_bias`]).

use std::f64::consts::PI;

use faer::linalg::solvers::Solve;
use faer::Mat;

use dynsys::{AeroelasticModel, Freeplay};

use crate::error::{out_of_range, FreqError};

/// `(mean, first-harmonic gain)` of one edge `max(u − e, 0)` (unit stiffness) for
/// `u = U₀ + U₁ sin θ`, with `a = (e − U₀)/U₁`.
fn edge(a: f64, u1: f64) -> (f64, f64) {
    if a >= 1.0 {
        (0.0, 0.0)
    } else if a <= -1.0 {
        (-a * u1, 1.0)
    } else {
        let th = a.asin();
        let c = (1.0 - a * a).sqrt();
        (
            u1 / (2.0 * PI) * (2.0 * c - a * (PI - 2.0 * th)),
            (0.5 * PI - th - a * c) / PI,
        )
    }
}

/// `(N₀, N₁)`: the mean restoring force and the equivalent stiffness of freeplay `fp` with
/// nominal stiffness `k` for the motion `U₀ + U₁ sin θ`.
///
/// # Errors
/// [`FreqError::OutOfRange`] for `U₁ ≤ 0`, non-finite input or `k < 0`.
pub fn biased_freeplay(fp: &Freeplay, k: f64, u0: f64, u1: f64) -> Result<(f64, f64), FreqError> {
    if !(u1.is_finite() && u1 > 0.0) {
        return Err(out_of_range("u1", u1, "finite U1 > 0"));
    }
    if !u0.is_finite() {
        return Err(out_of_range("u0", u0, "finite U0"));
    }
    if !(k.is_finite() && k >= 0.0) {
        return Err(out_of_range("stiffness", k, "finite k >= 0"));
    }
    let (mr, gr) = edge((fp.delta_right - u0) / u1, u1);
    let (ml, gl) = edge((fp.delta_left + u0) / u1, u1);
    Ok((k * (mr - ml), k * (gr + gl)))
}

/// The mean balance of a loaded freeplay at one speed: every periodic orbit satisfies
/// `K_{a,in}(V) ū + T_lᵀ ⟨f^δ⟩ = F(V)` (module doc). Written with the *nominal* static
/// aeroelastic stiffness `K_a(V) = K − q∞Q₀` (hinge spring `k` included, so it is invertible
/// below static divergence even where the hinge without its spring has no static stiffness, e.g.
/// a pitch freeplay about the aerodynamic centre), `K_{a,in} = K_a − k T_lᵀT_l` and
/// Sherman–Morrison give, for the hinge's mean `U₀ = T_l ū`,
///
/// `φ(U₀) = a U₀ + d_n N₀(U₀, U₁) − g_n = 0`, `a = 1 − k d_n`,
///
/// with `g_n = T_l K_a⁻¹ F`, `d_n = T_l K_a⁻¹ T_lᵀ` and the DF's `N₀ ≈ ⟨f^δ⟩`. Dividing by `a`
/// gives the in-gap form `U₀ = g − d N₀` ([`MeanBalance::g`], [`MeanBalance::d`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanBalance {
    /// `g = g_n / a = T_l K_{a,in}(V)⁻¹ F(V)`: the hinge displacement under the steady load
    /// with the hinge spring removed (infinite when `a = 0`).
    pub g: f64,
    /// `d = d_n / a = T_l K_{a,in}(V)⁻¹ T_lᵀ`: the hinge's static compliance without its spring
    /// (`> 0` where the hinge without its spring is statically stable, `< 0` where it diverges).
    pub d: f64,
    /// `g_n = T_l K_a(V)⁻¹ F(V)` (nominal stiffness).
    pub g_nominal: f64,
    /// `d_n = T_l K_a(V)⁻¹ T_lᵀ > 0` (below static divergence of the nominal system).
    pub d_nominal: f64,
    /// The hinge's nominal stiffness `k`.
    pub stiffness: f64,
    /// The speed [m/s].
    pub speed: f64,
}

/// The mean balance of freeplay `fp` on `model` (its steady loads included) at `speed`.
///
/// # Errors
/// [`FreqError::OutOfRange`] on `speed` where the nominal static aeroelastic stiffness is
/// singular or divergent for the hinge (`d_n ≤ 0` or not finite); on a hinge stiffness `k ≤ 0`.
pub fn mean_balance(
    model: &AeroelasticModel,
    fp: &Freeplay,
    speed: f64,
) -> Result<MeanBalance, FreqError> {
    let k = crate::elt::nominal_stiffness(model, fp.dof)?;
    let (_, _, ka) = model.aeroelastic_matrices(speed)?;
    let n = model.n();
    let t = model.basis();
    let f = model.steady_force(speed)?;
    let rhs = Mat::<f64>::from_fn(n, 2, |i, j| if j == 0 { f[i] } else { t[(fp.dof, i)] });
    let sol = ka.partial_piv_lu().solve(&rhs);
    let dot = |j: usize| (0..n).map(|i| t[(fp.dof, i)] * sol[(i, j)]).sum::<f64>();
    let (g_nominal, d_nominal) = (dot(0), dot(1));
    if !(g_nominal.is_finite() && d_nominal.is_finite() && d_nominal > 0.0) {
        return Err(out_of_range(
            "speed",
            speed,
            "a speed below the static divergence of the nominal system (hinge compliance d_n > 0)",
        ));
    }
    let a = 1.0 - k * d_nominal;
    Ok(MeanBalance {
        g: g_nominal / a,
        d: d_nominal / a,
        g_nominal,
        d_nominal,
        stiffness: k,
        speed,
    })
}

/// One solution of the mean-term DF at a fixed `p` ([`MeanBalance::amplitudes`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BiasedDfPoint {
    /// The hinge's mean `U₀` [rad or m].
    pub u0: f64,
    /// The first-harmonic amplitude `U₁` [rad or m].
    pub u1: f64,
    /// Whether `p(U₁) = N₁(U₀(U₁), U₁)/k` grows with `U₁` there (`dp/dU₁ > 0`). The ELT's
    /// stability test `∂g/∂p < 0` assumes it (Eq. 16 is monotone); where it falls, a growing
    /// amplitude lowers `p` and the test is reversed.
    pub rising: bool,
}

/// Scan points per decade of `U₁` of [`MeanBalance::amplitudes`].
pub const AMPLITUDE_SCAN_PER_DECADE: usize = 40;

/// Bisection of a continuous `h` with `h(lo) < 0 ≤ h(hi)` (or the reverse) to round-off.
fn bisect(
    mut lo: f64,
    mut hi: f64,
    h: impl Fn(f64) -> Result<f64, FreqError>,
) -> Result<f64, FreqError> {
    let lo_neg = h(lo)? < 0.0;
    for _ in 0..300 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo.min(hi) || mid >= lo.max(hi) {
            break;
        }
        if (h(mid)? < 0.0) == lo_neg {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

impl MeanBalance {
    /// `φ(U₀) = a U₀ + d_n N₀(U₀, U₁) − g_n`.
    fn phi(&self, fp: &Freeplay, u0: f64, u1: f64) -> Result<f64, FreqError> {
        let a = 1.0 - self.stiffness * self.d_nominal;
        Ok(
            a * u0 + self.d_nominal * biased_freeplay(fp, self.stiffness, u0, u1)?.0
                - self.g_nominal,
        )
    }

    /// The DF's mean `U₀` of the hinge at first-harmonic amplitude `U₁`: the root of `φ`.
    ///
    /// `φ` has slope `a + d_n σ`, `σ ∈ [0, k]` the slope of `N₀` (`k` times the fraction of
    /// the period outside the gap), so it is exactly linear with slope 1 where the motion never
    /// enters the gap (`U₀ ≥ δ_R + U₁` or `U₀ ≤ −δ_L − U₁`): those roots are closed-form. With
    /// `a ≥ 0` (the hinge without its spring statically stable or neutral) `φ` is monotone and
    /// the root unique, found by bisection to round-off; with `a < 0` the middle interval is
    /// scanned and a mean balance with more than one root is an error.
    ///
    /// # Errors
    /// [`FreqError::MeanNotUnique`]; as [`biased_freeplay`].
    pub fn mean(&self, fp: &Freeplay, u1: f64) -> Result<f64, FreqError> {
        let (k, dn, gn) = (self.stiffness, self.d_nominal, self.g_nominal);
        let a = 1.0 - k * dn;
        let (m_lo, m_hi) = (-fp.delta_left - u1, fp.delta_right + u1);
        let right = gn + dn * k * fp.delta_right;
        let left = gn - dn * k * fp.delta_left;
        let mut roots = Vec::new();
        if right > m_hi {
            roots.push(right);
        }
        if left < m_lo {
            roots.push(left);
        }
        let h = |x: f64| self.phi(fp, x, u1);
        if a >= 0.0 {
            // Monotone: one root, outside (found above) or inside the middle interval.
            if let Some(&r) = roots.first() {
                return Ok(r);
            }
            return bisect(m_lo, m_hi, h);
        }
        const SCAN: usize = 512;
        let mut x0 = m_lo;
        let mut h0 = h(x0)?;
        for i in 1..=SCAN {
            let x1 = m_lo + (m_hi - m_lo) * i as f64 / SCAN as f64;
            let h1 = h(x1)?;
            if (h0 < 0.0) != (h1 < 0.0) {
                roots.push(bisect(x0, x1, h)?);
            }
            (x0, h0) = (x1, h1);
        }
        match roots.as_slice() {
            [r] => Ok(*r),
            _ => Err(FreqError::MeanNotUnique {
                speed: self.speed,
                roots: roots.len(),
            }),
        }
    }

    /// `(p, U₀)` at first-harmonic amplitude `U₁`: the mean from [`MeanBalance::mean`] and
    /// `p = N₁(U₀, U₁)/k`.
    ///
    /// # Errors
    /// As [`MeanBalance::mean`].
    pub fn stiffness_ratio(&self, fp: &Freeplay, u1: f64) -> Result<(f64, f64), FreqError> {
        let u0 = self.mean(fp, u1)?;
        let (_, n1) = biased_freeplay(fp, self.stiffness, u0, u1)?;
        Ok((n1 / self.stiffness, u0))
    }

    /// Every solution `(U₀, U₁)` of the mean-term DF at `p = k̂/k`: the mean balance and
    /// `N₁(U₀, U₁) = p k` together. With the mean eliminated (`U₀(U₁)` of
    /// [`MeanBalance::mean`]) `p(U₁)` is no longer Eq. 16's monotone curve — a load that holds the
    /// hinge outside the gap at rest gives `p → 1` as `U₁ → 0` — so `U₁` is scanned on a
    /// logarithmic grid ([`AMPLITUDE_SCAN_PER_DECADE`] points a decade, from `10⁻⁶ w` to beyond
    /// the symmetric DF's amplitude, `w = (δ_L + δ_R)/2`) and each sign change of `p(U₁) − p`
    /// bisected to round-off; in increasing `U₁`. None: no LCO of the DF at this `p`.
    ///
    /// # Errors
    /// [`FreqError::OutOfRange`] for `p ∉ (0, 1)` or a band of zero width; as
    /// [`MeanBalance::mean`].
    pub fn amplitudes(&self, fp: &Freeplay, p: f64) -> Result<Vec<BiasedDfPoint>, FreqError> {
        if !(p.is_finite() && p > 0.0 && p < 1.0) {
            return Err(out_of_range("p", p, "0 < p < 1 (p = k_hat/k)"));
        }
        let w = 0.5 * (fp.delta_left + fp.delta_right);
        if !(w.is_finite() && w > 0.0) {
            return Err(out_of_range(
                "delta",
                w,
                "a freeplay band of positive width (delta_left + delta_right > 0)",
            ));
        }
        let h = |u1: f64| -> Result<f64, FreqError> { Ok(self.stiffness_ratio(fp, u1)?.0 - p) };
        let lo = 1e-6 * w;
        // Beyond every root: p(U₁) → 1 − (4/π) w/U₁ as U₁ → ∞ whatever the mean, so eight times
        // the symmetric DF's amplitude plus the band's distance from the mean, then doubled
        // until p(U₁) > p.
        let mut hi = 8.0
            * (w * crate::df::amplitude_ratio(p)?
                + fp.delta_left.abs()
                + fp.delta_right.abs()
                + self.g_nominal.abs());
        for _ in 0..60 {
            if h(hi)? > 0.0 {
                break;
            }
            hi *= 2.0;
        }
        let decades = (hi / lo).log10();
        let n = (decades * AMPLITUDE_SCAN_PER_DECADE as f64).ceil().max(2.0) as usize;
        let at = |i: usize| lo * (hi / lo).powf(i as f64 / n as f64);
        let mut out = Vec::new();
        let (mut x0, mut h0) = (lo, h(lo)?);
        for i in 1..=n {
            let x1 = if i == n { hi } else { at(i) };
            let h1 = h(x1)?;
            if (h0 < 0.0) != (h1 < 0.0) {
                let u1 = bisect(x0, x1, h)?;
                out.push(BiasedDfPoint {
                    u0: self.mean(fp, u1)?,
                    u1,
                    rising: h0 < 0.0,
                });
            }
            (x0, h0) = (x1, h1);
        }
        Ok(out)
    }
}

/// The DF's mean `U₀` of the hinge at first-harmonic amplitude `U₁`
/// ([`mean_balance`] then [`MeanBalance::mean`]).
///
/// # Errors
/// As [`mean_balance`] and [`MeanBalance::mean`].
pub fn mean_deflection(
    model: &AeroelasticModel,
    fp: &Freeplay,
    speed: f64,
    u1: f64,
) -> Result<f64, FreqError> {
    mean_balance(model, fp, speed)?.mean(fp, u1)
}
