#!/usr/bin/env bash
# The Python package's tests (crates/python/tests, pytest) in a fresh virtual environment
# (tests/python/setup.sh: python3-venv when missing, maturin, pytest, numpy, PanelAero and
# pyNastran from the package registry; skipped when FREEPLAY_PYTHON_ENV_READY is set because
# tests/run.sh ran it already), builds and installs ./crates/python (maturin as the PEP 517
# backend, into the workspace's target directory so the Rust crates are not compiled again),
# and runs pytest against the `freeplay` program of the same checkout.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}

venv=$CARGO_TARGET_DIR/python-venv
if [ -z "${FREEPLAY_PYTHON_ENV_READY:-}" ]; then
    bash tests/python/setup.sh
fi
# First the program the tests compare with (and the crates the wheel reuses), as
# `cargo test --release --workspace` (tests/run.sh) builds it: after that command nothing is
# compiled, and a changed source is rebuilt. `cargo build --workspace` would unify features
# without the dev-dependencies and compile every workspace crate once more (docs/testing.md).
cargo test --release --workspace --no-run --quiet
export FREEPLAY_BIN=$CARGO_TARGET_DIR/release/freeplay
# The op4 reader's example (built by `cargo test`, which builds examples): every value's bits
# as JSON, compared with pyNastran.
export OP4DUMP_BIN=$CARGO_TARGET_DIR/release/examples/op4dump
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
cd crates/python
"$venv/bin/python" -m pytest -q -p no:cacheprovider tests
