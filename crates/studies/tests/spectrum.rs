//! Spectra and harmonics (`studies::spectrum`): known periodic signals, the amplitude
//! quadrature against direct trigonometry, a window starting between samples, bad input.

use studies::spectrum::{amplitude_spectrum, fourier_amplitude, harmonics, SpectrumError};

#[test]
fn harmonics_of_a_known_periodic_signal() {
    let dt = 1e-3;
    let (f, u1, u3) = (3.7, 1.2, 0.15);
    let y: Vec<f64> = (0..20_000)
        .map(|i| {
            let t = i as f64 * dt;
            0.3 + u1 * (2.0 * std::f64::consts::PI * f * t).sin()
                + u3 * (2.0 * std::f64::consts::PI * 3.0 * f * t + 0.4).cos()
        })
        .collect();
    let h = harmonics(&y, dt, 4).unwrap();
    assert!((h.f1_hz - f).abs() < 1e-6, "{}", h.f1_hz);
    assert!((h.amplitudes[0] - u1).abs() < 1e-5, "{:?}", h.amplitudes);
    assert!(h.amplitudes[1].abs() < 1e-5, "{h:?}");
    assert!((h.amplitudes[2] - u3).abs() < 1e-5);
    assert!((h.mean - 0.3).abs() < 1e-3);
}

/// The rotated-phasor sums inside [`fourier_amplitude`] (the phasor advanced by a rotation per
/// sample, re-seeded every 256 samples from an offset that is no multiple of 256) equal
/// direct trigonometry: the same trapezoidal quadrature over the last whole periods (linear
/// interpolation at the window start), computed here with one `sin`/`cos` pair per point, on
/// an irregular signal of 50 000 samples, for the fundamental and two harmonics.
///
/// The bound is that of the sums themselves, `1e-13 Σ|y|` per component, carried through the
/// quadrature's factor `dt` and the amplitude's `2 / span` (the amplitude moves by at most
/// the length of the sums' error vector).
#[test]
fn rotated_phasor_sums_match_direct_trigonometry() {
    let y: Vec<f64> = (0..50_000)
        .map(|i| ((i * 7919) % 1000) as f64 / 500.0 - 1.0)
        .collect();
    let dt = 1e-3;
    // 2π f₁ dt = 0.0123456 rad a sample.
    let f1 = 0.0123456 / (2.0 * std::f64::consts::PI * dt);
    let n = y.len();
    let t_total = (n - 1) as f64 * dt;
    let periods = (t_total * f1).floor();
    let span = periods / f1;
    let t0 = t_total - span;
    let i0 = (t0 / dt).floor() as usize;
    let y0 = y[i0] + (t0 / dt - i0 as f64) * (y[i0 + 1] - y[i0]);
    let first = (i0..n).find(|&k| k as f64 * dt > t0).unwrap();
    assert!(first % 256 != 0, "the window starts at sample {first}");
    let scale: f64 = y.iter().map(|v| v.abs()).sum();
    for h in 1..=3 {
        let w = 2.0 * std::f64::consts::PI * f1 * h as f64;
        let mut pts = vec![(t0, y0)];
        pts.extend((first..n).map(|k| (k as f64 * dt, y[k])));
        let (c, s) = pts.windows(2).fold((0.0, 0.0), |(c, s), p| {
            let ((ta, ya), (tb, yb)) = (p[0], p[1]);
            let half = 0.5 * (tb - ta);
            (
                c + half * (ya * (w * ta).cos() + yb * (w * tb).cos()),
                s + half * (ya * (w * ta).sin() + yb * (w * tb).sin()),
            )
        });
        let direct = 2.0 / span * (c * c + s * s).sqrt();
        let ours = fourier_amplitude(&y, dt, f1, h);
        assert!(
            (ours - direct).abs() < 2.0 / span * dt * 1e-13 * scale,
            "harmonic {h}: {ours} vs {direct}"
        );
    }
}

#[test]
fn harmonic_amplitudes_with_a_window_start_between_samples() {
    // 2.3 Hz over 1.9 s: the last whole period starts between samples.
    let dt = 1e-3;
    let y: Vec<f64> = (0..1900)
        .map(|i| 0.7 * (2.0 * std::f64::consts::PI * 2.3 * i as f64 * dt + 0.2).sin())
        .collect();
    assert!((fourier_amplitude(&y, dt, 2.3, 1) - 0.7).abs() < 1e-5);
    assert!(fourier_amplitude(&y, dt, 2.3, 2).abs() < 1e-5);
}

#[test]
fn spectrum_peak_and_bad_input() {
    let dt = 0.01;
    let y: Vec<f64> = (0..1000)
        .map(|i| (2.0 * std::f64::consts::PI * 5.0 * i as f64 * dt).sin())
        .collect();
    let s = amplitude_spectrum(&y, dt).unwrap();
    let (fmax, amax) = s
        .iter()
        .skip(1)
        .cloned()
        .fold((0.0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
    assert!((fmax - 5.0).abs() < 1e-9 && (amax - 1.0).abs() < 1e-9);
    assert!(matches!(
        amplitude_spectrum(&y, 0.0),
        Err(SpectrumError::BadInterval(_))
    ));
    assert!(matches!(
        amplitude_spectrum(&y[..3], dt),
        Err(SpectrumError::TooShort { .. })
    ));
    let mut bad = y.clone();
    bad[7] = f64::NAN;
    assert!(matches!(
        amplitude_spectrum(&bad, dt),
        Err(SpectrumError::NonFinite(7))
    ));
    let flat = vec![1.0; 100];
    assert_eq!(harmonics(&flat, dt, 2).unwrap().f1_hz, 0.0);
}
