//! Bifurcation sweeps with time-domain simulations (thesis §3.3 "Bifurcation diagrams
//! construction with time domain simulations", §5.3).
//!
//! A parameter (airspeed, freeplay size, asymmetry ratio, friction torque, freeplay ratio) is
//! varied up or down; each point starts from the last state of the previous one
//! (`x⁰_{i+1} = x^end_i`), runs until the LCO detector (Eq. 15) fires or a maximum time, and
//! reports the steady extremes (inversion points) of each observed DOF, the fundamental
//! frequency, the harmonic amplitudes and a classification. Independent branches (up and
//! down, or runs from different initial conditions) run in parallel with rayon; each branch is
//! itself sequential, so results are identical to a serial run.
//!
//! Layout: this module holds the sweep's inputs (`Case`, `Parameter`, `RunSettings`), its
//! result per point (`Point`), its errors and the sweeps themselves (`sweep`, `sweep_both`,
//! `independent_runs`); `point` one point (`run_point`: integrate, detect, measure, classify);
//! `classify` the tests on the extremes that tell decay, LCOs, growth, drift and
//! quasi-periodic motion apart; `integrate` the one entry point to the integrators with its
//! step-stability and divergence guards. Each is tested on its own: the classification on
//! synthetic sequences, the guards on the integrators' limits, the point on A1 runs.

mod classify;
mod integrate;
mod point;

use dynsys::{AeroelasticModel, DynError, Nonlinearities};

use crate::spectrum::SpectrumError;

pub use classify::{
    decaying, drifting, growing, min_max, periodicity, time_mean, Classification, Periodicity,
    CHATTER_STEPS, GROWTH_RATIO, GROWTH_SPAN, MIN_WINDOW_SAMPLES,
};
pub use integrate::{
    divergence_scale, has_unstable_region, integrate, step_limit, unstable_step,
    DIVERGENCE_SCALE_FROM, UNSTABLE_RATE,
};
pub use point::{modal_initial_states, resolving_dt, run_point, SAMPLES_PER_TOP_HARMONIC};

/// Errors of a sweep.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The model layer rejected a system (bad parameter value, DOF…).
    #[error("{0}")]
    Model(#[from] DynError),
    /// A study's own integration failure (an orbit that is not the LCO asked for, a
    /// system the family could not build), in words.
    #[error("integration: {0}")]
    Integration(String),
    /// A continuation family could not build its system at a parameter value
    /// (`orbits::Family::system`: the model layer's error, boxed).
    #[error("integration: {0}")]
    Family(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// The time integrator rejected its settings or its system.
    #[error("integration: {0}")]
    Henon(#[from] henon::HenonError),
    /// The periodic-orbit solver (shooting, continuation) failed.
    #[error("integration: {0}")]
    Orbit(#[from] orbits::OrbitError),
    /// The describing-function roots (the start of a continuation) could not be computed.
    #[error("integration: {0}")]
    Freq(#[from] freqdomain::FreqError),
    /// Spectral analysis failed.
    #[error("{0}")]
    Spectrum(#[from] SpectrumError),
    /// The explicit method's step is beyond its stability limit on this system: its solution
    /// would grow however bounded the true motion is. Never reported as physical divergence.
    #[error(
        "the step dt = {dt} s exceeds the stability limit {limit:.4e} s of {method} on this \
         system (its fastest decaying mode, lambda = {re:.4e} {im:+.4e}i 1/s, is amplified by \
         the method above it): use dt <= {limit:.4e} s or the exact method"
    )]
    UnstableStep {
        /// The method.
        method: &'static str,
        /// The step.
        dt: f64,
        /// The largest stable step.
        limit: f64,
        /// Real part of the limiting eigenvalue.
        re: f64,
        /// Imaginary part of the limiting eigenvalue.
        im: f64,
    },
    /// A continuation start's time run (of at most `t_settle` s) stopped without the LCO
    /// detector (Eq. 15) firing: still settling, decaying, diverged or chattering.
    #[error(
        "t_settle = {t_settle} is out of range: allowed long enough for the time run to settle \
         on an LCO (it stopped: {stop:?})"
    )]
    NoLcoStart {
        /// The time run's length \[s\].
        t_settle: f64,
        /// Why it stopped.
        stop: henon::StopReason,
    },
    /// A describing-function start's root index beyond the roots at its speed.
    #[error("branch = {branch} is out of range: allowed 0..{roots} (DF roots at {speed} m/s)")]
    NoRoot {
        /// The requested root.
        branch: usize,
        /// How many roots there are.
        roots: usize,
        /// The speed \[m/s\].
        speed: f64,
    },
    /// Bad sweep setting.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Allowed range.
        allowed: String,
    },
}

fn integ_err(e: henon::HenonError) -> SweepError {
    SweepError::Henon(e)
}

fn bad(field: &str, value: f64, allowed: &str) -> SweepError {
    SweepError::OutOfRange {
        field: field.into(),
        value,
        allowed: allowed.into(),
    }
}

