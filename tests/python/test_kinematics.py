"""Kinematics and IK against independent results: finite differences, the CLI's fk."""

import re

import numpy as np
import pytest

import continuum_planner as cp


def random_feasible(rng, l_max=0.02, count=1):
    """Configurations drawn uniformly from each section's hexagon |l2|, |l3|, |l2 + l3| <= l_max."""
    out = []
    while len(out) < count:
        q = rng.uniform(-l_max, l_max, 6)
        if all(abs(q[2 * i] + q[2 * i + 1]) <= l_max for i in range(3)):
            out.append(q)
    return np.array(out)


def test_straight_arm_tip_and_shapes(arm):
    tip = cp.tip_position(arm, np.zeros(6))
    assert tip.shape == (3,)
    np.testing.assert_allclose(tip, [0.0, 0.0, 3 * 0.278], atol=1e-12)
    points = cp.backbone_points(arm, np.zeros(6), 5)
    assert points.shape == (16, 3)
    np.testing.assert_allclose(points[:, 2], np.linspace(0.0, 0.834, 16), atol=1e-12)
    assert cp.tip_jacobian(arm, np.zeros(6)).shape == (3, 6)


def test_backbone_ends_at_the_tip_and_keeps_section_length(arm):
    rng = np.random.default_rng(3)
    for q in random_feasible(rng, count=20):
        points = cp.backbone_points(arm, q, 50)
        np.testing.assert_allclose(points[0], 0.0, atol=1e-15)
        np.testing.assert_allclose(points[-1], cp.tip_position(arm, q), atol=1e-12)
        # The backbone is inextensible: the polyline through 50 points per section is a chord
        # approximation of arcs of 0.278 m each, slightly shorter.
        length = np.linalg.norm(np.diff(points, axis=0), axis=1).sum()
        assert 0.834 * (1 - 1e-3) < length <= 0.834 + 1e-12


def test_jacobian_matches_central_differences(arm):
    rng = np.random.default_rng(7)
    h = 1e-7
    for q in random_feasible(rng, l_max=0.019, count=30):  # room for the +-h steps
        J = cp.tip_jacobian(arm, q)
        fd = np.empty((3, 6))
        for j in range(6):
            step = np.zeros(6)
            step[j] = h
            fd[:, j] = (cp.tip_position(arm, q + step) - cp.tip_position(arm, q - step)) / (2 * h)
        np.testing.assert_allclose(J, fd, atol=1e-6, rtol=1e-6)


def test_a_wrong_jacobian_would_be_caught(arm):
    """The finite-difference comparison above rejects a Jacobian with one column off by 1 %."""
    q = np.array([0.01, -0.005, 0.004, 0.002, -0.008, 0.003])
    J = cp.tip_jacobian(arm, q)
    wrong = J.copy()
    wrong[:, 2] *= 1.01
    h = 1e-7
    step = np.zeros(6)
    step[2] = h
    fd = (cp.tip_position(arm, q + step) - cp.tip_position(arm, q - step)) / (2 * h)
    assert np.allclose(J[:, 2], fd, atol=1e-6, rtol=1e-6)
    assert not np.allclose(wrong[:, 2], fd, atol=1e-6, rtol=1e-6)


def test_fk_agrees_with_the_cli(arm, cli_json):
    rng = np.random.default_rng(11)
    for q in random_feasible(rng, count=3):
        code, out, _ = cli_json("fk", *[repr(float(v)) for v in q], "--backbone", 4)
        assert code == 0
        np.testing.assert_allclose(cp.tip_position(arm, q), out["tip"], atol=1e-9)
        np.testing.assert_allclose(cp.backbone_points(arm, q, 4), out["backbone"], atol=1e-9)


