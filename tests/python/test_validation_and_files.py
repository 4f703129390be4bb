"""validate against the CLI's `validate`, trajectory files, scenarios."""

import re

import numpy as np
import pytest

import continuum_planner as cp
from conftest import REACH_SAMPLES


@pytest.fixture(scope="module")
def circle_plan(arm):
    s = cp.scenario("small-circle-2")
    return cp.plan_trace(arm, s.waypoints, reach_samples=REACH_SAMPLES)


def test_validate_equals_the_cli(arm, circle_plan, cli_json, tmp_path):
    path = tmp_path / "plan.csv"
    cp.write_trajectory(str(path), circle_plan.times, circle_plan.configurations)
    v = cp.validate(arm, circle_plan.times, circle_plan.configurations)
    code, out, err = cli_json("validate", path)
    assert code == 0, err
    assert v.verdict == out["verdict"] == "pass" and v.passed
    assert v.duration_s == pytest.approx(out["duration_s"], rel=1e-12)
    assert v.rms_m == pytest.approx(out["rms_m"], rel=1e-12)
    assert v.simulations == out["simulations"] == len(v.trial_durations_s)
    assert v.planned_duration_s == pytest.approx(circle_plan.cost_s)
    assert v.rms_m < 0.01


def test_validate_with_a_mismatched_plant_and_target_equals_the_cli(arm, circle_plan, cli_json,
                                                                   tmp_path):
    path = tmp_path / "plan.csv"
    target = tmp_path / "target.csv"
    cp.write_trajectory(str(path), circle_plan.times, circle_plan.configurations)
    waypoints = cp.scenario("small-circle-2").waypoints
    target.write_text("x,y,z\n" + "".join(f"{x!r},{y!r},{z!r}\n" for x, y, z in waypoints))
    v = cp.validate(arm, circle_plan.times, circle_plan.configurations, rms_limit=0.005,
                    plant_mismatch=0.1, plant_seed=2, target=waypoints)
    code, out, err = cli_json("validate", path, "--rms-limit", 0.005, "--plant-mismatch", 0.1,
                              "--plant-seed", 2, "--target", target)
    assert v.verdict == out["verdict"]
    assert v.duration_s == pytest.approx(out["duration_s"], rel=1e-12)
    assert v.max_target_deviation_m == pytest.approx(out["max_target_deviation_m"], rel=1e-12)
    assert v.max_target_deviation_m > 0


def test_a_tighter_limit_needs_a_longer_duration(arm, circle_plan):
    loose = cp.validate(arm, circle_plan.times, circle_plan.configurations, rms_limit=0.02)
    tight = cp.validate(arm, circle_plan.times, circle_plan.configurations, rms_limit=0.005)
    assert loose.passed and tight.passed
    assert tight.duration_s > loose.duration_s
    assert tight.rms_m < 0.005 and loose.rms_m < 0.02


