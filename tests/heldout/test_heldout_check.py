"""The independent checker (scripts/heldout_check.py): its model against ARM_MODEL.md's quick
checks and brute force, and that every check rejects what it should. With CONTINUUM_CLI set, a
trajectory planned by `continuum-plan trace` passes it and a perturbed copy fails it."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import heldout_check as hc  # noqa: E402


def test_forward_kinematics_matches_the_arm_sheet():
    assert np.allclose(hc.tip(np.zeros(6)), [0, 0, 0.834], atol=1e-12)
    assert np.allclose(hc.tip(np.array([0.02, 0, 0, 0, 0, 0])), [0.6346, -0.3664, 0.0396], atol=1e-4)


def test_series_and_closed_form_agree_at_the_small_bend_switch(monkeypatch):
    q = np.array([[1e-6, 2e-6, -1e-6, 3e-6, -3e-6, 1e-6]])
    q *= 0.999e-3 / np.hypot(*hc.section_uv(q)).max()
    series = hc.tip(q)
    monkeypatch.setattr(hc, "SMALL_PHI", 0.0)
    assert np.linalg.norm(series - hc.tip(q)) < 1e-12


def test_exact_arc_distance_is_the_limit_of_dense_sampling():
    rng = np.random.default_rng(3)
    for i in range(100):
        q = rng.uniform(-0.01, 0.01, (1, 6)) * (1e-4 if i % 9 == 0 else 1)
        c = hc.backbone(q, 7)[0, rng.integers(1, 22)] + rng.normal(0, 0.02, 3)
        exact = hc.arc_distance(q, c).min()
        brute = np.linalg.norm(hc.backbone(q, 3000)[0] - c, axis=1).min()
        assert exact <= brute + 1e-9
        assert brute - exact < 0.278 / 3000


def straight_trajectory(qa, qb, rows=5):
    """A trajectory from qa to qb timed at V_th, with its FK columns."""
    f = np.linspace(0, 1, rows)[:, None]
    q = qa + f * (qb - qa)
    t = np.concatenate([[0], np.cumsum(hc.time_rule(q))])
    return np.hstack([t[:, None], q, hc.tip(q)])


QA = np.array([0.004, -0.002, 0.006, 0.001, -0.003, 0.002])
QB = np.array([0.006, -0.001, 0.004, 0.003, -0.002, 0.001])


def test_a_valid_trajectory_passes_and_each_perturbation_is_rejected():
    traj = straight_trajectory(QA, QB)
    tips = traj[:, 7:10]
    assert hc.check(traj, tips, None, tube=0.001)["violations"] == []

    bent = traj.copy()
    bent[2, 1:7] += 0.002                      # a row off the path
    bent[2, 7:10] = hc.tip(bent[2, 1:7])[0]
    assert any("target polyline" in v for v in hc.check(bent, tips, tube=0.001)["violations"])

    stale = traj.copy()
    stale[1, 8] += 1e-4                        # x,y,z columns not the row's FK
    assert any("FK" in v for v in hc.check(stale)["violations"])

    fast = traj.copy()
    fast[1:, 0] *= 0.5                         # faster than V_th
    assert any("V_th" in v for v in hc.check(fast)["violations"])

    back = traj.copy()
    back[3, 0] = back[2, 0]                    # time not increasing
    assert any("increasing" in v for v in hc.check(back)["violations"])

    out = straight_trajectory(QA, np.array([0.015, 0.006, 0, 0, 0, 0]))
    assert any("bound" in v for v in hc.check(out)["violations"])


def test_clearance_checks_the_motions_not_only_the_rows():
    # a sphere touching the backbone only between two rows (at half the motion)
    traj = straight_trajectory(QA, QB, rows=2)
    mid = hc.backbone(((QA + QB) / 2)[None], 16)[0, 40]
    radius = 0.01
    normal = np.cross(hc.tip(QB)[0] - hc.tip(QA)[0], [0, 0, 1.0])
    normal /= np.linalg.norm(normal)
    sphere = np.array([[*(mid + normal * (radius + hc.BODY_RADIUS_M + 0.005)), radius]])
    rows_only = min(hc.arc_distance(traj[:, 1:7], sphere[0, :3]).min(1)) - radius - hc.BODY_RADIUS_M
    res = hc.check(traj, spheres=sphere, margin=0.0)
    assert res["min_clearance_m"] <= rows_only
    assert res["violations"] == []
    # a margin larger than the clearance is rejected; a smaller one passes
    assert hc.check(traj, spheres=sphere, margin=res["min_clearance_m"] + 0.001)["violations"]
    assert not hc.check(traj, spheres=sphere, margin=res["min_clearance_m"] - 0.001)["violations"]


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    cli = os.environ.get("CONTINUUM_CLI")
    if not cli or not os.path.exists(cli):
        pytest.skip("CONTINUUM_CLI (the continuum-plan binary) not given")
    d = tmp_path_factory.mktemp("heldout")
    wp = d / "wp.csv"
    wp.write_text("x,y,z\n0.25,-0.05,0.65\n0.25,0.05,0.65\n0.2,0.05,0.7\n")
    ob = d / "ob.csv"
    ob.write_text("x,y,z,radius\n0.32,0,0.62,0.02\n")
    out = d / "t.csv"
    p = subprocess.run([cli, "trace", "--waypoints", str(wp), "--obstacles", str(ob),
                        "--reach-samples", "200000", "--threads", "1", "--out", str(out), "--json"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    js = json.loads(p.stdout)
    return (hc.read_csv(str(out), hc.HEADER), hc.read_csv(str(wp), ["x", "y", "z"]),
            hc.read_csv(str(ob), ["x", "y", "z", "radius"]), js)


def test_a_planned_trajectory_passes_and_a_perturbed_one_fails(planned):
    traj, wp, ob, js = planned
    res = hc.check(traj, wp, ob, 0.01, js["tube_radius_m"])
    assert res["violations"] == [], res
    assert abs(res["max_target_deviation_m"] - js["max_target_deviation_m"]) < 1e-4
    worse = traj.copy()
    worse[len(traj) // 2, 1:7] *= 1.5
    worse[:, 7:10] = hc.tip(worse[:, 1:7])
    assert hc.check(worse, wp, ob, 0.01, js["tube_radius_m"])["violations"]
    # the clearance measured plus 1 mm as the margin: rejected
    assert hc.check(traj, wp, ob, res["min_clearance_m"] + 0.0011, js["tube_radius_m"])["violations"]


def test_a_waypoint_whose_cube_is_blocked_is_named_so(tmp_path):
    """Held-out finding: a waypoint 6 mm clear of the grown sphere (body radius + margin) is
    refused because its cube touches it; the reason says so instead of placing the waypoint
    inside the obstacle."""
    cli = os.environ.get("CONTINUUM_CLI")
    if not cli or not os.path.exists(cli):
        pytest.skip("CONTINUUM_CLI (the continuum-plan binary) not given")
    wp = tmp_path / "wp.csv"
    wp.write_text("x,y,z\n0.2501,0.0049,0.6549\n0.2501,0.0449,0.6549\n")
    # 0.02 radius + 0.02 body + 0.01 margin + 0.006: the waypoint is outside the grown sphere,
    # its cube [0.25, 0.26) x ... is not
    ob = tmp_path / "ob.csv"
    ob.write_text("x,y,z,radius\n0.3061,0.0049,0.6549,0.02\n")
    out = tmp_path / "t.csv"
    p = subprocess.run([cli, "trace", "--waypoints", str(wp), "--obstacles", str(ob),
                        "--reach-samples", "200000", "--threads", "1", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 3
    assert "waypoint_in_obstacle" in p.stderr and "blocked cube" in p.stderr, p.stderr
    assert not out.exists()

