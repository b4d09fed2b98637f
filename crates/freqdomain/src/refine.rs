//! Refinement of `g = 0` crossings inside a bracket of a V-g-f sweep (thesis §2.3 flutter
//! analysis as used by the ELT of §4.1.2 and the iterative ELT of §4.2.2).
//!
//! Same contract as dynsys' `find_crossings` (the mode re-identified at each trial speed by its
//! MAC with the bracket's eigenvectors, a bracket narrower than the tolerance, the speed
//! interpolated linearly in the final bracket), with an Illinois step that moves both ends of
//! the bracket: ~6–8 eigen-decompositions per crossing instead of ~22 (the refinement was most
//! of the run time of the ELT and of the iterative ELT; profiled with perf).

use std::f64::consts::PI;

use dynsys::{mac, oscillatory_modes, BranchPoint, Crossing, Direction, DynError, VgfSweep};
use faer::Mat;
use num_complex::Complex64;

/// Every `g = 0` crossing of every branch of `sweep`, sorted by speed, each refined by
/// [`refine`] to a bracket narrower than `tol` (what dynsys' `find_crossings` returns, to far
/// below `tol`).
pub(crate) fn crossings<F>(
    system: &F,
    sweep: &VgfSweep,
    tol: f64,
) -> Result<Vec<Crossing>, DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    let mut out = Vec::new();
    for br in &sweep.branches {
        for w in br.points.windows(2) {
            if (w[0].lambda.re > 0.0) != (w[1].lambda.re > 0.0) {
                let c = refine(system, sweep.settings.real_tol, &w[0], &w[1], tol)?;
                out.push(Crossing { branch: br.id, ..c });
            }
        }
    }
    out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(out)
}

/// Refines the `g = 0` crossing of one tracked mode inside the bracket `p`, `q` (grid points of
/// one branch, `Re λ` of opposite signs) until the bracket is narrower than `tol`: the same
/// contract as dynsys' crossing refinement (the mode re-identified at each trial speed by its
/// MAC with the bracket's eigenvectors, the speed interpolated linearly in the final bracket),
/// with an Illinois (modified regula falsi) step instead of a secant kept inside the middle
/// 80 % of the bracket. Both ends of the bracket move, so it reaches `tol` in ~6–8
/// eigen-decompositions instead of ~22 (the refinement was 70 % of the run time; the root is
/// the same to far below `tol`).
pub(crate) fn refine<F>(
    system: &F,
    real_tol: f64,
    p: &BranchPoint,
    q: &BranchPoint,
    tol: f64,
) -> Result<Crossing, DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    let unstable = |re: f64| re > 0.0;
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
        let modes = oscillatory_modes(&system(v)?, v, real_tol)?;
        let Some(m) = modes
            .iter()
            .map(|m| (mac(&lo.2, &m.vector) + mac(&hi.2, &m.vector), m))
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .filter(|(score, _)| *score > 0.5)
            .map(|(_, m)| m)
        else {
            // The mode turned real inside the bracket: report the bracket as it stands.
            break;
        };
        if unstable(m.lambda.re) == lo_unstable {
            lo = (v, m.lambda, m.vector.clone());
            f_lo = m.lambda.re;
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = (v, m.lambda, m.vector.clone());
            f_hi = m.lambda.re;
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
        if m.lambda.re.abs() <= 1e-14 * m.lambda.norm() {
            return Ok(done(v, m.lambda, hi.0 - lo.0));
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
