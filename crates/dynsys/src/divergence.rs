//! Static divergence of the linear system: the lowest airspeed at which the state matrix
//! `A(V)` of Eq. 22 has a real eigenvalue with `Re λ > 0` — a non-oscillatory instability that
//! no `g = 0` crossing of the V-g-f sweep (§4.1.2) shows.

use crate::eigen::eigenpairs;
use crate::error::DynError;
use crate::model::AeroelasticModel;
use crate::tracking::SweepSettings;

/// A real eigenvalue of `A(V)` counts as positive (a static divergence root) above this
/// fraction of the spectral radius: far above the eigen-solver's round-off (`~ε‖A‖`), far
/// below any root that grows with the speed past divergence.
pub const DIVERGENCE_REL_TOL: f64 = 1e-9;

/// Whether `A(V)` has a real eigenvalue with `Re λ > 0` (a root is real when
/// `|Im λ| ≤ real_tol·max(|λ|, 1)`, the tracking's rule; Eq. 22's state matrix).
///
/// # Errors
/// A speed the model refuses, or a failed eigen-decomposition.
pub fn has_divergence_root(
    model: &AeroelasticModel,
    speed: f64,
    real_tol: f64,
) -> Result<bool, DynError> {
    let a = model.dynamic_matrix(speed)?;
    let modes = eigenpairs(&a, speed)?;
    let radius = modes.iter().map(|m| m.lambda.norm()).fold(0.0, f64::max);
    Ok(modes.iter().any(|m| {
        m.lambda.im.abs() <= real_tol * m.lambda.norm().max(1.0)
            && m.lambda.re > DIVERGENCE_REL_TOL * radius
    }))
}

/// Static divergence: the lowest grid speed of `settings` where `A(V)` has a real root with
/// `Re λ > 0`, refined by bisection against the grid speed below to `tol` m/s; `None` if no
/// grid speed has one, `Some(v_min)` when the root is there from the start of the range.
///
/// # Errors
/// As [`has_divergence_root`].
pub fn divergence_speed(
    model: &AeroelasticModel,
    settings: &SweepSettings,
    tol: f64,
) -> Result<Option<f64>, DynError> {
    let speeds = settings.speeds();
    let mut first = None;
    for (i, &v) in speeds.iter().enumerate() {
        if has_divergence_root(model, v, settings.real_tol)? {
            first = Some(i);
            break;
        }
    }
    let Some(i) = first else {
        return Ok(None);
    };
    if i == 0 {
        return Ok(Some(speeds[0]));
    }
    let (mut lo, mut hi) = (speeds[i - 1], speeds[i]);
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if has_divergence_root(model, mid, settings.real_tol)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}
