"""retime against the CLI's `retime`, and its contract checked independently: the same C-space
path, a timing that passes the validation, never slower than the uniform stretch."""

import numpy as np
import pytest

import continuum_planner as cp
from conftest import REACH_SAMPLES
from test_threads import largest_gap_while, timed


@pytest.fixture(scope="module")
def circle_plan(arm):
    s = cp.scenario("small-circle-2")
    return cp.plan_trace(arm, s.waypoints, reach_samples=REACH_SAMPLES)


def on_same_path(original, retimed, tolerance_m=1e-12):
    """Every original row in order, the ends equal, each added row on the segment it lies in."""
    if not (np.array_equal(retimed[0], original[0]) and np.array_equal(retimed[-1], original[-1])):
        return False
    row = 0
    for k in range(1, len(original)):
        a, b = original[k - 1], original[k]
        while row < len(retimed) and not np.array_equal(retimed[row], b):
            d = b - a
            s = np.clip(np.dot(retimed[row] - a, d) / np.dot(d, d), 0.0, 1.0)
            if np.abs(a + s * d - retimed[row]).max() > tolerance_m:
                return False
            row += 1
        if row == len(retimed):
            return False
    return row == len(retimed) - 1


def test_on_same_path_rejects_what_it_should():
    q = np.array([[0.0] * 6, [0.01] + [0.0] * 5, [0.01, 0.01] + [0.0] * 4])
    assert on_same_path(q, np.insert(q, 1, q[0] + 0.5 * (q[1] - q[0]), axis=0))
    assert not on_same_path(q, np.insert(q, 1, q[0] + [0.005, 1e-6, 0, 0, 0, 0], axis=0))
    assert not on_same_path(q, q[[0, 2]])         # a missing row
    assert not on_same_path(q, q[[0, 2, 1, 2]])   # reordered
    assert not on_same_path(q, q[:2])             # a short end


def test_retime_equals_the_cli(arm, circle_plan, cli_json, tmp_path):
    path, out_path = tmp_path / "plan.csv", tmp_path / "retimed.csv"
    cp.write_trajectory(str(path), circle_plan.times, circle_plan.configurations)
    r = cp.retime(arm, circle_plan.times, circle_plan.configurations)
    code, out, err = cli_json("retime", path, "--out", out_path)
    assert code == 0, err
    assert r.verdict == out["verdict"] == "pass" and r.passed
    assert r.duration_s == pytest.approx(out["retimed"]["duration_s"], rel=1e-12)
    assert r.rms_m == pytest.approx(out["retimed"]["rms_m"], rel=1e-12)
    assert r.input_duration_s == pytest.approx(out["input"]["duration_s"], rel=1e-12)
    assert r.simulations == out["simulations"] and r.added_rows == out["retimed"]["added_rows"]
    written = cp.read_trajectory(str(out_path))
    np.testing.assert_allclose(written.times, r.times, rtol=1e-15, atol=0)
    np.testing.assert_allclose(written.configurations, r.configurations, rtol=1e-15, atol=0)


def test_retime_keeps_the_path_and_passes_the_validation(arm, circle_plan):
    r = cp.retime(arm, circle_plan.times, circle_plan.configurations)
    assert r.passed and r.rms_m < 0.01
    assert len(r.times) == len(circle_plan.times) + r.added_rows
    assert r.times[0] == 0.0 and np.all(np.diff(r.times) > 0) and r.times[-1] == r.duration_s
    assert on_same_path(circle_plan.configurations, r.configurations)
    np.testing.assert_allclose(r.tips, [cp.tip_position(arm, q) for q in r.configurations],
                               atol=1e-12)
    uniform = cp.validate(arm, circle_plan.times, circle_plan.configurations)
    assert r.input_duration_s == pytest.approx(uniform.duration_s, rel=1e-12)
    assert r.duration_s <= uniform.duration_s
    again = cp.validate(arm, r.times, r.configurations)
    assert again.passed and again.duration_s <= r.duration_s * (1 + 1e-12)


def test_a_margin_gives_a_longer_timing(arm, circle_plan):
    plain = cp.retime(arm, circle_plan.times, circle_plan.configurations, rounds=0)
    headroom = cp.retime(arm, circle_plan.times, circle_plan.configurations, rounds=0, margin=0.3)
    assert plain.passed and headroom.passed
    assert headroom.duration_s > plain.duration_s


def test_retime_refuses_bad_input(arm, circle_plan):
    t, q = circle_plan.times, circle_plan.configurations
    cases = [
        (dict(rms_limit=0.0), "rms_limit must be positive"),
        (dict(margin=1.0), r"margin must be in \[0, 1\)"),
        (dict(rounds=-1), r"rounds must be in \[0, 100\]"),
        (dict(plant=arm, plant_mismatch=0.1), "exclude each other"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            cp.retime(arm, t, q, **kwargs)
    with pytest.raises(ValueError, match="differ in length"):
        cp.retime(arm, t[:-1], q)
    repeated = t.copy()
    repeated[2] = repeated[1]
    with pytest.raises(ValueError, match="increas"):
        cp.retime(arm, repeated, q)


def test_retime_releases_the_gil(arm):
    # A large shape: its retiming (tens of simulations) is long against the 5 ms switch
    # interval, so a held GIL would show as a pause of about the whole call.
    s = cp.scenario("large-circle-1")
    p = cp.plan_trace(arm, s.waypoints, reach_samples=REACH_SAMPLES)
    alone = cp.retime(arm, p.times, p.configurations)
    results = {}
    workers = [timed(results, "r", lambda: cp.retime(arm, p.times, p.configurations))]
    gap = largest_gap_while(workers)
    assert results["r_s"] > 0.05
    assert gap < 0.5 * results["r_s"], (gap, results["r_s"])
    assert results["r"].duration_s == alone.duration_s
