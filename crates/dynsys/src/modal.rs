//! Modal models in the state space (beyond the thesis; docs/theory/modal-models.md): the
//! Roger fit (Eq. 7) or Karpel's minimum-state fit of a tabulated `Q(ik)` and the model of
//! Eq. 22–24 in coordinates where every hinge is a state, optionally reduced to the hinge
//! coordinates and the lowest modes of the hinge-locked structure (the MGCS of §3.1.3, Eq. 14,
//! for several hinges).

#![allow(non_snake_case)]

use aeromodel::{FitReport, HingeKind, ModalModel, Rfa, RfaMethod};
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, Side};

use crate::error::DynError;
use crate::model::AeroelasticModel;

/// The MGCS option of a modal model: keep the hinges `keep` (indices into
/// [`ModalModel::hinges`]) as physical coordinates and the `n_modes` lowest undamped modes of
/// the structure with those hinges locked.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeReduction {
    /// Locked-structure modes retained (`≥ 0`, at most the number of other coordinates).
    pub n_modes: usize,
    /// Hinges kept physical (indices into `hinges`); empty: every hinge.
    pub keep: Vec<usize>,
}

/// What the reduction retained.
#[derive(Debug, Clone, PartialEq)]
pub struct ReductionInfo {
    /// Natural frequencies of the retained locked modes [rad/s], increasing.
    pub omega: Vec<f64>,
    /// Natural frequencies of every locked mode [rad/s] (the first `n_modes` are retained).
    pub omega_all: Vec<f64>,
    /// Physical DOFs kept as coordinates (the hinges), in model-coordinate order after the
    /// modes.
    pub hinge_dofs: Vec<usize>,
}

fn congruence(P: &Mat<f64>, x: &Mat<f64>) -> Mat<f64> {
    P.transpose() * x * P
}

/// Undamped modes `K φ = ω² M φ` (`M` symmetric positive definite), mass-normalised, by
/// increasing `ω²`.
fn undamped_modes(M: &Mat<f64>, K: &Mat<f64>) -> Result<(Mat<f64>, Vec<f64>), DynError> {
    let n = M.nrows();
    let sym = |a: &Mat<f64>| Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    // The congruence-transformed M may be unsymmetric by round-off: symmetrised first.
    let m_inv_half = crate::mgcs::inverse_sqrt(&sym(M))?;
    let c = sym(&(&m_inv_half * sym(K) * &m_inv_half));
    let ek = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| DynError::Eigen { speed: 0.0 })?;
    let w2 = ek.S().column_vector();
    Ok((&m_inv_half * ek.U(), (0..n).map(|j| w2[j]).collect()))
}

impl AeroelasticModel {
    /// The state space of a modal model: Roger's fit (Eq. 7) of its table with `lags`, in
    /// coordinates where every hinge is a coordinate ([`ModalModel::hinge_coordinates`]; the
    /// model's own coordinates when every hinge is one). The physical DOFs are
    /// [`ModalModel::dof_names`] with the nominal springs of
    /// [`ModalModel::nominal_stiffness`], so a freeplay or friction on any of them works as on
    /// a section's `β`. Returns the fit report (in the model's own coordinates).
    pub fn from_modal(
        modal: &ModalModel,
        rho: f64,
        lags: &[f64],
    ) -> Result<(Self, FitReport), DynError> {
        Self::from_modal_with(modal, rho, lags, RfaMethod::Roger)
    }

    /// [`AeroelasticModel::from_modal`] with the fit `method`: Roger's Eq. 7 or Karpel's
    /// minimum-state form ([`ModalModel::fit`]), made over the table's own reduced frequencies
    /// in the model's own coordinates and then carried into the hinge coordinates `q = P q'`
    /// exactly (`A_i → PᵀA_iP`, `D → PᵀD`, `E → EP`: the same approximation, so a minimum-state
    /// model still has `n_lag` aerodynamic states).
    pub fn from_modal_with(
        modal: &ModalModel,
        rho: f64,
        lags: &[f64],
        method: RfaMethod,
    ) -> Result<(Self, FitReport), DynError> {
        modal.validate()?;
        let rfa = modal.fit(lags, method)?;
        let (P, pivots) = modal.hinge_coordinates()?;
        let report = rfa.report().clone();
        let model = Self::modal_in(modal, &rfa, rho, &P, |dof| {
            hinge_column(modal, &pivots, dof)
        })?;
        Ok((model, report))
    }

