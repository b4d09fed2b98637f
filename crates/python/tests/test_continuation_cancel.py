"""Progress and Ctrl-C of `lco_continuation` (issue 24, item 7): progress reported 2 stages
and none during the walk, and after Ctrl-C raised KeyboardInterrupt the worker burned a core
for tens of seconds more, until the walk ended. Every continuation point is now a progress
step, and the worker stops at the next one."""

import subprocess
import sys
import textwrap

from conftest import FP05

START = {"speed_m_s": 30.0, "initial_conditions": [{"dof": 2, "displacement_deg": 1.0}]}


def test_progress_reports_every_continuation_point(a1):
    seen = []
    # 16 shooting segments: each point costs a few ms, so that the walk spans many of the
    # polling thread's 25 ms polls on a fast, idle machine too (with one segment the whole walk
    # took about 75 ms there and the steps of a poll merged into 4 values).
    res = a1.lco_continuation(FP05, start=5, stop=50, from_run=START, max_points=60,
                              segments=16,
                              progress=lambda stage, done, total: seen.append((done, total)))
    # One step per point (the polling thread merges the steps between two polls): more values
    # than the 2 stages and the end that main reported.
    assert len({d for d, _ in seen}) > 5, seen
    assert seen[-1][0] == seen[-1][1] > res.n_points
    assert all(d <= t for d, t in seen)


def test_ctrl_c_stops_the_continuation_worker_within_a_step():
    # A walk long enough to be running after 1 s (32 shooting segments: the A1 branch with one
    # segment takes about 0.5 s), interrupted then; the process' CPU time over 1.5 s of sleep
    # says whether the worker still runs (it would add ~1.5 s).
    script = textwrap.dedent("""
        import os, signal, sys, threading, time
        import freeplay_lco as fl
        a1 = fl.preset("A1")
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.perf_counter()
        try:
            a1.lco_continuation([fl.freeplay(dof=2, delta_deg=0.5)], start=5, stop=50,
                                from_run={"speed_m_s": 30.0, "initial_conditions":
                                          [{"dof": 2, "displacement_deg": 1.0}]},
                                max_points=100000, max_branches=64, segments=32)
        except KeyboardInterrupt:
            took = time.perf_counter() - t0
            c0 = time.process_time()
            time.sleep(1.5)
            print(took, time.process_time() - c0)
            sys.exit(0)
        sys.exit("not interrupted")
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    took, cpu = map(float, p.stdout.split())
    assert 0.9 < took < 3.0, took
    assert cpu < 0.5, cpu
