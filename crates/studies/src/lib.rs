//! The study library (thesis chapters 3–5): bifurcation sweeps with continuation and
//! classification ([`sweep`]), Poincaré sections ([`poincare`]), spectra and harmonics
//! ([`spectrum`]), SVG figures ([`plot`]), the one record format of reproduced numbers and
//! atomic file writes ([`report`]), HTML contact sheets of figures ([`gallery`]), and progress
//! reporting ([`progress`]).
//!
//! The scenario format and its runner are the `scenario` crate; the thesis targets are the
//! `reproduce` crate; the `freeplay` program is its own crate.

pub mod continuation;
pub mod gallery;
pub mod plot;
pub mod poincare;
pub mod progress;
pub mod report;
pub mod spectrum;
pub mod sweep;
