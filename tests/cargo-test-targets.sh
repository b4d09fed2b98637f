# shellcheck shell=bash
# The one target selection of the test build, sourced by tests/run.sh, tests/slurm/run.sh and
# tests/python/wheel.sh, so that after tests/run.sh's build no later step compiles anything.
# `--tests`: the integration-test binaries (and the programs they run); plain `cargo test`
# builds every example too, `test = false` or not (cargo checks that examples compile), and the
# examples run by hand (`reproduce`'s iii_band alone takes ~19 s to compile) are not tests.
# The programs the tests run (`freeplay`, `reproduce`, `op4dump`) are built with their
# package's integration tests. `cargo clippy --all-targets` (run before every submission)
# still builds every example.
cargo_test_targets=(--release --workspace --tests)
