//! Marginal stability: every `g = 0` crossing of every tracked mode (thesis §4.1.2 Fig. 19a,
//! §5.2 Table 5), refined in airspeed to a tolerance (default 1e-6 m/s), not to the grid.

use faer::Mat;
use num_complex::Complex64;

use crate::eigen::{mac, oscillatory_modes, Mode};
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

/// Every `g = 0` crossing of every branch of `sweep`, sorted by speed, each refined by a
/// safeguarded secant/bisection on `Re λ(V)` until the bracket is narrower than `tol` m/s.
///
/// Along the refinement the mode is re-identified at each trial speed by its MAC with the
/// bracketing eigenvectors, so the root found belongs to the same tracked mode.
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
            let (p, q) = (&w[0], &w[1]);
            if !changes_sign(p, q) {
                continue;
            }
            let direction = if unstable(q.lambda.re) {
                Direction::Destabilising
            } else {
                Direction::Stabilising
            };
            let (speed, lambda, bracket) = refine(&system, sweep.settings.real_tol, p, q, tol)?;
            out.push(Crossing {
                speed,
                freq_hz: lambda.im / (2.0 * std::f64::consts::PI),
                lambda,
                branch: b.id,
                direction,
                bracket,
            });
        }
    }
    out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    Ok(out)
}

fn refine<F>(
    system: &F,
    real_tol: f64,
    p: &BranchPoint,
    q: &BranchPoint,
    tol: f64,
) -> Result<(f64, Complex64, f64), DynError>
where
    F: Fn(f64) -> Result<Mat<f64>, DynError>,
{
    // Bracket ends: speed, eigenvalue, vector.
    let mut lo = (p.speed, p.lambda, p.vector.clone());
    let mut hi = (q.speed, q.lambda, q.vector.clone());
    let lo_unstable = unstable(lo.1.re);
    let mut iterations = 0;
    while hi.0 - lo.0 > tol && iterations < 200 {
        iterations += 1;
        let w = hi.0 - lo.0;
        // Secant on Re λ, kept inside the middle 80 % of the bracket; bisection otherwise.
        let secant = lo.0 - lo.1.re * w / (hi.1.re - lo.1.re);
        let v = if secant.is_finite() && secant > lo.0 + 0.1 * w && secant < hi.0 - 0.1 * w {
            secant
        } else {
            0.5 * (lo.0 + hi.0)
        };
        let modes = oscillatory_modes(&system(v)?, v, real_tol)?;
        let Some(m) = best_match(&modes, &lo.2, &hi.2) else {
            // The mode turned real inside the bracket: report the bracket as it stands.
            break;
        };
        if unstable(m.lambda.re) == lo_unstable {
            lo = (v, m.lambda, m.vector.clone());
        } else {
            hi = (v, m.lambda, m.vector.clone());
        }
        if m.lambda.re.abs() <= 1e-14 * m.lambda.norm() {
            return Ok((v, m.lambda, hi.0 - lo.0));
        }
    }
    // Linear interpolation of Re λ inside the final bracket.
    let t = if hi.1.re != lo.1.re {
        lo.1.re / (lo.1.re - hi.1.re)
    } else {
        0.5
    };
    let t = t.clamp(0.0, 1.0);
    let speed = lo.0 + t * (hi.0 - lo.0);
    let lambda = lo.1 + (hi.1 - lo.1) * t;
    Ok((speed, lambda, hi.0 - lo.0))
}

fn best_match<'a>(modes: &'a [Mode], a: &[Complex64], b: &[Complex64]) -> Option<&'a Mode> {
    modes
        .iter()
        .map(|m| (mac(a, &m.vector) + mac(b, &m.vector), m))
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .filter(|(score, _)| *score > 0.5)
        .map(|(_, m)| m)
}

/// The flutter condition of a linear system: the lowest destabilising crossing.
pub fn flutter_onset(crossings: &[Crossing]) -> Option<&Crossing> {
    crossings
        .iter()
        .find(|c| c.direction == Direction::Destabilising)
}
