//! Modal models (beyond the thesis): generalized mass, damping and stiffness of a structure
//! with its generalized aerodynamic forces tabulated at reduced frequencies, as a
//! finite-element and doublet-lattice (or strip-theory) chain produces them, and the hinges
//! whose freeplay and friction act on it (docs/theory/modal-models.md).
//!
//! Convention (the same as the typical section's Eq. 6–7 and NASTRAN's QHH): with generalized
//! coordinates `q` (`n` of them), `M q̈ + D q̇ + K q = q_∞ Q(ik) q`, `q_∞ = ρV²/2`,
//! `k = ω b_ref / V`. Roger's fit (Eq. 7) of the tabulated `Q(ik_j)` gives the state space of
//! Eq. 22–24 exactly as for a section: a typical section exported through
//! [`ModalModel::from_section`] reproduces its Roger coefficients to rounding.
//!
//! A hinge is either a generalized coordinate (its spring on the diagonal of `K`, as `β` and
//! `γ` of a section) or a linear combination `u = cᵀq` of the coordinates with its own spring
//! `k_h` (the term `k_h c cᵀ` is part of `K`, so that a freeplay removes exactly that term).
//!
//! The physical DOFs (what nonlinearities, initial conditions and observations refer to) are
//! the `n` coordinates, in order, followed by the combination hinges in order.

#![allow(non_snake_case)]

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, Side};
use num_complex::Complex64;
use thiserror::Error;

use crate::config::AeroConfig;
use crate::error::ParamError;
use crate::fitted::Rfa;
use crate::matrices::AeroMatrices;
use crate::rfa::{RfaMethod, RfaSettings, RogerRfa};
use crate::section::TypicalSection;

/// Largest `|M_ij − M_ji| / max|M|` accepted as symmetric (entries written with 12 or more
/// significant digits pass; a transposed or mistyped entry does not).
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;
/// Smallest `λ_min(M) / λ_max(M)` accepted as positive definite: below it the mass matrix is
/// singular to working precision and `M_a⁻¹` of Eq. 24 is meaningless.
pub const DEFINITENESS_TOLERANCE: f64 = 1e-12;
/// Largest negative eigenvalue, relative to `max|λ(K)|`, of `K − Σ k_h c cᵀ` still taken as
/// zero (a hinge whose spring is all of the stiffness along `c`, written with ~12 digits).
pub const HINGE_SPRING_TOLERANCE: f64 = 1e-10;

/// The unit of a generalized coordinate (or hinge) displacement.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub enum CoordinateUnit {
    /// A rotation in radians (degrees in scenario files).
    #[serde(rename = "rad")]
    Rad,
    /// A translation in metres.
    #[serde(rename = "m")]
    Metre,
    /// A dimensionless modal amplitude (an elastic mode).
    #[serde(rename = "-")]
    Modal,
}

impl CoordinateUnit {
    /// The unit as written in files: `rad`, `m` or `-`.
    pub fn as_str(self) -> &'static str {
        match self {
            CoordinateUnit::Rad => "rad",
            CoordinateUnit::Metre => "m",
            CoordinateUnit::Modal => "-",
        }
    }

    /// Whether the displacement is an angle.
    pub fn is_rotation(self) -> bool {
        self == CoordinateUnit::Rad
    }
}

/// How a hinge displacement is read from the generalized coordinates.
#[derive(Debug, Clone, PartialEq)]
pub enum HingeKind {
    /// The hinge rotation is coordinate `j`; its spring is `K[j][j]` (damping `D[j][j]`).
    Coordinate(usize),
    /// `u = cᵀq` with its own spring `k_h` and damper `d_h`; `k_h c cᵀ` and `d_h c cᵀ` are
    /// parts of `K` and `D`.
    Combination {
        /// `c` (`n` entries, not all zero).
        vector: Vec<f64>,
        /// `k_h ≥ 0`.
        stiffness: f64,
        /// `d_h ≥ 0`.
        damping: f64,
        /// Unit of `u`.
        unit: CoordinateUnit,
    },
}

/// A hinge: a name and how it reads the coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Hinge {
    /// Name (for a coordinate hinge, the coordinate's name).
    pub name: String,
    /// Coordinate or combination.
    pub kind: HingeKind,
}

