//! Roger's rational function approximation (thesis Eq. 7, App. A.4 Eq. 32–34).
//!
//! `Q_a(ik) ≈ Q₀ + Q₁ (ik) + Q₂ (ik)² + Σⱼ Q_{j+2} (ik)/(ik + ϱⱼ)`, fitted entry by entry as an
//! ordinary real least-squares problem over stacked real and imaginary rows. The thesis'
//! normal equations (Eq. 32–33) carry a wrong sign in `P₂` (shared/SPEC-NOTES.md); the fit
//! here is solved by QR on the stacked system, which is the same least-squares problem
//! without squaring its condition number.

#![allow(non_snake_case)]

use faer::linalg::solvers::SolveLstsq;
use faer::Mat;
use num_complex::Complex64;

use crate::error::{check, ParamError};
use crate::matrices::AeroMatrices;

/// The seven lag parameters of §2.4 (Ribeiro, Dowell & Bueno 2021).
pub const DEFAULT_LAGS: [f64; 7] = [0.05, 0.21, 0.48, 0.85, 1.33, 1.91, 2.60];

/// Which rational function approximation is fitted.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
pub enum RfaMethod {
    /// Roger's Eq. 7: `n` aerodynamic states per lag, `(n_lag + 2)·n` states (default).
    #[default]
    #[serde(rename = "roger")]
    Roger,
    /// Karpel's minimum-state form ([`crate::minstate`]): one aerodynamic state per lag shared
    /// by all coordinates, `2n + n_lag` states.
    #[serde(rename = "minimum-state")]
    MinimumState,
}

fn is_roger(m: &RfaMethod) -> bool {
    *m == RfaMethod::Roger
}

/// Settings of the rational function fit: method, lag parameters `ϱⱼ` and the
/// reduced-frequency grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RfaSettings {
    /// Roger (default) or minimum-state; the lags below are either's.
    #[serde(default, skip_serializing_if = "is_roger")]
    pub method: RfaMethod,
    /// Lag parameters `ϱⱼ > 0`, distinct (Eq. 7).
    pub lags: Vec<f64>,
    /// Largest reduced frequency of the fit grid.
    pub k_max: f64,
    /// Number of uniformly spaced reduced frequencies in `[0, k_max]` (including both ends).
    pub n_k: usize,
    /// An explicit reduced-frequency grid; when non-empty it replaces the uniform
    /// `k_max`/`n_k` grid (values `≥ 0`, distinct, at least `n_lag + 3` of them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub k_values: Vec<f64>,
}

impl Default for RfaSettings {
    /// Seven lags of §2.4 and `k ∈ [0, 2]` with 100 points: the thesis does not state its grid;
    /// this one reproduces Table 5 (shared/SPEC-NOTES.md, "Reduced-frequency grid").
    fn default() -> Self {
        Self {
            method: RfaMethod::Roger,
            lags: DEFAULT_LAGS.to_vec(),
            k_max: 2.0,
            n_k: 100,
            k_values: Vec::new(),
        }
    }
}

impl RfaSettings {
    /// Checks every field; each bad one is its own error naming the field.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.lags.is_empty() {
            return Err(ParamError::BadLength {
                field: "lags".into(),
                len: 0,
                allowed: "at least one lag parameter".into(),
            });
        }
        for (j, &l) in self.lags.iter().enumerate() {
            let field = format!("lags[{j}]");
            check(&field, l, |v| v > 0.0, "lag > 0")?;
            if self.lags[..j].contains(&l) {
                return Err(ParamError::Duplicate { field, value: l });
            }
        }
        let unknowns = self.lags.len() + 3;
        if !self.k_values.is_empty() {
            for (u, &k) in self.k_values.iter().enumerate() {
                let field = format!("k_values[{u}]");
                check(&field, k, |v| v >= 0.0, "k >= 0")?;
                if self.k_values[..u].contains(&k) {
                    return Err(ParamError::Duplicate { field, value: k });
                }
            }
            if self.k_values.len() < unknowns {
                return Err(ParamError::BadLength {
                    field: "k_values".into(),
                    len: self.k_values.len(),
                    allowed: format!("at least n_lag + 3 = {unknowns} reduced frequencies"),
                });
            }
            return self.check_conditioning();
        }
        check("k_max", self.k_max, |v| v > 0.0, "k_max > 0")?;
        if self.n_k < unknowns {
            return Err(ParamError::BadLength {
                field: "n_k".into(),
                len: self.n_k,
                allowed: format!("n_k >= n_lag + 3 = {unknowns} reduced frequencies"),
            });
        }
        self.check_conditioning()
    }

    /// Refuses lags whose basis is numerically rank deficient on the grid
    /// ([`MAX_BASIS_CONDITION`]), naming the lag whose removal helps most.
    fn check_conditioning(&self) -> Result<(), ParamError> {
        let ks = self.grid();
        let cond = basis_condition(&ks, &self.lags);
        if cond <= MAX_BASIS_CONDITION {
            return Ok(());
        }
        let (j, _) = (0..self.lags.len())
            .map(|j| {
                let mut rest = self.lags.clone();
                rest.remove(j);
                (j, basis_condition(&ks, &rest))
            })
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let (lo, hi) = ks
            .iter()
            .filter(|&&k| k > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(l, h), &k| (l.min(k), h.max(k)));
        Err(ParamError::IllConditioned {
            field: format!("lags[{j}]"),
            value: self.lags[j],
            condition: cond,
            allowed: format!(
                "lags within the fitted reduced frequencies (k = {lo:.3e} … {hi:.3e}) and not \
                 nearly equal to another lag, so that the condition number is <= {MAX_BASIS_CONDITION:e}"
            ),
        })
    }

    /// The reduced-frequency grid `k_u` (the explicit `k_values`, or `n_k` uniform points).
    pub fn grid(&self) -> Vec<f64> {
        if !self.k_values.is_empty() {
            return self.k_values.clone();
        }
        let n = self.n_k;
        (0..n)
            .map(|u| self.k_max * u as f64 / (n - 1).max(1) as f64)
            .collect()
    }
}

