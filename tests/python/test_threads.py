"""The GIL is released while planning and validating: two Python threads plan at once, and a
third keeps running Python code meanwhile; concurrent results equal sequential ones."""

import ctypes
import threading
import time

import numpy as np

import continuum_planner as cp
from conftest import REACH_SAMPLES


def largest_gap_while(workers):
    """Runs the workers and returns the longest pause [s] of this thread's Python loop while
    any of them is alive. With the GIL held by a worker for its whole call the pause would be
    that call's length."""
    last = time.monotonic()  # before start(): a worker may begin its call before it returns
    gap = 0.0
    for w in workers:
        w.start()
    while True:
        alive = any(w.is_alive() for w in workers)
        now = time.monotonic()  # also after the last pause, which may end with a worker
        gap = max(gap, now - last)
        last = now
        if not alive:
            break
        time.sleep(0.001)
    for w in workers:
        w.join()
    return gap


def timed(results, key, call):
    def run():
        t0 = time.monotonic()
        results[key] = call()
        results[key + "_s"] = time.monotonic() - t0

    return threading.Thread(target=run)


def test_two_threads_plan_at_once(arm):
    s = cp.scenario("large-circle-1")
    problems = {
        "seq": dict(planner="ik-seq", seed=1),
        "global": dict(planner="ik-global", seed=2),
    }
    # The reachability map is built once per arm, outside the timed calls.
    cp.plan_trace(arm, s.waypoints[:2], reach_samples=REACH_SAMPLES)
    alone = {k: cp.plan_trace(arm, s.waypoints, reach_samples=REACH_SAMPLES, **kw)
             for k, kw in problems.items()}
    results = {}
    workers = [
        timed(results, k, lambda kw=kw: cp.plan_trace(arm, s.waypoints,
                                                      reach_samples=REACH_SAMPLES, **kw))
        for k, kw in problems.items()
    ]
    gap = largest_gap_while(workers)
    shortest_call = min(results["seq_s"], results["global_s"])
    assert shortest_call > 0.1  # the calls are long enough to tell
    # Generous: a held GIL would pause this thread for the whole of both calls.
    assert gap < 0.5 * shortest_call, (gap, shortest_call)
    for k in problems:
        assert results[k].outcome == "planned"
        np.testing.assert_array_equal(results[k].configurations, alone[k].configurations)


def test_validation_releases_the_gil(arm):
    # A large shape: its validation (~0.1 s) is long against the 5 ms switch interval, so a held
    # GIL would show as a gap of about the whole call.
    s = cp.scenario("large-circle-1")
    p = cp.plan_trace(arm, s.waypoints, reach_samples=REACH_SAMPLES)
    times = p.times
    alone = cp.validate(arm, times, p.configurations)
    results = {}
    workers = [timed(results, "v", lambda: cp.validate(arm, times, p.configurations))]
    gap = largest_gap_while(workers)
    assert results["v_s"] > 0.05
    assert gap < 0.5 * results["v_s"], (gap, results["v_s"])
    assert results["v"].duration_s == alone.duration_s


def test_gap_measure_sees_a_held_gil():
    """The measure above detects a call that keeps the GIL: ctypes.PyDLL calls C with the GIL
    held (ctypes.CDLL releases it), here usleep for 0.3 s."""
    for library, holds in ((ctypes.PyDLL(None), True), (ctypes.CDLL(None), False)):
        results = {}
        workers = [timed(results, "sleep", lambda: library.usleep(300_000))]
        gap = largest_gap_while(workers)
        assert results["sleep_s"] >= 0.3
        assert (gap > 0.9 * results["sleep_s"]) == holds, (holds, gap, results["sleep_s"])
