//! Describing functions of the hinge nonlinearities (thesis §4.1.2 Eq. 16, §4.2.2 Eq. 20,
//! App. C Eq. 40–44, Tables 6–7).
//!
//! **Freeplay** (Eq. 16, 43). For `û = U₁ sin θ` and a symmetric gap `δ`, the first harmonic of
//! the restoring torque of Eq. 1 gives the equivalent stiffness
//! `k̂ = (k/π) [π − 2θ_δ − sin 2θ_δ]`, `θ_δ = arcsin(δ/U₁)`. In the non-dimensional form of
//! Fig. 19b, `p = k̂/k` and `Ū₁ = U₁/δ = 1/sin θ_δ`: `p` falls monotonically from 1 at
//! `θ_δ = 0` (`Ū₁ → ∞`) to 0 at `θ_δ = π/2` (`Ū₁ = 1`, motion touching the gap).
//!
//! Numerically both directions are written in the variable that avoids cancellation:
//! with `φ = π/2 − θ_δ`, `p = (2φ − sin 2φ)/π` (a series for small `2φ`), and near `p = 1`,
//! `1 − p = (2θ_δ + sin 2θ_δ)/π`. The inverse `p → Ū₁` is a bracketed, safeguarded Newton
//! iteration on the monotone `p(φ)` (shared/SPEC-NOTES.md: "invert it by bracketed root
//! finding").
//!
//! **Friction** (Eq. 20, 44). For the same motion, Coulomb friction `C` acting outside the gap
//! only has the first harmonic `F_c1 = 4C(1 − δ/U₁)/π` in phase with the velocity, so the
//! equivalent viscous damping is `d̂ = F_c1/(ωU₁) = 4C/(πU₁ω)·(1 − δ/U₁)`.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::{out_of_range, FreqError};

/// `x − sin x`, accurate for small `x` (series below 0.5, 8 terms: relative error < 1e-17).
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() < 0.5 {
        // x³/3! − x⁵/5! + x⁷/7! − …
        let x2 = x * x;
        let mut term = x * x2 / 6.0;
        let mut sum = 0.0;
        let mut k = 3.0;
        for _ in 0..8 {
            sum += term;
            term *= -x2 / ((k + 1.0) * (k + 2.0));
            k += 2.0;
        }
        sum
    } else {
        x - x.sin()
    }
}

/// Eq. (16) in terms of `φ = π/2 − θ_δ ∈ [0, π/2]`: `p = (2φ − sin 2φ)/π`.
fn p_of_phi(phi: f64) -> f64 {
    x_minus_sin(2.0 * phi) / PI
}

/// `1 − p` of Eq. (16) in terms of `θ_δ`: `(2θ_δ + sin 2θ_δ)/π`.
fn one_minus_p_of_theta(theta: f64) -> f64 {
    (2.0 * theta + (2.0 * theta).sin()) / PI
}

/// Eq. (16), non-dimensional: `p = k̂/k` of the amplitude ratio `Ū₁ = U₁/δ ≥ 1`.
///
/// `Ū₁ = 1` gives `p = 0` (the inner system); `Ū₁ → ∞` gives `p → 1`.
///
/// # Errors
/// [`FreqError::OutOfRange`] for `Ū₁ < 1` (inside the gap the DF is undefined) or non-finite.
pub fn stiffness_ratio(u1_over_delta: f64) -> Result<f64, FreqError> {
    let u = u1_over_delta;
    if !(u.is_finite() && u >= 1.0) {
        return Err(out_of_range(
            "u1_over_delta",
            u,
            "finite U1/delta >= 1 (amplitude at or beyond the freeplay boundary)",
        ));
    }
    // φ = π/2 − θ_δ with cos φ = 1/Ū₁, sin φ = sqrt(Ū₁² − 1)/Ū₁: tan φ = sqrt((Ū₁−1)(Ū₁+1)).
    let phi = ((u - 1.0) * (u + 1.0)).sqrt().atan();
    if phi < 1.0 {
        Ok(p_of_phi(phi))
    } else {
        // θ_δ = arcsin(1/Ū₁), well conditioned away from Ū₁ = 1.
        Ok(1.0 - one_minus_p_of_theta((1.0 / u).asin()))
    }
}

/// The crossing angle `θ_δ ∈ (0, π/2]` with `p(θ_δ) = p` (inverse of Eq. 16), by a bracketed
/// safeguarded Newton iteration (bisection when a Newton step leaves the bracket).
///
/// # Errors
/// [`FreqError::OutOfRange`] unless `0 ≤ p < 1`.
pub fn crossing_angle(p: f64) -> Result<f64, FreqError> {
    if !(p.is_finite() && (0.0..1.0).contains(&p)) {
        return Err(out_of_range("p", p, "0 <= p < 1 (p = k_hat/k)"));
    }
    if p == 0.0 {
        return Ok(FRAC_PI_2);
    }
    if p <= 0.5 {
        // Solve p(φ) = p on φ ∈ [0, π/2]; p'(φ) = 4 sin²φ/π ≥ 0.
        let phi = bracketed_newton(
            |x| p_of_phi(x) - p,
            |x| 4.0 * x.sin().powi(2) / PI,
            0.0,
            FRAC_PI_2,
            // Start from the small-φ asymptote p ≈ 4φ³/(3π).
            (0.75 * PI * p).cbrt().min(FRAC_PI_2),
        );
        Ok(FRAC_PI_2 - phi)
    } else {
        // Solve 1 − p(θ) = 1 − p on θ ∈ [0, π/2]; d(1 − p)/dθ = 4 cos²θ/π ≥ 0.
        let q = 1.0 - p;
        Ok(bracketed_newton(
            |x| one_minus_p_of_theta(x) - q,
            |x| 4.0 * x.cos().powi(2) / PI,
            0.0,
            FRAC_PI_2,
            // Small-θ asymptote 1 − p ≈ 4θ/π.
            (0.25 * PI * q).min(FRAC_PI_2),
        ))
    }
}

