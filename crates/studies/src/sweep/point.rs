//! One point of a bifurcation sweep (thesis §3.3): integrate from the previous point's final
//! state until the LCO detector (Eq. 15) fires or the time runs out, then measure the steady
//! extremes, the fundamental frequency and the harmonics, and classify; plus the initial
//! states along the model's modes. Separate from the sweeps (which only chain points) and
//! from the classification (pure tests on the extremes).

use dynsys::{AeroPiecewise, AeroelasticModel};
use henon::{EventKind, LcoSettings, Observer, Settings, StopReason};

use super::classify::{
    drifting, envelope_trend, min_max, periodicity, time_mean, Classification, CHATTER_STEPS,
    GROWTH_SPAN, MIN_WINDOW_SAMPLES,
};
use super::integrate::{check_stable_step, divergence_scale, propagate};
use super::{bad, integ_err, Case, Point, RunSettings, SweepError};
use crate::spectrum::harmonics;

/// Samples per period of the highest reported harmonic below which a spectrum is resampled:
/// `U_n` at `n·f₁` needs `f_s > 2 n f₁` (Nyquist); 2.5 keeps it at 80 % of the Nyquist
/// frequency, where the Hann-windowed DTFT still separates it from its alias.
pub const SAMPLES_PER_TOP_HARMONIC: f64 = 2.5;

/// The sampling interval that resolves `n_harmonics` harmonics of `f_hz`, when `sample_dt` does
/// not (`None` when it does).
pub fn resolving_dt(sample_dt: f64, f_hz: f64, n_harmonics: usize) -> Option<f64> {
    let need = 1.0 / (SAMPLES_PER_TOP_HARMONIC * n_harmonics.max(1) as f64 * f_hz);
    (f_hz > 0.0 && sample_dt > need).then_some(need)
}