/// Fit quality of a Roger approximation over its grid.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// Reduced frequencies of the grid.
    pub k: Vec<f64>,
    /// Per entry `(i, j)`: `max_u |Q_ap(ik_u) − Q_a(ik_u)| / max_u |Q_a(ik_u)|`.
    ///
    /// Normalised by the entry's largest magnitude over the grid, because pointwise relative
    /// errors are meaningless where an entry passes through zero (e.g. every `K_nc`-free
    /// entry at `k = 0`). An entry that is zero on the whole grid has error 0.
    pub rel_max_error: Mat<f64>,
    /// Per entry: RMS over the grid of `|Q_ap − Q_a|`, divided by `max_u |Q_a|`.
    pub rel_rms_error: Mat<f64>,
}

impl FitReport {
    /// Largest entry of [`FitReport::rel_max_error`].
    pub fn worst(&self) -> f64 {
        let m = &self.rel_max_error;
        let mut w = 0.0f64;
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                w = w.max(m[(i, j)]);
            }
        }
        w
    }
}

/// A fitted Roger approximation: `C_Q = [Q₀ Q₁ Q₂ Q₃ … Q_{n_lag+2}]` (Eq. 7).
#[derive(Debug, Clone)]
pub struct RogerRfa {
    /// `Q₀ … Q_{n_lag+2}`, each `n_dof × n_dof`.
    pub Q: Vec<Mat<f64>>,
    /// Lag parameters `ϱⱼ`.
    pub lags: Vec<f64>,
    /// Fit quality over the grid.
    pub report: FitReport,
}

/// Eq. 34: the real and imaginary basis rows `B^R_u`, `B^I_u` of Roger's least-squares fit at
/// reduced frequency `k`, the real and imaginary parts of `[1, ik, (ik)², ik/(ik + ϱ₁), …]`
/// (Eq. 7) with the lags `ϱⱼ` of `lags`: `lags.len() + 3` entries each. Eq. 33's normal
/// equations, and the least-squares problem [`RogerRfa::fit_samples`] solves by QR, are built
/// from them.
pub fn basis_rows(k: f64, lags: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut br = vec![1.0, 0.0, -k * k];
    let mut bi = vec![0.0, k, 0.0];
    for &r in lags {
        let den = k * k + r * r;
        br.push(k * k / den);
        bi.push(r * k / den);
    }
    (br, bi)
}

/// Largest condition number of Roger's least-squares basis (Eq. 7, columns scaled to unit
/// norm) that [`RfaSettings::validate`] accepts. Beyond it the coefficients `A_j` are
/// determined by rounding: a lag far above the fitted reduced frequencies makes its column
/// `ik/(ik + γ) ≈ ik/γ` a copy of the `A₁` column, one far below them a copy of `A₀`, and two
/// nearly equal lags copies of each other.
pub const MAX_BASIS_CONDITION: f64 = 1e10;

/// 2-norm condition number of Roger's basis (Eq. 7) on `ks` with `lags`, its columns scaled
/// to unit norm (so that the scale of `k` itself does not count); infinite when rank deficient.
pub fn basis_condition(ks: &[f64], lags: &[f64]) -> f64 {
    let nu = lags.len() + 3;
    let mut b = Mat::<f64>::zeros(2 * ks.len(), nu);
    for (u, &k) in ks.iter().enumerate() {
        let (br, bi) = basis_rows(k, lags);
        for c in 0..nu {
            b[(2 * u, c)] = br[c];
            b[(2 * u + 1, c)] = bi[c];
        }
    }
    for c in 0..nu {
        let norm = (0..b.nrows())
            .map(|r| b[(r, c)].powi(2))
            .sum::<f64>()
            .sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return f64::INFINITY;
        }
        for r in 0..b.nrows() {
            b[(r, c)] /= norm;
        }
    }
    match b.singular_values() {
        Ok(s) if s.last().is_some_and(|&m| m > 0.0) => s[0] / s[s.len() - 1],
        _ => f64::INFINITY,
    }
}

