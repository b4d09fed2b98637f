//! The study library (thesis chapters 3–5): bifurcation sweeps with continuation and
//! classification ([`sweep`]), Poincaré sections ([`poincare`]), spectra and harmonics
//! ([`spectrum`]), LCO branches by continuation ([`continuation`]), the one record format of
//! reproduced numbers ([`report`]), the one atomic file write of the workspace ([`atomic`]), and
//! progress reporting ([`progress`]).
//!
//! The figures of these results (SVG, HTML contact sheets) are the `figures` crate; the scenario
//! format and its runner are the `scenario` crate; the thesis targets are the `reproduce` crate;
//! the `freeplay` program is its own crate.

pub mod acceleration;
pub mod atomic;
pub mod continuation;
pub mod envelope;
pub mod poincare;
pub mod progress;
pub mod report;
pub mod spectrum;
pub mod sweep;