/// A generalized-coordinate aeroelastic model (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalModel {
    /// Coordinate names (unique).
    pub names: Vec<String>,
    /// Coordinate units.
    pub units: Vec<CoordinateUnit>,
    /// Generalized mass `M` (`n × n`, symmetric positive definite).
    pub mass: Mat<f64>,
    /// Generalized damping `D` (`n × n`).
    pub damping: Mat<f64>,
    /// Generalized stiffness `K` (`n × n`), hinge springs included.
    pub stiffness: Mat<f64>,
    /// Reference length of the reduced frequency `k = ω b_ref / V` \[m\].
    pub b_ref: f64,
    /// Reduced frequencies of the table, `0 ≤ k_0 < k_1 < …`.
    pub k: Vec<f64>,
    /// `Q(ik_j)`, one `n × n` matrix per reduced frequency.
    pub gaf: Vec<Mat<Complex64>>,
    /// Hinges.
    pub hinges: Vec<Hinge>,
}

/// Why a modal model is rejected. `field` is a path below the model (`mass[2][1]`,
/// `gaf[3]`, `hinges[0].vector`), so a caller can prefix its own location.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModalError {
    /// A matrix or list of the wrong size.
    #[error("{field}: wrong size: expected {expected}, got {got}")]
    Size {
        /// Where.
        field: String,
        /// Expected size.
        expected: String,
        /// Actual size.
        got: String,
    },
    /// NaN or infinity.
    #[error("{field} = {value} is not a finite number")]
    NotFinite {
        /// Where.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number outside its range.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Where.
        field: String,
        /// The value.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The mass matrix is not symmetric.
    #[error(
        "{field} is not symmetric: M[{i}][{j}] = {a} but M[{j}][{i}] = {b} (allowed |M_ij - M_ji| <= {tol:e} * max|M|)"
    )]
    NotSymmetric {
        /// Where.
        field: String,
        /// Row.
        i: usize,
        /// Column.
        j: usize,
        /// `M_ij`.
        a: f64,
        /// `M_ji`.
        b: f64,
        /// [`SYMMETRY_TOLERANCE`].
        tol: f64,
    },
    /// The mass matrix is not positive definite.
    #[error(
        "{field} is not positive definite: smallest eigenvalue {min:e}, largest {max:e} (allowed lambda_min > {tol:e} * lambda_max)"
    )]
    NotPositiveDefinite {
        /// Where.
        field: String,
        /// Smallest eigenvalue.
        min: f64,
        /// Largest eigenvalue.
        max: f64,
        /// [`DEFINITENESS_TOLERANCE`].
        tol: f64,
    },
    /// Reduced frequencies not strictly increasing.
    #[error("{field} = {value} is not larger than the previous k = {previous}: k must be strictly increasing")]
    NotIncreasing {
        /// Where.
        field: String,
        /// The value.
        value: f64,
        /// The previous value.
        previous: f64,
    },
    /// A hinge vector of zeros.
    #[error("{field} is all zeros: a hinge u = c^T q needs a non-zero c")]
    ZeroHinge {
        /// Where.
        field: String,
    },
    /// A name used twice, an empty name, or an unknown coordinate.
    #[error("{field} = {name:?}: {problem}")]
    Name {
        /// Where.
        field: String,
        /// The name.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// The hinges cannot all be coordinates at once (their vectors are linearly dependent).
    #[error("{field}: the hinge vectors are linearly dependent on the other hinges (pivot {pivot:e}): each hinge needs a direction of its own")]
    DependentHinges {
        /// Where.
        field: String,
        /// The vanishing pivot.
        pivot: f64,
    },
    /// A bad Roger-fit setting (lags against this table).
    #[error("{0}")]
    Fit(#[from] ParamError),
}

impl ModalError {
    /// The path below the model of the offending field (`""` for a fit setting, whose
    /// [`ParamError`] names its own field).
    pub fn field(&self) -> &str {
        match self {
            ModalError::Size { field, .. }
            | ModalError::NotFinite { field, .. }
            | ModalError::OutOfRange { field, .. }
            | ModalError::NotSymmetric { field, .. }
            | ModalError::NotPositiveDefinite { field, .. }
            | ModalError::NotIncreasing { field, .. }
            | ModalError::ZeroHinge { field }
            | ModalError::Name { field, .. }
            | ModalError::DependentHinges { field, .. } => field,
            ModalError::Fit(_) => "",
        }
    }
}

fn finite(field: String, v: f64) -> Result<(), ModalError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ModalError::NotFinite { field, value: v })
    }
}

