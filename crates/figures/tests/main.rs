//! The integration tests of `figures` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`; shared helpers are
//! `common` (`crate::common`).

mod axes;
mod branches;
mod common;
mod gallery;
mod heatmap;
mod line;
mod mesh;
mod style;
mod vgf;
