"""plan_trace against the CLI's `trace` on the same input, the outcome of failures, bad input,
and the collision guarantee checked by an independent distance."""

import re
import warnings

import numpy as np
import pytest

import continuum_planner as cp
from conftest import REACH_SAMPLES


def plan(arm, waypoints, obstacles=None, **kwargs):
    kwargs.setdefault("reach_samples", REACH_SAMPLES)
    return cp.plan_trace(arm, waypoints, obstacles, **kwargs)


def cli_trace(cli_json, tmp_path, *args):
    out = tmp_path / "cli.csv"
    code, summary, err = cli_json(
        "trace", *args, "--reach-samples", REACH_SAMPLES, "--threads", 1, "--out", out
    )
    assert code == 0, err
    return summary, cp.read_trajectory(str(out))


def assert_same_trajectory(result, summary, trajectory):
    assert result.outcome == "planned" and result.status == "planned"
    # The CLI writes 17 significant digits: the round trip is exact.
    np.testing.assert_array_equal(result.times, trajectory.times)
    np.testing.assert_array_equal(result.configurations, trajectory.configurations)
    np.testing.assert_allclose(result.tips, trajectory.tips, atol=1e-15)
    assert result.cost_s == pytest.approx(summary["cost_s"], rel=1e-12)
    assert result.cubes == summary["cubes"]


def test_result_arrays_have_the_documented_shapes(arm):
    s = cp.scenario("small-circle-2")
    r = plan(arm, s.waypoints)
    n = len(r.times)
    assert n >= 2
    assert r.times.shape == (n,) and r.configurations.shape == (n, 6) and r.tips.shape == (n, 3)
    assert r.times[0] == 0.0 and np.all(np.diff(r.times) > 0)
    assert r.times[-1] == pytest.approx(r.cost_s)
    for q, tip in zip(r.configurations, r.tips):
        np.testing.assert_allclose(cp.tip_position(arm, q), tip, atol=1e-12)
    assert r.reason == "" and r.planning_time_s > 0


@pytest.mark.parametrize(
    "scenario, planner, seed",
    [("small-circle-2", "ik-seq", 1), ("small-figure-8", "ik-global", 3)],
)
def test_trace_equals_the_cli(arm, cli_json, tmp_path, scenario, planner, seed):
    r = plan(arm, cp.scenario(scenario).waypoints, planner=planner, seed=seed)
    summary, trajectory = cli_trace(
        cli_json, tmp_path, "--scenario", scenario, "--planner", planner, "--seed", seed
    )
    assert_same_trajectory(r, summary, trajectory)


def test_bf_equals_the_cli(arm, cli_json, tmp_path):
    s = cp.scenario("small-circle-2")
    r = plan(arm, s.waypoints, planner="bf", lut_samples=17, cube_size_m=0.03)
    summary, trajectory = cli_trace(
        cli_json, tmp_path, "--scenario", s.id, "--planner", "bf", "--lut-samples", 17,
        "--cube-size", 0.03,
    )
    assert_same_trajectory(r, summary, trajectory)


def test_point_to_point_among_obstacles_equals_the_cli(arm, cli_json, tmp_path):
    s = cp.scenario("obstacle-trial-1")
    start = cp.solve_ik(arm, np.zeros(6), s.waypoints[0]).q
    r = plan(arm, s.waypoints, s.obstacles, start=start, point_to_point=True,
             safety_margin_m=s.safety_margin_m)
    summary, trajectory = cli_trace(
        cli_json, tmp_path, "--scenario", s.id, "--start", *[repr(float(v)) for v in start]
    )
    assert_same_trajectory(r, summary, trajectory)
    np.testing.assert_array_equal(r.configurations[0], start)
    assert r.on_target and r.tip_error_m <= 1e-3
    assert r.lower_bound_s == pytest.approx(summary["lower_bound_s"], rel=1e-12)


def clearance(arm, configurations, spheres, samples=32):
    """Smallest distance of the body (backbone points grown by the body radius) to a sphere, at
    every configuration given: independent of the library's capsule checks."""
    worst = np.inf
    for q in configurations:
        points = cp.backbone_points(arm, q, samples)
        for c in spheres:
            d = np.linalg.norm(points - c[:3], axis=1).min() - c[3] - arm.body_radius_m
            worst = min(worst, d)
    return worst


