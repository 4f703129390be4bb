#!/usr/bin/env python3
"""BF sweep: samples per coordinate (m), joining neighbourhood (W) and cube size, against IK-Seq.

For every (m, cube size) it measures how far one C-grid step moves the tip (median and 90th
percentile over random grid configurations and coordinates, by `continuum-plan fk`), and for
every W it plans the chosen scenarios with BF (`trace --planner bf`) and validates the result
(`validate`, the PI-in-charge validation of docs/dynamics.md); IK-Seq is planned and validated
at the same cube size as the reference. Prints a markdown table and writes it with a CSV.

    scripts/bf_sweep.py [--build build] [--out results/bf_sweep] [--samples 21,31]
                        [--cubes 0.01,0.03,0.05] [--neighbourhoods 1,2,3]
                        [--scenarios small-circle-1,large-circle-1]

BF tables are cached in OUT (m = 31 is 1.5 GB per cube size). Exit 2 on bad arguments.
"""
import argparse
import csv
import json
import math
import os
import random
import subprocess
import sys
import time


def run(cmd):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr, time.time() - t0


def tip(cli, q):
    rc, out, err, _ = run([cli, "fk", *[repr(x) for x in q], "--json"])
    if rc != 0:
        raise RuntimeError("fk failed: " + err.strip())
    return json.loads(out)["tip"]


def feasible(q, lmax):
    for i in range(3):
        a, b = q[2 * i], q[2 * i + 1]
        if abs(a) > lmax + 1e-12 or abs(b) > lmax + 1e-12 or abs(a + b) > lmax + 1e-12:
            return False
    return True


def grid_step_tip_motion(cli, m, lmax=0.02, count=40, seed=1):
    """Tip displacement [m] of one grid step on one coordinate, at random grid configurations."""
    rng = random.Random(seed)
    step = 2 * lmax / (m - 1)
    values = [lmax * (2 * a / (m - 1) - 1) for a in range(m)]
    moves = []
    while len(moves) < count:
        q = [rng.choice(values) for _ in range(6)]
        if not feasible(q, lmax):
            continue
        j = rng.randrange(6)
        q2 = list(q)
        q2[j] += step if rng.random() < 0.5 else -step
        if not feasible(q2, lmax):
            continue
        a, b = tip(cli, q), tip(cli, q2)
        moves.append(math.dist(a, b))
    moves.sort()
    return moves[len(moves) // 2], moves[int(0.9 * (len(moves) - 1))]


def plan_and_validate(cli, out, scenario, planner, cube, extra, tag=""):
    traj = os.path.join(out, "traj_%s_%s_c%s%s.csv" % (scenario, planner, cube, tag))
    reach = os.path.join(out, "reach_c%s.bin" % cube)
    rc, so, se, dt = run([cli, "trace", "--scenario", scenario, "--planner", planner,
                          "--cube-size", str(cube), "--reach-cache", reach, "--out", traj,
                          "--json", *extra])
    if rc == 3:
        return {"status": "Failure", "reason": se.strip()[:120], "plan_s": dt}
    if rc != 0:
        raise RuntimeError("trace failed (%d): %s" % (rc, se.strip()))
    t = json.loads(so)
    rc, vo, ve, _ = run([cli, "validate", traj, "--json"])
    if rc not in (0, 4):
        raise RuntimeError("validate failed (%d): %s" % (rc, ve.strip()))
    v = json.loads(vo)
    return {"status": v["verdict"], "cubes": t.get("cubes"), "planned_s": t.get("cost_s"),
            "validated_s": v["duration_s"] if v["verdict"] == "pass" else None,
            "plan_s": t.get("planning_time_s", dt)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="results/bf_sweep")
    ap.add_argument("--samples", default="21,31")
    ap.add_argument("--cubes", default="0.01,0.03,0.05")
    ap.add_argument("--neighbourhoods", default="1,2,3")
    ap.add_argument("--scenarios", default="small-circle-1,large-circle-1")
    a = ap.parse_args()
    try:
        samples = [int(x) for x in a.samples.split(",")]
        cubes = [float(x) for x in a.cubes.split(",")]
        hoods = [int(x) for x in a.neighbourhoods.split(",")]
    except ValueError as e:
        print("bf_sweep.py: bad list: %s" % e, file=sys.stderr)
        return 2
    if any(m < 2 or m > 46 for m in samples) or any(c <= 0 for c in cubes) or \
            any(w < 1 or w > 8 for w in hoods):
        print("bf_sweep.py: samples in [2, 46], cubes > 0, neighbourhoods in [1, 8]", file=sys.stderr)
        return 2
    cli = os.path.join(a.build, "continuum-plan")
    if not os.access(cli, os.X_OK):
        print("bf_sweep.py: %s not built" % cli, file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    scenarios = a.scenarios.split(",")
    rows = []
    ik = {}
    for cube in cubes:
        for s in scenarios:
            ik[(s, cube)] = plan_and_validate(cli, a.out, s, "ik-seq", cube, [])
            print("ik-seq", s, cube, ik[(s, cube)], file=sys.stderr, flush=True)
    for m in samples:
        med, p90 = grid_step_tip_motion(cli, m)
        for cube in cubes:
            lut = os.path.join(a.out, "lut_m%d_c%s.bin" % (m, cube))
            for w in hoods:
                for s in scenarios:
                    r = plan_and_validate(cli, a.out, s, "bf", cube,
                                          ["--lut", lut, "--lut-samples", str(m),
                                           "--bf-neighbourhood", str(w)],
                                          "_m%d_W%d" % (m, w))
                    ref = ik[(s, cube)]
                    row = {"scenario": s, "m": m, "cube_m": cube, "W": w,
                           "step_tip_median_m": med, "step_tip_p90_m": p90,
                           "step_over_cube": med / cube, "bf_status": r["status"],
                           "bf_planned_s": r.get("planned_s"), "bf_validated_s": r.get("validated_s"),
                           "ik_seq_status": ref["status"], "ik_seq_validated_s": ref.get("validated_s"),
                           "cubes": r.get("cubes") or ref.get("cubes")}
                    bv, iv = row["bf_validated_s"], row["ik_seq_validated_s"]
                    row["bf_over_ik_seq"] = bv / iv if bv and iv else None
                    rows.append(row)
                    print(json.dumps(row), file=sys.stderr, flush=True)
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    def fmt(x, d=2):
        return "-" if x is None else ("%.*f" % (d, x))

    lines = ["| scenario | m | cube (m) | W | tip per grid step, median / p90 (mm) | step / cube "
             "| BF | BF validated (s) | IK-Seq validated (s) | BF / IK-Seq |",
             "| --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |"]
    for r in rows:
        lines.append("| %s | %d | %.2f | %d | %.1f / %.1f | %.2f | %s | %s | %s | %s |" % (
            r["scenario"], r["m"], r["cube_m"], r["W"], 1000 * r["step_tip_median_m"],
            1000 * r["step_tip_p90_m"], r["step_over_cube"], r["bf_status"],
            fmt(r["bf_validated_s"]),
            fmt(r["ik_seq_validated_s"]) if r["ik_seq_validated_s"] else r["ik_seq_status"],
            fmt(r["bf_over_ik_seq"])))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "sweep.md"), "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