/// Period of the slowest oscillatory mode of `A(speed)` of `model` \[s\] (`None` without one).
fn slowest_period(model: &AeroelasticModel, speed: f64) -> Option<f64> {
    let a = model.dynamic_matrix(speed).ok()?;
    let modes = dynsys::oscillatory_modes(&a, speed, 1e-8).ok()?;
    modes
        .iter()
        .map(|m| m.lambda.im)
        .filter(|w| *w > 0.0)
        .fold(None, |acc: Option<f64>, w| {
            Some(acc.map_or(w, |a| a.min(w)))
        })
        .map(|w| 2.0 * std::f64::consts::PI / w)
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
    if s.dt > s.t_max {
        return Err(bad("dt", s.dt, &format!("dt <= t_max = {}", s.t_max)));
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
    let lco = LcoSettings::new(0, idx[0].0)
        .with_package_len(s.lco_package)
        .and_then(|l| l.with_tolerance(s.lco_tol))
        .and_then(|l| l.with_identical_packages(s.lco_packages))
        .map_err(integ_err)?;
    // One stability check for every integration of this point (all at steps <= s.dt).
    check_stable_step(&sys, s.method, s.dt)?;
    let scale = if s.relative_divergence {
        divergence_scale(&sys, s.method, x0, s.dt)?
    } else {
        1.0
    };
    // Memory is bounded by what the result reads: samples and extremes of the last
    // GROWTH_SPAN of the run (the envelope test; the steady window is within it), no switching
    // events; chattering spread over steps stops the run (CHATTER_STEPS). The samples are at
    // exactly `k·sample_dt` (the spectrum's interval), whether or not that is a whole number
    // of steps.
    let settings = Settings::new(s.dt, s.t_max)
        .and_then(|st| st.with_divergence_bound(s.divergence_bound * scale))
        .and_then(|st| st.with_chatter_limit(CHATTER_STEPS))
        .and_then(|st| st.with_sample_interval(s.sample_dt))
        .map_err(integ_err)?
        .with_switch_recording(false)
        .with_recording_from(s.t_max * (1.0 - GROWTH_SPAN.max(s.steady_fraction)))
        .with_lco(lco);
    let out = propagate(&sys, s.method, x0, &settings, &obs)?;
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
    // The sampling interval of the spectrum window (the user's, unless it cannot resolve the
    // harmonics: then the window is integrated again, sampled finely).
    let mut spectrum_dt = s.sample_dt;
    // A decay still visible at the end of the run ([`decaying`]), not one below `decay_tol`.
    let mut still_decaying = false;
    let mut lco_mean = None;
    let (class, extremes, window, t_stop, x_end) = match &out.stop {
        StopReason::Lco(r) => {
            // A clean steady window: continue for whole periods from the detected state,
            // sampled finely enough for the harmonics whatever the user's step (the exact
            // propagator is exact at any step; an explicit method is then only more accurate).
            let t_more = r.period * s.spectrum_periods as f64;
            let (dt_c, sample_c) = match resolving_dt(s.sample_dt, r.frequency, s.n_harmonics) {
                Some(need) => {
                    let dt_c = s.dt.min(need);
                    spectrum_dt = dt_c;
                    (dt_c, dt_c)
                }
                None => (s.dt, s.sample_dt),
            };
            let more = Settings::new(dt_c, t_more)
                .and_then(|st| st.with_sample_interval(sample_c))
                .map_err(integ_err)?;
            let cont = propagate(&sys, s.method, &out.x, &more, &obs)?;
            // The mean over exactly the m whole periods [0, m T] of the continuation, from the
            // detected state to the final one (a sample grid that does not divide the period
            // would otherwise weigh one part of the cycle once more than the rest).
            let k0 = idx[0].0;
            let mut pts: Vec<(f64, f64)> = Vec::with_capacity(cont.samples.len() + 2);
            pts.push((0.0, out.x[k0]));
            pts.extend(
                cont.samples
                    .iter()
                    .filter(|q| q.t > 0.0 && q.t < cont.t)
                    .map(|q| (q.t, q.x[k0])),
            );
            pts.push((cont.t, cont.x[k0]));
            lco_mean = Some(time_mean(&pts));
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
            let ex = extremes_in(&out.events, t_from);
            let (lo, hi) = min_max(&w);
            let class = if w.len() < MIN_WINDOW_SAMPLES {
                Classification::Undetermined
            } else if hi - lo < s.decay_tol {
                Classification::Decay
            } else if drifting(&w) {
                Classification::Drift
            } else if ex.first().map_or(0, Vec::len) < 3 {
                // No oscillation seen: a drift if the window spans two slowest periods.
                let span = out.t - t_from;
                match slowest_period(m, case.speed) {
                    Some(t) if span >= 2.0 * t => Classification::Drift,
                    None if span > 0.0 => Classification::Drift,
                    _ => Classification::Undetermined,
                }
            } else if let Some(c) =
                envelope_trend(&sampled(&out.samples, out.t * (1.0 - GROWTH_SPAN)), &sys)?
            {
                // A falling envelope with every region damped: a decay slower than the run,
                // not a bounded steady motion.
                still_decaying = c == Classification::Decay;
                c
            } else {
                Classification::QuasiPeriodicOrChaotic
            };
            // The frequency of the motion from its located maxima (exact events, never
            // aliased): when the sampling cannot resolve its harmonics, the window is run
            // again from its first sample's state, sampled finely.
            let span = out.t - t_from;
            let n_max = ex.first().map_or(0, Vec::len) / 2;
            let f_est = if span > 0.0 { n_max as f64 / span } else { 0.0 };
            let spectral = matches!(
                class,
                Classification::QuasiPeriodicOrChaotic | Classification::Growing
            ) || still_decaying;
            let w = match (spectral, resolving_dt(s.sample_dt, f_est, s.n_harmonics)) {
                (true, Some(need)) => match out.samples.iter().find(|q| q.t >= t_from) {
                    Some(first) => {
                        let dt_c = s.dt.min(need);
                        let again = Settings::new(dt_c, out.t - first.t)
                            .map_err(integ_err)?
                            .with_sampling(1)
                            .with_event_recording(false);
                        let re = propagate(&sys, s.method, &first.x, &again, &[])?;
                        spectrum_dt = dt_c;
                        re.samples.iter().map(|q| q.x[idx[0].0]).collect()
                    }
                    None => w,
                },
                _ => w,
            };
            (class, ex, w, out.t, out.x.clone())
        }
    };
    // The mean of a non-periodic motion: over the whole steady window (uniform samples).
    let window_mean = if window.is_empty() || class == Classification::Divergent {
        0.0
    } else {
        window.iter().sum::<f64>() / window.len() as f64
    };
    let no_spectrum = matches!(
        class,
        Classification::Divergent | Classification::Undetermined | Classification::Drift
    ) || window.len() < MIN_WINDOW_SAMPLES
        || (class == Classification::Decay && !still_decaying);
    let (f1, amps, mean) = if no_spectrum {
        (0.0, vec![0.0; s.n_harmonics], window_mean)
    } else {
        let h = harmonics(&window, spectrum_dt, s.n_harmonics)?;
        (h.f1_hz, h.amplitudes, lco_mean.unwrap_or(h.mean))
    };
    let periodicity = if class == Classification::QuasiPeriodicOrChaotic {
        extremes.first().and_then(|e| periodicity(e))
    } else {
        None
    };
    Ok(Point {
        value,
        spectrum_dt,
        chattered: matches!(out.stop, StopReason::TooManyEvents { .. }),
        still_decaying,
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
