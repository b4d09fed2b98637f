//! The assumed modes of the strip-theory wing (docs/theory/strip-wing.md): the uncoupled
//! bending modes `φᵢ(y)` and torsion modes `ψⱼ(y)` of the uniform clamped–free beam, each
//! normalised to 1 at the tip, the roots `βᵢL` of `cos βL cosh βL = −1`, and the
//! Gauss–Legendre rule the assembly integrates with. Separate from the assembly because these
//! are closed forms with their own checks (tables of the roots, exactness of the rule).

use std::f64::consts::PI;

/// The `n`-point Gauss–Legendre rule on [−1, 1]: nodes (from +1 down) and weights, by Newton's
/// iteration on the Legendre polynomial `P_n`; exact for polynomials of degree up to `2n − 1`.
/// The strip wing's span-wise integrals use it with [`GAUSS_POINTS`] points per panel.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-15 {
                let (mut p0, mut p1) = (1.0, z);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
                w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
                break;
            }
        }
        x[i] = z;
    }
    (x, w)
}

/// `βᵢL` of the clamped–free beam: the `i`-th root (from 1) of `cos x cosh x = −1`, solved as
/// `cos x + sech x = 0` (bounded) by Newton from `(i − ½)π`.
pub fn cantilever_root(i: usize) -> f64 {
    let mut x = (i as f64 - 0.5) * PI;
    if i == 1 {
        x = 1.875;
    }
    for _ in 0..50 {
        let sech = 1.0 / x.cosh();
        let f = x.cos() + sech;
        let df = -x.sin() - sech * x.tanh();
        let dx = f / df;
        x -= dx;
        if dx.abs() < 1e-15 * x {
            break;
        }
    }
    x
}

/// A clamped–free bending mode `φ(y)` of a beam of length `L`, normalised to `φ(L) = 1`:
/// value and second derivative, evaluated without the cancellation of `cosh z − σ sinh z`
/// (written as `c₊ e^{z−B} + c₋ e^{−z}`, `B = βL`), so that many modes stay accurate.
#[derive(Debug, Clone, Copy)]
pub(super) struct BendingMode {
    pub(super) beta: f64,
    bl: f64,
    c_plus: f64,
    c_minus: f64,
    pub(super) sigma: f64,
    pub(super) tip: f64,
}

impl BendingMode {
    pub(super) fn new(i: usize, length: f64) -> Self {
        let bl = cantilever_root(i);
        let e = (-bl).exp();
        // σ = (cosh B + cos B)/(sinh B + sin B), numerator and denominator over e^B/2.
        let den = 1.0 - e * e + 2.0 * bl.sin() * e;
        let sigma = (1.0 + e * e + 2.0 * bl.cos() * e) / den;
        // (1 − σ) e^B / 2 with 1 − σ = (sin B − cos B − e^{−B})/(sinh B + sin B).
        let c_plus = (bl.sin() - bl.cos() - e) / den;
        let mut m = Self {
            beta: bl / length,
            bl,
            c_plus,
            c_minus: 0.5 * (1.0 + sigma),
            sigma,
            tip: 1.0,
        };
        m.tip = m.raw(length).0;
        m
    }

    /// Unnormalised `(φ, φ'')` at `y`: `φ = H + T`, `φ'' = β² (H − T)` with
    /// `H = cosh z − σ sinh z`, `T = −cos z + σ sin z`, `z = βy`.
    fn raw(&self, y: f64) -> (f64, f64) {
        let z = self.beta * y;
        let h = self.c_plus * (z - self.bl).exp() + self.c_minus * (-z).exp();
        let t = -z.cos() + self.sigma * z.sin();
        (h + t, self.beta * self.beta * (h - t))
    }

    /// `(φ, φ'')` normalised to a unit tip deflection.
    fn eval(&self, y: f64) -> (f64, f64) {
        let (v, d2) = self.raw(y);
        (v / self.tip, d2 / self.tip)
    }
}

/// The `j`-th (from 1) clamped–free torsion mode `ψ(y) = sin(γy)/sin(γL)`,
/// `γ = (2j − 1)π/(2L)` (unit tip twist): value and first derivative.
fn torsion_mode(j: usize, length: f64, y: f64) -> (f64, f64) {
    let g = (2 * j - 1) as f64 * PI / (2.0 * length);
    let tip = (g * length).sin();
    ((g * y).sin() / tip, g * (g * y).cos() / tip)
}

/// Shape functions of the generalized coordinates: row `r ∈ {h, α, β}` of `N(y)` and the
/// derivative each strain energy needs (`φ''` for bending, `ψ'` for torsion).
pub(super) trait Shapes {
    /// Number of coordinates.
    fn n(&self) -> usize;
    /// Fills `n_h`, `n_a` (rows h and α of N at y) and `d_h`, `d_a` (φ'' and ψ').
    fn eval(&self, y: f64, n_h: &mut [f64], n_a: &mut [f64], d_h: &mut [f64], d_a: &mut [f64]);
}

/// The cantilever's uncoupled modes, then the aileron coordinates (handled by the caller).
pub(super) struct Cantilever {
    pub(super) bending: Vec<BendingMode>,
    pub(super) n_t: usize,
    pub(super) length: f64,
    pub(super) n: usize,
}

impl Shapes for Cantilever {
    fn n(&self) -> usize {
        self.n
    }
    fn eval(&self, y: f64, n_h: &mut [f64], n_a: &mut [f64], d_h: &mut [f64], d_a: &mut [f64]) {
        n_h.fill(0.0);
        n_a.fill(0.0);
        d_h.fill(0.0);
        d_a.fill(0.0);
        let nb = self.bending.len();
        for (i, m) in self.bending.iter().enumerate() {
            let (v, d2) = m.eval(y);
            n_h[i] = v;
            d_h[i] = d2;
        }
        for j in 0..self.n_t {
            let (v, d1) = torsion_mode(j + 1, self.length, y);
            n_a[nb + j] = v;
            d_a[nb + j] = d1;
        }
    }
}

/// Gauss–Legendre points per panel of the strip wing's span-wise integrals
/// ([`gauss_legendre`]).
pub const GAUSS_POINTS: usize = 12;
