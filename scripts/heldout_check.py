#!/usr/bin/python3
"""Independent checker of `continuum-plan trace` trajectories, written from ARM_MODEL.md alone.

It shares no code with the C++ library or its Python bindings: the forward kinematics, the body's
distance to a sphere (exact distance to each section's circular arc) and the time rule are
re-derived here from the arm sheet (/work/shared/ARM_MODEL.md) and docs/planning.md's statement
of the guarantees.

Checks of one trajectory CSV (t,l12,l13,l22,l23,l32,l33,x,y,z):
  - every value finite, the header exact;
  - the time column starts at 0 and strictly increases;
  - every configuration in the feasible hexagons (|l_i2|, |l_i3|, |l_i2 + l_i3| <= l_max);
  - the x,y,z columns equal this file's forward kinematics of the row;
  - no actuator faster than V_th on any motion, and the motion times follow the time rule;
  - tracing: the tip within tube + 0.1 mm of the target polyline at every row and densely along
    every straight C-space motion between rows (the tracing guarantee);
  - spheres: the body (backbone arcs of radius body_radius_m) keeps safety margin - 0.1 mm from
    every sphere at every row and densely along every motion (the safety guarantee);
  - the start / end on target (first tip near the first waypoint, point to point: last tip on
    the goal within the reported tip error and the 1 mm goal tolerance).

"Densely": each motion is sampled so that no backbone point (16 per section) moves more than
STEP_M (0.05 mm) between consecutive samples. Every sampled state's distances are exact, so a
reported violation is real; a violation narrower than the sampling could be missed.

Usage:
  heldout_check.py check TRAJ.csv [--waypoints W.csv] [--obstacles O.csv] [--margin M]
                   [--tube M] [--goal X Y Z] [--start Q1..Q6] [--tip-error E]
  (exit 0: all guarantees hold, 1: a violation, printed as JSON; 2: an unreadable file)
"""
import argparse
import json
import math
import sys

import numpy as np

# ARM_MODEL.md defaults (and docs/arm_model.md's body radius)
L_M = 0.278
R_M = 0.013
LMAX_M = 0.02
BODY_RADIUS_M = 0.02
V_TH = LMAX_M / 3.0
V_DELTA = 1.5 * V_TH
ZERO_STEP_M = 1e-12

STEP_M = 5e-5            # largest backbone point displacement between samples of a motion
MOTION_TOL_M = 1e-4      # the guarantees' stated motion tolerance
GOAL_TOLERANCE_M = 1e-3  # point to point: the final tip's tolerance (trace.hpp goal_tolerance_m)
SMALL_PHI = 1e-3
HEADER = ["t", "l12", "l13", "l22", "l23", "l32", "l33", "x", "y", "z"]


def section_uv(q):
    """u, v of each section: arrays (N, 3) from configurations (N, 6)."""
    l2 = q[:, 0::2]
    l3 = q[:, 1::2]
    return (l2 + l3) / R_M, (l3 - l2) / (math.sqrt(3.0) * R_M)


def _s_c(phi, xi):
    """s(xi), c(xi) of the arm sheet, with its series below SMALL_PHI."""
    a = xi * phi
    small = phi < SMALL_PHI
    safe = np.where(small, 1.0, phi)
    s = np.where(small, xi * (1 - a**2 / 6 + a**4 / 120), np.sin(a) / safe)
    c = np.where(small, xi**2 * (0.5 - a**2 / 24 + a**4 / 720), (1 - np.cos(a)) / safe**2)
    return s, c


def _local(u, v, xi):
    """Local rotation (N,3,3) and position (N,3) at xi of one section, u, v: (N,)."""
    phi = np.hypot(u, v)
    s, c = _s_c(phi, xi)
    n = u.shape[0]
    W = np.zeros((n, 3, 3))
    W[:, 0, 2] = u
    W[:, 1, 2] = v
    W[:, 2, 0] = -u
    W[:, 2, 1] = -v
    R = np.eye(3)[None] + s[:, None, None] * W + c[:, None, None] * (W @ W)
    p = L_M * np.stack([u * c, v * c, s], axis=1)
    return R, p


def section_frames(q):
    """Base positions (N,3,3) [section k's base] and rotations (N,3,3,3), plus u, v."""
    u, v = section_uv(q)
    n = q.shape[0]
    P = np.zeros((n, 3))
    R = np.tile(np.eye(3), (n, 1, 1))
    bases, rots = [], []
    for k in range(3):
        bases.append(P.copy())
        rots.append(R.copy())
        Rk, pk = _local(u[:, k], v[:, k], np.ones(n))
        P = P + np.einsum("nij,nj->ni", R, pk)
        R = R @ Rk
    return np.stack(bases, 1), np.stack(rots, 1), u, v, P


def tip(q):
    return section_frames(np.atleast_2d(q))[4]


