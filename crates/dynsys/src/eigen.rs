//! Eigen-analysis of the dynamic matrix (thesis §2.3, §4.1.2, §5.2): V-g-f quantities.

use faer::Mat;
use num_complex::Complex64;

use crate::error::DynError;

/// One eigenpair of `A(V)` with its V-g-f quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Eigenvalue λ [1/s].
    pub lambda: Complex64,
    /// `g = Re λ / |λ|` (shared/SPEC-NOTES.md, "Eigenvalues").
    pub g: f64,
    /// `f = Im λ / 2π` \[Hz\].
    pub freq_hz: f64,
    /// Right eigenvector, normalised to unit 2-norm.
    pub vector: Vec<Complex64>,
}

/// Damping ratio-like `g = Re λ/|λ|` (0 for λ = 0).
pub fn damping_g(lambda: Complex64) -> f64 {
    let r = lambda.norm();
    if r > 0.0 {
        lambda.re / r
    } else {
        0.0
    }
}

/// All eigenpairs of `a`, eigenvectors normalised (`speed` only labels an error).
pub fn eigenpairs(a: &Mat<f64>, speed: f64) -> Result<Vec<Mode>, DynError> {
    let evd = a.eigen().map_err(|_| DynError::Eigen { speed })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let n = a.nrows();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let lambda = s[k];
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return Err(DynError::Eigen { speed });
        }
        let mut v: Vec<Complex64> = (0..n).map(|i| u[(i, k)]).collect();
        let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 {
            v.iter_mut().for_each(|z| *z /= norm);
        }
        out.push(Mode {
            lambda,
            g: damping_g(lambda),
            freq_hz: lambda.im / (2.0 * std::f64::consts::PI),
            vector: v,
        });
    }
    Ok(out)
}

/// The oscillatory modes: one of each conjugate pair (`Im λ > 0`), real roots (aerodynamic
/// lag and divergence roots) excluded. A root counts as real when
/// `|Im λ| ≤ real_tol · max(|λ|, 1)`.
pub fn oscillatory_modes(a: &Mat<f64>, speed: f64, real_tol: f64) -> Result<Vec<Mode>, DynError> {
    Ok(eigenpairs(a, speed)?
        .into_iter()
        .filter(|m| m.lambda.im > real_tol * m.lambda.norm().max(1.0))
        .collect())
}

/// Modal assurance criterion `|aᴴ b|² / (|a|² |b|²)` between two complex vectors.
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    let dot: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let na: f64 = a.iter().map(|z| z.norm_sqr()).sum();
    let nb: f64 = b.iter().map(|z| z.norm_sqr()).sum();
    if na == 0.0 || nb == 0.0 {
        0.0
    } else {
        dot.norm_sqr() / (na * nb)
    }
}
