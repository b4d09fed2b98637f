//! The integration tests of `svgcheck` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod render;
