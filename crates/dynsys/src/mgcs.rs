//! The modified generalised coordinate system, MGCS (thesis §3.1.3, Eq. 14, §3.1.4).
//!
//! With the undamped modes `Φ` of `M⁻¹K` (`n_tru` retained), the generalised coordinate of
//! mode `r` is replaced by the physical displacement `u_l` of the nonlinear DOF:
//! `u = Ψ u_ψ`, `Ψ = Φ [I − w_r (w_lᵀΦ − w_rᵀ)/φ_lr]` (Eq. 14). Row `l` of `Ψ` is `w_rᵀ`, so
//! `u_l` is a state of the transformed system and the Hénon surfaces stay `x_k = c`.

#![allow(non_snake_case)]

use faer::{Mat, Side};

use crate::error::{out_of_range, DynError};
use crate::model::AeroelasticModel;

/// `M^{-1/2} = U diag(1/√s) Uᵀ` of a symmetric positive definite `M` from its self-adjoint
/// eigendecomposition `M = U diag(s) Uᵀ` (only the lower triangle of `M` is read: a caller
/// whose `M` may be unsymmetric by round-off symmetrises it first). The one computation behind
/// the undamped modes of [`Mgcs::new`] (thesis §3.1.3) and of the modal MGCS (`dynsys::modal`).
///
/// # Errors
/// [`DynError::SingularMass`] when the decomposition fails or an eigenvalue is not positive.
pub fn inverse_sqrt(M: &Mat<f64>) -> Result<Mat<f64>, DynError> {
    let n = M.nrows();
    let em = M
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| DynError::SingularMass)?;
    let s = em.S().column_vector();
    if (0..n).any(|i| s[i].is_nan() || s[i] <= 0.0) {
        return Err(DynError::SingularMass);
    }
    let u = em.U();
    Ok(Mat::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| u[(i, k)] * u[(j, k)] / s[k].sqrt())
            .sum::<f64>()
    }))
}

/// The MGCS basis for one nonlinear DOF.
#[derive(Debug, Clone)]
pub struct Mgcs {
    /// Retained mass-normalised undamped modes `Φ` (`n × n_tru`), by increasing frequency.
    pub phi: Mat<f64>,
    /// Their natural frequencies [rad/s].
    pub omega: Vec<f64>,
    /// Eq. 14's `Ψ` (`n × n_tru`).
    pub psi: Mat<f64>,
    /// Nonlinear DOF `l` (model coordinate).
    pub l: usize,
    /// Replaced mode `r` (column of `Φ`).
    pub r: usize,
}

