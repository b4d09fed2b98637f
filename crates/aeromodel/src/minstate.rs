//! Karpel's minimum-state rational function approximation (beyond the thesis; Karpel 1982,
//! J. Aircraft 19(3) 221–227; Tiffany & Adams, NASA TP-2776, 1988), the second fit next to
//! Roger's Eq. 7.
//!
//! `Q(p̄) ≈ A₀ + A₁ p̄ + A₂ p̄² + D (p̄ I − R)⁻¹ E p̄`, `p̄ = ik`, `R = −diag(γ₁ … γ_{n_ms})`:
//! the lag terms share `n_ms` aerodynamic states among all coordinates (`D`: `n × n_ms`,
//! `E`: `n_ms × n`), so the state has `2n + n_ms` entries instead of Roger's `(n_lag + 2)·n`.
//! Entry `(i, j)` of the lag term is `Σ_m D_im E_mj · ik/(ik + γ_m)`: Roger's form with each
//! lag matrix `Q_{m+2}` restricted to the rank-one `D_{:m} E_{m:}`.
//!
//! **Fit** (Tiffany & Adams §"Minimum-state method"): the problem is linear in `D` for fixed
//! `E` and in `E` for fixed `D`. `A₀, A₁, A₂` enter linearly per entry, so they are
//! eliminated by projecting every entry's samples onto the complement of their basis
//! (`1, p̄, p̄²`, stacked real and imaginary rows); then `E` (one QR least-squares solve per
//! column) and `D` (one per row) alternate until the weighted error stops decreasing, and the
//! `A`s are solved last on the residual. Constraint: when the grid contains `k = 0`, `A₀ =
//! Q(0)` exactly (the static aerodynamics, hence divergence, are not approximated; the lag
//! terms vanish at `p̄ = 0`); otherwise `A₀` is fitted like `A₁, A₂`. Weights: each entry by
//! `1 / max_u |Q_ij(ik_u)|`, the normalisation of the fit report, so small entries count as
//! much as large ones.

#![allow(non_snake_case)]

use faer::linalg::solvers::SolveLstsq;
use faer::Mat;
use num_complex::Complex64;

use crate::error::ParamError;
use crate::matrices::AeroMatrices;
use crate::rfa::{FitReport, RfaSettings, RogerRfa};

/// How the alternation is started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MinStateStart {
    /// `D_{:m} E_{m:}` = the best rank-one part (SVD) of lag matrix `Q_{m+2}` of a Roger fit
    /// with the same lags (default: the alternation starts near a good fit).
    #[default]
    Roger,
    /// Karpel's unit blocks: `D_im = 1` for `m ≡ i (mod n)`, else 0.
    UnitBlocks,
}

/// Iteration controls of the minimum-state fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinStateOptions {
    /// Starting guess of `D`.
    pub start: MinStateStart,
    /// At most this many `E`/`D` sweeps.
    pub max_iterations: usize,
    /// Stop when one sweep lowers the weighted error by less than this fraction of it.
    pub rel_tolerance: f64,
}

impl Default for MinStateOptions {
    /// 500 sweeps, relative decrease `1e-9`: on Theodorsen's aerodynamics of A1–A3 the error
    /// stops falling after a few dozen sweeps; exactly representable data converge to round-off.
    fn default() -> Self {
        Self {
            start: MinStateStart::Roger,
            max_iterations: 500,
            rel_tolerance: 1e-9,
        }
    }
}

/// A fitted minimum-state approximation.
#[derive(Debug, Clone)]
pub struct MinStateRfa {
    /// `A₀, A₁, A₂` (`n × n`).
    pub A: Vec<Mat<f64>>,
    /// `D` (`n × n_ms`): how the aerodynamic states load the coordinates.
    pub D: Mat<f64>,
    /// `E` (`n_ms × n`): how the coordinates' velocities drive the aerodynamic states.
    pub E: Mat<f64>,
    /// Lags `γ_m > 0` (`R = −diag(γ)`).
    pub lags: Vec<f64>,
    /// Fit quality over the grid (the same measures as Roger's).
    pub report: FitReport,
    /// Number of `E`/`D` sweeps made.
    pub iterations: usize,
    /// Final weighted squared error `Σ_ij w_ij² Σ_u |Q_ap − Q|²`.
    pub weighted_error: f64,
    /// Whether the error stopped decreasing before `max_iterations`.
    pub converged: bool,
}