@pytest.mark.parametrize(
    "times, configurations, message",
    [
        ([0.0, 1.0], np.zeros((3, 6)), "differ in length"),
        ([0.0, 0.0], np.zeros((2, 6)), "strictly increasing"),
        ([0.5, 1.0], np.zeros((2, 6)), "first time must be 0"),
        ([0.0], np.zeros((1, 6)), "at least 2 rows"),
        ([0.0, np.nan], np.zeros((2, 6)), "finite"),
        ([0.0, 1.0], [[0] * 6, [0.05] + [0] * 5], "outside the feasible set"),
        ([0.0, 1.0], np.zeros((2, 5)), "shape (N, 6)"),
        ([[0.0, 1.0]], np.zeros((2, 6)), "shape (N,)"),
        ([0.0, 1e9], np.zeros((2, 6)), "at most 3600 s"),  # would simulate for days
    ],
)
def test_validate_refuses_bad_trajectories(arm, times, configurations, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        cp.validate(arm, times, configurations)


def test_validate_refuses_bad_options(arm, circle_plan):
    t, q = circle_plan.times, circle_plan.configurations
    with pytest.raises(ValueError, match="rms_limit"):
        cp.validate(arm, t, q, rms_limit=0.0)
    with pytest.raises(ValueError, match="exclude each other"):
        cp.validate(arm, t, q, plant=cp.ArmModel(), plant_mismatch=0.1)
    with pytest.raises(ValueError):
        cp.validate(arm, t, q, plant_mismatch=1.5)
    for scale in (0.5, np.nan, 1e9):
        with pytest.raises(ValueError, match=re.escape("max_scale must be in [1, 64]")):
            cp.validate(arm, t, q, max_scale=scale)


def test_trajectory_round_trip_and_the_cli_format(arm, circle_plan, tmp_path):
    path = tmp_path / "t.csv"
    cp.write_trajectory(str(path), circle_plan.times, circle_plan.configurations)
    lines = path.read_text().splitlines()
    assert lines[0] == "t,l12,l13,l22,l23,l32,l33,x,y,z"
    assert len(lines) == 1 + len(circle_plan.times)
    back = cp.read_trajectory(str(path))
    np.testing.assert_array_equal(back.times, circle_plan.times)
    np.testing.assert_array_equal(back.configurations, circle_plan.configurations)
    np.testing.assert_allclose(back.tips, circle_plan.tips, atol=1e-15)


def test_trajectory_files_refuse_bad_input_and_write_nothing(arm, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,l12,l13,l22,l23,l32,l33,x,y,z\n0,0,0,0,0,0,0,0,0,0.834\n1,0,0,0,0,0,nan,0,0,0.834\n")
    with pytest.raises(ValueError, match="bad.csv"):
        cp.read_trajectory(str(bad))
    with pytest.raises(ValueError):
        cp.read_trajectory(str(tmp_path / "missing.csv"))
    out = tmp_path / "never.csv"
    with pytest.raises(ValueError, match="outside the feasible set"):
        cp.write_trajectory(str(out), [0.0, 1.0], [[0] * 6, [0.05] + [0] * 5])
    assert not out.exists()
    with pytest.raises(ValueError):
        cp.write_trajectory(str(tmp_path / "no_dir" / "x.csv"), [0.0, 1.0], np.zeros((2, 6)))
    # A file read_trajectory would refuse is not written.
    for times, message in (([1.0, 0.0], "first time must be 0"), ([0.0, 0.0], "strictly increasing")):
        with pytest.raises(ValueError, match=message):
            cp.write_trajectory(str(out), times, np.zeros((2, 6)))
        assert not out.exists()


def csv_rows(path, columns):
    rows = [list(map(float, line.split(","))) for line in path.read_text().splitlines()[1:]]
    return np.array(rows).reshape(-1, columns)


def test_scenarios_match_the_cli(cli, tmp_path):
    ids = cp.scenarios()
    assert len(ids) == 11 and ids[0] == "small-circle-1" and ids[-1] == "obstacle-trial-2"
    for name in ("large-figure-8", "obstacle-trial-2"):
        s = cp.scenario(name)
        assert s.id == name and s.waypoints.ndim == 2 and s.waypoints.shape[1] == 3
        assert s.obstacles.shape[1] == 4
        w, o = tmp_path / "w.csv", tmp_path / "o.csv"
        code, _, err = cli("scenarios", "--write-waypoints", name, w, "--write-obstacles", name, o)
        assert code == 0, err
        np.testing.assert_allclose(s.waypoints, csv_rows(w, 3), atol=1e-15)
        np.testing.assert_allclose(s.obstacles, csv_rows(o, 4), atol=1e-15)
    assert cp.scenario("obstacle-trial-1").point_to_point
    assert not cp.scenario("small-circle-1").point_to_point
    with pytest.raises(ValueError, match="small-circle-1"):
        cp.scenario("no-such-scenario")
