//! `ch4`: the time-domain reference of chapter 4 — an LCO from the exact propagator with its
//! harmonics by Fourier quadrature (Eq. 20), and the decreasing airspeed sweeps of Fig. 21,
//! 30 and 35.

use dynsys::{AeroPiecewise, AeroelasticModel, Freeplay, Friction, FrictionModel, Nonlinearities};
use freqdomain::fourier::harmonic_amplitude;
use henon::{ExactAffine, Integrator, LcoSettings, Observer, Settings, StopReason};

use super::{fq, DELTA_DEG};
use crate::ReproError;
use studies::sweep::{sweep as td_sweep, Case, Classification, Parameter, Point};

/// Samples per period and periods of the Fourier quadrature of a time-domain LCO.
pub(super) const SAMPLES_PER_PERIOD: usize = 256;

pub(super) const PERIODS: usize = 8;

/// A time-domain LCO.
#[derive(Debug, Clone, Copy)]
pub struct TdLco {
    /// First-harmonic amplitude of β \[rad\].
    pub u1: f64,
    /// Third-harmonic amplitude of β \[rad\].
    pub u3: f64,
    /// Fundamental frequency \[Hz\].
    pub freq_hz: f64,
    /// Extremes of β per period.
    pub extremes_per_period: usize,
    /// Largest β of the period \[rad\].
    pub max: f64,
}

/// Runs the exact propagator on `m` at `speed` with freeplay δ on β from β⁰ = 1° to an LCO and
/// returns its harmonics (see the module doc); `None` when no LCO is detected within 300 s.
pub fn time_domain_lco(m: &AeroelasticModel, speed: f64) -> Result<Option<TdLco>, ReproError> {
    let henon = |e: henon::HenonError| ReproError::Integration(e.to_string());
    let nl = Nonlinearities {
        freeplays: vec![Freeplay::symmetric(2, DELTA_DEG.to_radians())],
        ..Default::default()
    };
    let sys = AeroPiecewise::new(m, speed, &nl)?;
    let k = m.displacement_index(2).ok_or_else(|| ReproError::Missing {
        id: "beta".into(),
        why: "beta is not a state".into(),
    })?;
    let rate = m.velocity_index(2).unwrap_or(k);
    let mut x0 = vec![0.0; m.n_states()];
    x0[k] = 1f64.to_radians();
    let obs = [Observer::extremes(k, rate)];
    let st = Settings::new(2e-3, 300.0)
        .map_err(henon)?
        .with_lco(LcoSettings::new(0, k))
        .with_event_recording(false);
    let out = ExactAffine::new(&sys)
        .map_err(henon)?
        .integrate(0.0, &x0, &st, &obs)
        .map_err(henon)?;
    let StopReason::Lco(r) = &out.stop else {
        return Ok(None);
    };
    let st = Settings::new(
        r.period / SAMPLES_PER_PERIOD as f64,
        out.t + PERIODS as f64 * r.period,
    )
    .map_err(henon)?
    .with_sampling(1)
    .with_event_recording(false);
    let o = ExactAffine::new(&sys)
        .map_err(henon)?
        .integrate(out.t, &out.x, &st, &[])
        .map_err(henon)?;
    let s: Vec<f64> = o
        .samples
        .iter()
        .take(SAMPLES_PER_PERIOD * PERIODS)
        .map(|q| q.x[k])
        .collect();
    Ok(Some(TdLco {
        u1: harmonic_amplitude(&s, PERIODS, 1).map_err(fq)?,
        u3: harmonic_amplitude(&s, PERIODS, 3).map_err(fq)?,
        freq_hz: r.frequency,
        extremes_per_period: r.extremes_per_period,
        max: r.max,
    }))
}

/// A decreasing time-domain airspeed sweep ([`studies::sweep::sweep`], each point from the last
/// state of the previous one) of `m` with `δ = 0.5°` on β — and Coulomb friction `C` on β when
/// given, with the stick model ([`FrictionModel::Stick`], see docs/theory/time-integration.md:
/// the thesis' slip-only Eq. 2 chatters at a finite step) — from `β⁰ = 1°`, with
/// [`crate::sweep_settings`] (exact propagator, Δt = 2e-3 s, up to 70 s per point, U₁…U₆ from
/// the steady window).
pub(super) fn td_speed_sweep(
    m: &AeroelasticModel,
    speeds: &[f64],
    torque: Option<f64>,
) -> Result<Vec<Point>, ReproError> {
    let k = m.displacement_index(2).ok_or_else(|| ReproError::Missing {
        id: "beta".into(),
        why: "beta is not a state".into(),
    })?;
    let mut x0 = vec![0.0; m.n_states()];
    x0[k] = 1f64.to_radians();
    let case = Case {
        model: m.clone(),
        speed: speeds.first().copied().unwrap_or(0.0),
        nonlinearities: Nonlinearities {
            freeplays: vec![Freeplay::symmetric(2, DELTA_DEG.to_radians())],
            frictions: torque
                .map(|c| vec![Friction { dof: 2, torque: c }])
                .unwrap_or_default(),
            friction_model: FrictionModel::Stick,
        },
        observe: vec![2],
    };
    td_sweep(
        &case,
        Parameter::Airspeed,
        speeds,
        &x0,
        &crate::sweep_settings(),
        &|_, _| {},
    )
    .map_err(|e| ReproError::Integration(e.to_string()))
}

/// Whether a sweep point carries a steady oscillation with harmonics (LCO or quasi-periodic).
pub(super) fn oscillates(p: &Point) -> bool {
    matches!(
        p.class,
        Classification::Lco | Classification::QuasiPeriodicOrChaotic
    ) && p.harmonics.first().is_some_and(|u| *u > 0.0)
}
