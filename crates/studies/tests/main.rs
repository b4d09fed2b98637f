//! The integration tests of `studies` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod atomic;
mod balancing;
mod classify;
mod continuation;
mod continuation_phase;
mod continuation_pitchfork;
mod envelope;
mod minstate;
mod poincare;
mod progress;
mod report;
mod spectrum;
mod sweep;
