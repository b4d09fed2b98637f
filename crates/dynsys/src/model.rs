//! The aeroelastic state space (thesis §2.3, App. A.1–A.2, Eq. 22–24).
//!
//! `x = {u̇, u, u_{a,1}, …, u_{a,n_lag}}`, `N = (n_lag + 2)·n`, and
//! `ẋ = A x − Σ b^δ_l − Σ b^C_l` (Eq. 10). With Karpel's minimum-state fit
//! ([`aeromodel::minstate`]) the aerodynamic block is `x_a` (`n_ms` states shared by all
//! coordinates, `ẋ_a = E u̇ − (V/b) γ ∘ x_a`, force `q D x_a`) and `N = 2n + n_ms`; everything
//! else (the first `2n` states, hinge loads, overrides) is the same for both ([`LagStates`]).
//! The model works in any coordinates `u_m` related to the physical DOFs by `u = T u_m`
//! (`T = I` physically; `T = Ψ` in the MGCS of §3.1.3), so that per-DOF stiffness and damping
//! overrides and hinge loads always refer to physical DOFs.

#![allow(non_snake_case)]

use aeromodel::{AeroConfig, AeroMatrices, MinStateRfa, Rfa, RogerRfa, TypicalSection};
use faer::linalg::solvers::Solve;
use faer::Mat;

use crate::error::{check_speed, out_of_range, DynError};

/// Preloads and steady aerodynamic deflections a model carries (dynsys::steady: what they mean
/// and what they do to the piecewise system).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SteadyLoads {
    /// `(l, f_l)`: a constant load `f_l` on physical DOF `l` [N m/m on a rotation, N/m on a
    /// translation], positive along positive `u_l`. In the literature's restoring-moment form
    /// `M(α) = M₀ + f^δ(α)` (Lee, Price & Wong 1999) the preload is `f = −M₀`.
    pub constant: Vec<(usize, f64)>,
    /// `(l, u⁰_l)`: a steady aerodynamic deflection of DOF `l` [rad, or m on a translation]
    /// whose load is `q∞ u⁰_l Q₀ e_l` (column `l` of `Q₀`); on the pitch DOF of a section,
    /// the steady angle of attack `α₀`.
    pub aero_deflection: Vec<(usize, f64)>,
}

impl SteadyLoads {
    /// Whether every load is exactly zero (then the model behaves bit for bit as without).
    pub fn is_zero(&self) -> bool {
        self.constant
            .iter()
            .chain(&self.aero_deflection)
            .all(|&(_, v)| v == 0.0)
    }
}

/// `(M_a, D_a, K_a)` of Eq. 24.
pub type MatrixTriple = (Mat<f64>, Mat<f64>, Mat<f64>);

/// Second-order aeroelastic model `M ü + D u̇ + K u = q Q_ap(s) u` (Eq. 3, 7) with its
/// state-space form.
#[derive(Debug, Clone)]
pub struct AeroelasticModel {
    /// Semi-chord `b` [m] (reference length of the reduced frequency).
    pub(crate) b: f64,
    /// Air density ρ [kg/m³].
    pub(crate) rho: f64,
    /// Structural mass, damping, stiffness in model coordinates.
    pub(crate) M: Mat<f64>,
    pub(crate) D: Mat<f64>,
    pub(crate) K: Mat<f64>,
    /// Roger coefficients `Q₀ … Q_{n_lag+2}` in model coordinates (minimum-state: `A₀, A₁, A₂`).
    pub(crate) Q: Vec<Mat<f64>>,
    pub(crate) lags: Vec<f64>,
    /// Layout of the aerodynamic states.
    pub(crate) lag_states: LagStates,
    /// What the fit reported (when the model was built from one).
    pub(crate) fit: FitSummary,
    /// `u_phys = T u_model` (n_phys × n).
    pub(crate) T: Mat<f64>,
    /// Nominal hinge stiffness and damping of each physical DOF (what an override replaces).
    pub(crate) k_phys: Vec<f64>,
    pub(crate) d_phys: Vec<f64>,
    /// Physical DOF names.
    pub(crate) dof_names: Vec<String>,
    /// Cached products with `M_a⁻¹` (independent of V because `M_a = M − (ρb²/2) Q₂`).
    cache: Cache,
    /// Preloads and steady aerodynamic deflections (none by default).
    pub(crate) steady: SteadyLoads,
}

