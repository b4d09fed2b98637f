//! The strip-theory wing (src/wing/): its parameters and their validation, the assumed modes
//! (`modes`), the Rayleigh–Ritz assembly (`assemble`) and the doublet-lattice GAFs (`dlm`).
//! The assumed modes are written out here in closed form, independently of the crate's
//! evaluation, for the checks of the assembly and of the lattice's modes.

use aeromodel::wing::{cantilever_root, goland_aileron, Aileron, Wing, WingParams};
use aeromodel::{ParamError, RfaSettings};

mod assemble;
mod dlm;
mod modes;

/// The `i`-th (from 1) clamped–free bending mode of a uniform beam of length `L`,
/// `φ(y) = [cosh z − cos z − σ (sinh z − sin z)] / φ_raw(L)`, `z = βy`, with
/// `σ = (cosh βL + cos βL)/(sinh βL + sin βL)` and the unit-tip normalisation
/// `φ_raw(L) = 2 (cosh βL sin βL − cos βL sinh βL)/(sinh βL + sin βL)` (the two ratios taken
/// over `e^{βL}/2`, which cancels no digits).
struct Bending {
    beta: f64,
    sigma: f64,
    tip: f64,
}

impl Bending {
    fn new(i: usize, length: f64) -> Self {
        let bl = cantilever_root(i);
        let e = (-bl).exp();
        let den = 1.0 - e * e + 2.0 * e * bl.sin();
        Self {
            beta: bl / length,
            sigma: (1.0 + e * e + 2.0 * e * bl.cos()) / den,
            tip: 2.0 * ((1.0 + e * e) * bl.sin() - (1.0 - e * e) * bl.cos()) / den,
        }
    }

    /// `φ(y)`.
    fn value(&self, y: f64) -> f64 {
        let z = self.beta * y;
        (z.cosh() - z.cos() - self.sigma * (z.sinh() - z.sin())) / self.tip
    }

    /// `∫_{y0}^{y1} φ dy = [sinh z − sin z − σ (cosh z + cos z)] / (β φ_raw(L))` between
    /// `z = βy0` and `βy1`.
    fn integral(&self, y0: f64, y1: f64) -> f64 {
        let f = |y: f64| {
            let z = self.beta * y;
            z.sinh() - z.sin() - self.sigma * (z.cosh() + z.cos())
        };
        (f(y1) - f(y0)) / (self.beta * self.tip)
    }

    /// `∫_{y0}^{y1} φ ψ dy` from the antiderivatives of `cosh βy sin γy`, `cos βy sin γy`,
    /// `sinh βy sin γy` and `sin βy sin γy` (`β ≠ γ`).
    fn integral_times(&self, t: &Torsion, y0: f64, y1: f64) -> f64 {
        let (b, g) = (self.beta, t.gamma);
        let (plus, minus) = (b * b + g * g, b * b - g * g);
        let f = |y: f64| {
            let (sb, cb, shb, chb) = ((b * y).sin(), (b * y).cos(), (b * y).sinh(), (b * y).cosh());
            let (sg, cg) = ((g * y).sin(), (g * y).cos());
            let cosh_sin = (b * shb * sg - g * chb * cg) / plus;
            let cos_sin = (g * cb * cg + b * sb * sg) / minus;
            let sinh_sin = (b * chb * sg - g * shb * cg) / plus;
            let sin_sin = (g * sb * cg - b * cb * sg) / minus;
            cosh_sin - cos_sin - self.sigma * (sinh_sin - sin_sin)
        };
        (f(y1) - f(y0)) / (self.tip * t.tip)
    }
}

/// The `j`-th (from 1) clamped–free torsion mode `ψ(y) = sin(γy)/sin(γL)`,
/// `γ = (2j − 1)π/(2L)` (unit tip twist).
struct Torsion {
    gamma: f64,
    tip: f64,
    length: f64,
}

impl Torsion {
    fn new(j: usize, length: f64) -> Self {
        let gamma = (2 * j - 1) as f64 * std::f64::consts::PI / (2.0 * length);
        Self {
            gamma,
            tip: (gamma * length).sin(),
            length,
        }
    }

    /// `ψ(y)`.
    fn value(&self, y: f64) -> f64 {
        (self.gamma * y).sin() / self.tip
    }

