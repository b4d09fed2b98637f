//! Linear stability of an explicit Runge–Kutta method on a piecewise-affine system: the largest
//! step at which no decaying or neutral mode of any region is amplified by the method.
//!
//! For `ẋ = A x + b`, one step of an explicit RK method multiplies each eigencomponent by the
//! stability polynomial `R(hλ) = Σ_{k=0}^{s} (bᵀ A^{k−1} 1) (hλ)^k` (with `A^{−1}` read as the
//! `k = 0` term 1), `A` and `b` the Butcher tableau's. A mode with `Re λ ≤ 0` decays or keeps
//! its size; the method grows it once `|R(hλ)| > 1`: the numerical solution then diverges
//! however bounded the true one is (issue 11: RK4 + Hénon at `Δt = 0.008 s` on A1 at 30 m/s
//! "diverged" where the exact solution is a 1.93° LCO; the fastest modes are the aerodynamic
//! lag roots).

use faer::{c64, Mat};

use crate::system::PiecewiseAffine;
use crate::tableau::ButcherTableau;
use crate::HenonError;

/// Spurious growth tolerated for a nearly neutral mode (`|Re λ| ≤ GROWTH_TOL·|λ|`), as a rate
/// relative to `|λ|`: `ln|R(hλ)|/h ≤ GROWTH_TOL·|λ|`. A clearly damped mode must not grow at
/// all (`|R(hλ)| ≤ 1`).
///
/// Some fifth-order methods are very slightly unstable on the imaginary axis for small `hλ`
/// (`|R(iy)| = 1 + O(y⁶)`), which would make an undamped mode limit the step to zero; a growth
/// 1000 times slower than the mode's own rate is far below the physical damping of any mode
/// here, and the sharp edge of the stability region (RK4: `|hλ| ≈ 2.8`) is unaffected.
pub const GROWTH_TOL: f64 = 1e-3;

/// The stability polynomial's coefficients `[1, bᵀ1, bᵀA1, bᵀA²1, …]` (degree = stages).
pub fn stability_polynomial(t: &ButcherTableau) -> Vec<f64> {
    let s = t.stages();
    let a = t.a();
    let b = t.b();
    let mut coef = vec![1.0];
    // v = A^{k-1} 1, starting with k = 1: v = 1.
    let mut v = vec![1.0; s];
    for _ in 1..=s {
        coef.push(b.iter().zip(&v).map(|(bi, vi)| bi * vi).sum());
        v = (0..s)
            .map(|i| a[i].iter().zip(&v).map(|(aij, vj)| aij * vj).sum())
            .collect();
    }
    coef
}

fn eval(coef: &[f64], z: c64) -> c64 {
    coef.iter()
        .rev()
        .fold(c64::new(0.0, 0.0), |acc, &c| acc * z + c)
}

/// Whether the step `h` amplifies the mode `λ`: `|R(hλ)| > 1` for a clearly damped mode
/// (`Re λ < −GROWTH_TOL·|λ|`); for a nearly neutral one, a growth rate above
/// [`GROWTH_TOL`]`·|λ|`.
fn amplified(coef: &[f64], lambda: c64, h: f64) -> bool {
    let r = eval(coef, lambda * h).norm();
    if lambda.re < -GROWTH_TOL * lambda.norm() {
        r > 1.0 + 4.0 * f64::EPSILON
    } else {
        r.ln() > GROWTH_TOL * lambda.norm() * h
    }
}

/// Largest step that does not amplify the mode `λ` (`+∞` for `λ = 0` or a mode the method never
/// amplifies along its ray; `Re λ > 0` modes grow physically and are not limits).
pub fn mode_step_limit(coef: &[f64], lambda: c64) -> f64 {
    let mag = lambda.norm();
    if mag == 0.0 || lambda.re > 0.0 {
        return f64::INFINITY;
    }
    // Scan |hλ| up to 8 (beyond the stability radius of any explicit method of up to 6 stages
    // used here), then bisect the first amplified step.
    let n = 8000;
    let dz = 8.0 / n as f64;
    let mut lo = 0.0;
    for i in 1..=n {
        let h = i as f64 * dz / mag;
        if amplified(coef, lambda, h) {
            let mut hi = h;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if amplified(coef, lambda, mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        lo = h;
    }
    f64::INFINITY
}

/// The stability limit of an explicit method on a system, with the mode that sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepLimit {
    /// Largest stable step \[s\].
    pub dt: f64,
    /// The region whose mode sets it.
    pub region: usize,
    /// That mode's eigenvalue.
    pub lambda: c64,
}

/// The eigenvalues of region `r`'s matrix `A_r` of `sys`, in no particular order.
///
/// # Errors
/// A failing eigenvalue computation ([`HenonError::Eigen`]).
pub fn region_eigenvalues<S: PiecewiseAffine + ?Sized>(
    sys: &S,
    r: usize,
) -> Result<Vec<c64>, HenonError> {
    let a = sys.matrix(r);
    let m = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)]);
    m.eigenvalues().map_err(|e| HenonError::Eigen {
        region: r,
        why: format!("{e:?}"),
    })
}

/// The largest step at which `tableau` amplifies no mode with `Re λ ≤ 0` of any region of
/// `sys` ([`mode_step_limit`] over every eigenvalue of every `A_r`), or `None` when no mode
/// limits it.
///
/// # Errors
/// A failing eigenvalue computation.
pub fn explicit_step_limit<S: PiecewiseAffine + ?Sized>(
    sys: &S,
    tableau: &ButcherTableau,
) -> Result<Option<StepLimit>, HenonError> {
    let coef = stability_polynomial(tableau);
    let mut best: Option<StepLimit> = None;
    for r in 0..sys.n_regions() {
        for lambda in region_eigenvalues(sys, r)? {
            let dt = mode_step_limit(&coef, lambda);
            if dt.is_finite() && best.is_none_or(|b| dt < b.dt) {
                best = Some(StepLimit {
                    dt,
                    region: r,
                    lambda,
                });
            }
        }
    }
    Ok(best)
}