/// The aerodynamic-state block of the state vector (everything past `{u̇, u}`).
#[derive(Debug, Clone)]
pub enum LagStates {
    /// Roger (Eq. 22): `n` states per lag, `u̇_{a,j} = u̇ − (V/b) ϱⱼ u_{a,j}`, force
    /// `q Q_{j+2} u_{a,j}`.
    Roger,
    /// Karpel's minimum-state form: `ẋ_a = E u̇ − (V/b) γ ∘ x_a`, force `q D x_a`.
    MinimumState {
        /// `D` (`n × n_ms`) in model coordinates.
        D: Mat<f64>,
        /// `E` (`n_ms × n`) in model coordinates.
        E: Mat<f64>,
    },
}

/// What the rational function fit behind a model reported over its grid.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSummary {
    /// Roger or minimum-state.
    pub method: aeromodel::RfaMethod,
    /// Per entry `(i, j)` of the coordinates the fit was made in, row-major:
    /// `max_u |Q_ap − Q_a| / max_u |Q_a|` (empty when the model was given coefficients
    /// without a report).
    pub rel_max_error: Vec<f64>,
    /// Largest entry of `rel_max_error` (`None` when empty).
    pub worst: Option<f64>,
    /// Minimum-state: `E`/`D` sweeps made and whether the error stopped decreasing.
    pub iterations: Option<usize>,
    /// Minimum-state: whether the alternation converged (Roger: always).
    pub converged: bool,
}

impl FitSummary {
    fn of(rfa: &Rfa) -> Self {
        let r = rfa.report();
        let m = &r.rel_max_error;
        let rel_max_error: Vec<f64> = (0..m.nrows())
            .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
            .collect();
        let worst = (!rel_max_error.is_empty()).then(|| r.worst());
        let (iterations, converged) = match rfa {
            Rfa::Roger(_) => (None, true),
            Rfa::MinimumState(ms) => (Some(ms.iterations), ms.converged),
        };
        Self {
            method: rfa.method(),
            rel_max_error,
            worst,
            iterations,
            converged,
        }
    }
}

#[derive(Debug, Clone)]
struct Cache {
    /// `M_a⁻¹ D`, `M_a⁻¹ K`, `M_a⁻¹ Q₀`, `M_a⁻¹ Q₁`, `M_a⁻¹ Q_{j+2}`.
    mad: Mat<f64>,
    mak: Mat<f64>,
    maq: Vec<Mat<f64>>,
    /// `M_a⁻¹ Tᵀ` — column `l` is the response to a unit hinge load on physical DOF `l`.
    mat: Mat<f64>,
    /// Minimum-state only: `M_a⁻¹ D`.
    ma_lag: Option<Mat<f64>>,
}

