//! Flutter points from the exact Theodorsen aerodynamics, without any rational approximation
//! (beyond the thesis): the V-g ("k") method.
//!
//! At a marginally stable condition the motion is harmonic, `u = x e^{iωt}`, so Eq. 3 without
//! nonlinearities and with `F_a = q Q_a(ik) u` (Eq. 6) is exact there:
//! `K x = ω² [M + ρb²/(2k²) Q_a(ik)] x` (with `q = ρV²/2 = ρω²b²/(2k²)`). For each reduced
//! frequency `k` the eigenvalues `μ` of `B(k)⁻¹K` give `ω² = 1/Re(1/μ)` and the artificial
//! structural damping `g_s = Im(1/μ)/Re(1/μ)` needed for neutral stability; a flutter point
//! is a root `g_s(k) = 0`, where `V = ωb/k`. This is the classical exact flutter
//! determinant; it is the independent reference for the RFA-based crossings of
//! [`crate::flutter`] (whose only model error is the Roger fit). Structural damping must be
//! zero (as in the thesis): with `D ≠ 0` the problem is not an eigenproblem in `ω²`.
//!
//! The points carry no stability direction: `g_s` is an artificial damping and `V(k)` along
//! a branch can fold near flutter (A1: V falls from 47.16 to 47.03 m/s while k decreases
//! through the root), so the sign change of `g_s` in `k` says nothing reliable about the
//! sign change of the true damping in `V`. Directions come from the state-space analysis.

#![allow(non_snake_case)]

use aeromodel::{AeroMatrices, TypicalSection};
use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64;

use crate::eigen::mac;
use crate::error::{out_of_range, DynError};

/// One exact flutter point.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactFlutterPoint {
    /// Airspeed [m/s].
    pub speed: f64,
    /// Frequency \[Hz\].
    pub freq_hz: f64,
    /// Reduced frequency `k = ωb/V`.
    pub k: f64,
}

struct Root {
    mu: Complex64,
    vec: Vec<Complex64>,
}

fn roots(
    aero: &AeroMatrices,
    M: &Mat<f64>,
    K: &Mat<f64>,
    rho: f64,
    b: f64,
    k: f64,
) -> Result<Vec<Root>, DynError> {
    let n = M.nrows();
    let qa = aero.qa(k);
    let c = rho * b * b / (2.0 * k * k);
    let B = Mat::<Complex64>::from_fn(n, n, |i, j| Complex64::new(M[(i, j)], 0.0) + qa[(i, j)] * c);
    let Kc = Mat::<Complex64>::from_fn(n, n, |i, j| Complex64::new(K[(i, j)], 0.0));
    let Z = B.partial_piv_lu().solve(&Kc);
    let evd = Z.eigen().map_err(|_| DynError::Eigen { speed: f64::NAN })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let scale = (0..n).map(|i| s[i].norm()).fold(0.0, f64::max);
    Ok((0..n)
        // A DOF without stiffness contributes μ = 0 (static, K x = 0): not a vibration mode.
        .filter(|&i| s[i].norm() > 1e-10 * scale)
        .map(|i| Root {
            mu: s[i],
            vec: (0..n).map(|r| u[(r, i)]).collect(),
        })
        .collect())
}

fn g_s(mu: Complex64) -> f64 {
    let inv = mu.inv();
    inv.im / inv.re
}

fn omega(mu: Complex64) -> f64 {
    let inv = mu.inv();
    (1.0 / inv.re).sqrt()
}