/// Per entry real/imaginary stacked samples: column `i·n + j` of the result holds
/// `Re Q_ij(k_1), Im Q_ij(k_1), Re Q_ij(k_2), …`.
fn stack(targets: &[&Mat<Complex64>], n: usize, offset: Option<&Mat<Complex64>>) -> Mat<f64> {
    let mut Y = Mat::<f64>::zeros(2 * targets.len(), n * n);
    for (u, q) in targets.iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                let z = q[(i, j)] - offset.map_or(Complex64::new(0.0, 0.0), |o| o[(i, j)]);
                Y[(2 * u, i * n + j)] = z.re;
                Y[(2 * u + 1, i * n + j)] = z.im;
            }
        }
    }
    Y
}

/// Basis of the `A` terms (`A₀` only when not fixed) and of the lag terms, stacked rows.
fn bases(ks: &[f64], lags: &[f64], fit_a0: bool) -> (Mat<f64>, Mat<f64>) {
    let na = if fit_a0 { 3 } else { 2 };
    let mut B = Mat::<f64>::zeros(2 * ks.len(), na);
    let mut L = Mat::<f64>::zeros(2 * ks.len(), lags.len());
    for (u, &k) in ks.iter().enumerate() {
        let c = usize::from(fit_a0);
        if fit_a0 {
            B[(2 * u, 0)] = 1.0;
        }
        B[(2 * u + 1, c)] = k;
        B[(2 * u, c + 1)] = -k * k;
        for (m, &g) in lags.iter().enumerate() {
            let den = k * k + g * g;
            L[(2 * u, m)] = k * k / den;
            L[(2 * u + 1, m)] = g * k / den;
        }
    }
    (B, L)
}

/// `X − B B⁺ X`: the part of every column of `X` the `A` terms cannot represent.
fn project_out(B: &Mat<f64>, X: &Mat<f64>) -> Mat<f64> {
    let c = B.qr().solve_lstsq(X);
    X - B * c
}

/// One half-sweep: for every column `j`, the `n_ms` coefficients `x` minimising
/// `Σ_i w_ij² ‖Ỹ_ij − L̃ (F_{i:} ∘ x)‖²` (`F` fixed, `n × n_ms`); `Ỹ` indexed by `(i, j)` through
/// `col(i, j)`. Used for `E` (F = D) and, transposed, for `D` (F = Eᵀ).
fn half_sweep(
    Lt: &Mat<f64>,
    Yt: &Mat<f64>,
    w: &Mat<f64>,
    F: &Mat<f64>,
    col: impl Fn(usize, usize) -> usize,
) -> Mat<f64> {
    let n = F.nrows();
    let nms = F.ncols();
    let rows = Lt.nrows();
    let mut out = Mat::<f64>::zeros(nms, n);
    let mut S = Mat::<f64>::zeros(n * rows, nms);
    let mut y = Mat::<f64>::zeros(n * rows, 1);
    for j in 0..n {
        for i in 0..n {
            let wij = w[(i, j)];
            let c = col(i, j);
            for r in 0..rows {
                for m in 0..nms {
                    S[(i * rows + r, m)] = wij * Lt[(r, m)] * F[(i, m)];
                }
                y[(i * rows + r, 0)] = wij * Yt[(r, c)];
            }
        }
        let x = S.qr().solve_lstsq(&y);
        for m in 0..nms {
            out[(m, j)] = x[(m, 0)];
        }
    }
    out
}

