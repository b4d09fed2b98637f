//! The integration tests of `henon` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod common;
mod convergence;
mod exact;
mod expm;
mod friction;
mod lazy;
mod lco;
mod lco_detector;
mod observers;
mod search;
mod settings;
mod stability;
mod stops;
mod stress;
mod surface;
mod system;
mod tableau;