def test_planned_motions_keep_the_margin_by_an_independent_distance(arm):
    s = cp.scenario("obstacle-trial-2")
    start = cp.solve_ik(arm, np.zeros(6), s.waypoints[0]).q
    margin = s.safety_margin_m
    for planner in ("ik-seq", "ik-global"):
        r = plan(arm, s.waypoints, s.obstacles, planner=planner, start=start,
                 point_to_point=True, safety_margin_m=margin)
        assert r.outcome == "planned"
        # Rows and interpolated states at most 0.25 mm of actuator change apart.
        states = []
        for a, b in zip(r.configurations[:-1], r.configurations[1:]):
            steps = max(1, int(np.ceil(np.abs(b - a).max() / 2.5e-4)))
            states.extend(a + (b - a) * k / steps for k in range(steps))
        states.append(r.configurations[-1])
        # The guarantee: margin - 1.1 mm (chords of the arc, motion tolerance).
        assert clearance(arm, states, s.obstacles) >= margin - 1.1e-3


def test_the_independent_distance_sees_a_collision(arm):
    """The check above rejects a configuration whose body touches a sphere."""
    q = np.array([0.01, -0.005, 0.004, 0.002, -0.008, 0.003])
    middle = cp.backbone_points(arm, q, 10)[15]
    assert clearance(arm, [q], np.array([[*middle, 0.01]])) < 0


def test_outcomes_name_what_failed(arm):
    s = cp.scenario("small-circle-2")
    far = plan(arm, [[0.0, 0.0, 0.5], [2.0, 0.0, 0.0]])
    assert far.outcome == "unreachable_waypoint" and far.status == "no_path"
    assert far.failed_waypoint == 1 and "outside the arm's reach" in far.reason
    assert far.times.shape == (0,) and far.configurations.shape == (0, 6)
    w = s.waypoints
    blocked = plan(arm, w, [[*w[10], 0.02]])
    assert blocked.outcome == "waypoint_in_obstacle"
    assert "inside an obstacle" in blocked.reason
    assert blocked.failed_waypoint >= 0
    assert np.linalg.norm(w[blocked.failed_waypoint] - w[10]) < 0.02 + 0.01 + 0.02 + 0.01 * 3**0.5
    stopped = plan(arm, w, time_limit=1e-6)
    assert stopped.outcome == "stopped" and stopped.status == "no_path"


def test_a_colliding_start_is_invalid_start(arm):
    qa = np.array([0.01, 0, 0, 0, 0, 0.005])
    qb = np.array([0.011, 0, 0, 0.001, 0, 0.006])
    waypoints = [cp.tip_position(arm, qa), cp.tip_position(arm, qb)]
    near_base = cp.backbone_points(arm, qa, 10)[5]  # middle of section 1, far from the tip
    r = plan(arm, waypoints, [[*near_base, 0.03]], start=qa, point_to_point=True)
    assert r.outcome == "invalid_start", r.reason
    free = plan(arm, waypoints, start=qa, point_to_point=True)
    assert free.outcome == "planned"


def test_settings_reach_the_planner(arm, cli_json, tmp_path):
    """Settings change the plan, and exactly as the CLI's flags of the same meaning do."""
    s = cp.scenario("small-circle-2")
    default = plan(arm, s.waypoints)
    tuned = plan(arm, s.waypoints, per_cube=20, v_th_mps=0.005, metric="time-first-order")
    assert tuned.outcome == "planned"
    assert tuned.cost_s != pytest.approx(default.cost_s, rel=1e-6)
    summary, trajectory = cli_trace(
        cli_json, tmp_path, "--scenario", s.id, "--per-cube", 20, "--vth", 0.005,
        "--metric", "time-first-order",
    )
    assert_same_trajectory(tuned, summary, trajectory)
    assert "per_cube" in cp.plan_settings() and "safety_margin_m" in cp.plan_settings()


def test_end_on_target_and_goal_tolerance_settings_reach_the_planner(arm):
    """A trace ends in the last waypoint's cube, or on the waypoint with end_on_target; a goal
    point is reached within goal_tolerance_m."""
    waypoints = [[0.02, 0.0, 0.62], [0.03, 0.01, 0.61], [0.04, 0.02, 0.60]]
    start = cp.solve_ik(arm, np.zeros(6), waypoints[0]).q
    loose = plan(arm, waypoints, start=start)
    exact = plan(arm, waypoints, start=start, end_on_target=True)
    assert loose.planned and exact.planned
    assert not loose.on_target and loose.tip_error_m > 1e-3
    assert exact.on_target and exact.tip_error_m <= 1e-3
    goal = [[0.02, 0.0, 0.62], [0.06, 0.03, 0.58]]
    for tolerance_m in (1e-3, 5e-3):
        r = plan(arm, goal, start=start, point_to_point=True, goal_tolerance_m=tolerance_m)
        assert r.on_target and r.tip_error_m <= tolerance_m
        np.testing.assert_array_equal(r.configurations[0], start)


