#!/usr/bin/python3
"""Seeded random held-out cases for `continuum-plan trace`, each planned result checked by the
independent checker (scripts/heldout_check.py).

Kinds: large circles, ellipses, figure-8s, polygons and helices near the rim of the reachable
workspace; shapes crossing the arm's axis (x = y = 0), in tilted planes; the same with spheres
placed near the path; random point-to-point problems with spheres (start / goal the tips of
random feasible configurations, with and without --start). Reachability is sampled with the
checker's own forward kinematics (1 cm cubes holding a sampled tip); a waypoint is "at the rim"
when its cube touches a cube that holds none.

Usage: heldout_cases.py BUILD/continuum-plan WORKDIR [--seed S] [--only KIND] [--bf N]
                        [--timeout S] [--limit N]
Prints one JSON line per case and a table of the results by kind.
"""
import argparse
import collections
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import heldout_check as hc  # noqa: E402

CUBE_M = 0.01
STEP_M = 0.005


def random_feasible(rng, n, scale=1.0):
    """n configurations uniform in the hexagons (rejection), scaled by `scale`."""
    out = []
    while len(out) < n:
        q = rng.uniform(-hc.LMAX_M, hc.LMAX_M, (4 * n, 6))
        q = q[hc.feasible_excess(q) <= 0] * scale
        out.extend(q)
    return np.array(out[:n])


class Reach:
    """Sampled reachable workspace of the tip (the checker's FK): a point is reachable when a
    sampled tip lies within REACH_TOL_M of it, at the rim when one of the six points RIM_PROBE_M
    away along the axes has no sampled tip within RIM_GAP_M."""
    REACH_TOL_M = 0.012
    RIM_PROBE_M = 0.05
    RIM_GAP_M = 0.025

    def __init__(self, rng, samples=1500000):
        from scipy.spatial import cKDTree
        q = np.vstack([random_feasible(rng, samples), self._boundary(rng, samples // 2)])
        self.tips = hc.tip(q)
        self.tree = cKDTree(self.tips)

    @staticmethod
    def _boundary(rng, n):
        """Configurations with every section near its hexagon's boundary (the most bent)."""
        q = random_feasible(rng, n)
        l2, l3 = q[:, 0::2], q[:, 1::2]
        m = np.max(np.stack([np.abs(l2), np.abs(l3), np.abs(l2 + l3)], 2), axis=2)
        s = rng.uniform(0.9, 1.0, m.shape) * hc.LMAX_M / np.maximum(m, 1e-12)
        q[:, 0::2] *= s
        q[:, 1::2] *= s
        return q

    def reachable(self, pts):
        return self.tree.query(pts, distance_upper_bound=self.REACH_TOL_M)[0] < np.inf

    def rim_fraction(self, pts):
        probes = np.vstack([pts + self.RIM_PROBE_M * d for d in np.vstack([np.eye(3), -np.eye(3)])])
        empty = self.tree.query(probes, distance_upper_bound=self.RIM_GAP_M)[0] == np.inf
        return float(np.mean(empty.reshape(6, -1).any(0)))


def rotation(rng, tilt_max=math.pi):
    """A random rotation whose z axis is at most tilt_max from +z."""
    yaw, tilt, roll = rng.uniform(0, 2 * math.pi), rng.uniform(0, tilt_max), rng.uniform(0, 2 * math.pi)
    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, math.cos(tilt), -math.sin(tilt)], [0, math.sin(tilt), math.cos(tilt)]])
    return rz(yaw) @ rx @ rz(roll)


def densify(pts, closed):
    pts = np.vstack([pts, pts[:1]]) if closed else pts
    out = [pts[0]]
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, int(math.ceil(np.linalg.norm(b - a) / STEP_M)))
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return np.array(out)


