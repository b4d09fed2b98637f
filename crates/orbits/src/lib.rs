//! Periodic orbits of piecewise-affine systems: shooting, Floquet multipliers, continuation
//! and bifurcations (beyond the thesis: the LCO branches behind its time-domain sweeps).
//!
//! - [`FlowMap`]: the flow `φ(x₀, t)` with its exact Jacobian — matrix exponentials inside the
//!   regions, saltation matrices `S = I + (f⁺ − f⁻)wᵀ/(wᵀf⁻)` at the crossings.
//! - [`solve`]: a periodic orbit by (multiple) shooting with Newton on the exact Jacobian;
//!   [`Orbit`] carries its monodromy and [`floquet`] multipliers, the trivial one marked.
//! - [`Family`], [`continue_branch`]: pseudo-arclength continuation in one parameter with step
//!   control, detection and location of folds, period doublings, Neimark–Sacker points,
//!   symmetry-breaking pitchforks and grazing, and branch switching.
//!
//! **Architecture invariant:** this crate is generic piecewise-affine mathematics over
//! `henon`; it knows nothing about aeroelasticity and depends on no other workspace crate.

mod continuation;
mod error;
mod flow;
pub mod period;
mod shooting;
mod solver;

pub use continuation::{
    continue_branch, explore, explore_with, solve_on_branch, Bifurcation, BifurcationKind, Branch,
    BranchOrigin, BranchPoint, ContinuationSettings, EndReason, Exploration, Family, Monitor,
    Silent, Start,
};
pub use error::OrbitError;
pub use flow::{Crossing, Flow, FlowMap};
pub use shooting::{floquet, Multiplier, Orbit, ShootingSettings};
pub use solver::{
    solve, solve_reported, solve_segments, solve_segments_reported, SolveReport,
    TRIVIAL_ERROR_LIMIT,
};
