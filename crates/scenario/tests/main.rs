//! The integration tests of `scenario` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.
//! `cost_and_sampling.rs` is the exception, its own binary (Cargo.toml): its cost test
//! measures the CPU time of the whole process, which tests running beside it would add to.

mod allowable;
mod allowable_acceleration;
mod campaign;
mod continuation;
mod continuation_friction_phase;
mod continuation_starts;
mod continuation_walk;
mod edge_cases;
mod envelope;
mod error_chains;
mod fe_modes;
mod input_bounds;
mod inputs;
mod map;
mod minstate;
mod modal;
mod modes;
mod nastran;
mod no_wrong_number;
mod op4_writer;
mod pitch_plunge;
mod preload;
mod restart;
mod schema_reference;
mod thesis_scenarios;
mod trigger;
mod units;
mod wing;
mod wing_dlm;
mod wrong_numbers;
mod zero_speed;
