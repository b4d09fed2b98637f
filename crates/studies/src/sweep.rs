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

use dynsys::{AeroPiecewise, AeroelasticModel, DynError, Nonlinearities};
use henon::{
    ButcherTableau, EventKind, ExactAffine, Integrator, LcoSettings, Observer, RkHenon, Settings,
    StopReason,
};

use crate::spectrum::{harmonics, SpectrumError};

/// Errors of a sweep.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The model layer rejected a system (bad parameter value, DOF…).
    #[error(transparent)]
    Model(#[from] DynError),
    /// The integrator rejected its settings or system.
    #[error("integration: {0}")]
    Integration(String),
    /// Spectral analysis failed.
    #[error(transparent)]
    Spectrum(#[from] SpectrumError),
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
    SweepError::Integration(e.to_string())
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

/// What a point's steady motion is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Classification {
    /// The motion died out (steady peak-to-peak below the decay tolerance).
    Decay,
    /// The LCO detector (Eq. 15) fired.
    Lco,
    /// Bounded, not decaying, not periodic within the run: quasi-periodic or chaotic (or an
    /// LCO not yet converged to ε_LCO within the maximum time).
    QuasiPeriodicOrChaotic,
    /// Growth past the divergence bound (flutter).
    Divergent,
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
    /// Mean of the first observed DOF over the steady window.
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

/// Integrates `sys` from `x0` at `t = 0` with `method` (the one entry point of sweeps, [`crate::poincare`] and the scenario runner's `simulate`).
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
    match method {
        Method::Exact => ExactAffine::new(sys)
            .map_err(integ_err)?
            .integrate(0.0, x0, settings, obs),
        Method::Rk4Henon => {
            RkHenon::new(sys, ButcherTableau::rk4()).integrate(0.0, x0, settings, obs)
        }
        Method::Rk5Henon => {
            RkHenon::new(sys, ButcherTableau::rk5()).integrate(0.0, x0, settings, obs)
        }
    }
    .map_err(integ_err)
}

/// Runs one point from `x0`.
pub fn run_point(
    case: &Case,
    value: f64,
    x0: &[f64],
    s: &RunSettings,
) -> Result<Point, SweepError> {
    if !(s.dt > 0.0 && s.t_max > 0.0 && s.sample_dt >= s.dt) {
        return Err(bad(
            "dt / t_max / sample_dt",
            s.dt,
            "dt > 0, t_max > 0, sample_dt >= dt",
        ));
    }
    if case.observe.is_empty() {
        return Err(bad("observe", 0.0, "at least one observed DOF"));
    }
    let m = &case.model;
    let sys = AeroPiecewise::new(m, case.speed, &case.nonlinearities)?;
    let idx: Vec<(usize, usize)> = case
        .observe
        .iter()
        .map(|&l| match (m.displacement_index(l), m.velocity_index(l)) {
            (Some(k), Some(v)) => Ok((k, v)),
            _ => Err(bad(
                "observe",
                l as f64,
                "a DOF that is a state of the model",
            )),
        })
        .collect::<Result<_, _>>()?;
    let obs: Vec<Observer> = idx.iter().map(|&(k, v)| Observer::extremes(k, v)).collect();
    let stride = (s.sample_dt / s.dt).round().max(1.0) as usize;
    let lco = LcoSettings::new(0, idx[0].0)
        .with_package_len(s.lco_package)
        .and_then(|l| l.with_tolerance(s.lco_tol))
        .and_then(|l| l.with_identical_packages(s.lco_packages))
        .map_err(integ_err)?;
    let settings = Settings::new(s.dt, s.t_max)
        .and_then(|st| st.with_divergence_bound(s.divergence_bound))
        .map_err(integ_err)?
        .with_sampling(stride)
        .with_lco(lco);
    let out = integrate(&sys, s.method, x0, &settings, &obs)?;
    let extremes_between = |events: &[henon::Event], t_from: f64, t_to: f64| -> Vec<Vec<f64>> {
        (0..idx.len())
            .map(|j| {
                events
                    .iter()
                    .filter(|e| e.t >= t_from && e.t < t_to && matches!(e.kind, EventKind::Observed { observer, .. } if observer == j))
                    .map(|e| e.x[idx[j].0])
                    .collect()
            })
            .collect()
    };
    let extremes_in =
        |events: &[henon::Event], t_from: f64| extremes_between(events, t_from, f64::INFINITY);
    let sampled = |samples: &[henon::Sample], t_from: f64| -> Vec<f64> {
        samples
            .iter()
            .filter(|x| x.t >= t_from)
            .map(|x| x.x[idx[0].0])
            .collect()
    };
    let lco_frequency_hz = match &out.stop {
        StopReason::Lco(r) => Some(r.frequency),
        _ => None,
    };
    let (class, extremes, window, t_stop, x_end) = match &out.stop {
        StopReason::Lco(r) => {
            // A clean steady window: continue for whole periods from the detected state.
            let t_more = r.period * s.spectrum_periods as f64;
            let more = Settings::new(s.dt, t_more)
                .map_err(integ_err)?
                .with_sampling(stride);
            let cont = integrate(&sys, s.method, &out.x, &more, &obs)?;
            // Exactly one period, half-open, ending one tenth of a period before the end so
            // that an extreme at the window edge is neither counted twice nor lost.
            let t_to = t_more - 0.1 * r.period;
            let ex = extremes_between(&cont.events, t_to - r.period, t_to);
            (
                Classification::Lco,
                ex,
                sampled(&cont.samples, 0.0),
                out.t,
                cont.x,
            )
        }
        StopReason::Diverged { .. } => (
            Classification::Divergent,
            vec![Vec::new(); idx.len()],
            Vec::new(),
            out.t,
            out.x.clone(),
        ),
        StopReason::EndTime | StopReason::TooManyEvents { .. } => {
            let t_from = out.t * (1.0 - s.steady_fraction);
            let w = sampled(&out.samples, t_from);
            let (lo, hi) = min_max(&w);
            let class = if hi - lo < s.decay_tol {
                Classification::Decay
            } else {
                Classification::QuasiPeriodicOrChaotic
            };
            (
                class,
                extremes_in(&out.events, t_from),
                w,
                out.t,
                out.x.clone(),
            )
        }
    };
    let (f1, amps, mean) = if class == Classification::Divergent || window.len() < 16 {
        (0.0, vec![0.0; s.n_harmonics], 0.0)
    } else if class == Classification::Decay {
        (
            0.0,
            vec![0.0; s.n_harmonics],
            window.iter().sum::<f64>() / window.len() as f64,
        )
    } else {
        let h = harmonics(&window, s.sample_dt, s.n_harmonics)?;
        (h.f1_hz, h.amplitudes, h.mean)
    };
    let periodicity = if class == Classification::QuasiPeriodicOrChaotic {
        extremes.first().and_then(|e| periodicity(e))
    } else {
        None
    };
    Ok(Point {
        value,
        periodicity,
        class,
        extremes,
        f1_hz: f1,
        harmonics: amps,
        mean,
        lco_frequency_hz,
        t_stop,
        x_end,
    })
}

/// §5.3.2's modal initial conditions: one state per oscillatory mode (Im λ > 0) of `A(speed)`
/// of `model`, the real modal motion `Re(φ e^{−iθ})` scaled so that physical DOF `dof` has
/// amplitude `amplitude` [rad or m], θ the phase of the eigenvector's `dof` entry (the thesis
/// puts 1 on the mode's conjugate pair in modal coordinates, `x = φ + φ̄ = 2 Re φ`; only the
/// scale differs). A mode that does not move `dof` (|φ_dof| < 1e-9) is scaled on its largest
/// displacement instead. Returned with each mode's frequency \[Hz\].
///
/// # Errors
/// `dof` not a state of the model; a failing eigen-decomposition.
pub fn modal_initial_states(
    model: &AeroelasticModel,
    speed: f64,
    dof: usize,
    amplitude: f64,
) -> Result<Vec<(f64, Vec<f64>)>, SweepError> {
    let kl = model.displacement_index(dof).ok_or_else(|| {
        bad(
            "modal dof",
            dof as f64,
            "a DOF that is a state of the model",
        )
    })?;
    let disp: Vec<usize> = (0..model.n_phys())
        .filter_map(|d| model.displacement_index(d))
        .collect();
    let a = model.dynamic_matrix(speed)?;
    let modes = dynsys::oscillatory_modes(&a, speed, 1e-8)?;
    Ok(modes
        .into_iter()
        .map(|m| {
            let pick = if m.vector[kl].norm() > 1e-9 {
                kl
            } else {
                *disp
                    .iter()
                    .max_by(|&&i, &&j| m.vector[i].norm().total_cmp(&m.vector[j].norm()))
                    .unwrap_or(&kl)
            };
            let z = m.vector[pick];
            let rot = z.conj() / z.norm();
            let scale = amplitude / z.norm();
            (
                m.freq_hz,
                m.vector.iter().map(|c| (c * rot).re * scale).collect(),
            )
        })
        .collect())
}

/// `(min, max)` of `v` (`(+∞, −∞)` when empty).
pub fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// The best period of a sequence of extremes and how far the sequence is from repeating with it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Periodicity {
    /// Extremes per period of the best match.
    pub extremes_per_period: usize,
    /// `max_i |e_i − e_{i+m}|` over the sequence, relative to its peak-to-peak (0: periodic).
    pub residual: f64,
}