/// Weighted squared error of `D, E` on the projected samples.
fn weighted_error(Lt: &Mat<f64>, Yt: &Mat<f64>, w: &Mat<f64>, D: &Mat<f64>, E: &Mat<f64>) -> f64 {
    let n = D.nrows();
    let mut total = 0.0;
    for i in 0..n {
        for j in 0..n {
            let mut e2 = 0.0;
            for r in 0..Lt.nrows() {
                let ap: f64 = (0..D.ncols())
                    .map(|m| Lt[(r, m)] * D[(i, m)] * E[(m, j)])
                    .sum();
                e2 += (Yt[(r, i * n + j)] - ap).powi(2);
            }
            total += w[(i, j)].powi(2) * e2;
        }
    }
    total
}

/// Rescales so that every row of `E` has unit norm (`D E` unchanged): the product is invariant
/// under `D diag(s)`, `diag(s)⁻¹ E`, and without a normalisation the factors drift apart.
fn normalise(D: &mut Mat<f64>, E: &mut Mat<f64>) {
    for m in 0..E.nrows() {
        let s = (0..E.ncols())
            .map(|j| E[(m, j)].powi(2))
            .sum::<f64>()
            .sqrt();
        if s > 0.0 && s.is_finite() {
            for j in 0..E.ncols() {
                E[(m, j)] /= s;
            }
            for i in 0..D.nrows() {
                D[(i, m)] *= s;
            }
        }
    }
}

impl MinStateRfa {
    /// Fits the minimum-state form to `Q_a(ik)` of Eq. 6 on the grid of `settings` (its lags
    /// are the `γ_m`, one aerodynamic state each).
    pub fn fit(
        aero: &AeroMatrices,
        settings: &RfaSettings,
        options: &MinStateOptions,
    ) -> Result<Self, ParamError> {
        settings.validate()?;
        let ks = settings.grid();
        let targets: Vec<Mat<Complex64>> = ks.iter().map(|&k| aero.qa(k)).collect();
        Ok(Self::fit_samples(&ks, &targets, &settings.lags, options))
    }

    /// Fits the minimum-state form to arbitrary samples `Q(ik_u)` (all `n × n`).
    ///
    /// The caller guarantees distinct `ks`, `ks.len() == targets.len() ≥ lags.len() + 3` and
    /// distinct positive lags (checked by [`RfaSettings::validate`] on the public path).
    pub fn fit_samples(
        ks: &[f64],
        targets: &[Mat<Complex64>],
        lags: &[f64],
        options: &MinStateOptions,
    ) -> Self {
        let n = targets[0].nrows();
        let nms = lags.len();
        let zero = ks.iter().position(|&k| k == 0.0);
        let fit_a0 = zero.is_none();
        let q0 = zero.map(|u| &targets[u]);
        // With A₀ = Q(0) fixed the k = 0 samples are matched exactly by construction.
        let used: Vec<usize> = (0..ks.len()).filter(|&u| Some(u) != zero).collect();
        let ku: Vec<f64> = used.iter().map(|&u| ks[u]).collect();
        let tu: Vec<&Mat<Complex64>> = used.iter().map(|&u| &targets[u]).collect();
        let Y = stack(&tu, n, q0);
        let (B, L) = bases(&ku, lags, fit_a0);
        let Yt = project_out(&B, &Y);
        let Lt = project_out(&B, &L);

        let all_max = targets
            .iter()
            .flat_map(|q| (0..n).flat_map(move |i| (0..n).map(move |j| q[(i, j)].norm())))
            .fold(0.0f64, f64::max);
        let floor = (all_max * 1e-12).max(f64::MIN_POSITIVE);
        let w = Mat::from_fn(n, n, |i, j| {
            let s = targets
                .iter()
                .map(|q| q[(i, j)].norm())
                .fold(0.0f64, f64::max);
            1.0 / s.max(floor)
        });

        let mut D = match options.start {
            MinStateStart::Roger => {
                let roger = RogerRfa::fit_samples(ks, targets, lags);
                let mut D = Mat::<f64>::zeros(n, nms);
                for m in 0..nms {
                    // Best rank-one part of Q_{m+2}; a failed SVD leaves the column a unit block.
                    match roger.Q[m + 2].thin_svd() {
                        Ok(svd) => {
                            let s = svd.S().column_vector()[0];
                            for i in 0..n {
                                D[(i, m)] = s * svd.U()[(i, 0)];
                            }
                        }
                        Err(_) => D[(m % n, m)] = 1.0,
                    }
                }
                D
            }
            MinStateStart::UnitBlocks => {
                Mat::from_fn(n, nms, |i, m| if m % n == i { 1.0 } else { 0.0 })
            }
        };
        let mut E = half_sweep(&Lt, &Yt, &w, &D, |i, j| i * n + j);
        normalise(&mut D, &mut E);
        let mut err = weighted_error(&Lt, &Yt, &w, &D, &E);
        let scale = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| {
                w[(i, j)].powi(2)
                    * (0..Y.nrows())
                        .map(|r| Y[(r, i * n + j)].powi(2))
                        .sum::<f64>()
            })
            .sum::<f64>();
        let mut iterations = 0;
        let mut converged = false;
        while iterations < options.max_iterations {
            iterations += 1;
            // D step: row i of D from Qᵀ ≈ Eᵀ diag(r) Dᵀ, i.e. the E step on the transpose.
            let Et = E.transpose().to_owned();
            let wt = w.transpose().to_owned();
            let Dn = half_sweep(&Lt, &Yt, &wt, &Et, |j, i| i * n + j)
                .transpose()
                .to_owned();
            let mut En = half_sweep(&Lt, &Yt, &w, &Dn, |i, j| i * n + j);
            let mut Dn = Dn;
            normalise(&mut Dn, &mut En);
            let e_new = weighted_error(&Lt, &Yt, &w, &Dn, &En);
            let finite = e_new.is_finite();
            if finite && e_new <= err {
                let drop = err - e_new;
                D = Dn;
                E = En;
                err = e_new;
                if drop <= options.rel_tolerance * err || err <= 1e-28 * scale {
                    converged = true;
                    break;
                }
            } else {
                // A sweep that does not lower the error ends the alternation (each half-step
                // is a least-squares optimum, so only round-off can raise it).
                converged = true;
                break;
            }
        }