fn solve_cache(
    M: &Mat<f64>,
    D: &Mat<f64>,
    K: &Mat<f64>,
    Q: &[Mat<f64>],
    T: &Mat<f64>,
    lag_D: Option<&Mat<f64>>,
    rho: f64,
    b: f64,
) -> Result<Cache, DynError> {
    let n = M.nrows();
    // Eq. 24 written as a product so that V = 0 needs no division: q (b/V)² = ρ b² / 2.
    let ma = Mat::from_fn(n, n, |i, j| M[(i, j)] - 0.5 * rho * b * b * Q[2][(i, j)]);
    let lu = ma.partial_piv_lu();
    // A singular M_a shows up as non-finite or huge solutions; check the reciprocal condition
    // through the solved identity instead of trusting the factorisation blindly.
    let inv = lu.solve(Mat::<f64>::identity(n, n));
    let finite = (0..n).all(|i| (0..n).all(|j| inv[(i, j)].is_finite()));
    let norm = |m: &Mat<f64>| {
        (0..n)
            .map(|i| (0..n).map(|j| m[(i, j)].abs()).sum::<f64>())
            .fold(0.0f64, f64::max)
    };
    if !finite || norm(&ma) * norm(&inv) > 1e14 {
        return Err(DynError::SingularMass);
    }
    let s = |x: &Mat<f64>| lu.solve(x);
    Ok(Cache {
        mad: s(D),
        mak: s(K),
        maq: Q.iter().map(s).collect(),
        mat: s(&T.transpose().to_owned()),
        ma_lag: lag_D.map(s),
    })
}