    /// [`AeroelasticModel::from_modal`] reduced to the hinges of `reduction` and the
    /// `n_modes` lowest modes of the structure with them locked (the MGCS of Eq. 14 extended
    /// to several hinges: `q = Φ_L η + Ψ_c u_h`, `Φ_L` the locked modes, `Ψ_c` the static
    /// constraint modes `[−K_NN⁻¹ K_Nh; I]`). With every mode retained the basis spans the
    /// whole space and the model's eigenvalues are the full model's.
    pub fn from_modal_reduced(
        modal: &ModalModel,
        rho: f64,
        lags: &[f64],
        reduction: &HingeReduction,
    ) -> Result<(Self, FitReport, ReductionInfo), DynError> {
        Self::from_modal_reduced_with(modal, rho, lags, RfaMethod::Roger, reduction)
    }

    /// [`AeroelasticModel::from_modal_reduced`] with the fit `method`. The fit is made over the
    /// full table in the model's own coordinates and then projected on the reduced basis
    /// `q = B u_m` (Roger: `Q_i → BᵀQ_iB`; minimum-state: `A_i → BᵀA_iB`, `D → BᵀD`,
    /// `E → EB`), the Galerkin projection of the fitted forces: the minimum-state model keeps
    /// its `n_lag` aerodynamic states however few modes are retained. (A minimum-state fit
    /// made in the reduced coordinates would differ: the fit is not linear in the samples.)
    pub fn from_modal_reduced_with(
        modal: &ModalModel,
        rho: f64,
        lags: &[f64],
        method: RfaMethod,
        reduction: &HingeReduction,
    ) -> Result<(Self, FitReport, ReductionInfo), DynError> {
        modal.validate()?;
        let rfa = modal.fit(lags, method)?;
        let (P, pivots) = modal.hinge_coordinates()?;
        let n = modal.n();
        let nh = modal.hinges.len();
        let keep: Vec<usize> = if reduction.keep.is_empty() {
            (0..nh).collect()
        } else {
            reduction.keep.clone()
        };
        for (i, &h) in keep.iter().enumerate() {
            if h >= nh || keep[..i].contains(&h) {
                return Err(DynError::OutOfRange {
                    field: format!("keep[{i}]"),
                    value: h as f64,
                    allowed: format!("distinct hinge indices 0 <= h < {nh}"),
                });
            }
        }
        if keep.is_empty() {
            return Err(DynError::OutOfRange {
                field: "keep".into(),
                value: 0.0,
                allowed: "at least one hinge (the model has none)".into(),
            });
        }
        let kept: Vec<usize> = keep.iter().map(|&h| pivots[h]).collect();
        let free: Vec<usize> = (0..n).filter(|j| !kept.contains(j)).collect();
        let nf = free.len();
        if reduction.n_modes > nf {
            return Err(DynError::OutOfRange {
                field: "n_modes".into(),
                value: reduction.n_modes as f64,
                allowed: format!(
                    "0 <= n_modes <= {nf} (the coordinates other than the kept hinges)"
                ),
            });
        }
        // In hinge coordinates q' (q = P q').
        let Mh = congruence(&P, &modal.mass);
        let Kh = congruence(&P, &modal.stiffness);
        let sub = |a: &Mat<f64>, r: &[usize], c: &[usize]| {
            Mat::from_fn(r.len(), c.len(), |i, j| a[(r[i], c[j])])
        };
        let (phi, w2) = if nf > 0 {
            undamped_modes(&sub(&Mh, &free, &free), &sub(&Kh, &free, &free))?
        } else {
            (Mat::zeros(0, 0), Vec::new())
        };
        let static_modes = if nf > 0 {
            let Knn = sub(&Kh, &free, &free);
            let lu = Knn.partial_piv_lu();
            let inv = lu.inverse();
            let resid = &Knn * &inv - Mat::<f64>::identity(nf, nf);
            let bad = (0..nf)
                .flat_map(|i| (0..nf).map(move |j| (i, j)))
                .any(|(i, j)| {
                    let r = resid[(i, j)].abs();
                    r.is_nan() || r > 1e-8
                });
            if bad {
                return Err(DynError::OutOfRange {
                    field: "stiffness".into(),
                    value: 0.0,
                    allowed: "a hinge-locked structure with positive definite stiffness (MGCS constraint modes -K_NN^-1 K_Nh need K_NN invertible)".into(),
                });
            }
            lu.solve(&sub(&Kh, &free, &kept))
        } else {
            Mat::zeros(0, kept.len())
        };
        let nm = reduction.n_modes;
        let m = nm + kept.len();
        // R: q' = R u_m, columns = retained locked modes, then one constraint mode per hinge.
        let mut R = Mat::<f64>::zeros(n, m);
        for (a, &i) in free.iter().enumerate() {
            for c in 0..nm {
                R[(i, c)] = phi[(a, c)];
            }
            for (h, _) in kept.iter().enumerate() {
                R[(i, nm + h)] = -static_modes[(a, h)];
            }
        }
        for (h, &p) in kept.iter().enumerate() {
            R[(p, nm + h)] = 1.0;
        }
        let PR = &P * &R;
        let hinge_dofs: Vec<usize> = keep.iter().map(|&h| modal.hinge_dofs()[h]).collect();
        let model = Self::modal_in(modal, &rfa, rho, &PR, |dof| {
            hinge_dofs.iter().position(|&d| d == dof).map(|h| nm + h)
        })?;
        let omega_all: Vec<f64> = w2.iter().map(|&x| x.max(0.0).sqrt()).collect();
        Ok((
            model,
            rfa.report().clone(),
            ReductionInfo {
                omega: omega_all[..nm].to_vec(),
                omega_all,
                hinge_dofs,
            },
        ))
    }