        // A terms on the residual (unprojected), per entry.
        let lagfit = {
            let mut R = Y.clone();
            for i in 0..n {
                for j in 0..n {
                    for r in 0..L.nrows() {
                        let ap: f64 = (0..nms).map(|m| L[(r, m)] * D[(i, m)] * E[(m, j)]).sum();
                        R[(r, i * n + j)] -= ap;
                    }
                }
            }
            R
        };
        let c = B.qr().solve_lstsq(&lagfit);
        let coef = |row: usize| Mat::from_fn(n, n, |i, j| c[(row, i * n + j)]);
        let A = if fit_a0 {
            vec![coef(0), coef(1), coef(2)]
        } else {
            let q0 = q0.expect("k = 0 sample");
            vec![Mat::from_fn(n, n, |i, j| q0[(i, j)].re), coef(0), coef(1)]
        };
        let mut out = Self {
            A,
            D,
            E,
            lags: lags.to_vec(),
            report: FitReport {
                k: ks.to_vec(),
                rel_max_error: Mat::zeros(n, n),
                rel_rms_error: Mat::zeros(n, n),
            },
            iterations,
            weighted_error: err,
            converged,
        };
        out.report = crate::rfa::assess(ks, targets, |k| out.eval(k));
        out
    }

    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        self.A[0].nrows()
    }

    /// Number of aerodynamic states `n_ms`.
    pub fn n_lag(&self) -> usize {
        self.lags.len()
    }

    /// The approximation at `p̄ = ik`.
    pub fn eval(&self, k: f64) -> Mat<Complex64> {
        let n = self.n_dof();
        let s = Complex64::new(0.0, k);
        let r: Vec<Complex64> = self.lags.iter().map(|&g| s / (s + g)).collect();
        Mat::from_fn(n, n, |i, j| {
            self.A[0][(i, j)]
                + s * self.A[1][(i, j)]
                + s * s * self.A[2][(i, j)]
                + (0..r.len())
                    .map(|m| r[m] * self.D[(i, m)] * self.E[(m, j)])
                    .sum::<Complex64>()
        })
    }
}
