#!/usr/bin/env bash
# The test command of README.md (and of .ci/run): every cargo test in release (the numerical
# tests need optimised linear algebra, shared/CRATE-NOTES.md), the real single-node Slurm run of
# a sharded parameter map (tests/slurm/run.sh: installs slurm-wlm and munge when they are
# missing, stops every daemon it started), and the Python package's pytest suite in a fresh
# virtual environment (tests/python/run.sh).
#
# Arranged so that both cores stay busy (issue 25, docs/testing.md "Two cores kept busy"):
#   1. the two install steps (tests/slurm/install.sh, tests/python/setup.sh) run in the
#      background while cargo compiles: they wait on the network, the build on the CPU;
#   2. after the build, the test executables run two at a time (tests/cargo_tests.py: cargo
#      runs them one after another, and most leave a core idle for part of their run), while
#      beside them the doc tests, the Python wheel's build, pytest (one process, mostly one
#      thread) and the Slurm run go on in turn.
# Each stage's wall time goes to stderr (the command's time is measured, not guessed). A failed
# stage fails the command, with its log printed.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
mkdir -p "$CARGO_TARGET_DIR"
command -v python3 >/dev/null || { echo "tests/run.sh: python3 is needed (the test runner, the Python tests)" >&2; exit 1; }
stage() {
    local start=$SECONDS
    "$@"
    echo "tests/run.sh: '$*' took $((SECONDS - start)) s (total $SECONDS s)" >&2
}
pids=()
# Background work must not outlive a failed command unseen.
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done' EXIT

setup_log=$CARGO_TARGET_DIR/test-setup.log
(
    start=$SECONDS
    bash tests/slurm/install.sh
    bash tests/python/setup.sh
    echo "tests/run.sh: the installs took $((SECONDS - start)) s (in the background)"
) >"$setup_log" 2>&1 &
setup=$!
pids+=("$setup")

# shellcheck source=tests/cargo-test-targets.sh
source tests/cargo-test-targets.sh
build_json=$CARGO_TARGET_DIR/test-build.json
stage cargo test "${cargo_test_targets[@]}" --no-run --message-format=json-render-diagnostics >"$build_json"
if ! wait "$setup"; then
    cat "$setup_log" >&2
    echo "tests/run.sh: the test environment's installs failed (log above: $setup_log)" >&2
    exit 1
fi
tail -1 "$setup_log" >&2

# Beside the test executables: the doc tests, the wheel, pytest, the Slurm run.
side_log=$CARGO_TARGET_DIR/test-side.log
(
    set -e
    stage cargo test --release --workspace --doc
    stage bash tests/python/wheel.sh
    stage env FREEPLAY_PYTHON_ENV_READY=1 FREEPLAY_PYTHON_WHEEL_READY=1 bash tests/python/run.sh
    stage bash tests/slurm/run.sh
) >"$side_log" 2>&1 &
side=$!
pids+=("$side")

stage python3 tests/cargo_tests.py --jobs 2 --timings "$CARGO_TARGET_DIR/test-timings.json" <"$build_json"
side_ok=0
wait "$side" || side_ok=$?
cat "$side_log" >&2
if [ "$side_ok" -ne 0 ]; then
    echo "tests/run.sh: the doc tests, the wheel, pytest or the Slurm run failed (log above: $side_log)" >&2
    exit 1
fi
trap - EXIT
echo "tests/run.sh: all passed in $SECONDS s" >&2
