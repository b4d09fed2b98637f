//! Spectral content of steady responses (thesis §3.2.3 Fig. 15, §4.3 Fig. 26, §5.3.3):
//! the fundamental frequency `f₁` (strongest non-zero component) and the harmonic amplitudes
//! `U_n` of a uniformly sampled signal.
//!
//! The FFT (realfft) locates the strongest component; `f₁` is then refined by maximising the
//! discrete-time Fourier magnitude around that bin (golden section), and each `U_n` is the
//! Fourier coefficient at `n f₁` by direct quadrature over the largest whole number of periods
//! in the window (so a periodic signal gives its harmonics to quadrature accuracy, with no
//! leakage from a window that is not a whole number of periods).

use realfft::RealFftPlanner;

/// Errors of the spectral analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// Fewer samples than needed.
    #[error("signal has {len} samples: at least {min} needed")]
    TooShort {
        /// Number of samples.
        len: usize,
        /// Minimum.
        min: usize,
    },
    /// Non-positive or non-finite sample interval.
    #[error("sample interval dt = {0} must be finite and > 0")]
    BadInterval(f64),
    /// A sample is NaN or infinite.
    #[error("sample {0} is not finite")]
    NonFinite(usize),
}

/// The one-sided amplitude spectrum: `(frequency [Hz], amplitude)` per FFT bin, amplitude of
/// bin `k` (`0 < k < n/2`) `2|X_k|/n` (CRATE-NOTES), mean removed.
pub fn amplitude_spectrum(y: &[f64], dt: f64) -> Result<Vec<(f64, f64)>, SpectrumError> {
    check(y, dt, 8)?;
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n as f64;
    let mut input: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut out = fft.make_output_vec();
    // The plan's lengths match by construction.
    fft.process(&mut input, &mut out)
        .map_err(|_| SpectrumError::TooShort { len: n, min: 8 })?;
    let df = 1.0 / (n as f64 * dt);
    Ok(out
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let scale = if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                1.0
            } else {
                2.0
            };
            (k as f64 * df, scale * c.norm() / n as f64)
        })
        .collect())
}

fn check(y: &[f64], dt: f64, min: usize) -> Result<(), SpectrumError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SpectrumError::BadInterval(dt));
    }
    if y.len() < min {
        return Err(SpectrumError::TooShort { len: y.len(), min });
    }
    if let Some(i) = y.iter().position(|v| !v.is_finite()) {
        return Err(SpectrumError::NonFinite(i));
    }
    Ok(())
}

/// Magnitude of the Hann-windowed discrete-time Fourier coefficient at `f`, mean removed
/// (used to refine `f₁` between FFT bins; the window keeps the negative-frequency image and
/// the other harmonics from biasing the peak).
fn dtft(windowed: &[f64], dt: f64, f: f64) -> f64 {
    let (re, im) = phasor_sum(windowed, 2.0 * std::f64::consts::PI * f * dt, 0);
    (re * re + im * im).sqrt()
}

/// `Σᵢ yᵢ (cos(w(i₀ + i)), sin(w(i₀ + i)))`. The phasor is advanced by a complex rotation and
/// re-seeded from `sin_cos` every [`RESEED`] samples: the sums were most of a bifurcation
/// point's cost with one `sin`/`cos` pair per sample (profiled), and re-seeding keeps the
/// rotation's round-off growth below ~1e-13.
fn phasor_sum(y: &[f64], w: f64, i0: usize) -> (f64, f64) {
    let (sw, cw) = w.sin_cos();
    let (mut c, mut s) = (0.0, 0.0);
    for (b, block) in y.chunks(RESEED).enumerate() {
        let (mut zs, mut zc) = (w * (i0 + b * RESEED) as f64).sin_cos();
        for &v in block {
            c += v * zc;
            s += v * zs;
            let nc = zc * cw - zs * sw;
            zs = zs * cw + zc * sw;
            zc = nc;
        }
    }
    (c, s)
}

/// Samples between exact re-seedings of the rotated phasor of [`phasor_sum`].
const RESEED: usize = 256;

/// `y − mean` times a Hann window (what [`dtft`] transforms).
fn hann_windowed(y: &[f64], mean: f64) -> Vec<f64> {
    let n = y.len() as f64;
    y.iter()
        .enumerate()
        .map(|(i, v)| {
            let hann = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1.0)).cos();
            hann * (v - mean)
        })
        .collect()
}