    /// The model in coordinates `q = B u_m`; `unit_row(dof)` names the model coordinate that
    /// physical DOF `dof` is exactly (its row of the read-out is stored as that unit row, so
    /// that the DOF is a state despite round-off in `B`).
    fn modal_in(
        modal: &ModalModel,
        rfa: &Rfa,
        rho: f64,
        B: &Mat<f64>,
        unit_row: impl Fn(usize) -> Option<usize>,
    ) -> Result<Self, DynError> {
        let mut T = modal.readout() * B;
        for dof in 0..T.nrows() {
            if let Some(c) = unit_row(dof) {
                for j in 0..T.ncols() {
                    T[(dof, j)] = if j == c { 1.0 } else { 0.0 };
                }
            }
        }
        let identity = B.nrows() == B.ncols()
            && (0..B.nrows()).all(|i| (0..B.ncols()).all(|j| B[(i, j)] == f64::from(i == j)));
        let ct = |x: &Mat<f64>| {
            if identity {
                x.clone()
            } else {
                congruence(B, x)
            }
        };
        // The fit's report (and minimum-state iterations) describe the fit in the model's own
        // coordinates; the coefficients are carried into `u_m` exactly.
        let fit = match rfa {
            Rfa::Roger(r) => {
                let mut r = r.clone();
                r.Q = r.Q.iter().map(ct).collect();
                Rfa::Roger(r)
            }
            Rfa::MinimumState(m) => {
                let mut m = m.clone();
                m.A = m.A.iter().map(ct).collect();
                if !identity {
                    m.D = B.transpose() * &m.D;
                    m.E = &m.E * B;
                }
                Rfa::MinimumState(m)
            }
        };
        Self::from_parts(
            ct(&modal.mass),
            ct(&modal.damping),
            ct(&modal.stiffness),
            fit,
            modal.b_ref,
            rho,
            T,
            modal.nominal_stiffness(),
            modal.nominal_damping(),
            modal.dof_names(),
        )
    }
}

/// The model coordinate a hinge DOF is in hinge coordinates (`q'_{p_h} = u_h`).
fn hinge_column(modal: &ModalModel, pivots: &[usize], dof: usize) -> Option<usize> {
    let n = modal.n();
    let h = modal.hinge_dofs().iter().position(|&d| d == dof)?;
    match modal.hinges[h].kind {
        // Coordinate rows are already unit rows (P keeps them); only combinations need it.
        HingeKind::Coordinate(_) => None,
        HingeKind::Combination { .. } if dof >= n => Some(pivots[h]),
        HingeKind::Combination { .. } => None,
    }
}
