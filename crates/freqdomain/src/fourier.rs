//! Fourier coefficients of a sampled periodic signal by direct quadrature (thesis App. C,
//! Eq. 40, applied to a computed response instead of an assumed one; used to compare
//! describing-function amplitudes with time-domain LCOs, §4.3 Fig. 21, 26–27).
//!
//! For samples `x_i = x(t₀ + iΔt)`, `i = 0…N−1`, covering exactly an integer number of periods
//! `NΔt = mT`, the rectangle rule `a_n = (2/N) Σ x_i cos(nωt_i)`, `b_n = (2/N) Σ x_i sin(nωt_i)`
//! is the trapezoidal rule of a periodic integrand: exact for trigonometric polynomials of
//! degree below `N − n` and otherwise converging as fast as the signal is smooth. No FFT is
//! needed, and `T` need not fit a power of two.

use crate::error::{out_of_range, FreqError};

/// Cosine and sine coefficients `(a_n, b_n)` of harmonic `n` of `x(t) ≈ Σ a_n cos nωt +
/// b_n sin nωt`, `ω = 2π/T`, with `t_i = i·Δt`, `Δt = mT/N`, from `N` uniform samples over `m`
/// whole periods (the sample at `t = mT` is not included).
///
/// # Errors
/// [`FreqError::OutOfRange`] for fewer than `2n + 2` samples, `m = 0` or `n = 0`.
pub fn harmonic(samples: &[f64], periods: usize, n: usize) -> Result<(f64, f64), FreqError> {
    if n == 0 {
        return Err(out_of_range("n", 0.0, "harmonic n >= 1"));
    }
    if periods == 0 {
        return Err(out_of_range("periods", 0.0, "periods >= 1"));
    }
    let len = samples.len();
    if len < 2 * n + 2 {
        return Err(out_of_range(
            "samples",
            len as f64,
            format!(">= {} samples", 2 * n + 2),
        ));
    }
    let w = 2.0 * std::f64::consts::PI * (periods * n) as f64 / len as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for (i, x) in samples.iter().enumerate() {
        let (s, c) = (w * i as f64).sin_cos();
        a += x * c;
        b += x * s;
    }
    Ok((2.0 * a / len as f64, 2.0 * b / len as f64))
}

/// Amplitude `sqrt(a_n² + b_n²)` of harmonic `n` (see [`harmonic`]).
///
/// # Errors
/// As [`harmonic`].
pub fn harmonic_amplitude(samples: &[f64], periods: usize, n: usize) -> Result<f64, FreqError> {
    let (a, b) = harmonic(samples, periods, n)?;
    Ok(a.hypot(b))
}