/// The quantity a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Parameter {
    /// Airspeed `V` [m/s].
    Airspeed,
    /// Symmetric freeplay `δ_L = δ_R = value` \[rad\] of freeplay `index`.
    FreeplaySize {
        /// Freeplay index in the nonlinearities.
        index: usize,
    },
    /// Asymmetry `p_R = δ_R/(δ_R + δ_L)` at fixed total gap `total` \[rad\] (§3.2.2, Fig. 10b).
    AsymmetryRatio {
        /// Freeplay index.
        index: usize,
        /// `δ_R + δ_L` \[rad\].
        total: f64,
    },
    /// Coulomb friction torque `C` [N m/m] of friction `index` (§3.2.3).
    FrictionTorque {
        /// Friction index.
        index: usize,
    },
    /// Freeplay ratio `R = δ_varied/δ_reference` (symmetric gaps; chapter 5's R).
    FreeplayRatio {
        /// Freeplay whose gap is set to `R·δ_reference`.
        varied: usize,
        /// Freeplay whose gap is the reference.
        reference: usize,
    },
}

/// Integration method of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// Exact piecewise-affine propagator (default: exact for any step).
    #[default]
    Exact,
    /// RK4 + Hénon.
    Rk4Henon,
    /// RK5 + Hénon.
    Rk5Henon,
}

/// Settings of every run of a sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSettings {
    /// Time step \[s\].
    pub dt: f64,
    /// Maximum time per point \[s\] (the thesis uses up to 70 s in chapter 5).
    pub t_max: f64,
    /// Integration method.
    pub method: Method,
    /// Eq. 15 package length (default 50).
    pub lco_package: usize,
    /// Eq. 15 tolerance ε_LCO (default 1e-10).
    pub lco_tol: f64,
    /// Identical consecutive packages (default 4).
    pub lco_packages: usize,
    /// Sampling interval of the responses used for spectra \[s\].
    pub sample_dt: f64,
    /// Fraction of a non-LCO run treated as steady (extremes, spectrum), from the end.
    pub steady_fraction: f64,
    /// After an LCO is detected, this many further periods are integrated for a clean
    /// spectrum window.
    pub spectrum_periods: usize,
    /// Harmonics reported (`U₁ … U_n`).
    pub n_harmonics: usize,
    /// `max |x|` beyond which a run is divergent.
    /// Default 1e3: the state mixes angles \[rad\], rates [rad/s] and lag states, and an LCO of a
    /// 26 Hz mode has rates of 10 rad/s at 1°, so a small bound stops LCOs as "divergent";
    /// flutter growth is exponential and passes any bound within a few periods.
    pub divergence_bound: f64,
    /// A non-LCO run whose steady peak-to-peak of the first observed DOF is below this is a
    /// decay [rad or m].
    pub decay_tol: f64,
    /// Whether the divergence bound scales with the state's own size at the start of the run
    /// ([`divergence_scale`]; default `true`). The thesis reproductions use the absolute bound
    /// of the thesis' sweeps (`false`).
    pub relative_divergence: bool,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            t_max: 70.0,
            method: Method::Exact,
            lco_package: 50,
            lco_tol: 1e-10,
            lco_packages: 4,
            sample_dt: 1e-3,
            steady_fraction: 0.3,
            spectrum_periods: 16,
            n_harmonics: 6,
            divergence_bound: 1e3,
            decay_tol: 1e-7,
            relative_divergence: true,
        }
    }
}

/// The system swept: a nominal model, its airspeed and nonlinearities, and the physical DOFs
/// whose extremes are reported (the first one drives the LCO detector).
#[derive(Debug, Clone)]
pub struct Case {
    /// Model with nominal stiffnesses.
    pub model: AeroelasticModel,
    /// Airspeed [m/s] (replaced by the swept value when sweeping airspeed).
    pub speed: f64,
    /// Freeplays and frictions.
    pub nonlinearities: Nonlinearities,
    /// Observed physical DOFs (e.g. `[2]` for β, `[2, 3]` for β and γ).
    pub observe: Vec<usize>,
}

