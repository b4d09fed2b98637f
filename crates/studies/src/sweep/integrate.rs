//! The one entry point of the studies to the integrators (`integrate`: RK4/RK5 with Hénon's
//! step or the exact propagator) with its guards: the explicit methods' step-stability limit
//! (a typed error instead of a blown-up run), unstable regions and the divergence scale.
//! Separate from the classification and from the point runner because it is the only code
//! that chooses and calls an integrator.

use dynsys::AeroPiecewise;
use henon::{ButcherTableau, ExactAffine, Integrator, Observer, RkHenon, Settings};

use super::{integ_err, Case, Method, SweepError};

/// The explicit method's name and tableau (`None` for the exact propagator).
fn tableau(method: Method) -> Option<(&'static str, ButcherTableau)> {
    match method {
        Method::Exact => None,
        Method::Rk4Henon => Some(("rk4-henon", ButcherTableau::rk4())),
        Method::Rk5Henon => Some(("rk5-henon", ButcherTableau::rk5())),
    }
}

/// Integrates `sys` from `x0` at `t = 0` with `method` (the one entry point of sweeps,
/// [`crate::poincare`] and the scenario runner's `simulate`), refusing an explicit method's
/// step beyond its stability limit.
pub fn integrate<S>(
    sys: &S,
    method: Method,
    x0: &[f64],
    settings: &Settings,
    obs: &[Observer],
) -> Result<henon::Outcome, SweepError>
where
    S: henon::PiecewiseAffine + henon::PiecewiseRhs + ?Sized,
{
    check_stable_step(sys, method, settings.dt())?;
    propagate(sys, method, x0, settings, obs)
}

/// [`integrate`] without the stability check, for runs whose step was checked already (or is
/// smaller than a checked one: the limit is the first amplified step along every mode's ray).
pub(super) fn propagate<S>(
    sys: &S,
    method: Method,
    x0: &[f64],
    settings: &Settings,
    obs: &[Observer],
) -> Result<henon::Outcome, SweepError>
where
    S: henon::PiecewiseAffine + henon::PiecewiseRhs + ?Sized,
{
    match tableau(method) {
        // Balanced halvings where they save many levels (a wing with many bending modes:
        // fewer matrices per region and cheaper landings); a typical section keeps the plain
        // halvings' bits (`henon::AUTO_BALANCE_MIN_SAVING`).
        None => ExactAffine::new(sys)
            .map_err(integ_err)?
            .with_auto_balancing()
            .integrate(0.0, x0, settings, obs),
        Some((_, t)) => RkHenon::new(sys, t).integrate(0.0, x0, settings, obs),
    }
    .map_err(integ_err)
}

/// The stability limit of `method` on the system of `case` (every region matrix at
/// `case.speed`; [`henon::explicit_step_limit`]): `None` for the exact propagator, or when no
/// mode limits the step. What [`run_point`](super::run_point) refuses a step beyond, available
/// before a run (the scenario checker reports it for every speed a sweep visits).
///
/// # Errors
/// A system the model layer rejects; a failing eigenvalue computation.
pub fn step_limit(case: &Case, method: Method) -> Result<Option<henon::StepLimit>, SweepError> {
    let Some((_, t)) = tableau(method) else {
        return Ok(None);
    };
    let sys = AeroPiecewise::new(&case.model, case.speed, &case.nonlinearities)?;
    henon::explicit_step_limit(&sys, &t).map_err(integ_err)
}

/// The [`SweepError::UnstableStep`] of a step `dt` of `method` beyond `limit`, or `None` when
/// the step is within it (or the method is the exact propagator).
pub fn unstable_step(method: Method, dt: f64, limit: &henon::StepLimit) -> Option<SweepError> {
    let (name, _) = tableau(method)?;
    (dt > limit.dt).then_some(SweepError::UnstableStep {
        method: name,
        dt,
        limit: limit.dt,
        re: limit.lambda.re,
        im: limit.lambda.im,
    })
}

/// Refuses a step of `method` beyond its stability limit on `sys`
/// ([`henon::explicit_step_limit`] over every region matrix; the exact propagator has none).
pub(super) fn check_stable_step<S>(sys: &S, method: Method, dt: f64) -> Result<(), SweepError>
where
    S: henon::PiecewiseAffine + ?Sized,
{
    let Some((_, t)) = tableau(method) else {
        return Ok(());
    };
    match henon::explicit_step_limit(sys, &t).map_err(integ_err)? {
        Some(l) => unstable_step(method, dt, &l).map_or(Ok(()), Err),
        None => Ok(()),
    }
}

/// Growth rate (1/s) above which a region's mode counts as growing ([`has_unstable_region`]): a
/// growth by e in 100 s is slower than anything a run of this library can tell from a beat.
pub const UNSTABLE_RATE: f64 = 1e-2;

/// Whether some region of `sys` has a growing mode (`Re λ > 0`): without one, a piecewise-affine
/// system with a continuous vector field (freeplay) cannot grow without bound, and an envelope
/// that rises through a run is a slow beat or a transient, not an instability.
pub fn has_unstable_region<S: henon::PiecewiseAffine + ?Sized>(
    sys: &S,
) -> Result<bool, SweepError> {
    for r in 0..sys.n_regions() {
        // A zero-stiffness region (inside a freeplay) has a rigid-body mode at λ ≈ 0 whose real
        // part is rounding; a growing mode is one whose rate is not.
        let ev = henon::stability::region_eigenvalues(sys, r).map_err(integ_err)?;
        if ev.iter().any(|l| l.re > UNSTABLE_RATE) {
            return Ok(true);
        }
    }
    Ok(false)
}

/// State size (rad, rad/s, m, m/s) from which the divergence bound scales with the state's own
/// size ([`divergence_scale`]).
pub const DIVERGENCE_SCALE_FROM: f64 = 100.0;

/// Scale of the divergence test of a run from `x0`: `max(1, max_i |x_i| / DIVERGENCE_SCALE_FROM)`
/// over `x0` and the state after one step.
///
/// The divergence bound applies to the whole state, rates included. A very stiff section (a
/// hinge stiffness of 1e12) reaches rates of 1e5 rad/s from a 1° start within its first step:
/// that is its normal motion, not growth, so the bound grows with the size the state takes at
/// once. States up to [`DIVERGENCE_SCALE_FROM`] (rad/s) are the normal size of the thesis'
/// sections (a 26 Hz tab LCO of 1° has rates of 0.3 rad/s; continuation sweeps start points
/// from LCO states of a few rad/s), for which the bound stays absolute, as the thesis' sweeps
/// used it.
pub fn divergence_scale<S>(sys: &S, method: Method, x0: &[f64], dt: f64) -> Result<f64, SweepError>
where
    S: henon::PiecewiseAffine + henon::PiecewiseRhs + ?Sized,
{
    let one = Settings::new(dt, dt)
        .map_err(integ_err)?
        .with_event_recording(false);
    // One step only sizes the bound: no stability check (the run itself is checked).
    let out = propagate(sys, method, x0, &one, &[])?;
    let m = out.x.iter().chain(x0).fold(
        1.0f64,
        |m, v| if v.is_finite() { m.max(v.abs()) } else { m },
    );
    Ok(m)
}