/// The period `m` (in extremes, up to a third of the sequence and at most 200) that best
/// repeats `extremes`, and its relative residual — the Eq. 15 package comparison with the
/// package length free and the tolerance replaced by a measure. `None` for fewer than 6
/// extremes or a constant sequence.
///
/// Why: Eq. 15 with ε_LCO = 1e-10 tells "converged LCO" from "anything else" only; a run that
/// ends before a slow LCO converges and a quasi-periodic motion both land in the second group.
/// The residual separates them (tested on a converging LCO and on a quasi-periodic sequence).
pub fn periodicity(extremes: &[f64]) -> Option<Periodicity> {
    let n = extremes.len();
    if n < 6 {
        return None;
    }
    let (lo, hi) = min_max(extremes);
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return None;
    }
    (1..=(n / 3).min(200))
        .map(|m| {
            let r = (0..n - m)
                .map(|i| (extremes[i] - extremes[i + m]).abs())
                .fold(0.0, f64::max);
            Periodicity {
                extremes_per_period: m,
                residual: r / span,
            }
        })
        .min_by(|a, b| a.residual.total_cmp(&b.residual))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Known answers of [`periodicity`]: an exactly periodic sequence (period 4), an LCO still
    /// converging (a geometric transient on top), and a quasi-periodic one (two incommensurate
    /// frequencies).
    #[test]
    fn periodicity_tells_slow_lcos_from_quasi_periodic_motion() {
        let base = [1.0, -0.5, 0.7, -0.9];
        let periodic: Vec<f64> = (0..80).map(|i| base[i % 4]).collect();
        let p = periodicity(&periodic).unwrap();
        assert_eq!((p.extremes_per_period, p.residual), (4, 0.0));
        let converging: Vec<f64> = (0..80)
            .map(|i| base[i % 4] * (1.0 + 1e-5 * 0.9f64.powi(i as i32)))
            .collect();
        let c = periodicity(&converging).unwrap();
        assert_eq!(c.extremes_per_period, 4);
        assert!(c.residual < 1e-5, "{c:?}");
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        let qp: Vec<f64> = (0..400)
            .map(|i| {
                (i as f64).sin() + 0.5 * (2.0 * std::f64::consts::PI * golden * i as f64).sin()
            })
            .collect();
        let q = periodicity(&qp).unwrap();
        assert!(q.residual > 1e-2, "{q:?}");
        assert!(periodicity(&[1.0; 10]).is_none());
        assert!(periodicity(&periodic[..5]).is_none());
    }
    use aeromodel::{AeroConfig, Preset, TypicalSection};
    use dynsys::Freeplay;

    fn a1_case(freeplay: bool) -> Case {
        let m = AeroelasticModel::from_section(
            &TypicalSection::new(Preset::A1.params()).unwrap(),
            &AeroConfig::default(),
        )
        .unwrap();
        Case {
            model: m,
            speed: 30.0,
            nonlinearities: Nonlinearities {
                freeplays: if freeplay {
                    vec![Freeplay::symmetric(2, 0.5f64.to_radians())]
                } else {
                    vec![]
                },
                ..Default::default()
            },
            observe: vec![2],
        }
    }

    fn x0(c: &Case) -> Vec<f64> {
        let mut x = vec![0.0; c.model.n_states()];
        x[c.model.displacement_index(2).unwrap()] = 1f64.to_radians();
        x
    }

    /// Known answers: a linear stable system decays; A1 with freeplay at 30 m/s has a
    /// symmetric LCO whose spectrum is dominated by its fundamental.
    #[test]
    fn decay_and_lco_are_classified() {
        let lin = a1_case(false);
        let s = RunSettings {
            t_max: 60.0,
            ..Default::default()
        };
        let p = run_point(
            &lin.with(Parameter::Airspeed, 20.0).unwrap(),
            20.0,
            &x0(&lin),
            &s,
        )
        .unwrap();
        assert_eq!(p.class, Classification::Decay);
        let fp = a1_case(true);
        let p = run_point(&fp, 30.0, &x0(&fp), &s).unwrap();
        assert_eq!(p.class, Classification::Lco);
        let e = &p.extremes[0];
        let (mx, mn) = (
            e.iter().cloned().fold(f64::MIN, f64::max),
            e.iter().cloned().fold(f64::MAX, f64::min),
        );
        assert!((mx + mn).abs() < 1e-8, "{e:?}");
        // The spectral f₁ agrees with the detector's period from located extremes.
        let f_lco = p.lco_frequency_hz.unwrap();
        assert!(
            (p.f1_hz - f_lco).abs() < 1e-5 * f_lco,
            "{} vs {f_lco}",
            p.f1_hz
        );
        assert!(p.harmonics[0] > 5.0 * p.harmonics[2], "{:?}", p.harmonics);
        // Linear flutter: above V_F the linear system diverges.
        let p = run_point(
            &lin.with(Parameter::Airspeed, 55.0).unwrap(),
            55.0,
            &x0(&lin),
            &s,
        )
        .unwrap();
        assert_eq!(p.class, Classification::Divergent);
    }

    /// Known answer from the thesis (§5.3): with tab freeplay only (A3, δ^γ = 0.4°), between
    /// V_F1^γ = 2.13 and V_F2^γ = 5.47 m/s the motion is quasi-periodic, not an LCO nor a decay.
    #[test]
    fn tab_freeplay_between_vf1_and_vf2_is_quasi_periodic() {
        let m = AeroelasticModel::from_section(
            &TypicalSection::new(Preset::A3.params()).unwrap(),
            &AeroConfig::default(),
        )
        .unwrap();
        let mut x = vec![0.0; m.n_states()];
        x[m.displacement_index(3).unwrap()] = 0.5f64.to_radians();
        let c = Case {
            model: m,
            speed: 3.3,
            nonlinearities: Nonlinearities {
                freeplays: vec![Freeplay::symmetric(3, 0.4f64.to_radians())],
                ..Default::default()
            },
            observe: vec![3],
        };
        let p = run_point(
            &c,
            3.3,
            &x,
            &RunSettings {
                t_max: 30.0,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(p.class, Classification::QuasiPeriodicOrChaotic, "{p:?}");
        assert!(p.extremes[0].len() > 50);
    }

    /// Parallel independent runs equal the serial loop bit for bit.
    #[test]
    fn parallel_runs_equal_serial_runs() {
        let c = a1_case(true);
        let s = RunSettings {
            t_max: 10.0,
            ..Default::default()
        };
        let jobs: Vec<(f64, Vec<f64>)> = [15.0, 25.0, 35.0].iter().map(|&v| (v, x0(&c))).collect();
        let par = independent_runs(&c, Parameter::Airspeed, &jobs, &s).unwrap();
        let ser: Vec<Point> = jobs
            .iter()
            .map(|(v, x)| run_point(&c.with(Parameter::Airspeed, *v).unwrap(), *v, x, &s).unwrap())
            .collect();
        assert_eq!(par, ser);
        let json_par = serde_json::to_string(&par).unwrap();
        let json_ser = serde_json::to_string(&ser).unwrap();
        assert_eq!(json_par, json_ser);
    }

    #[test]
    fn parameters_set_the_nonlinearities() {
        let c = a1_case(true);
        let a = c
            .with(
                Parameter::AsymmetryRatio {
                    index: 0,
                    total: 1.0,
                },
                0.8,
            )
            .unwrap();
        assert!((a.nonlinearities.freeplays[0].delta_right - 0.8).abs() < 1e-15);
        assert!((a.nonlinearities.freeplays[0].delta_left - 0.2).abs() < 1e-12);
        assert!(c
            .with(
                Parameter::AsymmetryRatio {
                    index: 0,
                    total: 1.0
                },
                1.5
            )
            .is_err());
        assert!(c.with(Parameter::FrictionTorque { index: 0 }, 1.0).is_err());
    }
}