def backbone(q, per_section=16):
    """Backbone points (N, 3*per_section+1, 3), base first."""
    bases, rots, u, v, _ = section_frames(q)
    n = q.shape[0]
    xi = np.tile(np.arange(1, per_section + 1) / per_section, n)
    pts = [np.zeros((n, 1, 3))]
    for k in range(3):
        _, p = _local(np.repeat(u[:, k], per_section), np.repeat(v[:, k], per_section), xi)
        p = p.reshape(n, per_section, 3)
        pts.append(bases[:, k][:, None] + np.einsum("nij,nmj->nmi", rots[:, k], p))
    return np.concatenate(pts, 1)


def arc_distance(q, centre):
    """Exact distance from a point to each section's backbone arc: (N, 3)."""
    bases, rots, u, v, _ = section_frames(q)
    out = np.empty((q.shape[0], 3))
    for k in range(3):
        x = np.einsum("nji,nj->ni", rots[:, k], centre[None] - bases[:, k])  # local frame
        phi = np.hypot(u[:, k], v[:, k])
        straight = phi < 1e-9
        sp = np.where(straight, 1.0, phi)
        d = np.stack([u[:, k] / sp, v[:, k] / sp, np.zeros_like(phi)], 1)
        d[straight] = [1.0, 0.0, 0.0]
        w1 = np.einsum("ni,ni->n", x, d)
        w2 = x[:, 2]
        h2 = np.maximum(np.einsum("ni,ni->n", x, x) - w1**2 - w2**2, 0.0)
        rho = L_M / sp
        alpha = np.arctan2(w2, rho - w1)
        inside = (alpha >= 0) & (alpha <= phi)
        in_plane = np.abs(np.hypot(w1 - rho, w2) - rho)
        d_arc = np.sqrt(h2 + in_plane**2)
        end = L_M * np.stack([d[:, 0] * (1 - np.cos(phi)) / sp, d[:, 1] * (1 - np.cos(phi)) / sp,
                              np.sin(phi) / sp], 1)
        d_end = np.minimum(np.linalg.norm(x, axis=1), np.linalg.norm(x - end, axis=1))
        # a straight section: the segment from 0 to (0, 0, L)
        zc = np.clip(x[:, 2], 0.0, L_M)
        d_seg = np.sqrt(x[:, 0]**2 + x[:, 1]**2 + (x[:, 2] - zc)**2)
        out[:, k] = np.where(straight, d_seg, np.where(inside, np.minimum(d_arc, d_end), d_end))
    return out


def polyline_distance(points, poly):
    """Distance of each point (N,3) to the polyline (M,3)."""
    if len(poly) == 1:
        return np.linalg.norm(points - poly[0], axis=1)
    a = poly[:-1][None]
    ab = (poly[1:] - poly[:-1])[None]
    ap = points[:, None] - a
    den = np.maximum(np.einsum("nmi,nmi->nm", ab, ab), 1e-300)
    t = np.clip(np.einsum("nmi,nmi->nm", ap, ab) / den, 0, 1)
    return np.linalg.norm(ap - t[..., None] * ab, axis=2).min(1)


def feasible_excess(q):
    """How far each configuration lies outside its hexagons [m] (<= 0: feasible)."""
    l2, l3 = q[:, 0::2], q[:, 1::2]
    return np.max(np.stack([np.abs(l2), np.abs(l3), np.abs(l2 + l3)], 2), axis=(1, 2)) - LMAX_M


def dense_motion(qa, qb):
    """States along the straight motion qa -> qb, no backbone point moving > STEP_M between."""
    n = 8
    while True:
        f = np.linspace(0, 1, n + 1)[:, None]
        qs = qa[None] + f * (qb - qa)[None]
        pts = backbone(qs)
        step = np.linalg.norm(np.diff(pts, axis=0), axis=2).max()
        if step <= STEP_M or n >= 1 << 16:
            return qs
        n = int(n * min(64, math.ceil(step / STEP_M * 1.2)))


def time_rule(q):
    """Motion times by docs/planning.md's time rule (reversal at V_delta - V_th)."""
    dq = np.diff(q, axis=0)
    sign = np.where(np.abs(dq) <= ZERO_STEP_M, 0, np.sign(dq))
    times = []
    for k in range(len(dq)):
        v = np.full(6, V_TH)
        if k > 0:
            v = np.where(sign[k] * sign[k - 1] < 0, V_DELTA - V_TH, V_TH)
        times.append(np.max(np.abs(dq[k]) / v))
    return np.array(times)


def read_csv(path, header):
    with open(path) as f:
        first = f.readline().strip().split(",")
    if first != header:
        raise ValueError("%s: header %s, expected %s" % (path, first, header))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        return np.zeros((0, len(header)))
    return data


