//! The integration tests of `scenario` as one test binary: each file beside this one is a
//! module (issue 25: one binary to link per crate instead of one per file; see
//! docs/testing.md). A new test file is added here as `mod name;`.

mod allowable;
mod allowable_acceleration;
mod analysis_tags;
mod campaign;
mod continuation;
mod continuation_friction_phase;
mod continuation_starts;
mod continuation_walk;
mod cost_and_sampling;
mod edge_cases;
mod envelope;
mod error_chains;
mod fe_modes;
mod input_bounds;
mod inputs;
mod map;
mod map_asymmetry;
mod minstate;
mod modal;
mod modes;
mod nastran;
mod no_wrong_number;
mod op4_writer;
mod pitch_plunge;
mod preload;
mod restart;
mod results_schema;
mod schema_reference;
mod thesis_scenarios;
mod trigger;
mod units;
mod wing;
mod wing_dlm;
mod wrong_numbers;
mod zero_speed;