/// Inverse of Eq. (16): the amplitude ratio `Ū₁ = U₁/δ = 1/sin θ_δ` at `p = k̂/k`.
///
/// # Errors
/// [`FreqError::OutOfRange`] unless `0 ≤ p < 1` (`p = 1` is an infinite amplitude).
pub fn amplitude_ratio(p: f64) -> Result<f64, FreqError> {
    let theta = crossing_angle(p)?;
    Ok(1.0 / theta.sin())
}

/// Root of a monotone increasing `f` on `[lo, hi]` with `f(lo) ≤ 0 ≤ f(hi)`: Newton steps kept
/// inside the bracket, bisection otherwise, to machine precision.
fn bracketed_newton(
    f: impl Fn(f64) -> f64,
    df: impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
) -> f64 {
    let mut x = x0.clamp(lo, hi);
    for _ in 0..200 {
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let d = df(x);
        let newton = x - fx / d;
        let next = if d > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1e-300) || hi - lo <= 0.0 {
            return next;
        }
        x = next;
    }
    x
}

/// The classic freeplay describing function of one hinge (Eq. 16) in dimensional form.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FreeplayDf {
    /// Half gap `δ > 0` [rad or m].
    pub delta: f64,
    /// Nominal hinge stiffness `k > 0` [N m/rad/m or N/m/m].
    pub stiffness: f64,
}

impl FreeplayDf {
    /// A validated describing function: `δ > 0`, `k > 0`, both finite.
    ///
    /// # Errors
    /// [`FreqError::OutOfRange`] naming `delta` or `stiffness`.
    pub fn new(delta: f64, stiffness: f64) -> Result<Self, FreqError> {
        if !(delta.is_finite() && delta > 0.0) {
            return Err(out_of_range("delta", delta, "finite delta > 0"));
        }
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(out_of_range("stiffness", stiffness, "finite k > 0"));
        }
        Ok(Self { delta, stiffness })
    }

    /// Eq. (16): `k̂(U₁) = (k/π)[π − 2θ_δ − sin 2θ_δ]`, `θ_δ = arcsin(δ/U₁)`, for `U₁ ≥ δ`.
    ///
    /// # Errors
    /// [`FreqError::OutOfRange`] for `U₁ < δ`.
    pub fn equivalent_stiffness(&self, u1: f64) -> Result<f64, FreqError> {
        Ok(self.stiffness * stiffness_ratio(u1 / self.delta)?)
    }

    /// Inverse of Eq. (16): the amplitude `U₁` at which the DF equals `k̂`, `0 ≤ k̂ < k`.
    ///
    /// # Errors
    /// [`FreqError::OutOfRange`] unless `0 ≤ k̂/k < 1`.
    pub fn amplitude(&self, k_hat: f64) -> Result<f64, FreqError> {
        Ok(self.delta * amplitude_ratio(k_hat / self.stiffness)?)
    }
}

/// Eq. (20): the equivalent viscous damping of Coulomb friction `C` acting outside a freeplay
/// `δ`, for the motion `U₁ sin ωt`: `d̂ = 4C/(πU₁ω)·(1 − δ/U₁)` (App. C Eq. 44 divided by
/// `ωU₁`). `δ = 0` is friction without freeplay.
///
/// # Errors
/// [`FreqError::OutOfRange`] for `C < 0`, `δ < 0`, `U₁ < δ` or `U₁ = 0`, `ω ≤ 0`.
pub fn friction_damping(torque: f64, u1: f64, omega: f64, delta: f64) -> Result<f64, FreqError> {
    if !(torque.is_finite() && torque >= 0.0) {
        return Err(out_of_range("torque", torque, "finite C >= 0 N m/m"));
    }
    if !(delta.is_finite() && delta >= 0.0) {
        return Err(out_of_range("delta", delta, "finite delta >= 0"));
    }
    if !(u1.is_finite() && u1 >= delta && u1 > 0.0) {
        return Err(out_of_range(
            "u1",
            u1,
            format!("finite U1 >= delta = {delta}, U1 > 0"),
        ));
    }
    if !(omega.is_finite() && omega > 0.0) {
        return Err(out_of_range("omega", omega, "finite omega > 0 rad/s"));
    }
    Ok(4.0 * torque / (PI * u1 * omega) * (1.0 - delta / u1))
}

/// Equivalent damping ratio of the friction DF (§4.3, Fig. 34): `ξ_eq = d̂/(4π I f)` with `I`
/// the inertia of the DOF and `f` the LCO frequency \[Hz\] (`d̂ = 2 ξ I ω`).
pub fn damping_ratio(d_hat: f64, inertia: f64, freq_hz: f64) -> f64 {
    d_hat / (4.0 * PI * inertia * freq_hz)
}