/// Every exact flutter point with reduced frequency in `[k_min, k_max]` (scanned with
/// `n_k` logarithmically spaced values, each root refined by bisection to `1e-12` relative in
/// `k`), for the section with hinge stiffnesses `stiffness` (e.g. zero on a DOF inside its
/// freeplay), sorted by speed.
pub fn exact_flutter_points(
    section: &TypicalSection,
    rho: f64,
    stiffness: &[f64],
    k_min: f64,
    k_max: f64,
    n_k: usize,
) -> Result<Vec<ExactFlutterPoint>, DynError> {
    if section.damping().iter().any(|&d| d != 0.0) {
        return Err(out_of_range(
            "damping",
            1.0,
            "zero structural damping for the exact V-g method",
        ));
    }
    let n = section.n_dof();
    if stiffness.len() != n {
        return Err(out_of_range(
            "stiffness",
            stiffness.len() as f64,
            format!("{n} entries"),
        ));
    }
    if !(k_min > 0.0 && k_max > k_min && k_max.is_finite()) {
        return Err(out_of_range("k_min", k_min, "0 < k_min < k_max"));
    }
    if n_k < 2 {
        return Err(out_of_range("n_k", n_k as f64, "n_k >= 2"));
    }
    if !(rho > 0.0 && rho.is_finite()) {
        return Err(out_of_range("rho", rho, "rho > 0"));
    }
    let aero = AeroMatrices::new(&section.geometry());
    let M = section.mass_matrix();
    let K = Mat::from_fn(n, n, |i, j| if i == j { stiffness[i] } else { 0.0 });
    let b = section.b();
    let ks: Vec<f64> = (0..n_k)
        .map(|i| k_max * (k_min / k_max).powf(i as f64 / (n_k - 1) as f64))
        .collect();
    let mut prev = roots(&aero, &M, &K, rho, b, ks[0])?;
    let mut out = Vec::new();
    for w in ks.windows(2) {
        let next = roots(&aero, &M, &K, rho, b, w[1])?;
        for p in &prev {
            let Some(q) = next
                .iter()
                .max_by(|x, y| mac(&p.vec, &x.vec).total_cmp(&mac(&p.vec, &y.vec)))
            else {
                continue;
            };
            // ω² = 1/Re(1/μ) < 0 is no vibration at all: skip such roots.
            let physical = omega(p.mu).is_finite() && omega(q.mu).is_finite();
            if !physical || mac(&p.vec, &q.vec) < 0.5 || (g_s(p.mu) > 0.0) == (g_s(q.mu) > 0.0) {
                continue;
            }
            if let Some(pt) = refine(&aero, &M, &K, rho, b, (w[0], p), (w[1], q))? {
                out.push(pt);
            }
        }
        prev = next;
    }
    out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(out)
}

fn refine(
    aero: &AeroMatrices,
    M: &Mat<f64>,
    K: &Mat<f64>,
    rho: f64,
    b: f64,
    a: (f64, &Root),
    c: (f64, &Root),
) -> Result<Option<ExactFlutterPoint>, DynError> {
    let (mut ka, mut ra) = (
        a.0,
        Root {
            mu: a.1.mu,
            vec: a.1.vec.clone(),
        },
    );
    let (mut kc, mut rc) = (
        c.0,
        Root {
            mu: c.1.mu,
            vec: c.1.vec.clone(),
        },
    );
    let sa = g_s(ra.mu) > 0.0;
    for _ in 0..200 {
        if (ka - kc).abs() <= 1e-12 * ka.abs() {
            break;
        }
        let km = (ka * kc).sqrt();
        let rs = roots(aero, M, K, rho, b, km)?;
        let Some(m) = rs.into_iter().max_by(|x, y| {
            (mac(&ra.vec, &x.vec) + mac(&rc.vec, &x.vec))
                .total_cmp(&(mac(&ra.vec, &y.vec) + mac(&rc.vec, &y.vec)))
        }) else {
            return Ok(None);
        };
        if (g_s(m.mu) > 0.0) == sa {
            (ka, ra) = (km, m);
        } else {
            (kc, rc) = (km, m);
        }
    }
    let (wa, wc) = (omega(ra.mu), omega(rc.mu));
    if !(wa.is_finite() && wc.is_finite()) {
        return Ok(None);
    }
    let k = 0.5 * (ka + kc);
    let w = 0.5 * (wa + wc);
    Ok(Some(ExactFlutterPoint {
        speed: w * b / k,
        freq_hz: w / (2.0 * std::f64::consts::PI),
        k,
    }))
}