def shape_points(kind, rng, size):
    """Local (planar, z = 0 except the helix) points of a shape of the given size [m]."""
    t = np.linspace(0, 2 * math.pi, 400, endpoint=False)
    if kind == "circle":
        return densify(np.stack([size * np.cos(t), size * np.sin(t), 0 * t], 1), True)
    if kind == "ellipse":
        b = size * rng.uniform(0.3, 0.7)
        return densify(np.stack([size * np.cos(t), b * np.sin(t), 0 * t], 1), True)
    if kind == "figure-8":
        return densify(np.stack([size * np.sin(t), size * np.sin(t) * np.cos(t), 0 * t], 1), True)
    if kind == "polygon":
        k = int(rng.integers(3, 8))
        a = np.arange(k) * 2 * math.pi / k + rng.uniform(0, 1)
        return densify(np.stack([size * np.cos(a), size * np.sin(a), 0 * a], 1), True)
    if kind == "helix":
        s = np.linspace(0, 4 * math.pi, 800)
        pitch = rng.uniform(0.02, 0.06)
        return densify(np.stack([size * np.cos(s), size * np.sin(s), pitch * s / (2 * math.pi)], 1), False)
    raise ValueError(kind)


def make_shape(rng, reach, kind, family):
    """Waypoints of one shape of the family 'rim' or 'axis', all in sampled-reachable cubes."""
    for _ in range(200):
        size = rng.uniform(0.12, 0.3)
        R = rotation(rng)
        centre = reach.tips[rng.integers(len(reach.tips))]
        pts = shape_points(kind, rng, size if family == "rim" else rng.uniform(0.08, 0.3)) @ R.T
        if family == "rim":
            pts = pts + centre
        else:  # across the arm's axis: a random point of the shape moved onto x = y = 0
            on_axis = np.array([rng.normal(0, 0.002), rng.normal(0, 0.002), rng.uniform(0.45, 0.8)])
            pts = pts - pts[rng.integers(len(pts))] + on_axis
        if not reach.reachable(pts).all():
            continue
        xy = np.hypot(pts[:, 0], pts[:, 1])
        if family == "rim" and reach.rim_fraction(pts) < 0.2:
            continue
        if family == "axis" and not (xy.min() < 0.01 and xy.max() > 0.05):
            continue
        return pts, size
    return None, None


def spheres_near(rng, path, count, margin):
    """Spheres beside the path: every path point's cube stays clear of the sphere grown by the
    body radius and the margin (the centre farther than that + a cube diagonal from every path
    point: a point may sit in its cube's corner), at most 4 cm more from a random path point."""
    out = []
    clear = hc.BODY_RADIUS_M + margin + CUBE_M * math.sqrt(3) + 0.001
    for _ in range(50 * count):
        if len(out) == count:
            break
        p = path[rng.integers(len(path))]
        r = rng.uniform(0.015, 0.05)
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        c = p + (r + clear + rng.uniform(0.001, 0.04)) * d
        if np.min(np.linalg.norm(path - c, axis=1)) > r + clear:
            out.append([*c, r])
    return np.array(out).reshape(-1, 4)


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")


def run_case(args, case, workdir):
    name = case["name"]
    wp = os.path.join(workdir, name + "_wp.csv")
    out = os.path.join(workdir, name + ".csv")
    write_csv(wp, ["x", "y", "z"], case["waypoints"])
    cmd = ["nice", args.binary, "trace", "--waypoints", wp, "--out", out, "--json", "--threads", "1",
           "--planner", case["planner"], "--seed", str(case["seed"]),
           "--reach-cache", os.path.join(workdir, "reach.bin")]
    spheres = case.get("spheres")
    if spheres is not None and len(spheres):
        ob = os.path.join(workdir, name + "_ob.csv")
        write_csv(ob, ["x", "y", "z", "radius"], spheres)
        cmd += ["--obstacles", ob]
    if case.get("p2p"):
        cmd += ["--point-to-point"]
    if case.get("start") is not None:
        cmd += ["--start"] + [repr(float(x)) for x in case["start"]]
    if case["planner"] == "bf":
        cmd += ["--lut-samples", str(args.bf), "--lut", os.path.join(workdir, "lut%d.bin" % args.bf)]
    if os.path.exists(out):
        os.remove(out)
    rec = {"name": name, "kind": case["kind"], "planner": case["planner"], "cmd": " ".join(cmd[1:])}
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        rec["class"] = "hang"
        return rec
    rec["rc"] = p.returncode
    rec["stderr"] = p.stderr.strip()[-300:]
    try:
        js = json.loads(p.stdout) if p.stdout.strip() else {}
    except ValueError:
        js = {}
    rec["outcome"] = js.get("outcome")
    if p.returncode == 0:
        if not os.path.exists(out):
            rec["class"] = "exit 0 without output"
            return rec
        traj = hc.read_csv(out, hc.HEADER)
        tube = js.get("tube_radius_m") or None
        goal = case["waypoints"][-1] if case.get("p2p") else None
        res = hc.check(traj, None if case.get("p2p") else case["waypoints"], spheres, 0.01,
                       None if case.get("p2p") else tube, goal, case.get("start"),
                       js.get("tip_error_m") if case.get("p2p") else None)
        rec["check"] = res
        rec["duration_s"] = float(traj[-1, 0])
        rec["planning_time_s"] = js.get("planning_time_s")
        rec["cli_deviation_m"] = js.get("max_target_deviation_m")
        rec["class"] = "violation" if res["violations"] else "planned"
    elif p.returncode == 3:
        ok = "no path (" in p.stderr and not os.path.exists(out)
        rec["class"] = "no path" if ok else "no path, unclear (no reason or output left)"
    elif p.returncode == 2:
        rec["class"] = "refused (exit 2)"
    elif p.returncode < 0 or p.returncode == 1:
        rec["class"] = "crash (rc %d)" % p.returncode
    else:
        rec["class"] = "exit %d" % p.returncode
    return rec