impl AeroelasticModel {
    /// Builds the physical model of a typical section: `M, D, K` of Eq. 25/28, Theodorsen
    /// aerodynamics (Eq. 6, 31) and its Roger fit (Eq. 7) or minimum-state fit, as
    /// `aero.rfa.method` says.
    pub fn from_section(section: &TypicalSection, aero: &AeroConfig) -> Result<Self, DynError> {
        aero.validate()?;
        let am = AeroMatrices::new(&section.geometry());
        let rfa = Rfa::fit(&am, &aero.rfa)?;
        let n = section.n_dof();
        let k = section.stiffness();
        let d = section.damping();
        Self::from_parts(
            section.mass_matrix(),
            Mat::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 }),
            Mat::from_fn(n, n, |i, j| if i == j { k[i] } else { 0.0 }),
            rfa,
            section.b(),
            aero.rho,
            Mat::identity(n, n),
            k,
            d,
            section.dof_names().iter().map(|s| s.to_string()).collect(),
        )
    }

    /// Generic constructor, e.g. for a modal model: `M, D, K` and the fitted aerodynamics
    /// (a `&RogerRfa`, or any [`Rfa`]) in model coordinates, and the basis `T` (physical =
    /// `T`·model) with the nominal hinge stiffness/damping of each physical DOF.
    pub fn from_parts(
        M: Mat<f64>,
        D: Mat<f64>,
        K: Mat<f64>,
        rfa: impl Into<Rfa>,
        b: f64,
        rho: f64,
        T: Mat<f64>,
        k_phys: Vec<f64>,
        d_phys: Vec<f64>,
        dof_names: Vec<String>,
    ) -> Result<Self, DynError> {
        let rfa: Rfa = rfa.into();
        let fit = FitSummary::of(&rfa);
        let (Q, lags, lag_states) = match rfa {
            Rfa::Roger(r) => (r.Q, r.lags, LagStates::Roger),
            Rfa::MinimumState(m) => (m.A, m.lags, LagStates::MinimumState { D: m.D, E: m.E }),
        };
        let n = M.nrows();
        let sq = format!("{n}x{n}");
        for (what, m) in [("M", &M), ("D", &D), ("K", &K)] {
            if m.nrows() != n || m.ncols() != n {
                return Err(DynError::Dimension {
                    what: what.into(),
                    expected: sq.clone(),
                    got: format!("{}x{}", m.nrows(), m.ncols()),
                });
            }
        }
        for (j, q) in Q.iter().enumerate() {
            if q.nrows() != n || q.ncols() != n {
                return Err(DynError::Dimension {
                    what: format!("Q[{j}]"),
                    expected: sq.clone(),
                    got: format!("{}x{}", q.nrows(), q.ncols()),
                });
            }
        }
        if let LagStates::MinimumState { D: Dl, E } = &lag_states {
            let nms = lags.len();
            if Dl.nrows() != n || Dl.ncols() != nms || E.nrows() != nms || E.ncols() != n {
                return Err(DynError::Dimension {
                    what: "minimum-state D / E".into(),
                    expected: format!("D {n}x{nms}, E {nms}x{n}"),
                    got: format!(
                        "D {}x{}, E {}x{}",
                        Dl.nrows(),
                        Dl.ncols(),
                        E.nrows(),
                        E.ncols()
                    ),
                });
            }
        }
        let np = T.nrows();
        if T.ncols() != n || k_phys.len() != np || d_phys.len() != np || dof_names.len() != np {
            return Err(DynError::Dimension {
                what: "T / k_phys / d_phys / dof_names".into(),
                expected: format!("T {np}x{n} and {np} physical DOFs"),
                got: format!(
                    "T {}x{}, {} / {} / {}",
                    T.nrows(),
                    T.ncols(),
                    k_phys.len(),
                    d_phys.len(),
                    dof_names.len()
                ),
            });
        }
        if !(b > 0.0 && b.is_finite()) {
            return Err(out_of_range("b", b, "b > 0 m"));
        }
        if !(rho > 0.0 && rho.is_finite()) {
            return Err(out_of_range("rho", rho, "rho > 0 kg/m^3"));
        }
        let lag_D = match &lag_states {
            LagStates::Roger => None,
            LagStates::MinimumState { D, .. } => Some(D),
        };
        let cache = solve_cache(&M, &D, &K, &Q, &T, lag_D, rho, b)?;
        Ok(Self {
            b,
            rho,
            M,
            D,
            K,
            Q,
            lags,
            lag_states,
            fit,
            T,
            k_phys,
            d_phys,
            dof_names,
            cache,
            steady: Default::default(),
        })
    }

    /// `(M_a⁻¹ Tᵀ)[(i, l)]`: the response of coordinate `i` to a unit load on physical DOF `l`.
    pub(crate) fn cache_mat(&self, i: usize, l: usize) -> f64 {
        self.cache.mat[(i, l)]
    }

    /// `(M_a⁻¹ Q₀)[(i, j)]`.
    pub(crate) fn cache_maq0(&self, i: usize, j: usize) -> f64 {
        self.cache.maq[0][(i, j)]
    }

    /// Number of model coordinates `n` (physical DOFs, or retained modes in MGCS).
    pub fn n(&self) -> usize {
        self.M.nrows()
    }

    /// Number of physical DOFs.
    pub fn n_phys(&self) -> usize {
        self.T.nrows()
    }

    /// Number of lag terms.
    pub fn n_lag(&self) -> usize {
        self.lags.len()
    }

    /// Number of aerodynamic states: `n_lag·n` (Roger) or `n_ms = n_lag` (minimum-state).
    pub fn n_aero_states(&self) -> usize {
        match self.lag_states {
            LagStates::Roger => self.n_lag() * self.n(),
            LagStates::MinimumState { .. } => self.n_lag(),
        }
    }

    /// State dimension `N = 2n + n_aero_states`: `(n_lag + 2)·n` with Roger's fit, `2n + n_ms`
    /// with the minimum-state fit.
    pub fn n_states(&self) -> usize {
        2 * self.n() + self.n_aero_states()
    }

    /// What the fit behind this model reported.
    pub fn fit_summary(&self) -> &FitSummary {
        &self.fit
    }

    /// Layout of the aerodynamic states (Roger or minimum-state).
    pub fn lag_states(&self) -> &LagStates {
        &self.lag_states
    }

    /// The fitted aerodynamics in model coordinates (no fit report: none was made in these
    /// coordinates when they are not physical).
    pub fn rfa(&self) -> Rfa {
        let report = aeromodel::FitReport {
            k: vec![],
            rel_max_error: Mat::zeros(0, 0),
            rel_rms_error: Mat::zeros(0, 0),
        };
        match &self.lag_states {
            LagStates::Roger => Rfa::Roger(RogerRfa {
                Q: self.Q.clone(),
                lags: self.lags.clone(),
                report,
            }),
            LagStates::MinimumState { D, E } => Rfa::MinimumState(MinStateRfa {
                A: self.Q.clone(),
                D: D.clone(),
                E: E.clone(),
                lags: self.lags.clone(),
                report,
                iterations: 0,
                weighted_error: f64::NAN,
                converged: true,
            }),
        }
    }

    /// `(V/b)` times the lag of each aerodynamic state, in state order (the decay rates of
    /// the aerodynamic block's diagonal).
    pub(crate) fn aero_decay(&self, speed: f64) -> Vec<f64> {
        let f = speed / self.b;
        match self.lag_states {
            LagStates::Roger => self
                .lags
                .iter()
                .flat_map(|r| std::iter::repeat_n(f * r, self.n()))
                .collect(),
            LagStates::MinimumState { .. } => self.lags.iter().map(|r| f * r).collect(),
        }
    }

    /// Semi-chord \[m\].
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Air density [kg/m³].
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// Physical DOF names (`h, alpha, beta(, gamma)` for a section).
    pub fn dof_names(&self) -> &[String] {
        &self.dof_names
    }

    /// Nominal hinge stiffness of each physical DOF.
    pub fn hinge_stiffness(&self) -> &[f64] {
        &self.k_phys
    }

    /// Structural matrices in model coordinates.
    pub fn structural(&self) -> (&Mat<f64>, &Mat<f64>, &Mat<f64>) {
        (&self.M, &self.D, &self.K)
    }

    /// Roger coefficients in model coordinates (for a minimum-state model `A₀, A₁, A₂`; its
    /// lag terms are in [`AeroelasticModel::lag_states`]).
    pub fn roger(&self) -> &[Mat<f64>] {
        &self.Q
    }

    /// Basis `T` with `u_phys = T u_model`.
    pub fn basis(&self) -> &Mat<f64> {
        &self.T
    }

    fn check_dof(&self, l: usize) -> Result<(), DynError> {
        if l < self.n_phys() {
            Ok(())
        } else {
            Err(out_of_range(
                "dof",
                l as f64,
                format!(
                    "0 <= dof < {} ({})",
                    self.n_phys(),
                    self.dof_names.join(", ")
                ),
            ))
        }
    }

    /// The same model with the hinge stiffness of physical DOF `l` replaced by `k` (the
    /// equivalent `K̂` of chapter 4, or `0` for the inside of a freeplay, Eq. 3's `K_l`).
    ///
    /// In model coordinates this is the rank-one update `K + (k − k_l) T_lᵀ T_l`, with `T_l`
    /// the row of `T` that reads DOF `l`.
    pub fn with_hinge_stiffness(&self, l: usize, k: f64) -> Result<Self, DynError> {
        let mut out = self.clone();
        out.set_hinge_stiffness(l, k)?;
        Ok(out)
    }

    pub(crate) fn set_hinge_stiffness(&mut self, l: usize, k: f64) -> Result<(), DynError> {
        self.check_dof(l)?;
        if !(k.is_finite() && k >= 0.0) {
            return Err(out_of_range("stiffness", k, "finite k >= 0"));
        }
        self.rank_one(l, k - self.k_phys[l], true);
        self.k_phys[l] = k;
        Ok(())
    }

    /// The same model with the structural damping of physical DOF `l` replaced by `d` (the
    /// equivalent viscous `D̂` of the iterative ELT, App. A.2 footnote).
    pub fn with_hinge_damping(&self, l: usize, d: f64) -> Result<Self, DynError> {
        self.check_dof(l)?;
        if !(d.is_finite() && d >= 0.0) {
            return Err(out_of_range("damping", d, "finite d >= 0"));
        }
        let dd = d - self.d_phys[l];
        let mut out = self.clone();
        out.rank_one(l, dd, false);
        out.d_phys[l] = d;
        Ok(out)
    }

    /// Zero stiffness on every DOF of `dofs`: the sub-linear system inside those freeplays
    /// (Eq. 21, Table 4).
    pub fn with_zero_stiffness(&self, dofs: &[usize]) -> Result<Self, DynError> {
        let mut out = self.clone();
        for &l in dofs {
            out.set_hinge_stiffness(l, 0.0)?;
        }
        Ok(out)
    }

    fn rank_one(&mut self, l: usize, delta: f64, stiffness: bool) {
        let n = self.n();
        let t: Vec<f64> = (0..n).map(|j| self.T[(l, j)]).collect();
        let target = if stiffness { &mut self.K } else { &mut self.D };
        for i in 0..n {
            for j in 0..n {
                target[(i, j)] += delta * t[i] * t[j];
            }
        }
        // M_a⁻¹ (X + δ T_lᵀ T_l) = M_a⁻¹X + δ (M_a⁻¹ T_lᵀ) T_l.
        let cached = if stiffness {
            &mut self.cache.mak
        } else {
            &mut self.cache.mad
        };
        for i in 0..n {
            let mt = self.cache.mat[(i, l)];
            for j in 0..n {
                cached[(i, j)] += delta * mt * t[j];
            }
        }
    }

    /// Eq. 24: the aeroelastic mass, damping and stiffness matrices `(M_a, D_a(V), K_a(V))` in
    /// model coordinates: `M_a = M − (ρb²/2) Q₂`, `D_a = D − (ρVb/2) Q₁`, `K_a = K − (ρV²/2) Q₀`.
    pub fn aeroelastic_matrices(&self, speed: f64) -> Result<MatrixTriple, DynError> {
        check_speed("speed", speed)?;
        let n = self.n();
        let (rho, b, v) = (self.rho, self.b, speed);
        let f = |x: &Mat<f64>, q: &Mat<f64>, c: f64| {
            Mat::from_fn(n, n, |i, j| x[(i, j)] - c * q[(i, j)])
        };
        Ok((
            f(&self.M, &self.Q[2], 0.5 * rho * b * b),
            f(&self.D, &self.Q[1], 0.5 * rho * v * b),
            f(&self.K, &self.Q[0], 0.5 * rho * v * v),
        ))
    }

    /// Eq. 22–24: the dynamic matrix `A(V)` (`N × N`); with a minimum-state fit the lag
    /// columns of the first `n` rows are `q M_a⁻¹ D` and the lag rows `[E 0 −(V/b) diag(γ)]`.
    ///
    /// `M_a = M − (ρb²/2) Q₂`, `D_a = D − (ρVb/2) Q₁`, `K_a = K − (ρV²/2) Q₀`: all factors are
    /// written as products of ρ, b and V, so `V = 0` is valid (pure structure, lag states
    /// decoupled with zero eigenvalues).
    ///
    /// A finite speed can still be too large for a 64-bit float (`V = 1e308`: `ρV²/2` is
    /// infinite): an entry that is not finite is an `OutOfRange` error on `speed`, never a
    /// matrix of infinities and NaN (the model's own matrices are finite, so only `V` can make
    /// an entry overflow).
    pub fn dynamic_matrix(&self, speed: f64) -> Result<Mat<f64>, DynError> {
        check_speed("speed", speed)?;
        let mut a = Mat::zeros(self.n_states(), self.n_states());
        self.fill_dynamic_matrix(speed, &mut a);
        let finite = (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].is_finite()));
        if !finite {
            return Err(out_of_range(
                "speed",
                speed,
                "a speed at which the state matrix A(V) of Eq. 22 is finite (its ρV²/2 and ρVb/2 terms overflow a 64-bit float at this one)",
            ));
        }
        Ok(a)
    }

    /// [`AeroelasticModel::dynamic_matrix`] into a preallocated `N × N` matrix (no
    /// allocation; `speed` must be finite and non-negative).
    pub fn fill_dynamic_matrix(&self, speed: f64, a: &mut Mat<f64>) {
        let n = self.n();
        let nl = self.n_lag();
        let (rho, b, v) = (self.rho, self.b, speed);
        let q = 0.5 * rho * v * v;
        let c1 = 0.5 * rho * v * b; // q (b/V)
        let c = &self.cache;
        a.fill(0.0);
        for i in 0..n {
            for j in 0..n {
                // −M_a⁻¹ D_a = −M_a⁻¹ D + (ρVb/2) M_a⁻¹ Q₁
                a[(i, j)] = -c.mad[(i, j)] + c1 * c.maq[1][(i, j)];
                // −M_a⁻¹ K_a = −M_a⁻¹ K + q M_a⁻¹ Q₀
                a[(i, n + j)] = -c.mak[(i, j)] + q * c.maq[0][(i, j)];
                if c.ma_lag.is_none() {
                    for lag in 0..nl {
                        a[(i, (2 + lag) * n + j)] = q * c.maq[3 + lag][(i, j)];
                    }
                }
            }
            a[(n + i, i)] = 1.0;
            if c.ma_lag.is_none() {
                for lag in 0..nl {
                    let row = (2 + lag) * n + i;
                    a[(row, i)] = 1.0;
                    // Γ̄ = −(V/b) ϱⱼ I
                    a[(row, row)] = -(v / b) * self.lags[lag];
                }
            }
        }
        if let (LagStates::MinimumState { E, .. }, Some(mld)) = (&self.lag_states, &c.ma_lag) {
            for m in 0..nl {
                let row = 2 * n + m;
                for i in 0..n {
                    a[(i, row)] = q * mld[(i, m)];
                }
                for j in 0..n {
                    a[(row, j)] = E[(m, j)];
                }
                a[(row, row)] = -(v / b) * self.lags[m];
            }
        }
    }

    /// `{M_a⁻¹ Tᵀ w_l, 0, …, 0}` (`N` entries): the state-space input of a unit hinge load
    /// on physical DOF `l` (Eq. 11 with `f_l = 1`, `w_l` the unit vector of DOF `l`).
    pub fn hinge_load_vector(&self, l: usize) -> Result<Vec<f64>, DynError> {
        self.check_dof(l)?;
        let mut v = vec![0.0; self.n_states()];
        for i in 0..self.n() {
            v[i] = self.cache.mat[(i, l)];
        }
        Ok(v)
    }

    /// State index of the physical displacement `u_l`, when the model carries it as a state
    /// (physical model, or the MGCS DOF kept physical); `None` otherwise.
    pub fn displacement_index(&self, l: usize) -> Option<usize> {
        self.coordinate_of(l).map(|j| self.n() + j)
    }

    /// State index of the physical velocity `u̇_l` (see [`AeroelasticModel::displacement_index`]).
    pub fn velocity_index(&self, l: usize) -> Option<usize> {
        self.coordinate_of(l)
    }

    /// Model coordinate `j` with `u_l = u_model[j]` exactly (row `l` of `T` is a unit vector).
    fn coordinate_of(&self, l: usize) -> Option<usize> {
        if l >= self.n_phys() {
            return None;
        }
        let row: Vec<f64> = (0..self.n()).map(|j| self.T[(l, j)]).collect();
        let ones: Vec<usize> = (0..row.len()).filter(|&j| row[j] == 1.0).collect();
        let zeros = row.iter().filter(|&&x| x == 0.0).count();
        (ones.len() == 1 && zeros == row.len() - 1).then(|| ones[0])
    }

    /// Physical displacements `u = T u_model` from a state vector.
    pub fn physical_displacements(&self, x: &[f64]) -> Vec<f64> {
        let n = self.n();
        (0..self.n_phys())
            .map(|l| (0..n).map(|j| self.T[(l, j)] * x[n + j]).sum())
            .collect()
    }
}
