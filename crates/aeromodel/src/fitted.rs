//! [`Rfa`]: a fitted rational function approximation of either form, Roger's (thesis Eq. 7,
//! [`crate::rfa`]) or Karpel's minimum-state form ([`crate::minstate`]), as the state-space
//! model consumes it, with the fit chosen by [`RfaMethod`].
//!
//! Why a module of its own: the minimum-state fit starts from Roger's and shares its settings
//! and fit report, so `minstate` builds on `rfa`; the choice between the two forms builds on
//! both. Here, above them, the dependencies stay one way (`rfa` ← `minstate` ← `fitted`).

use faer::Mat;
use num_complex::Complex64;

use crate::error::ParamError;
use crate::matrices::AeroMatrices;
use crate::minstate::{MinStateOptions, MinStateRfa};
use crate::rfa::{FitReport, RfaMethod, RfaSettings, RogerRfa};

/// A fitted approximation of either form, as the state-space model consumes it.
#[derive(Debug, Clone)]
pub enum Rfa {
    /// Roger's Eq. 7.
    Roger(RogerRfa),
    /// Karpel's minimum-state form.
    MinimumState(MinStateRfa),
}

impl Rfa {
    /// Fits `settings.method` to `Q_a(ik)` of Eq. 6 on the grid of `settings` (the
    /// minimum-state fit with [`MinStateOptions::default`]).
    pub fn fit(aero: &AeroMatrices, settings: &RfaSettings) -> Result<Self, ParamError> {
        Ok(match settings.method {
            RfaMethod::Roger => Self::Roger(RogerRfa::fit(aero, settings)?),
            RfaMethod::MinimumState => Self::MinimumState(MinStateRfa::fit(
                aero,
                settings,
                &MinStateOptions::default(),
            )?),
        })
    }

    /// Fits `method` to arbitrary samples (the preconditions of [`RogerRfa::fit_samples`]).
    pub fn fit_samples(
        ks: &[f64],
        targets: &[Mat<Complex64>],
        lags: &[f64],
        method: RfaMethod,
    ) -> Self {
        match method {
            RfaMethod::Roger => Self::Roger(RogerRfa::fit_samples(ks, targets, lags)),
            RfaMethod::MinimumState => Self::MinimumState(MinStateRfa::fit_samples(
                ks,
                targets,
                lags,
                &MinStateOptions::default(),
            )),
        }
    }

    /// Which form this is.
    pub fn method(&self) -> RfaMethod {
        match self {
            Self::Roger(_) => RfaMethod::Roger,
            Self::MinimumState(_) => RfaMethod::MinimumState,
        }
    }

    /// The approximation at `s̃ = ik`.
    pub fn eval(&self, k: f64) -> Mat<Complex64> {
        match self {
            Self::Roger(r) => r.eval(k),
            Self::MinimumState(m) => m.eval(k),
        }
    }

    /// Fit quality over the grid.
    pub fn report(&self) -> &FitReport {
        match self {
            Self::Roger(r) => &r.report,
            Self::MinimumState(m) => &m.report,
        }
    }

    /// Lag parameters (`ϱⱼ` or `γ_m`).
    pub fn lags(&self) -> &[f64] {
        match self {
            Self::Roger(r) => &r.lags,
            Self::MinimumState(m) => &m.lags,
        }
    }

    /// Number of degrees of freedom.
    pub fn n_dof(&self) -> usize {
        match self {
            Self::Roger(r) => r.n_dof(),
            Self::MinimumState(m) => m.n_dof(),
        }
    }

    /// Number of aerodynamic states: `n_lag·n` (Roger) or `n_ms` (minimum-state).
    pub fn n_aero_states(&self) -> usize {
        match self {
            Self::Roger(r) => r.n_lag() * r.n_dof(),
            Self::MinimumState(m) => m.n_lag(),
        }
    }
}

impl From<RogerRfa> for Rfa {
    fn from(r: RogerRfa) -> Self {
        Self::Roger(r)
    }
}

impl From<&RogerRfa> for Rfa {
    fn from(r: &RogerRfa) -> Self {
        Self::Roger(r.clone())
    }
}

impl From<MinStateRfa> for Rfa {
    fn from(m: MinStateRfa) -> Self {
        Self::MinimumState(m)
    }
}

impl From<&Rfa> for Rfa {
    fn from(r: &Rfa) -> Self {
        r.clone()
    }
}
