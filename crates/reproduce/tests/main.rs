//! The integration tests of `reproduce` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod ch5;
mod integration_metrics;
mod pages;
mod readouts;
mod render_all;
mod unique_ids;
