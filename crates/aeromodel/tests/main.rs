//! The tests of `aeromodel` as one test binary: each file beside this one is a module (issue
//! 25: one binary to link per crate instead of one per file, and no second, `cfg(test)` build
//! of the library; see docs/testing.md). A new test file is added here as `mod name;`.

mod matrices;
mod minstate;
mod modal;
mod nondim;
mod presets;
mod rfa;
mod theodorsen;
mod theodorsen_fn;
mod validation;
mod wing;