fn square(field: &str, m: &Mat<f64>, n: usize) -> Result<(), ModalError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(ModalError::Size {
            field: field.into(),
            expected: format!("{n}x{n}"),
            got: format!("{}x{}", m.nrows(), m.ncols()),
        });
    }
    for i in 0..n {
        for j in 0..n {
            finite(format!("{field}[{i}][{j}]"), m[(i, j)])?;
        }
    }
    Ok(())
}

/// Checks that `M` is symmetric and positive definite within the stated tolerances.
pub fn check_spd(field: &str, m: &Mat<f64>) -> Result<(), ModalError> {
    let n = m.nrows();
    let scale = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)].abs())
        .fold(0.0f64, f64::max);
    for i in 0..n {
        for j in i + 1..n {
            if (m[(i, j)] - m[(j, i)]).abs() > SYMMETRY_TOLERANCE * scale {
                return Err(ModalError::NotSymmetric {
                    field: field.into(),
                    i,
                    j,
                    a: m[(i, j)],
                    b: m[(j, i)],
                    tol: SYMMETRY_TOLERANCE,
                });
            }
        }
    }
    let sym = Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let bad = |min, max| ModalError::NotPositiveDefinite {
        field: field.into(),
        min,
        max,
        tol: DEFINITENESS_TOLERANCE,
    };
    let eig = sym
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| bad(f64::NAN, f64::NAN))?;
    let s = eig.S().column_vector();
    let (min, max) = (0..n).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), i| {
        (lo.min(s[i]), hi.max(s[i]))
    });
    if !(max > 0.0 && min > DEFINITENESS_TOLERANCE * max) {
        return Err(bad(min, max));
    }
    Ok(())
}

impl ModalModel {
    /// Number of generalized coordinates `n`.
    pub fn n(&self) -> usize {
        self.mass.nrows()
    }

    /// Checks every field (sizes, finiteness, `M` symmetric positive definite, `k` strictly
    /// increasing and `≥ 0`, `b_ref > 0`, unique names, hinges well defined and independent).
    pub fn validate(&self) -> Result<(), ModalError> {
        let n = self.names.len();
        if n == 0 {
            return Err(ModalError::Size {
                field: "names".into(),
                expected: "at least one coordinate".into(),
                got: "0".into(),
            });
        }
        if self.units.len() != n {
            return Err(ModalError::Size {
                field: "units".into(),
                expected: format!("{n} entries (one per name)"),
                got: self.units.len().to_string(),
            });
        }
        self.check_names()?;
        square("mass", &self.mass, n)?;
        square("damping", &self.damping, n)?;
        square("stiffness", &self.stiffness, n)?;
        check_spd("mass", &self.mass)?;
        finite("b_ref".into(), self.b_ref)?;
        if self.b_ref <= 0.0 {
            return Err(ModalError::OutOfRange {
                field: "b_ref".into(),
                value: self.b_ref,
                allowed: "b_ref > 0 m".into(),
            });
        }
        if self.k.is_empty() {
            return Err(ModalError::Size {
                field: "k".into(),
                expected: "at least one reduced frequency".into(),
                got: "0".into(),
            });
        }
        for (j, &k) in self.k.iter().enumerate() {
            let f = format!("k[{j}]");
            finite(f.clone(), k)?;
            if k < 0.0 {
                return Err(ModalError::OutOfRange {
                    field: f,
                    value: k,
                    allowed: "k >= 0".into(),
                });
            }
            if j > 0 && k <= self.k[j - 1] {
                return Err(ModalError::NotIncreasing {
                    field: f,
                    value: k,
                    previous: self.k[j - 1],
                });
            }
        }
        if self.gaf.len() != self.k.len() {
            return Err(ModalError::Size {
                field: "gaf".into(),
                expected: format!("{} matrices (one per k)", self.k.len()),
                got: self.gaf.len().to_string(),
            });
        }
        for (j, q) in self.gaf.iter().enumerate() {
            if q.nrows() != n || q.ncols() != n {
                return Err(ModalError::Size {
                    field: format!("gaf[{j}]"),
                    expected: format!("{n}x{n}"),
                    got: format!("{}x{}", q.nrows(), q.ncols()),
                });
            }
            for r in 0..n {
                for c in 0..n {
                    let z = q[(r, c)];
                    let f = format!("gaf[{j}][{r}][{c}]");
                    finite(format!("{f}.re"), z.re)?;
                    finite(format!("{f}.im"), z.im)?;
                }
            }
        }
        self.check_hinges()?;
        self.hinge_coordinates()?;
        self.check_hinge_springs()
    }