/// The fit-quality report of any approximation `eval` against `targets` at `ks`.
pub(crate) fn assess(
    ks: &[f64],
    targets: &[Mat<Complex64>],
    eval: impl Fn(f64) -> Mat<Complex64>,
) -> FitReport {
    let n = targets.first().map_or(0, |t| t.nrows());
    let mut max_err = Mat::<f64>::zeros(n, n);
    let mut sq_err = Mat::<f64>::zeros(n, n);
    let mut scale = Mat::<f64>::zeros(n, n);
    for (&k, q) in ks.iter().zip(targets) {
        let ap = eval(k);
        for i in 0..n {
            for j in 0..n {
                let e = (ap[(i, j)] - q[(i, j)]).norm();
                max_err[(i, j)] = f64::max(max_err[(i, j)], e);
                sq_err[(i, j)] += e * e;
                scale[(i, j)] = f64::max(scale[(i, j)], q[(i, j)].norm());
            }
        }
    }
    let nk = ks.len().max(1) as f64;
    let rel = |e: f64, s: f64| if s > 0.0 { e / s } else { 0.0 };
    FitReport {
        k: ks.to_vec(),
        rel_max_error: Mat::from_fn(n, n, |i, j| rel(max_err[(i, j)], scale[(i, j)])),
        rel_rms_error: Mat::from_fn(n, n, |i, j| {
            rel((sq_err[(i, j)] / nk).sqrt(), scale[(i, j)])
        }),
    }
}

impl RogerRfa {
    /// Fits Eq. 7 to `Q_a(ik)` of Eq. 6 on the grid of `settings`.
    pub fn fit(aero: &AeroMatrices, settings: &RfaSettings) -> Result<Self, ParamError> {
        settings.validate()?;
        let ks = settings.grid();
        let targets: Vec<Mat<Complex64>> = ks.iter().map(|&k| aero.qa(k)).collect();
        Ok(Self::fit_samples(&ks, &targets, &settings.lags))
    }

    /// Fits Eq. 7 to arbitrary samples `Q(ik_u)` (all `n × n`), e.g. a modal model's
    /// generalised aerodynamic forces.
    ///
    /// The caller guarantees `ks.len() == targets.len() ≥ lags.len() + 3` (checked by
    /// [`RfaSettings::validate`] on the public path).
    pub fn fit_samples(ks: &[f64], targets: &[Mat<Complex64>], lags: &[f64]) -> Self {
        let n = targets[0].nrows();
        let nk = ks.len();
        let nu = lags.len() + 3;
        let mut B = Mat::<f64>::zeros(2 * nk, nu);
        let mut Y = Mat::<f64>::zeros(2 * nk, n * n);
        for (u, (&k, q)) in ks.iter().zip(targets).enumerate() {
            let (br, bi) = basis_rows(k, lags);
            for c in 0..nu {
                B[(2 * u, c)] = br[c];
                B[(2 * u + 1, c)] = bi[c];
            }
            for i in 0..n {
                for j in 0..n {
                    Y[(2 * u, i * n + j)] = q[(i, j)].re;
                    Y[(2 * u + 1, i * n + j)] = q[(i, j)].im;
                }
            }
        }
        let coef = B.qr().solve_lstsq(&Y);
        let Q: Vec<Mat<f64>> = (0..nu)
            .map(|c| Mat::from_fn(n, n, |i, j| coef[(c, i * n + j)]))
            .collect();
        let mut rfa = Self {
            Q,
            lags: lags.to_vec(),
            report: FitReport {
                k: ks.to_vec(),
                rel_max_error: Mat::zeros(n, n),
                rel_rms_error: Mat::zeros(n, n),
            },
        };
        rfa.report = rfa.assess(ks, targets);
        rfa
    }

    /// Compares the approximation with `targets` at `ks` (the fit-quality report).
    pub fn assess(&self, ks: &[f64], targets: &[Mat<Complex64>]) -> FitReport {
        assess(ks, targets, |k| self.eval(k))
    }

    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.Q[0].nrows()
    }

    /// Number of lag terms.
    pub fn n_lag(&self) -> usize {
        self.lags.len()
    }

    /// Eq. 7 evaluated at `s̃ = ik`.
    pub fn eval(&self, k: f64) -> Mat<Complex64> {
        let n = self.n_dof();
        let s = Complex64::new(0.0, k);
        let mut w = vec![Complex64::new(1.0, 0.0), s, s * s];
        for &r in &self.lags {
            w.push(s / (s + r));
        }
        Mat::from_fn(n, n, |i, j| {
            w.iter()
                .zip(&self.Q)
                .map(|(wc, q)| wc * q[(i, j)])
                .sum::<Complex64>()
        })
    }
}