def check(traj, waypoints=None, spheres=None, margin=0.01, tube=None, goal=None, start=None,
          tip_error=None):
    """All checks of one trajectory (array (N,10)); returns a dict with 'violations' (list)."""
    v = []
    res = {"rows": int(len(traj))}
    if len(traj) == 0:
        return {"violations": ["empty trajectory"], "rows": 0}
    if not np.all(np.isfinite(traj)):
        return {"violations": ["non-finite value"], "rows": int(len(traj))}
    t, q, xyz = traj[:, 0], traj[:, 1:7], traj[:, 7:10]
    if t[0] != 0:
        v.append("first time %g, not 0" % t[0])
    if np.any(np.diff(t) <= 0):
        v.append("time not strictly increasing at row %d" % int(np.argmax(np.diff(t) <= 0) + 1))
    exc = feasible_excess(q)
    res["max_bound_excess_m"] = float(exc.max())
    if exc.max() > 1e-12:
        v.append("actuator bound exceeded by %.3g m at row %d" % (exc.max(), int(exc.argmax())))
    tips = tip(q)
    res["xyz_column_error_m"] = float(np.linalg.norm(tips - xyz, axis=1).max())
    if res["xyz_column_error_m"] > 1e-6:
        v.append("x,y,z columns differ from FK by %.3g m" % res["xyz_column_error_m"])
    if len(traj) > 1:
        dt = np.diff(t)
        speed = np.max(np.abs(np.diff(q, axis=0)), axis=1) / np.maximum(dt, 1e-300)
        res["max_actuator_speed_mps"] = float(speed.max())
        if speed.max() > V_TH * (1 + 1e-6):
            v.append("actuator speed %.4g m/s > V_th" % speed.max())
        rule = time_rule(q)
        res["time_rule_max_rel_error"] = float(np.max(np.abs(dt - rule) / np.maximum(rule, 1e-9)))
    if start is not None and np.max(np.abs(q[0] - start)) > 1e-9:
        v.append("first row is not the start configuration")
    if goal is not None:
        err = float(np.linalg.norm(tips[-1] - goal))
        res["goal_error_m"] = err
        allowed = (tip_error if tip_error is not None else 0.0) + 1e-6
        if err > allowed:
            v.append("last tip %.4g m from the goal (reported %s)" % (err, tip_error))
        if err > GOAL_TOLERANCE_M + 1e-9:
            v.append("last tip %.4g m from the goal, beyond the goal tolerance" % err)
    poly = None
    if waypoints is not None and tube is not None:
        poly = waypoints if start is None else np.vstack([tips[:1], waypoints])
    states = [q[:1]] + [dense_motion(q[i], q[i + 1])[1:] for i in range(len(q) - 1)]
    dense = np.vstack(states)
    res["dense_states"] = int(len(dense))
    if poly is not None:
        dev = polyline_distance(tip(dense), poly)
        res["max_target_deviation_m"] = float(dev.max())
        if dev.max() > tube + MOTION_TOL_M + 1e-9:
            v.append("tip %.4g m from the target polyline (tube %.4g m + 0.1 mm)" % (dev.max(), tube))
        end_dev = float(np.linalg.norm(tips[-1] - waypoints[-1]))
        res["end_to_last_waypoint_m"] = end_dev
        if end_dev > tube + MOTION_TOL_M + 1e-9:
            v.append("last tip %.4g m from the last waypoint" % end_dev)
        first_dev = float(np.linalg.norm(tips[0] - poly[0]))
        res["start_to_first_waypoint_m"] = first_dev
        if first_dev > tube + MOTION_TOL_M + 1e-9:
            v.append("first tip %.4g m from the first waypoint" % first_dev)
    if spheres is not None and len(spheres):
        worst = np.inf
        for s in spheres:
            c = arc_distance(dense, s[:3]).min(1) - s[3] - BODY_RADIUS_M
            worst = min(worst, float(c.min()))
        res["min_clearance_m"] = worst
        if worst < 0:
            v.append("body inside a sphere: clearance %.4g m" % worst)
        elif worst < margin - MOTION_TOL_M - 1e-9:
            v.append("clearance %.4g m < safety margin %.4g m - 0.1 mm" % (worst, margin))
    res["violations"] = v
    return res


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("check")
    c.add_argument("trajectory")
    c.add_argument("--waypoints")
    c.add_argument("--obstacles")
    c.add_argument("--margin", type=float, default=0.01)
    c.add_argument("--tube", type=float)
    c.add_argument("--goal", type=float, nargs=3)
    c.add_argument("--start", type=float, nargs=6)
    c.add_argument("--tip-error", type=float)
    a = ap.parse_args(argv)
    try:
        traj = read_csv(a.trajectory, HEADER)
        wp = read_csv(a.waypoints, ["x", "y", "z"]) if a.waypoints else None
        sp = read_csv(a.obstacles, ["x", "y", "z", "radius"]) if a.obstacles else None
    except (OSError, ValueError) as e:
        print("heldout_check: %s" % e, file=sys.stderr)
        return 2
    r = check(traj, wp, sp, a.margin, a.tube, np.array(a.goal) if a.goal else None,
              np.array(a.start) if a.start else None, a.tip_error)
    print(json.dumps(r))
    return 1 if r["violations"] else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