impl Mgcs {
    /// Builds `Φ` from `K φ = ω² M φ` (through `M^{-1/2} K M^{-1/2}`, symmetric, so the modes
    /// are real and `ΦᵀMΦ = I`), keeps the `n_tru` lowest modes, and forms Ψ (Eq. 14).
    ///
    /// `r = None` picks the retained mode with the largest component on DOF `l` (the mode
    /// "corresponding to" the nonlinear DOF, §3.1.3).
    pub fn new(
        M: &Mat<f64>,
        K: &Mat<f64>,
        l: usize,
        n_tru: usize,
        r: Option<usize>,
    ) -> Result<Self, DynError> {
        let n = M.nrows();
        if l >= n {
            return Err(out_of_range("l", l as f64, format!("0 <= l < {n}")));
        }
        if n_tru == 0 || n_tru > n {
            return Err(out_of_range(
                "n_tru",
                n_tru as f64,
                format!("1 <= n_tru <= {n}"),
            ));
        }
        let m_inv_half = inverse_sqrt(M)?;
        let c = &m_inv_half * K * &m_inv_half;
        // Symmetrise against round-off before the self-adjoint solver reads one triangle.
        let c = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
        let ek = c
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| DynError::Eigen { speed: 0.0 })?;
        let w2 = ek.S().column_vector();
        let phi_all = &m_inv_half * ek.U();
        let phi = Mat::from_fn(n, n_tru, |i, j| phi_all[(i, j)]);
        let omega = (0..n_tru).map(|j| w2[j].max(0.0).sqrt()).collect();
        let r = match r {
            Some(r) if r < n_tru => r,
            Some(r) => {
                return Err(out_of_range(
                    "r",
                    r as f64,
                    format!("0 <= r < n_tru = {n_tru}"),
                ))
            }
            None => (0..n_tru)
                .max_by(|&a, &b| phi[(l, a)].abs().total_cmp(&phi[(l, b)].abs()))
                .unwrap_or(0),
        };
        let phi_lr = phi[(l, r)];
        let scale = (0..n_tru).map(|j| phi[(l, j)].abs()).fold(0.0, f64::max);
        if phi_lr.is_nan() || phi_lr.abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
            return Err(DynError::MgcsDegenerate { l, r, phi_lr });
        }
        // Ψ = Φ − (Φ w_r)(w_lᵀΦ − w_rᵀ)/φ_lr
        let psi = Mat::from_fn(n, n_tru, |i, j| {
            let wr = if j == r { 1.0 } else { 0.0 };
            if i == l {
                // Row l is w_rᵀ analytically; store it exactly so that u_l is exactly a state
                // (round-off would leave ~1e-16 couplings).
                return wr;
            }
            phi[(i, j)] - phi[(i, r)] * (phi[(l, j)] - wr) / phi_lr
        });
        Ok(Self {
            phi,
            omega,
            psi,
            l,
            r,
        })
    }
}

impl AeroelasticModel {
    /// The model in coordinates `u_model = P u_new` (`P`: `n × m`): every matrix is
    /// congruence-transformed, `Pᵀ X P`, and the physical basis becomes `T P` (the equations
    /// pre-multiplied by `Pᵀ`, §3.1.3).
    pub fn transformed(&self, P: &Mat<f64>) -> Result<Self, DynError> {
        if P.nrows() != self.n() {
            return Err(DynError::Dimension {
                what: "P".into(),
                expected: format!("{} rows", self.n()),
                got: P.nrows().to_string(),
            });
        }
        let ct = |x: &Mat<f64>| P.transpose() * x * P;
        // The congruence-transformed coefficients; no fit was made in these coordinates, so
        // the report is empty. Minimum-state: `Pᵀ D (p̄I − R)⁻¹ E P`, so `D → PᵀD`, `E → EP`.
        let rfa = match self.rfa() {
            aeromodel::Rfa::Roger(mut r) => {
                r.Q = r.Q.iter().map(ct).collect();
                aeromodel::Rfa::Roger(r)
            }
            aeromodel::Rfa::MinimumState(mut m) => {
                m.A = m.A.iter().map(ct).collect();
                m.D = P.transpose() * &m.D;
                m.E = &m.E * P;
                aeromodel::Rfa::MinimumState(m)
            }
        };
        Self::from_parts(
            ct(&self.M),
            ct(&self.D),
            ct(&self.K),
            &rfa,
            self.b,
            self.rho,
            &self.T * P,
            self.k_phys.clone(),
            self.d_phys.clone(),
            self.dof_names.clone(),
        )
        .map(|mut m| {
            // The fit was made in the original coordinates; its report still describes it.
            m.fit = self.fit.clone();
            m
        })
    }

    /// The model in the MGCS of physical DOF `l` with `n_tru` retained modes (Eq. 14), built
    /// from this model's `M` and `K`. `self` must be in physical coordinates.
    pub fn to_mgcs(
        &self,
        l: usize,
        n_tru: usize,
        r: Option<usize>,
    ) -> Result<(Self, Mgcs), DynError> {
        let mg = Mgcs::new(&self.M, &self.K, l, n_tru, r)?;
        Ok((self.transformed(&mg.psi)?, mg))
    }
}
