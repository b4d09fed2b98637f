//! The integration tests of `dynsys` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod eigen;
mod exact;
mod flutter;
mod mgcs;
mod minstate;
mod modal;
mod model;
mod nonlinear;
mod piecewise;
mod pitch_plunge;
mod preload;
mod sublinear;
mod tracking;
mod wing;
mod wing_dlm;
