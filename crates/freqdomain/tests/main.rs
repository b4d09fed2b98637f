//! The tests of `freqdomain` as one test binary: each file beside this one is a module (issue
//! 25: one binary to link per crate instead of one per file, and no second, `cfg(test)` build
//! of the library; see docs/testing.md). A new test file is added here as `mod name;`.

mod bias;
mod bias_hb3;
mod df;
mod elt;
mod four_dof;
mod fourier;
mod hb3;
