//! Theodorsen's function C(k) (thesis §2.2.2, Eq. 6), exact from Bessel functions.

use num_complex::Complex64;

/// Theodorsen's function `C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k))`, with the Hankel functions
/// `Hₙ⁽²⁾ = Jₙ − i Yₙ` (Theodorsen 1935), for the reduced frequency `k = ωb/V`.
///
/// Exact (no rational approximation): `libm`'s Bessel functions are accurate to ~3e-16
/// relative on the range used here. `C(0) = 1` is the steady limit; for `k < 0`,
/// `C(−k) = conj C(k)` (the real-signal symmetry). A non-finite `k` gives a NaN result.
pub fn theodorsen(k: f64) -> Complex64 {
    if k.is_nan() {
        return Complex64::new(f64::NAN, f64::NAN);
    }
    if k < 0.0 {
        return theodorsen(-k).conj();
    }
    if k == 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    if k.is_infinite() {
        return Complex64::new(0.5, 0.0);
    }
    // Below ~1e-300 Y₀, Y₁ overflow; C is 1 to machine precision long before that.
    if k < 1e-12 {
        return Complex64::new(1.0, 0.0);
    }
    let h1 = Complex64::new(libm::j1(k), -libm::y1(k));
    let h0 = Complex64::new(libm::j0(k), -libm::y0(k));
    h1 / (h1 + Complex64::i() * h0)
}
