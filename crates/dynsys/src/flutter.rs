//! Marginal stability: every `g = 0` crossing of every tracked mode (thesis §4.1.2 Fig. 19a,
//! §5.2 Table 5), refined in airspeed to a tolerance (default 1e-6 m/s), not to the grid.

use std::f64::consts::PI;

use faer::linalg::solvers::Solve;
use faer::Mat;
use num_complex::Complex64;

use crate::eigen::{mac, oscillatory_modes};
use crate::error::{out_of_range, DynError};
use crate::tracking::{BranchPoint, VgfSweep};

/// Direction of a `g = 0` crossing with increasing airspeed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Direction {
    /// `g` goes from negative to positive: a mode becomes unstable (flutter onset).
    Destabilising,
    /// `g` goes from positive to negative: a mode becomes stable again.
    Stabilising,
}

/// A marginally stable condition `Re λ = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Airspeed [m/s], within the refinement tolerance.
    pub speed: f64,
    /// Frequency `Im λ/2π` at the crossing \[Hz\].
    pub freq_hz: f64,
    /// Eigenvalue at the refined speed.
    pub lambda: Complex64,
    /// Branch of the sweep the crossing belongs to.
    pub branch: usize,
    /// Destabilising or stabilising.
    pub direction: Direction,
    /// Width of the final speed bracket [m/s].
    pub bracket: f64,
}

fn unstable(re: f64) -> bool {
    re > 0.0
}

/// Whether `Re λ` changes sign between the consecutive points `p`, `q` of one tracked branch:
/// a `g = 0` crossing to refine.
///
/// A point at `V = 0` whose damping is zero to round-off (`|Re λ| ≤ 1e-9 |λ|`) carries no
/// sign: at rest there is no aerodynamic damping, so an undamped structural mode has `g = 0`
/// exactly and the sign of the computed `Re λ` is noise — not a crossing. Points at `V > 0`
/// are never affected, so sweeps that start above 0 find exactly the crossings they did.
pub fn changes_sign(p: &BranchPoint, q: &BranchPoint) -> bool {
    unstable(p.lambda.re) != unstable(q.lambda.re) && !neutral_at_rest(p) && !neutral_at_rest(q)
}

fn neutral_at_rest(x: &BranchPoint) -> bool {
    x.speed <= 0.0 && x.lambda.re.abs() <= 1e-9 * x.lambda.norm()
}

/// Every `g = 0` crossing of every branch of `sweep`, sorted by speed, each refined by
/// [`refine_crossing`] until the bracket is narrower than `tol` m/s.
///
/// Along the refinement the mode is re-identified at each trial speed by its MAC with the
/// bracketing eigenvectors, so the root found belongs to the same tracked mode.
///
/// # Errors
/// A bad-input [`DynError`] naming `tol` unless it is finite and positive; errors
/// of `system` and of the eigen-decompositions.
pub fn find_crossings<F>(system: F, sweep: &VgfSweep, tol: f64) -> Result<Vec<Crossing>, DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    if !(tol.is_finite() && tol > 0.0) {
        return Err(out_of_range("tol", tol, "finite tol > 0 m/s"));
    }
    let mut out = Vec::new();
    for b in &sweep.branches {
        for w in b.points.windows(2) {
            if changes_sign(&w[0], &w[1]) {
                let c = refine_crossing(&system, sweep.settings.real_tol, &w[0], &w[1], tol)?;
                out.push(Crossing { branch: b.id, ..c });
            }
        }
    }
    out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(out)
}

