#!/usr/bin/env python3
"""Random traces and point-to-point cases for docs/retime.md: plan each with `trace`, retime it
with `retime`, print one JSON line per case (planned, uniform-stretch and retimed validated
durations, their ratio, the lag model's estimate).

Usage: scripts/retime_random_cases.py BUILD/continuum-plan WORKDIR SEED [FILTER]
"""
import json, random, subprocess, sys, time
import os
B = sys.argv[1]
D = os.path.join(sys.argv[2], "seed" + sys.argv[3])  # one folder per seed: runs may overlap
os.makedirs(D, exist_ok=True)
rng = random.Random(int(sys.argv[3]))
def run(args):
    p = subprocess.run(["nice", B] + args, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr
def tip():
    q = [rng.uniform(-0.009, 0.009) for _ in range(6)]
    rc, out, _ = run(["fk"] + [repr(x) for x in q] + ["--json"])
    return json.loads(out)["tip"]
cases = []
for i in range(4):
    a, b = tip(), tip()
    with open(f"{D}/wp{i}.csv", "w") as f:
        f.write("x,y,z\n%r,%r,%r\n%r,%r,%r\n" % (*a, *b))
    cases.append((f"p2p{i}", ["--waypoints", f"{D}/wp{i}.csv", "--point-to-point"], "ik-seq"))
run(["scenarios", "--write-obstacles", "obstacle-trial-1", f"{D}/spheres.csv"])
for i in range(4):
    cases.append((f"p2p{i}-spheres", ["--waypoints", f"{D}/wp{i}.csv", "--point-to-point", "--obstacles", f"{D}/spheres.csv"], "ik-seq"))
for i in range(4):
    c = [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.72, 0.8)]
    r = rng.uniform(0.03, 0.07)
    shape = rng.choice(["circle", "figure-8"])
    planner = rng.choice(["ik-seq", "ik-global"])
    cases.append((f"{shape}{i}", ["--shape", shape, "--centre"] + [repr(x) for x in c] + ["--size", repr(r)], planner))
if len(sys.argv) > 4: cases = [c for c in cases if sys.argv[4] in c[0]]
for name, args, planner in cases:
    rc, out, err = run(["trace"] + args + ["--planner", planner, "--threads", "1", "--reach-cache", os.path.join(sys.argv[2], "reach.bin"), "--out", f"{D}/{name}.csv", "--json"])
    if rc != 0:
        print(name, planner, "no plan", err.strip()[:80], flush=True); continue
    t0 = time.process_time()
    rc, out, err = run(["retime", f"{D}/{name}.csv", "--out", f"{D}/{name}.rt.csv", "--json"])
    if rc not in (0, 4):
        print(name, "retime error", err, flush=True); continue
    j = json.loads(out)
    u = j["input"]["duration_s"]; rt = j["retimed"]["duration_s"] if j["retimed"] else None
    print(json.dumps({"case": name, "planner": planner, "planned_s": j["input"]["planned_duration_s"], "uniform_s": u, "retimed_s": rt,
                      "ratio": (rt / u if (rt and u) else None), "estimate_s": j["estimate_s"], "simulations": j["simulations"]}), flush=True)