    /// `∫_{y0}^{y1} ψ dy = (cos γy0 − cos γy1) / (γ sin γL)`.
    fn integral(&self, y0: f64, y1: f64) -> f64 {
        ((self.gamma * y0).cos() - (self.gamma * y1).cos()) / (self.gamma * self.tip)
    }

    /// `∫_0^L ψ² dy = [L/2 − sin(2γL)/(4γ)] / sin²(γL)`.
    fn square_integral(&self) -> f64 {
        let g = self.gamma;
        (0.5 * self.length - (2.0 * g * self.length).sin() / (4.0 * g)) / (self.tip * self.tip)
    }
}

/// Ailerons must not overlap span-wise; touching edges are fine.
#[test]
fn overlapping_ailerons_are_rejected() {
    let a = goland_aileron();
    let mid = 0.5 * (a.y_start + a.y_end);
    let p = WingParams::goland(2, 2)
        .with_aileron(Aileron {
            y_end: mid + 0.1,
            ..a
        })
        .with_aileron(Aileron { y_start: mid, ..a });
    match p.validate() {
        Err(ParamError::OutOfRange { field, allowed, .. }) => {
            assert_eq!(field, "ailerons[1].y_start");
            assert!(allowed.contains("ailerons[0]"), "{allowed}");
        }
        other => panic!("{other:?}"),
    }
    // Touching, and in either order.
    let p = WingParams::goland(2, 2)
        .with_aileron(Aileron { y_start: mid, ..a })
        .with_aileron(Aileron { y_end: mid, ..a });
    p.validate().unwrap();
    // One inside another.
    let p = WingParams::goland(2, 2)
        .with_aileron(a)
        .with_aileron(Aileron {
            y_start: mid,
            y_end: mid + 0.1,
            ..a
        });
    assert!(
        matches!(p.validate(), Err(ParamError::OutOfRange { field, .. }) if field == "ailerons[1].y_start")
    );
}

/// The modal model of the wing validates and carries the wing's matrices and GAFs.
#[test]
fn modal_model_of_the_wing_validates() {
    let w = Wing::new(WingParams::goland_with_aileron(3, 3)).unwrap();
    let ks = RfaSettings::default().grid();
    let mm = w.modal_model(&ks);
    mm.validate().unwrap();
    assert_eq!(mm.hinge_dofs(), vec![6]);
    assert_eq!(mm.gaf[5], w.gaf(ks[5]));
    assert_eq!(mm.stiffness, *w.stiffness());
    let w = Wing::new(WingParams::goland_with_ailerons(3, 3, 3)).unwrap();
    let mm = w.modal_model(&ks);
    mm.validate().unwrap();
    assert_eq!(mm.hinge_dofs(), vec![6, 7, 8]);
    assert_eq!(mm.names[8], "aileron_3");
}

/// Bad input names its field.
#[test]
fn bad_input_names_the_field() {
    let field = |p: WingParams| match p.validate() {
        Err(ParamError::OutOfRange { field, .. }) | Err(ParamError::NotFinite { field, .. }) => {
            field
        }
        Err(ParamError::BadLength { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let mut p = WingParams::goland(2, 2);
    p.segments[0].gj = -1.0;
    assert_eq!(field(p), "segments[0].gj");
    let mut p = WingParams::goland(2, 2);
    p.segments[0].i_alpha = 0.5;
    assert_eq!(field(p), "segments[0].i_alpha");
    let mut p = WingParams::goland(2, 2);
    p.n_torsion = 0;
    assert_eq!(field(p), "n_torsion");
    let mut p = WingParams::goland_with_aileron(2, 2);
    p.ailerons[0].y_end = 7.0;
    assert_eq!(field(p), "ailerons[0].y_end");
    let mut p = WingParams::goland_with_aileron(2, 2);
    p.ailerons[0].hinge = 0.2;
    assert_eq!(field(p), "ailerons[0].hinge");
    let mut p = WingParams::goland(2, 2);
    p.segments[0].chord = f64::NAN;
    assert_eq!(field(p), "segments[0].chord");
    let mut p = WingParams::goland(2, 2);
    p.segments.clear();
    assert_eq!(field(p), "segments");
}
