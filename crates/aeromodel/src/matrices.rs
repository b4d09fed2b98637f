//! Theodorsen aerodynamic matrices (thesis App. A.3, Eq. 31) and the frequency-domain
//! aerodynamic matrix `Q_a(ik)` (Eq. 6).
//!
//! Everything is dimensional with `h` in metres: Eq. 31's Hadamard product uses
//! `p = [1 b b b]` (3-DOF: `[1 b b]`) and `F_a = q Q_a u` carries the factor 2 inside `Q_a`
//! (shared/SPEC-NOTES.md, "Units").

#![allow(non_snake_case)]

use faer::Mat;
use num_complex::Complex64;
use std::f64::consts::PI;

use crate::theodorsen::{TConstants, YConstants};
use crate::theodorsen_fn::theodorsen;

/// Hinge geometry of a typical section: semi-chord `b` \[m\] and the positions `a` (elastic
/// axis), optionally `c` (control-surface hinge) and `d` (tab hinge, only with `c`), in
/// semi-chords from mid-chord, positive aft. Without `c` the section is the classical
/// pitch–plunge airfoil (h, α).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HingeGeometry {
    /// Semi-chord \[m\].
    pub b: f64,
    /// Elastic axis position [semi-chords].
    pub a: f64,
    /// Control-surface hinge position [semi-chords]; `None` makes the section 2-DOF.
    pub c: Option<f64>,
    /// Tab hinge position [semi-chords]; `Some` (with `c`) makes the section 4-DOF.
    pub d: Option<f64>,
}

impl HingeGeometry {
    /// Number of degrees of freedom: 2 (h, α), 3 (h, α, β) or 4 (h, α, β, γ).
    pub fn n_dof(&self) -> usize {
        match (self.c, self.d) {
            (None, _) => 2,
            (Some(_), None) => 3,
            (Some(_), Some(_)) => 4,
        }
    }
}

/// The non-circulatory (`M_nc`, `D_nc`, `K_nc`) and circulatory (`R`, `S₁`, `S₂`) matrices of
/// Eq. 31, already multiplied by `p pᵀ` (resp. `p`).
#[derive(Debug, Clone)]
pub struct AeroMatrices {
    /// Non-circulatory apparent-mass matrix, `n_dof × n_dof`.
    pub M_nc: Mat<f64>,
    /// Non-circulatory damping matrix, `n_dof × n_dof` (not symmetric in 4-DOF).
    pub D_nc: Mat<f64>,
    /// Non-circulatory stiffness matrix, `n_dof × n_dof` (not symmetric in 4-DOF).
    pub K_nc: Mat<f64>,
    /// Circulatory load distribution, `n_dof × 1`.
    pub R: Mat<f64>,
    /// Circulatory downwash from displacements, `1 × n_dof`.
    pub S1: Mat<f64>,
    /// Circulatory downwash from velocities, `1 × n_dof`.
    pub S2: Mat<f64>,
}

impl AeroMatrices {
    /// Eq. 31 for the 4-DOF section; the 3-DOF section takes the first three rows and
    /// columns (App. A.2), the 2-DOF pitch–plunge section the first two. That 2×2 block is
    /// Theodorsen's classical lift and moment (Theodorsen 1935; Bisplinghoff, Ashley &
    /// Halfman 1955, Eq. 5-308), and it does not depend on `c` or `d`.
    pub fn new(g: &HingeGeometry) -> Self {
        // Without a control surface the β and γ columns are computed at an arbitrary hinge
        // and discarded: nothing in the leading 2×2 block reads c.
        let (a, c, b) = (g.a, g.c.unwrap_or(0.0), g.b);
        let t = TConstants::new(a, c);
        // The tab column is computed for any d; for 3-DOF it is discarded.
        let dd = g.d.unwrap_or(c);
        let td = TConstants::new(a, dd);
        let y = YConstants::new(a, c, dd);
        let m4 = [
            [-PI, PI * a, t.t1, td.t1],
            [PI * a, -(0.125 + a * a) * PI, -2.0 * t.t13, -2.0 * td.t13],
            [t.t1, -2.0 * t.t13, t.t3 / PI, y.y6 / PI],
            [td.t1, -2.0 * td.t13, y.y6 / PI, td.t3 / PI],
        ];
        let d4 = [
            [0.0, -PI, t.t4, td.t4],
            [0.0, PI * (a - 0.5), -t.t16, -td.t16],
            [0.0, -t.t17, -t.t19 / PI, -y.y10 / PI],
            [0.0, -td.t17, -y.y18 / PI, -td.t19 / PI],
        ];
        let k4 = [
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -t.t15, -td.t15],
            [0.0, 0.0, -t.t18 / PI, -y.y9 / PI],
            [0.0, 0.0, -y.y17 / PI, -td.t18 / PI],
        ];
        let r4 = [-2.0 * PI, 2.0 * PI * (a + 0.5), -t.t12, -td.t12];
        let s1 = [0.0, 1.0, t.t10 / PI, td.t10 / PI];
        let s2 = [1.0, 0.5 - a, t.t11 / (2.0 * PI), td.t11 / (2.0 * PI)];
        let n = g.n_dof();
        let p = [1.0, b, b, b];
        let sq = |m: &[[f64; 4]; 4]| Mat::from_fn(n, n, |i, j| m[i][j] * p[i] * p[j]);
        Self {
            M_nc: sq(&m4),
            D_nc: sq(&d4),
            K_nc: sq(&k4),
            R: Mat::from_fn(n, 1, |i, _| r4[i] * p[i]),
            S1: Mat::from_fn(1, n, |_, j| s1[j] * p[j]),
            S2: Mat::from_fn(1, n, |_, j| s2[j] * p[j]),
        }
    }

    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.M_nc.nrows()
    }

    /// Eq. 6: `Q_a(ik) = 2 [M_nc (ik)² + (D_nc + C(k) R S₂)(ik) + K_nc + C(k) R S₁]`,
    /// so that the aerodynamic loads are `F_a = q Q_a u` with `q = ρV²/2`.
    pub fn qa(&self, k: f64) -> Mat<Complex64> {
        let n = self.n_dof();
        let ck = theodorsen(k);
        let s = Complex64::new(0.0, k);
        Mat::from_fn(n, n, |i, j| {
            let rs1 = self.R[(i, 0)] * self.S1[(0, j)];
            let rs2 = self.R[(i, 0)] * self.S2[(0, j)];
            2.0 * (s * s * self.M_nc[(i, j)]
                + s * (self.D_nc[(i, j)] + ck * rs2)
                + (self.K_nc[(i, j)] + ck * rs1))
        })
    }
}
