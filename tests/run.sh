#!/usr/bin/env bash
# The test command of README.md (and of .ci/run): every cargo test in release (the numerical
# tests need optimised linear algebra, shared/CRATE-NOTES.md), then the real single-node Slurm
# run of a sharded parameter map (tests/slurm/run.sh: installs slurm-wlm and munge when they
# are missing, stops every daemon it started), then the Python package's pytest suite in a fresh
# virtual environment (tests/python/run.sh).
#
# The two install steps (tests/slurm/install.sh, tests/python/setup.sh) run in the background
# while cargo compiles: they wait on the network, the build on the CPU (issue 25: about a
# minute of the command's time). Their output goes to target/test-setup.log, shown if they fail.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
mkdir -p "$CARGO_TARGET_DIR"
# Each stage's wall time goes to stderr (issue 25: the command's time is measured, not guessed).
stage() {
    local start=$SECONDS
    "$@"
    echo "tests/run.sh: '$*' took $((SECONDS - start)) s (total $SECONDS s)" >&2
}
setup_log=$CARGO_TARGET_DIR/test-setup.log
(
    start=$SECONDS
    bash tests/slurm/install.sh
    bash tests/python/setup.sh
    echo "tests/run.sh: the installs took $((SECONDS - start)) s (in the background)"
) >"$setup_log" 2>&1 &
setup=$!
# A failed cargo test must not leave the installs running unseen.
trap 'kill "$setup" 2>/dev/null || true' EXIT
stage cargo test --release --workspace
if ! wait "$setup"; then
    cat "$setup_log" >&2
    echo "tests/run.sh: the test environment's installs failed (log above: $setup_log)" >&2
    exit 1
fi
trap - EXIT
tail -1 "$setup_log" >&2
stage bash tests/slurm/run.sh
stage env FREEPLAY_PYTHON_ENV_READY=1 bash tests/python/run.sh