/// Refines the `g = 0` crossing of one tracked mode inside the bracket `p`, `q` (consecutive
/// points of one branch, `Re λ` of opposite signs, [`changes_sign`]) until the bracket is
/// narrower than `tol` m/s; the crossing's `branch` is left 0 for the caller to set.
///
/// At each trial speed the mode is re-identified by its MAC with the bracket's eigenvectors,
/// so the root belongs to the same tracked mode; the speed and eigenvalue are interpolated
/// linearly in `Re λ` inside the final bracket. The trial speed is an Illinois (modified
/// regula falsi) step, so both ends of the bracket move: ~6–8 trial speeds per crossing where
/// a secant kept inside the middle 80 % of the bracket needed ~22 (profiled: the refinement
/// was 70 % of the run time of the ELT). At each trial the tracked eigenpair comes from
/// inverse iteration (one complex LU) from the bracket's interpolation, accepted only when it
/// passes the same MAC test as a full decomposition, which otherwise decides.
///
/// # Errors
/// [`DynError`] from `system` or from an eigen-decomposition.
pub fn refine_crossing<F>(
    system: &F,
    real_tol: f64,
    p: &BranchPoint,
    q: &BranchPoint,
    tol: f64,
) -> Result<Crossing, DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    let direction = if unstable(q.lambda.re) {
        Direction::Destabilising
    } else {
        Direction::Stabilising
    };
    let done = |v: f64, lambda: Complex64, w: f64| Crossing {
        speed: v,
        freq_hz: lambda.im / (2.0 * PI),
        lambda,
        branch: 0,
        direction,
        bracket: w,
    };
    let mut lo = (p.speed, p.lambda, p.vector.clone());
    let mut hi = (q.speed, q.lambda, q.vector.clone());
    // Illinois weights of the two ends' Re λ.
    let (mut f_lo, mut f_hi) = (lo.1.re, hi.1.re);
    let lo_unstable = unstable(lo.1.re);
    let mut side = 0i8; // which end moved last: -1 lo, +1 hi
    let mut iterations = 0;
    while hi.0 - lo.0 > tol && iterations < 200 {
        iterations += 1;
        let w = hi.0 - lo.0;
        let x = lo.0 - f_lo * w / (f_hi - f_lo);
        // Never closer than tol/4 to an end (the bracket must shrink), bisection if undefined.
        let v = if x.is_finite() {
            x.clamp(
                lo.0 + 0.25 * tol.min(0.5 * w),
                hi.0 - 0.25 * tol.min(0.5 * w),
            )
        } else {
            0.5 * (lo.0 + hi.0)
        };
        let a = system(v)?;
        // The tracked pair by inverse iteration from the bracket's interpolation; accepted
        // only if it is the same mode by the same MAC test as a full decomposition would
        // apply and still oscillatory, else the full decomposition decides.
        let t = ((v - lo.0) / w).clamp(0.0, 1.0);
        let sigma = lo.1 + (hi.1 - lo.1) * t;
        let guess: Vec<Complex64> = {
            // Align the phases of the two end vectors before interpolating.
            let dot: Complex64 = lo.2.iter().zip(&hi.2).map(|(x, y)| x.conj() * y).sum();
            let phase = if dot.norm() > 0.0 {
                dot.conj() / dot.norm()
            } else {
                Complex64::new(1.0, 0.0)
            };
            lo.2.iter()
                .zip(&hi.2)
                .map(|(x, y)| x * (1.0 - t) + y * phase * t)
                .collect()
        };
        let quick = inverse_iteration(&a, sigma, &guess).filter(|(l, x)| {
            l.im > real_tol * l.norm().max(1.0) && mac(&lo.2, x) + mac(&hi.2, x) > 1.0
        });
        let (lambda, vector) = match quick {
            Some(pair) => pair,
            None => {
                let full = oscillatory_modes(&a, v, real_tol)?;
                let Some(m) = full
                    .iter()
                    .map(|m| (mac(&lo.2, &m.vector) + mac(&hi.2, &m.vector), m))
                    .max_by(|x, y| x.0.total_cmp(&y.0))
                    .filter(|(score, _)| *score > 0.5)
                    .map(|(_, m)| m)
                else {
                    // The mode turned real inside the bracket: report the bracket as it stands.
                    break;
                };
                (m.lambda, m.vector.clone())
            }
        };
        if unstable(lambda.re) == lo_unstable {
            f_lo = lambda.re;
            lo = (v, lambda, vector);
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            f_hi = lambda.re;
            hi = (v, lambda, vector);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    let t = if hi.1.re != lo.1.re {
        lo.1.re / (lo.1.re - hi.1.re)
    } else {
        0.5
    };
    let t = t.clamp(0.0, 1.0);
    Ok(done(
        lo.0 + t * (hi.0 - lo.0),
        lo.1 + (hi.1 - lo.1) * t,
        hi.0 - lo.0,
    ))
}

/// Largest number of inverse-iteration solves per trial speed before falling back to a full
/// decomposition (the shift is so close that two or three reach round-off).
const MAX_INVERSE_STEPS: usize = 8;

/// The eigenpair of `a` nearest the shift `sigma` by inverse iteration from `x0`, or `None`
/// when it does not settle within [`MAX_INVERSE_STEPS`] solves.
///
/// Why: a refinement trial needs one eigenpair, the tracked mode's, not all of them. Its
/// shift is interpolated between the bracket's eigenvalues and lies far closer to the tracked
/// eigenvalue than to any other, so each solve gains many digits; one complex LU of
/// `A − σI` costs a fraction of the Schur decomposition behind [`oscillatory_modes`] (profiled:
/// the decompositions were > 85 % of the iterative ELT's time). The result is accepted when
/// the Rayleigh quotient has stopped moving (relative 1e-13) and the residual
/// `‖A x − λ x‖ ≤ 1e-11 ‖A‖_max`: the backward error of a decomposition is of the same order.
fn inverse_iteration(
    a: &Mat<f64>,
    sigma: Complex64,
    x0: &[Complex64],
) -> Option<(Complex64, Vec<Complex64>)> {
    let n = a.nrows();
    let shifted = Mat::<Complex64>::from_fn(n, n, |i, j| {
        let v = Complex64::new(a[(i, j)], 0.0);
        if i == j {
            v - sigma
        } else {
            v
        }
    });
    let lu = shifted.partial_piv_lu();
    let norm_a = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(a[(i, j)].abs()));
    let unit = |v: &mut Vec<Complex64>| {
        let s = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        if s > 0.0 && s.is_finite() {
            v.iter_mut().for_each(|z| *z /= s);
            true
        } else {
            false
        }
    };
    let mut x = x0.to_vec();
    if !unit(&mut x) {
        return None;
    }
    let mut previous: Option<Complex64> = None;
    for _ in 0..MAX_INVERSE_STEPS {
        let rhs = Mat::<Complex64>::from_fn(n, 1, |i, _| x[i]);
        let y = lu.solve(&rhs);
        let mut next: Vec<Complex64> = (0..n).map(|i| y[(i, 0)]).collect();
        if !unit(&mut next) {
            return None;
        }
        x = next;
        // Rayleigh quotient xᴴ A x of the unit vector, and the residual A x − λ x.
        let ax: Vec<Complex64> = (0..n)
            .map(|i| (0..n).map(|j| x[j] * a[(i, j)]).sum())
            .collect();
        let lambda: Complex64 = x.iter().zip(&ax).map(|(u, v)| u.conj() * v).sum();
        let residual = ax
            .iter()
            .zip(&x)
            .map(|(v, u)| (v - lambda * u).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let settled = previous.is_some_and(|p| (lambda - p).norm() <= 1e-13 * lambda.norm());
        if settled && residual <= 1e-11 * norm_a.max(f64::MIN_POSITIVE) {
            return Some((lambda, x));
        }
        previous = Some(lambda);
    }
    None
}

/// The flutter condition of a linear system: the lowest destabilising crossing.
pub fn flutter_onset(crossings: &[Crossing]) -> Option<&Crossing> {
    crossings
        .iter()
        .find(|c| c.direction == Direction::Destabilising)
}
