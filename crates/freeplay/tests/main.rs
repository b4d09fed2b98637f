//! The integration tests of `freeplay` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod cli_errors;
mod cli_examples;
mod cli_examples_wing;
mod cli_export_modal;
mod cli_fuzz;
mod cli_golden;
mod cli_import_nastran;
mod cli_messages;
mod cli_output;
mod cli_render;
mod cli_results_schema;
mod cli_shard;
mod common;