/// Harmonic content of a steady signal.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Harmonics {
    /// Fundamental frequency `f₁` \[Hz\].
    pub f1_hz: f64,
    /// Mean value (the `U₀` offset, e.g. of an asymmetric-freeplay LCO).
    pub mean: f64,
    /// `U_n` for `n = 1 … n_max` (amplitude of `cos`/`sin` pair at `n f₁`).
    pub amplitudes: Vec<f64>,
    /// Number of whole periods the coefficients were integrated over.
    pub periods: usize,
}

/// `f₁` and `U₁ … U_{n_max}` of `y` sampled at `dt`.
///
/// `f₁` is the strongest non-zero spectral component (the thesis' definition), refined
/// between FFT bins; a signal without any oscillation (constant) gives `f₁ = 0` and no
/// harmonics.
pub fn harmonics(y: &[f64], dt: f64, n_max: usize) -> Result<Harmonics, SpectrumError> {
    let spec = amplitude_spectrum(y, dt)?;
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let (kbest, abest) = spec
        .iter()
        .enumerate()
        .skip(1)
        .map(|(k, &(_, a))| (k, a))
        .fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
    if kbest == 0 || abest == 0.0 {
        return Ok(Harmonics {
            f1_hz: 0.0,
            mean,
            amplitudes: vec![0.0; n_max],
            periods: 0,
        });
    }
    let df = spec[1].0;
    let windowed = hann_windowed(y, mean);
    // Golden-section maximisation of the DTFT magnitude within ±1 bin.
    let (mut a, mut b) = (
        (kbest as f64 - 1.0).max(0.5) * df,
        (kbest as f64 + 1.0) * df,
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (dtft(&windowed, dt, c), dtft(&windowed, dt, d));
    for _ in 0..60 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = dtft(&windowed, dt, c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = dtft(&windowed, dt, d);
        }
        if (b - a) < 1e-12 * b {
            break;
        }
    }
    let f1 = 0.5 * (a + b);
    Ok(Harmonics {
        f1_hz: f1,
        mean,
        amplitudes: (1..=n_max)
            .map(|n| fourier_amplitude(y, dt, f1, n))
            .collect(),
        periods: whole_periods(y.len(), dt, f1),
    })
}

fn whole_periods(len: usize, dt: f64, f1: f64) -> usize {
    ((len - 1) as f64 * dt * f1).floor() as usize
}

/// Amplitude of harmonic `h` (frequency `h·f1`) by trapezoidal quadrature over the last whole
/// number of *fundamental* periods in the window (linear interpolation at the window start),
/// so that the other harmonics are orthogonal over it.
pub fn fourier_amplitude(y: &[f64], dt: f64, f1: f64, h: usize) -> f64 {
    let n = y.len();
    if n < 2 || f1 <= 0.0 || h == 0 {
        return 0.0;
    }
    let t_total = (n - 1) as f64 * dt;
    let periods = (t_total * f1).floor();
    if periods < 1.0 {
        return 0.0;
    }
    let f = f1;
    let t0 = t_total - periods / f;
    let w = 2.0 * std::f64::consts::PI * f * h as f64;
    let sample = |t: f64| -> f64 {
        let u = t / dt;
        let i = (u.floor() as usize).min(n - 2);
        let s = u - i as f64;
        y[i] * (1.0 - s) + y[i + 1] * s
    };
    // Trapezoidal rule on the points t0, then every sample after t0 up to t_total: the
    // uniform samples weigh h (the last h/2), the first interval [t0, t_first] is added apart.
    let first = ((t0 / dt).ceil() as usize).min(n - 1);
    let first = if first as f64 * dt > t0 {
        first
    } else {
        first + 1
    };
    let (mut c, mut s) = (0.0, 0.0);
    if first < n {
        let (cu, su) = phasor_sum(&y[first..], w * dt, first);
        let (sl, cl) = (w * (n - 1) as f64 * dt).sin_cos();
        let (sf, cf) = (w * first as f64 * dt).sin_cos();
        // Interior trapezoid weights: dt for every sample, minus dt/2 at both ends.
        c += dt * (cu - 0.5 * (y[first] * cf + y[n - 1] * cl));
        s += dt * (su - 0.5 * (y[first] * sf + y[n - 1] * sl));
        let tf = first as f64 * dt;
        let h0 = tf - t0;
        let (s0, c0) = (w * t0).sin_cos();
        let y0 = sample(t0);
        c += 0.5 * h0 * (y0 * c0 + y[first] * cf);
        s += 0.5 * h0 * (y0 * s0 + y[first] * sf);
    }
    let span = periods / f;
    2.0 / span * (c * c + s * s).sqrt()
}