def build_cases(rng, reach, bf_count, shapes_too=True):
    cases = []
    planners = ["ik-seq", "ik-global"]
    shapes = ["circle", "ellipse", "figure-8", "polygon", "helix"]
    k = 0
    for family, per in (("rim", 3), ("axis", 2)) if shapes_too else ():
        for kind in shapes:
            for i in range(per):
                pts, size = make_shape(rng, reach, kind, family)
                if pts is None:
                    continue
                for with_spheres in (False, True):
                    c = {"name": "%s-%s-%d%s" % (family, kind, i, "-spheres" if with_spheres else ""),
                         "kind": "%s %s%s" % (family, "shape", " + spheres" if with_spheres else ""),
                         "planner": planners[(k // 2) % 2], "seed": int(rng.integers(1, 1000)),
                         "waypoints": pts, "size_m": size}
                    if with_spheres:
                        c["spheres"] = spheres_near(rng, pts, int(rng.integers(1, 4)), 0.01)
                    cases.append(c)
                    k += 1
    for i in range(16):
        q = random_feasible(rng, 3)
        a, b = hc.tip(q[:2])
        pts = np.array([a, b])
        seg = a + np.linspace(0, 1, 50)[:, None] * (b - a)
        c = {"name": "p2p-%d" % i, "kind": "point to point + spheres" + (", --start" if i % 2 else ""),
             "planner": planners[(i // 2) % 2], "seed": int(rng.integers(1, 1000)), "waypoints": pts,
             "p2p": True, "spheres": spheres_near(rng, seg, int(rng.integers(1, 4)), 0.01)}
        if i % 2:
            c["start"] = q[0]
        cases.append(c)
    bf = [c for c in cases if not c.get("p2p")][:bf_count // 2] + [c for c in cases if c.get("p2p")][:bf_count - bf_count // 2]
    for c in bf:
        d = dict(c)
        d["name"] = c["name"] + "-bf"
        d["planner"] = "bf"
        cases.append(d)
    return cases


def main(argv):
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("workdir")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", help="only the cases whose name contains one of these (comma-separated)")
    ap.add_argument("--bf", type=int, default=11, help="BF table samples per coordinate (--lut-samples)")
    ap.add_argument("--bf-cases", type=int, default=6)
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--limit", type=int)
    ap.add_argument("--p2p-only", action="store_true", help="only the point-to-point cases")
    args = ap.parse_args(argv)
    os.makedirs(args.workdir, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    reach = Reach(rng)
    cases = build_cases(rng, reach, args.bf_cases, not args.p2p_only)
    if args.only:
        cases = [c for c in cases if any(o in c["name"] for o in args.only.split(","))]
    if args.limit:
        cases = cases[:args.limit]
    table = collections.defaultdict(collections.Counter)
    for c in cases:
        rec = run_case(args, c, args.workdir)
        print(json.dumps(rec), flush=True)
        table["%s [%s]" % (c["kind"], "bf" if c["planner"] == "bf" else "ik")][rec["class"]] += 1
    print("\n| kind | cases | results |\n| --- | ---: | --- |")
    for kind, cnt in sorted(table.items()):
        print("| %s | %d | %s |" % (kind, sum(cnt.values()), ", ".join("%s %d" % kv for kv in sorted(cnt.items()))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
