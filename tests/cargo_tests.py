#!/usr/bin/env python3
"""The workspace's test executables, run two at a time (tests/run.sh; issue 25, the test
command's time).

`cargo test` runs its test executables one after another, and most of them leave a core idle
for much of their run (one long test at the end, a serial set-up): on two cores that was about
a minute of the command's time. This script reads the executables of the build that
`cargo test --release --workspace --no-run --message-format=json` printed (on stdin), runs them
`--jobs` at a time, the slowest first (as measured by the last run, else the order below), each
the way cargo runs it (the package's directory as the working directory, `CARGO_MANIFEST_DIR`
and `CARGO_PKG_NAME` set), prints each one's output whole when it ends, and exits non-zero if
any failed. The doc tests stay with cargo (`cargo test --doc`, tests/run.sh).

Usage: cargo test --release --workspace --no-run --message-format=json | \
       python3 tests/cargo_tests.py [--jobs N] [-- TEST-ARGS...]
"""

import argparse
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

# Slowest first when no timing of an earlier run is there (a fresh clone): measured on two idle
# cores (docs/testing.md).
KNOWN_ORDER = ["scenario", "studies", "freeplay", "reproduce", "e2e", "freqdomain", "dynsys",
               "henon", "aeromodel", "figures", "dlm"]


def executables(lines):
    """(package, target, executable, package directory) of every test executable cargo built."""
    found = []
    for line in lines:
        line = line.strip()
        if not line.startswith("{"):
            continue
        msg = json.loads(line)
        if msg.get("reason") != "compiler-artifact" or not msg.get("executable"):
            continue
        if not msg.get("profile", {}).get("test"):
            continue
        package_dir = Path(msg["manifest_path"]).parent
        # `package_id` is `path+file:///…/crates/NAME#0.1.0` (or `NAME 0.1.0 (…)`): take the
        # name from the manifest instead.
        name = package_name(Path(msg["manifest_path"]))
        found.append((name, msg["target"]["name"], msg["executable"], package_dir))
    return found


def package_name(manifest):
    in_package = False
    for line in manifest.read_text().splitlines():
        line = line.strip()
        if line.startswith("["):
            in_package = line == "[package]"
        elif in_package and line.startswith("name"):
            return line.split("=", 1)[1].strip().strip('"')
    raise SystemExit(f"tests/cargo_tests.py: no package name in {manifest}")


def run(exe, args):
    name, target, path, package_dir = exe
    env = dict(os.environ, CARGO_MANIFEST_DIR=str(package_dir), CARGO_PKG_NAME=name)
    start = time.monotonic()
    p = subprocess.run([path, *args], cwd=package_dir, env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return exe, p.returncode, p.stdout, time.monotonic() - start


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2, help="executables run at once (default 2)")
    ap.add_argument("--timings", type=Path, help="JSON file of each executable's last wall time")
    ap.add_argument("args", nargs="*", help="passed to every test executable")
    opts = ap.parse_args()
    if opts.jobs < 1:
        raise SystemExit("tests/cargo_tests.py: --jobs must be at least 1")
    exes = executables(sys.stdin)
    if not exes:
        raise SystemExit("tests/cargo_tests.py: cargo built no test executable")
    last = {}
    if opts.timings and opts.timings.exists():
        try:
            last = json.loads(opts.timings.read_text())
        except (OSError, ValueError):
            last = {}

    def key(e):
        label = f"{e[0]}/{e[1]}"
        if label in last:
            return (0, -last[label])
        rank = KNOWN_ORDER.index(e[0]) if e[0] in KNOWN_ORDER else len(KNOWN_ORDER)
        return (1, rank)

    exes.sort(key=key)
    failed = []
    took = {}
    start = time.monotonic()
    with ThreadPoolExecutor(max_workers=opts.jobs) as pool:
        jobs = [pool.submit(run, e, opts.args) for e in exes]
        for job in as_completed(jobs):
            (name, target, path, _), code, out, secs = job.result()
            took[f"{name}/{target}"] = round(secs, 2)
            print(f"     Running {name} {target} ({path}): {secs:.1f} s", flush=True)
            print(out, end="" if out.endswith("\n") else "\n", flush=True)
            if code != 0:
                failed.append(f"{name} ({target}): exit {code}")
    if opts.timings:
        tmp = opts.timings.with_suffix(".tmp")
        tmp.write_text(json.dumps(took, indent=1, sort_keys=True) + "\n")
        tmp.replace(opts.timings)
    print(f"tests/cargo_tests.py: {len(exes)} test executables in "
          f"{time.monotonic() - start:.0f} s, {opts.jobs} at a time", flush=True)
    if failed:
        print("tests/cargo_tests.py: failed: " + "; ".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except BrokenPipeError:
        # The reader of the output went away (`| head`): the results cannot be shown, so the
        # run does not count as passed.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(1)