    /// Every combination hinge's spring is part of `K` (module docs): `K − Σ k_h c cᵀ`, the
    /// structure with every combination hinge's spring removed (what is left inside all the
    /// gaps at once), must be positive semidefinite. A spring `k_h` beyond the stiffness the
    /// rest of the structure has along `u = cᵀq`, `1/(cᵀ K_r⁺ c)` (`K_r`: `K` less the
    /// springs of the combination hinges before it), gives negative stiffness inside the gap:
    /// the in-gap system diverges statically, a model no freeplay analysis can trust. Refused
    /// at `hinges[h].stiffness` with that bound; a `K` that is itself not positive
    /// semidefinite (static divergence at rest) is left to the analyses.
    fn check_hinge_springs(&self) -> Result<(), ModalError> {
        let n = self.n();
        let sym = |m: &Mat<f64>| Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
        let eig = |m: &Mat<f64>| -> Option<(Vec<f64>, Mat<f64>)> {
            let e = m.self_adjoint_eigen(Side::Lower).ok()?;
            let s = e.S().column_vector();
            Some(((0..n).map(|i| s[i]).collect(), e.U().to_owned()))
        };
        let mut rest = sym(&self.stiffness);
        let Some((lam, _)) = eig(&rest) else {
            return Ok(());
        };
        let top = lam.iter().fold(0.0f64, |a, &l| a.max(l.abs()));
        // Round-off of `K` written with ~12 digits and of the subtractions below.
        let tol = HINGE_SPRING_TOLERANCE * top;
        if top == 0.0 || lam.iter().any(|&l| l < -tol) {
            return Ok(());
        }
        for (h, hinge) in self.hinges.iter().enumerate() {
            let HingeKind::Combination {
                vector, stiffness, ..
            } = &hinge.kind
            else {
                continue;
            };
            let Some((lam, vecs)) = eig(&rest) else {
                return Ok(());
            };
            // The largest k with rest − k c cᵀ ⪰ 0: 1/(cᵀ rest⁺ c), zero when c reaches a
            // direction `rest` has no stiffness in.
            let norm = vector.iter().map(|c| c * c).sum::<f64>().sqrt();
            let mut inv = 0.0;
            let mut free = false;
            for (i, &l) in lam.iter().enumerate() {
                let w: f64 = (0..n).map(|r| vecs[(r, i)] * vector[r]).sum();
                if l <= tol {
                    free |= w.abs() > 1e-8 * norm;
                } else {
                    inv += w * w / l;
                }
            }
            let bound = if free || inv == 0.0 { 0.0 } else { 1.0 / inv };
            if *stiffness > bound * (1.0 + 1e-9) + tol / (norm * norm) {
                for r in 0..n {
                    for c in 0..n {
                        rest[(r, c)] -= stiffness * vector[r] * vector[c];
                    }
                }
                let min = eig(&rest)
                    .map(|(l, _)| l.into_iter().fold(f64::INFINITY, f64::min))
                    .unwrap_or(f64::NAN);
                return Err(ModalError::OutOfRange {
                    field: format!("hinges[{h}].stiffness"),
                    value: *stiffness,
                    allowed: format!(
                        "stiffness <= {bound}, the stiffness the structure has along u = c^T q (1/(c^T K_r^-1 c), K_r = `stiffness` less the springs of the combination hinges before it): k_h c c^T is part of `stiffness`, and a larger k_h leaves K - k_h c c^T with a negative eigenvalue ({min:.3e}), negative stiffness inside the gap"
                    ),
                });
            }
            for r in 0..n {
                for c in 0..n {
                    rest[(r, c)] -= stiffness * vector[r] * vector[c];
                }
            }
        }
        Ok(())
    }

