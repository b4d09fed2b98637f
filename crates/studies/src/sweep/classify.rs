//! The classification of a bifurcation point from its steady extremes (thesis §3.3, §5.3):
//! decay, LCO, growth, drift, chatter, and the periodicity test that tells slow LCOs from
//! quasi-periodic motion. Separate from the runs because every function here is a pure function
//! of a sequence of extremes (or of a sampled window), checked on synthetic sequences
//! (tests/classify.rs).

use super::integrate::has_unstable_region;
use super::SweepError;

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
    /// Oscillating with an envelope that grows through the whole steady window without
    /// reaching the divergence bound within the run ([`growing`]): flutter slower than the
    /// run, or an LCO still building up. Not bounded: not quasi-periodic.
    Growing,
    /// A drift: the mean of the first observed DOF moves monotonically through the steady window
    /// by more than the oscillation riding on it ([`drifting`]), or the DOF moves without a
    /// single oscillation (fewer than three inversion points in a window at least two periods
    /// of the slowest structural mode long), e.g. a plunge freeplay sliding through its gap.
    Drift,
    /// The run is too short to judge: fewer than [`MIN_WINDOW_SAMPLES`] samples in its steady
    /// window, or too few inversion points in a window shorter than two periods of the
    /// slowest structural mode.
    Undetermined,
}

/// Fraction of a run, from its end, over which [`growing`] reads the envelope.
pub const GROWTH_SPAN: f64 = 0.6;

/// Consecutive steps that each switch region after which a run stops as chattering
/// ([`henon::Settings::with_chatter_limit`], reported as too many events): a freeplay LCO
/// switches four times a period, so it would need fewer than four steps per period to switch
/// in every step for a thousand steps; slip-only friction chattering about a zero rate does
/// so at every step.
pub const CHATTER_STEPS: usize = 1000;

/// Fewest samples of a steady window from which a run is classified (and a spectrum taken).
pub const MIN_WINDOW_SAMPLES: usize = 16;

/// Growth that makes a bounded run [`Classification::Growing`] ([`growing`]).
pub const GROWTH_RATIO: f64 = 1.2;

/// Whether the envelope of `w` (the first observed DOF over the last [`GROWTH_SPAN`] of a run)
/// grows like an instability: split into eight segments, the half
/// peak-to-peak of every segment exceeds the one before, and the last four (the steady
/// window) grow by [`GROWTH_RATIO`] or more. A quasi-periodic motion's beats rise and fall
/// within such a span, and an LCO converging from below grows by far less over its last 30 %;
/// flutter just above V_F (A1 at 47.2 m/s) grows by 1.17 per segment.
pub fn growing(w: &[f64]) -> bool {
    segment_envelope(w)
        .is_some_and(|a| a.windows(2).all(|p| p[1] > p[0]) && a[7] >= GROWTH_RATIO * a[4])
}

/// [`Classification::Growing`] for an envelope that rises throughout with an unstable region,
/// [`Classification::Decay`] for one that falls throughout with none; `None` otherwise. The
/// region eigen-scan runs only for such an envelope, once.
pub(super) fn envelope_trend<S>(tail: &[f64], sys: &S) -> Result<Option<Classification>, SweepError>
where
    S: henon::PiecewiseAffine + ?Sized,
{
    Ok(if growing(tail) {
        has_unstable_region(sys)?.then_some(Classification::Growing)
    } else if decaying(tail) {
        (!has_unstable_region(sys)?).then_some(Classification::Decay)
    } else {
        None
    })
}

/// Half peak-to-peak of each of eight equal segments of `w` (`None` below 16 samples): the
/// envelope [`growing`] and [`decaying`] judge.
fn segment_envelope(w: &[f64]) -> Option<[f64; 8]> {
    if w.len() < 16 {
        return None;
    }
    let q = w.len() / 8;
    Some(std::array::from_fn(|i| {
        let (lo, hi) = min_max(&w[i * q..(i + 1) * q]);
        0.5 * (hi - lo)
    }))
}

/// Whether the envelope of `w` (the first observed DOF over the last [`GROWTH_SPAN`] of a run)
/// falls like a damped motion, the mirror of [`growing`]: split into eight segments, the half
/// peak-to-peak of every segment is below the one before, and the last four (the steady
/// window) fall by [`GROWTH_RATIO`] or more. A beat rises again within such a span; an LCO
/// converging from above falls by far less over its last 30 % (and its system has an unstable
/// region, which [`run_point`](super::run_point) also requires to be absent); linear A1 just
/// below V_F (46.9 m/s) falls by about 1.3 per segment.
pub fn decaying(w: &[f64]) -> bool {
    segment_envelope(w)
        .is_some_and(|a| a.windows(2).all(|p| p[1] < p[0]) && GROWTH_RATIO * a[7] <= a[4])
}

/// Whether `w` drifts: the means of its four quarters move monotonically, from the first to the
/// last by more than twice the largest half peak-to-peak of a quarter about its own mean (the
/// drift dominates whatever oscillation rides on it; an LCO or a quasi-periodic motion with an
/// offset keeps its mean).
pub fn drifting(w: &[f64]) -> bool {
    if w.len() < 8 {
        return false;
    }
    let q = w.len() / 4;
    let (mut means, mut amps) = (Vec::with_capacity(4), Vec::with_capacity(4));
    for i in 0..4 {
        let part = &w[i * q..(i + 1) * q];
        let mean = part.iter().sum::<f64>() / part.len() as f64;
        let amp = part.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
        means.push(mean);
        amps.push(amp);
    }
    let up = means.windows(2).all(|p| p[1] > p[0]);
    let down = means.windows(2).all(|p| p[1] < p[0]);
    let amp = amps.iter().copied().fold(0.0, f64::max);
    (up || down) && (means[3] - means[0]).abs() > 2.0 * amp
}

/// Time mean `(1/(t_n − t_0)) ∫ x dt` of the points `(t, x)` (increasing `t`) by the
/// trapezoidal rule; the plain mean of `x` when they span no time.
pub fn time_mean(pts: &[(f64, f64)]) -> f64 {
    let (Some(a), Some(b)) = (pts.first(), pts.last()) else {
        return 0.0;
    };
    let span = b.0 - a.0;
    if span <= 0.0 {
        return pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64;
    }
    pts.windows(2)
        .map(|w| 0.5 * (w[1].0 - w[0].0) * (w[0].1 + w[1].1))
        .sum::<f64>()
        / span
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