/// Result of one sweep point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Point {
    /// Parameter value.
    pub value: f64,
    /// Classification.
    pub class: Classification,
    /// Steady extremes (inversion points) per observed DOF, in time order.
    pub extremes: Vec<Vec<f64>>,
    /// Fundamental frequency of the first observed DOF \[Hz\] (0 when decayed).
    pub f1_hz: f64,
    /// Harmonic amplitudes `U₁ … U_n` of the first observed DOF.
    pub harmonics: Vec<f64>,
    /// Mean of the first observed DOF: over the whole periods of the steady window for an
    /// LCO, over the whole steady window otherwise (0 for a divergent run).
    pub mean: f64,
    /// Frequency from the LCO detector's period (events), when an LCO was detected \[Hz\].
    pub lco_frequency_hz: Option<f64>,
    /// Time at which the run stopped \[s\].
    pub t_stop: f64,
    /// For a [`Classification::QuasiPeriodicOrChaotic`] point, how close its steady motion is
    /// to periodic: [`periodicity`] of the first observed DOF's steady extremes (near 0: an
    /// LCO still converging when the run ended, e.g. the thesis' 70 s limit; order 0.1–1:
    /// quasi-periodic or chaotic). `None` for the other classes (an LCO passed Eq. 15).
    pub periodicity: Option<Periodicity>,
    /// Sampling interval of the spectrum window \[s\]: the run's `sample_dt`, or finer when
    /// that cannot resolve the reported harmonics ([`resolving_dt`]).
    pub spectrum_dt: f64,
    /// The run stopped because it chattered (too many events; [`CHATTER_STEPS`]).
    pub chattered: bool,
    /// A [`Classification::Decay`] whose envelope is still falling at the end of the run
    /// ([`decaying`]), not yet below the decay tolerance: its extremes and harmonics are those
    /// of the last window, not steady.
    pub still_decaying: bool,
    /// Final state (the next point's initial condition).
    #[serde(skip)]
    pub x_end: Vec<f64>,
}

impl Case {
    /// The case with parameter `p` set to `value`.
    pub fn with(&self, p: Parameter, value: f64) -> Result<Case, SweepError> {
        let mut c = self.clone();
        let nl = &mut c.nonlinearities;
        let fp_len = nl.freeplays.len();
        let idx = |i: usize, len: usize, what: &str| {
            if i < len {
                Ok(i)
            } else {
                Err(bad(what, i as f64, &format!("index < {len}")))
            }
        };
        match p {
            Parameter::Airspeed => c.speed = value,
            Parameter::FreeplaySize { index } => {
                let i = idx(index, fp_len, "freeplay index")?;
                nl.freeplays[i].delta_left = value;
                nl.freeplays[i].delta_right = value;
            }
            Parameter::AsymmetryRatio { index, total } => {
                let i = idx(index, fp_len, "freeplay index")?;
                if !(0.0..=1.0).contains(&value) {
                    return Err(bad("p_R", value, "0 <= p_R <= 1"));
                }
                nl.freeplays[i].delta_right = value * total;
                nl.freeplays[i].delta_left = (1.0 - value) * total;
            }
            Parameter::FrictionTorque { index } => {
                let i = idx(index, nl.frictions.len(), "friction index")?;
                nl.frictions[i].torque = value;
            }
            Parameter::FreeplayRatio { varied, reference } => {
                let v = idx(varied, fp_len, "varied freeplay")?;
                let r = idx(reference, fp_len, "reference freeplay")?;
                let d = nl.freeplays[r].delta_right;
                nl.freeplays[v].delta_left = value * d;
                nl.freeplays[v].delta_right = value * d;
            }
        }
        Ok(c)
    }
}

/// A sequential sweep over `values` in the given order, each point from the previous one's
/// final state (`x⁰_{i+1} = x^end_i`, §3.3); a divergent point restarts the next from `x0`.
pub fn sweep(
    case: &Case,
    p: Parameter,
    values: &[f64],
    x0: &[f64],
    s: &RunSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Point>, SweepError> {
    let mut out = Vec::with_capacity(values.len());
    let mut x = x0.to_vec();
    for (i, &v) in values.iter().enumerate() {
        let c = case.with(p, v)?;
        let pt = run_point(&c, v, &x, s)?;
        x = if pt.class == Classification::Divergent || pt.x_end.iter().any(|v| !v.is_finite()) {
            x0.to_vec()
        } else {
            pt.x_end.clone()
        };
        out.push(pt);
        progress(i + 1, values.len());
    }
    Ok(out)
}

/// Increasing and decreasing sweeps over `values` (sorted ascending), run in parallel; the
/// decreasing branch is returned in decreasing order.
#[allow(clippy::type_complexity)]
pub fn sweep_both(
    case: &Case,
    p: Parameter,
    values: &[f64],
    x0: &[f64],
    s: &RunSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Vec<Point>, Vec<Point>), SweepError> {
    let mut down: Vec<f64> = values.to_vec();
    down.reverse();
    let (a, b) = rayon::join(
        || sweep(case, p, values, x0, s, progress),
        || sweep(case, p, &down, x0, s, progress),
    );
    Ok((a?, b?))
}

/// Runs every `(value, x0)` pair independently (e.g. §5.3.2's modal initial conditions), in
/// parallel; the results are in input order and identical to a serial loop.
pub fn independent_runs(
    case: &Case,
    p: Parameter,
    jobs: &[(f64, Vec<f64>)],
    s: &RunSettings,
) -> Result<Vec<Point>, SweepError> {
    use rayon::prelude::*;
    jobs.par_iter()
        .map(|(v, x0)| run_point(&case.with(p, *v)?, *v, x0, s))
        .collect()
}