    fn check_names(&self) -> Result<(), ModalError> {
        let mut seen: Vec<&str> = Vec::new();
        let all = self
            .names
            .iter()
            .enumerate()
            .map(|(i, s)| (format!("names[{i}]"), s))
            .chain(
                self.hinges
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| matches!(x.kind, HingeKind::Combination { .. }))
                    .map(|(h, x)| (format!("hinges[{h}].name"), &x.name)),
            );
        for (field, name) in all {
            let bad = |problem: &str| ModalError::Name {
                field: field.clone(),
                name: name.clone(),
                problem: problem.into(),
            };
            if name.is_empty() || name.chars().all(|c| c.is_ascii_digit()) {
                return Err(bad(
                    "a DOF name must be non-empty and not a number (numbers are DOF indices)",
                ));
            }
            if seen.contains(&name.as_str()) {
                return Err(bad("repeats an earlier coordinate or hinge name"));
            }
            seen.push(name);
        }
        Ok(())
    }

    fn check_hinges(&self) -> Result<(), ModalError> {
        let n = self.n();
        let mut coords = Vec::new();
        for (h, hinge) in self.hinges.iter().enumerate() {
            match &hinge.kind {
                HingeKind::Coordinate(j) => {
                    if *j >= n {
                        return Err(ModalError::OutOfRange {
                            field: format!("hinges[{h}].coordinate"),
                            value: *j as f64,
                            allowed: format!("0 <= coordinate < {n}"),
                        });
                    }
                    if coords.contains(j) {
                        return Err(ModalError::Name {
                            field: format!("hinges[{h}].coordinate"),
                            name: self.names[*j].clone(),
                            problem: "is already a hinge".into(),
                        });
                    }
                    coords.push(*j);
                }
                HingeKind::Combination {
                    vector,
                    stiffness,
                    damping,
                    ..
                } => {
                    let f = format!("hinges[{h}].vector");
                    if vector.len() != n {
                        return Err(ModalError::Size {
                            field: f,
                            expected: format!("{n} entries (one per coordinate)"),
                            got: vector.len().to_string(),
                        });
                    }
                    for (i, &c) in vector.iter().enumerate() {
                        finite(format!("{f}[{i}]"), c)?;
                    }
                    if vector.iter().all(|&c| c == 0.0) {
                        return Err(ModalError::ZeroHinge { field: f });
                    }
                    for (name, v) in [("stiffness", *stiffness), ("damping", *damping)] {
                        let f = format!("hinges[{h}].{name}");
                        finite(f.clone(), v)?;
                        if v < 0.0 {
                            return Err(ModalError::OutOfRange {
                                field: f,
                                value: v,
                                allowed: format!("{name} >= 0"),
                            });
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The names of the physical DOFs: the coordinates, then the combination hinges.
    pub fn dof_names(&self) -> Vec<String> {
        let mut v = self.names.clone();
        v.extend(self.combinations().map(|(_, h)| h.name.clone()));
        v
    }

    /// The units of the physical DOFs (as [`ModalModel::dof_names`]).
    pub fn dof_units(&self) -> Vec<CoordinateUnit> {
        let mut v = self.units.clone();
        v.extend(self.combinations().map(|(_, h)| match &h.kind {
            HingeKind::Combination { unit, .. } => *unit,
            HingeKind::Coordinate(j) => self.units[*j],
        }));
        v
    }

    /// The physical DOF of every hinge, in hinge order.
    pub fn hinge_dofs(&self) -> Vec<usize> {
        let n = self.n();
        let mut next = n;
        self.hinges
            .iter()
            .map(|h| match h.kind {
                HingeKind::Coordinate(j) => j,
                HingeKind::Combination { .. } => {
                    next += 1;
                    next - 1
                }
            })
            .collect()
    }

    fn combinations(&self) -> impl Iterator<Item = (usize, &Hinge)> {
        self.hinges
            .iter()
            .enumerate()
            .filter(|(_, h)| matches!(h.kind, HingeKind::Combination { .. }))
    }

    /// The read-out `T` of the physical DOFs (`u_phys = T q`, `(n + n_comb) × n`): unit rows
    /// for the coordinates, `cᵀ` for the combination hinges.
    pub fn readout(&self) -> Mat<f64> {
        let n = self.n();
        let combos: Vec<&Vec<f64>> = self
            .combinations()
            .filter_map(|(_, h)| match &h.kind {
                HingeKind::Combination { vector, .. } => Some(vector),
                HingeKind::Coordinate(_) => None,
            })
            .collect();
        Mat::from_fn(n + combos.len(), n, |r, j| {
            if r < n {
                if r == j {
                    1.0
                } else {
                    0.0
                }
            } else {
                combos[r - n][j]
            }
        })
    }

    /// The nominal spring of every physical DOF (what a freeplay removes inside its gap):
    /// `K[i][i]` for a coordinate, `k_h` for a combination hinge.
    pub fn nominal_stiffness(&self) -> Vec<f64> {
        self.nominal(|h| h.0, &self.stiffness)
    }

    /// The nominal damper of every physical DOF (as [`ModalModel::nominal_stiffness`]).
    pub fn nominal_damping(&self) -> Vec<f64> {
        self.nominal(|h| h.1, &self.damping)
    }

    fn nominal(&self, pick: impl Fn((f64, f64)) -> f64, m: &Mat<f64>) -> Vec<f64> {
        let mut v: Vec<f64> = (0..self.n()).map(|i| m[(i, i)]).collect();
        v.extend(self.combinations().map(|(_, h)| match &h.kind {
            HingeKind::Combination {
                stiffness, damping, ..
            } => pick((*stiffness, *damping)),
            HingeKind::Coordinate(_) => 0.0,
        }));
        v
    }

    /// A coordinate change `q = P q'` in which every hinge is a coordinate: for each hinge
    /// its pivot coordinate `p_h` (the hinge's own coordinate, or for a combination the
    /// largest `|c_j|` not yet taken), `q'_{p_h} = u_h`, and every other `q'_i = q_i`.
    /// Returns `(P, pivots)`; `P = I` when no hinge is a combination.
    pub fn hinge_coordinates(&self) -> Result<(Mat<f64>, Vec<usize>), ModalError> {
        let n = self.n();
        let mut taken: Vec<usize> = self
            .hinges
            .iter()
            .filter_map(|h| match h.kind {
                HingeKind::Coordinate(j) => Some(j),
                HingeKind::Combination { .. } => None,
            })
            .collect();
        let mut pivots = Vec::with_capacity(self.hinges.len());
        // S (n × n): q' = S q. Rows of the pivots of combinations are cᵀ, the rest unit rows.
        let mut S = Mat::<f64>::identity(n, n);
        for (h, hinge) in self.hinges.iter().enumerate() {
            match &hinge.kind {
                HingeKind::Coordinate(j) => pivots.push(*j),
                HingeKind::Combination { vector, .. } => {
                    let scale = vector.iter().fold(0.0f64, |a, c| a.max(c.abs()));
                    let p = (0..n)
                        .filter(|j| !taken.contains(j))
                        .max_by(|&a, &b| vector[a].abs().total_cmp(&vector[b].abs()));
                    let Some(p) = p.filter(|&p| vector[p].abs() > 1e-12 * scale) else {
                        return Err(ModalError::DependentHinges {
                            field: format!("hinges[{h}].vector"),
                            pivot: 0.0,
                        });
                    };
                    taken.push(p);
                    pivots.push(p);
                    for j in 0..n {
                        S[(p, j)] = vector[j];
                    }
                }
            }
        }
        if self
            .hinges
            .iter()
            .all(|h| matches!(h.kind, HingeKind::Coordinate(_)))
        {
            return Ok((Mat::identity(n, n), pivots));
        }
        let P = S.partial_piv_lu().inverse();
        // Linearly dependent hinge vectors make S singular: the inverse is not finite or
        // does not invert S.
        let resid = &S * &P - Mat::<f64>::identity(n, n);
        let worst = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| resid[(i, j)].abs())
            .fold(
                0.0f64,
                |a, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
            );
        if worst > 1e-8 {
            let h = self
                .hinges
                .iter()
                .rposition(|h| matches!(h.kind, HingeKind::Combination { .. }))
                .unwrap_or(0);
            return Err(ModalError::DependentHinges {
                field: format!("hinges[{h}].vector"),
                pivot: worst,
            });
        }
        // Unit rows of S are the identity's: the same rows of P are exact unit rows.
        let mut P = P;
        let comb_pivots: Vec<usize> = self
            .hinges
            .iter()
            .zip(&pivots)
            .filter(|(h, _)| matches!(h.kind, HingeKind::Combination { .. }))
            .map(|(_, &p)| p)
            .collect();
        for i in (0..n).filter(|i| !comb_pivots.contains(i)) {
            for j in 0..n {
                P[(i, j)] = if i == j { 1.0 } else { 0.0 };
            }
        }
        Ok((P, pivots))
    }

    /// Roger's fit (Eq. 7) of the table with `lags`, over the table's own reduced
    /// frequencies, with its report (worst relative error per entry). `k = 0` need not be in
    /// the table: `Q₀` is then the fit's least-squares extrapolation to steady flow.
    pub fn fit_roger(&self, lags: &[f64]) -> Result<RogerRfa, ModalError> {
        self.fit_settings(lags, RfaMethod::Roger)?;
        Ok(RogerRfa::fit_samples(&self.k, &self.gaf, lags))
    }

    /// The fit `method` of the table with `lags`, over the table's own reduced frequencies:
    /// Roger's Eq. 7 ([`ModalModel::fit_roger`]) or Karpel's minimum-state form
    /// ([`crate::minstate`], with [`crate::MinStateOptions::default`], so `A₀ = Q(0)` exactly
    /// when the table has `k = 0`), with its report in the model's own coordinates. On the
    /// table of [`ModalModel::from_section`] this is the section's own fit of either form (the
    /// same samples, the same least-squares problems).
    pub fn fit(&self, lags: &[f64], method: RfaMethod) -> Result<Rfa, ModalError> {
        self.fit_settings(lags, method)?;
        Ok(Rfa::fit_samples(&self.k, &self.gaf, lags, method))
    }

    /// The RFA settings of a fit over the table (validated: lags, table length ≥ `n_lag + 3`,
    /// the basis condition).
    fn fit_settings(&self, lags: &[f64], method: RfaMethod) -> Result<RfaSettings, ModalError> {
        let settings = RfaSettings {
            lags: lags.to_vec(),
            k_max: self.k.last().copied().unwrap_or(0.0),
            n_k: self.k.len(),
            k_values: self.k.clone(),
            method,
        };
        settings.validate()?;
        Ok(settings)
    }

    /// The modal model of a typical section (Eq. 25/28, Eq. 6): coordinates `h, α, β(, γ)`
    /// in `m, rad, rad(, rad)`, `b_ref = b`, diagonal `D` and `K`, and `Q_a(ik)` of Eq. 6
    /// at the reduced frequencies of `aero.rfa` (so that a Roger fit with the same lags is the
    /// section's own fit); `β` and `γ` are coordinate hinges.
    pub fn from_section(section: &TypicalSection, aero: &AeroConfig) -> Result<Self, ParamError> {
        aero.validate()?;
        let am = AeroMatrices::new(&section.geometry());
        let n = section.n_dof();
        let k = aero.rfa.grid();
        let kd = section.stiffness();
        let dd = section.damping();
        let names: Vec<String> = section.dof_names().iter().map(|s| s.to_string()).collect();
        let mut units = vec![CoordinateUnit::Metre];
        units.extend(std::iter::repeat_n(CoordinateUnit::Rad, n - 1));
        let hinges = (2..n)
            .map(|j| Hinge {
                name: names[j].clone(),
                kind: HingeKind::Coordinate(j),
            })
            .collect();
        Ok(Self {
            mass: section.mass_matrix(),
            damping: Mat::from_fn(n, n, |i, j| if i == j { dd[i] } else { 0.0 }),
            stiffness: Mat::from_fn(n, n, |i, j| if i == j { kd[i] } else { 0.0 }),
            names,
            units,
            b_ref: section.b(),
            gaf: k.iter().map(|&kk| am.qa(kk)).collect(),
            k,
            hinges,
        })
    }
}