def test_ik_reaches_the_tip_of_a_random_configuration(arm):
    rng = np.random.default_rng(5)
    goals = random_feasible(rng, count=10)
    for goal in goals:
        target = cp.tip_position(arm, goal)
        r = cp.solve_ik(arm, np.zeros(6), target, tol=1e-4)
        assert r.status == "converged" and r.converged
        assert r.q.shape == (6,) and r.tip.shape == (3,)
        # Independent check: FK of the answer, not the answer's own tip field.
        assert np.linalg.norm(cp.tip_position(arm, r.q) - target) <= 1e-4
        assert abs(r.error - np.linalg.norm(r.tip - target)) < 1e-12


def test_ik_out_of_reach_does_not_converge_and_stays_feasible(arm):
    r = cp.solve_ik(arm, np.zeros(6), [0.0, 0.0, 2.0])
    assert r.status == "not_converged"
    assert r.error > 1.0
    cp.tip_position(arm, r.q)  # feasible: accepted without ValueError


def test_ik_with_random_starts_matches_the_cli(arm, cli_json):
    target = [0.2, 0.1, 0.7]
    r = cp.solve_ik(arm, None, target, seed=4)
    code, out, _ = cli_json("ik", *target, "--seed", 4)
    assert code == 0 and out["status"] == r.status
    np.testing.assert_allclose(r.q, out["q"], atol=1e-9)
    assert r.attempts == out["attempts"]


@pytest.mark.parametrize(
    "q, message",
    [
        ([np.nan, 0, 0, 0, 0, 0], "finite"),
        ([0.03, 0, 0, 0, 0, 0], "outside the feasible set"),
        ([0.015, 0.015, 0, 0, 0, 0], "outside the feasible set"),  # l_i1 = -0.03
        ([0, 0, 0, 0, 0], "shape (6,)"),
        (np.zeros((2, 6)), "shape (6,)"),
        ("abc", "array of numbers"),
        (None, "None"),
    ],
)
def test_bad_configurations_raise_value_error(arm, q, message):
    calls = [
        lambda: cp.tip_position(arm, q),
        lambda: cp.tip_jacobian(arm, q),
        lambda: cp.backbone_points(arm, q, 3),
    ]
    if q is not None:  # solve_ik's start=None means random starts
        calls.append(lambda: cp.solve_ik(arm, q, [0.1, 0.1, 0.7]))
    for call in calls:
        with pytest.raises(ValueError, match=re.escape(message)):
            call()


def test_bad_ik_arguments_raise_value_error(arm):
    with pytest.raises(ValueError, match="finite"):
        cp.solve_ik(arm, np.zeros(6), [np.inf, 0, 0.5])
    with pytest.raises(ValueError, match="shape"):
        cp.solve_ik(arm, np.zeros(6), [0.1, 0.5])
    with pytest.raises(ValueError):
        cp.solve_ik(arm, np.zeros(6), [0.1, 0.1, 0.7], tol=-1.0)
    with pytest.raises(ValueError, match=re.escape("1..100000")):
        cp.backbone_points(arm, np.zeros(6), 0)
    with pytest.raises(ValueError, match=re.escape("1..100000")):  # not a MemoryError
        cp.backbone_points(arm, np.zeros(6), 10**9)


def test_arm_from_json_round_trip_and_errors(tmp_path):
    default = cp.ArmModel()
    path = tmp_path / "arm.json"
    path.write_text('{"section_length_m": 0.3}')
    longer = cp.ArmModel.from_json(str(path))
    assert longer.section_length_m == pytest.approx(0.3)
    np.testing.assert_allclose(cp.tip_position(longer, np.zeros(6)), [0, 0, 0.9], atol=1e-12)
    again = tmp_path / "again.json"
    again.write_text(longer.to_json())
    assert cp.ArmModel.from_json(str(again)).section_length_m == pytest.approx(0.3)
    assert default.total_length_m == pytest.approx(0.834)
    (tmp_path / "bad.json").write_text('{"no_such_key": 1}')
    with pytest.raises(ValueError, match="no_such_key"):
        cp.ArmModel.from_json(str(tmp_path / "bad.json"))
    with pytest.raises(ValueError):
        cp.ArmModel.from_json(str(tmp_path / "missing.json"))
