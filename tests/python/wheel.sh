#!/usr/bin/env bash
# Builds the Python package (./crates/python) with maturin as the PEP 517 backend into the
# workspace's target directory (the Rust crates `cargo test --release --workspace` compiled are
# not compiled again) and installs it into the test environment of tests/python/setup.sh.
# tests/python/run.sh calls it before pytest; tests/run.sh runs it beside the cargo tests and
# then runs tests/python/run.sh with FREEPLAY_PYTHON_WHEEL_READY=1.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}
venv=$CARGO_TARGET_DIR/python-venv

# First the crates the wheel reuses (and the program the tests compare with), as
# `cargo test --release --workspace` (tests/run.sh) builds it: after that command nothing is
# compiled, and a changed source is rebuilt. `cargo build --workspace` would unify features
# without the dev-dependencies and compile every workspace crate once more (docs/testing.md).
# shellcheck source=tests/cargo-test-targets.sh
source tests/cargo-test-targets.sh
cargo test "${cargo_test_targets[@]}" --no-run --quiet
# --no-build-isolation: the maturin just installed builds the wheel (no second download); the
# backend runs `maturin` from PATH. maturin builds `-p freeplay-lco` alone; crates/python's
# manifest asks for the features the test build unifies into shared crates, so this reuses
# what `cargo test --release --workspace` compiled (docs/testing.md). The build's output goes
# to a log, which is checked for a relapse: a workspace crate compiled again.
log=$CARGO_TARGET_DIR/python-wheel.log
start=$(date +%s)
if ! PATH="$venv/bin:$PATH" "$venv/bin/python" -m pip install -v --no-build-isolation ./crates/python >"$log" 2>&1; then
    tail -50 "$log" >&2
    echo "python test: the wheel did not build (log: $log)" >&2
    exit 1
fi
again=$(grep -oE 'Compiling [a-z0-9_-]+ v[0-9.]+ \('"$root"'/' "$log" | awk '{print $2}' | grep -vx freeplay-lco | tr '\n' ' ' || true)
echo "python test: wheel built and installed in $(( $(date +%s) - start )) s"
if [ -n "$again" ]; then
    echo "python test: warning: the wheel compiled workspace crates again ($again): their" \
        "dependencies' features differ from the test build's (docs/testing.md)" >&2
fi
