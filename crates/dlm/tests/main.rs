//! The integration tests of `dlm` as one test binary: each file or directory beside this one
//! is a module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod dlm;
mod spline;