def test_the_tube_settings_reach_the_planner(arm, cli_json, tmp_path):
    """tracing_tube / tube_radius_m as the CLI's --tube: the same plan and the same measured
    deviation; a 20 mm tube keeps the tip within it (+ the 0.1 mm motion tolerance) where
    IK-Global's unconstrained plan of the large figure-8 leaves it."""
    s = cp.scenario("large-figure-8")
    deviation = {}
    for python_kw, cli_flag in ((dict(tracing_tube=False), "off"), (dict(tube_radius_m=0.02), 0.02)):
        result = plan(arm, s.waypoints, planner="ik-global", **python_kw)
        summary, trajectory = cli_trace(cli_json, tmp_path, "--scenario", s.id,
                                        "--planner", "ik-global", "--tube", cli_flag)
        assert_same_trajectory(result, summary, trajectory)
        assert result.max_target_deviation_m == pytest.approx(
            summary["max_target_deviation_m"], rel=1e-9)
        deviation[cli_flag] = result.max_target_deviation_m
    assert 0 < deviation[0.02] <= 0.02 + 1e-4 < deviation["off"]


BAD_INPUT = [
    (dict(waypoints=[[np.nan, 0, 0.6]]), "finite"),
    (dict(waypoints=np.zeros((0, 3))), "at least 1 row"),
    (dict(waypoints=[]), "shape (N, 3)"),
    (dict(waypoints=[[0.1, 0.6]]), "shape (N, 3)"),
    (dict(waypoints=[[0.1, 0, 0.6]], point_to_point=True), "at least two waypoints"),
    (dict(obstacles=[[0.1, 0, 0.6, -0.1]]), "radius"),
    (dict(obstacles=[[0.1, 0, 0.6]]), "shape (N, 4)"),
    (dict(planner="rrt"), "ik-seq"),
    (dict(start=[0.05, 0, 0, 0, 0, 0]), "outside the feasible set"),
    (dict(start=[0, 0, 0]), "shape (6,)"),
    (dict(time_limit=0.0), "time_limit"),
    (dict(time_limit="soon"), "time_limit"),
    (dict(threads=-1), "threads"),
    (dict(no_such_setting=1), "unknown setting 'no_such_setting'"),
    (dict(per_cube=True), "per_cube must be a number"),
    (dict(tube_radius_m=-0.01), "tube"),
    (dict(per_cube="many"), "per_cube has the wrong type"),
    (dict(metric="fast"), "time"),
    (dict(cube_size_m=-0.01), ""),
    (dict(v_th_mps=0.01, v_delta_mps=0.005), ""),
]


@pytest.mark.parametrize("change, message", BAD_INPUT)
def test_bad_input_raises_value_error(arm, change, message):
    args = dict(waypoints=cp.scenario("small-circle-2").waypoints[:5])
    args.update(change)
    waypoints = args.pop("waypoints")
    with pytest.raises(ValueError, match=re.escape(message)):
        plan(arm, waypoints, **args)


def test_a_damaged_cache_file_is_rebuilt_with_a_warning(tmp_path):
    cache = tmp_path / "reach.bin"
    cache.write_bytes(b"not a reachability map")
    waypoints = cp.scenario("small-circle-2").waypoints
    with pytest.warns(RuntimeWarning, match="rebuilt and replaced"):
        first = cp.plan_trace(cp.ArmModel(), waypoints, reach_samples=REACH_SAMPLES,
                              reach_cache=str(cache))
    assert first.outcome == "planned" and cache.stat().st_size > 1000
    # A fresh arm loads the rebuilt file without a warning and plans the same.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = cp.plan_trace(cp.ArmModel(), waypoints, reach_samples=REACH_SAMPLES,
                              reach_cache=str(cache))
    np.testing.assert_array_equal(first.configurations, again.configurations)
    with pytest.raises(ValueError, match="is a directory"):
        cp.plan_trace(cp.ArmModel(), waypoints, reach_samples=REACH_SAMPLES,
                      reach_cache=str(tmp_path))


def test_time_limit_stops_an_anytime_plan_near_its_limit(arm):
    s = cp.scenario("obstacle-trial-2")
    start = cp.solve_ik(arm, np.zeros(6), s.waypoints[0]).q
    limit = 0.3
    r = plan(arm, s.waypoints, s.obstacles, start=start, point_to_point=True,
             safety_margin_m=s.safety_margin_m, time_limit=limit)
    assert r.outcome == "planned"
    # Generous: the stop is polled between motion checks, IK solves and layers.
    assert r.planning_time_s < limit + 0.5
    assert r.on_target and r.lower_bound_s > 0
