//! Generic event-located explicit integration (Hénon's technique, thesis §3.1, §3.3, App. B).
//!
//! - [`ButcherTableau`]: explicit Runge–Kutta methods (Eq. 12), [`ButcherTableau::rk4`]
//!   (Eq. 38) and the six-stage fifth-order [`ButcherTableau::rk5`] (Eq. 39).
//! - [`Switching`], [`PiecewiseRhs`], [`PiecewiseAffine`]: piecewise systems with switching
//!   surfaces `x_k = c` or `w·x = c` ([`Surface`]); ready-made [`PiecewiseSystem`] and
//!   [`AffineSystem`] with sign-table classifiers.
//! - [`Integrator`]: fixed-step integration with every crossing located (shared driver):
//!   [`RkHenon`] (RK + the Hénon step, Eq. 13) and [`ExactAffine`] (matrix exponential of the
//!   augmented affine system, [`expm`]).
//! - [`bracketed_root`], [`hermite`], [`Surface::project`]: the landing numerics of the
//!   built-in integrators, for an own [`Integrator::land`].
//! - [`Observer`]: extremes and Poincaré sections located without changing region (§3.3).
//! - [`LcoDetector`]: packages of extremes compared by Eq. (15), with the package length made a
//!   multiple of the detected number of extremes per period.
//! - [`StopReason`]: end time, LCO, divergence, too many events in one step.
//!
//! **Architecture invariant:** this crate knows nothing about aeroelasticity and depends on no
//! other workspace crate.

mod driver;
mod error;
mod exact;
mod expm;
mod lco;
mod rk;
pub mod stability;
mod surface;
mod system;
mod tableau;

pub use driver::{
    bracketed_root, bracketed_root_from, hermite, hermite_critical_points, hermite_slope, run,
    Event, EventKind, EventLocation, Integrator, Landed, LandingProblem, Observer, ObserverKind,
    Outcome, Sample, Settings, Stats, StopReason, SurfaceId, DEFAULT_MAX_EVENTS_PER_STEP,
    DEFAULT_MAX_SUBDIVISIONS,
};
pub use error::HenonError;
pub use exact::{
    ExactAffine, AUTO_BALANCE_MIN_SAVING, DEFAULT_CACHE_LIMIT, DEFAULT_TAYLOR_NORM, MAX_TAYLOR_NORM,
};
pub use expm::{expm, expm_halvings, norm1};
pub use lco::{
    package_distance, LcoDetector, LcoReport, LcoSettings, DEFAULT_IDENTICAL_PACKAGES,
    DEFAULT_LCO_TOL, DEFAULT_MIN_PEAK_TO_PEAK, DEFAULT_PACKAGE_LEN,
};
pub use rk::{RkHenon, HENON_MAX_RATE_CHANGE};
pub use stability::{explicit_step_limit, mode_step_limit, stability_polynomial, StepLimit};
pub use surface::{Direction, Side, Surface};
pub use system::{
    intervals, sign_table, AffineSystem, Classifier, PiecewiseAffine, PiecewiseRhs,
    PiecewiseSystem, Rhs, SurfaceHandling, Switching,
};
pub use tableau::{ButcherTableau, RkWork, ORDER_CONDITION_TOL};
