#!/usr/bin/env bash
# The Python package's tests (crates/python/tests, pytest) in a fresh virtual environment
# (tests/python/setup.sh: python3-venv when missing, maturin, pytest, numpy, PanelAero and
# pyNastran from the package registry; skipped when FREEPLAY_PYTHON_ENV_READY is set because
# tests/run.sh ran it already), builds and installs ./crates/python (tests/python/wheel.sh;
# skipped when FREEPLAY_PYTHON_WHEEL_READY is set), and runs pytest against the `freeplay`
# program of the same checkout.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root/target}

venv=$CARGO_TARGET_DIR/python-venv
if [ -z "${FREEPLAY_PYTHON_ENV_READY:-}" ]; then
    bash tests/python/setup.sh
fi
if [ -z "${FREEPLAY_PYTHON_WHEEL_READY:-}" ]; then
    bash tests/python/wheel.sh
fi
# The program the tests compare with, as `cargo test --release --workspace` built it.
export FREEPLAY_BIN=$CARGO_TARGET_DIR/release/freeplay
# The op4 reader's dump program (built with op4's integration tests): every value's bits as
# JSON, compared with pyNastran.
export OP4DUMP_BIN=$CARGO_TARGET_DIR/release/op4dump
cd crates/python
"$venv/bin/python" -m pytest -q -p no:cacheprovider tests
