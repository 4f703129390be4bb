#!/usr/bin/env python3
"""Turns a `continuum-plan reproduce` table.csv (one row per run) into the tables of
docs/results.md: validated times (mean ± sample sd over the seeds) beside the seed paper's
Tables I and II (quoted exactly), validated / planned, per-cube times, BF / IK ratios, the
robustness column, planned durations, deviations from the target and BF layer sizes.

    scripts/results_tables.py results/table.csv > tables.md
"""
import csv, sys, math, collections
if len(sys.argv) != 2:
    print("usage: results_tables.py TABLE.csv", file=sys.stderr)
    sys.exit(2)
try:
    rows = list(csv.DictReader(open(sys.argv[1])))
except OSError as e:
    print("results_tables.py: %s" % e, file=sys.stderr)
    sys.exit(2)
seed = {"small-circle-1":("24.46","16.08","23.67"),"small-circle-2":("13.81","11.01","12.90"),
"small-figure-8":("20.82","17.03","18.02"),"small-rotated-cube":("110.14","86.45","83.53"),
"large-circle-1":("148.96","64.59","64.52"),"large-circle-2":("DSF","68.37","67.19"),
"large-circle-3":("Failure","57.71","57.01"),"large-figure-8":("81.61","53.71","56.47"),
"large-rotated-cube":("245.34","116.78","131.64"),"obstacle-trial-1":("14.34","16.43","9.44"),
"obstacle-trial-2":("12.89","14.22","7.11")}
order = list(seed.keys()); P=["bf","ik-global","ik-seq"]
by = collections.defaultdict(list)
names = {}
for r in rows:
    by[(r["scenario"], r["planner"])].append(r); names[r["scenario"]] = (r["display_name"], r["group"])
def stats(rs, key="validated_duration_s"):
    v=[float(r[key]) for r in rs if r["status"]=="pass" and r[key]]
    return v
def cell(rs):
    v=stats(rs); n=len(rs)
    if not v:
        return "DSF" if any(r["status"]=="DSF" for r in rs) else "Failure"
    m=sum(v)/len(v); sd=math.sqrt(sum((x-m)**2 for x in v)/(len(v)-1)) if len(v)>1 else 0
    t="%.2f"%m + (" ± %.2f"%sd if n>1 else "")
    if len(v)<n: t+=" (%d/%d)"%(len(v),n)
    return t
def mean(rs,key):
    v=stats(rs,key); return sum(v)/len(v) if v else None
print("**Validated traversal time (s)**, here (mean ± sd over the seeds; BF one run) beside the seed's:\n")
print("| Scenario | BF | IK-Global | IK-Seq | seed BF | seed IK-Global | seed IK-Seq |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
g=None
titles={"small":"Table I, small shapes","large":"Table I, large shapes","obstacles":"Table II, obstacle trials"}
for s in order:
    if (s,"bf") not in by: continue
    if names[s][1]!=g: g=names[s][1]; print("| *%s* | | | | | | |"%titles[g])
    print("| %s | %s | %s | %s | %s | %s | %s |"%((names[s][0],)+tuple(cell(by[(s,p)]) for p in P)+seed[s]))
print()
if any(p == "ours-ik-seq" for (_, p) in by):
    print("**Table II, the project's own road** (\"ours\": Sequential-IK layers, time-optimal goal configuration, time-metric shortcut, detour searches; not a seed method), beside the seed column with the shortest validated time on the same trial (validated and planned s):\n")
    print("| Scenario | ours | ours planned | best seed column (here) | its planned | seed IK-Seq |")
    print("| --- | ---: | ---: | --- | ---: | ---: |")
    for s in order:
        if (s, "ours-ik-seq") not in by: continue
        o = by[(s, "ours-ik-seq")]
        plan = [float(r["planned_cost_s"]) for r in o if r["planned_cost_s"]]
        best = None
        for p in P:
            m = mean(by[(s, p)], "validated_duration_s")
            if m and (best is None or m < best[1]): best = (p, m)
        bp = [float(r["planned_cost_s"]) for r in by[(s, best[0])] if r["planned_cost_s"]] if best else []
        print("| %s | %s | %s | %s | %s | %s |" % (names[s][0], cell(o), "%.2f" % (sum(plan)/len(plan)) if plan else "Failure",
              ("%s %.2f" % (best[0], best[1])) if best else "-", "%.2f" % (sum(bp)/len(bp)) if bp else "-", seed[s][2]))
    print()
print("**Validated / planned, per-cube time (validated s / cubes), BF / IK ratios, and the robustness column** (first seed's trajectory validated against the mismatched plant; nominal in brackets):\n")
print("| Scenario | cubes | BF val/plan | IK-Global val/plan | IK-Seq val/plan | BF s/cube | IK-Global s/cube | IK-Seq s/cube | seed BF/IK-Seq | BF/IK-Seq here | BF/IK-Global here | BF mismatched | IK-Global mismatched | IK-Seq mismatched |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for s in order:
    if (s,"bf") not in by: continue
    cubes=int(float(by[(s,"ik-seq")][0]["cubes"]))
    out=[names[s][0], str(cubes)]
    for p in P:
        m=mean(by[(s,p)],"validated_over_planned"); out.append("%.2f"%m if m else "-")
    ms={}
    for p in P:
        m=mean(by[(s,p)],"validated_duration_s"); ms[p]=m; out.append("%.3f"%(m/cubes) if m else "-")
    sb=seed[s]
    try: out.append("%.2f"%(float(sb[0])/float(sb[2])))
    except: out.append(sb[0])
    out.append("%.2f"%(ms["bf"]/ms["ik-seq"]) if ms["bf"] and ms["ik-seq"] else "-")
    out.append("%.2f"%(ms["bf"]/ms["ik-global"]) if ms["bf"] and ms["ik-global"] else "-")
    for p in P:
        r0=[r for r in by[(s,p)] if r["robust_status"]]
        if not r0: out.append("-"); continue
        r0=r0[0]; out.append(("%.2f"%float(r0["robust_duration_s"]) if r0["robust_status"]=="pass" else "DSF")+" (%s)"%(("%.2f"%float(r0["validated_duration_s"])) if r0["status"]=="pass" else r0["status"]))
    print("| "+" | ".join(out)+" |")
print()
print("**Planned time-metric duration (s, mean), largest deviation of the simulated tip from the target shape (mm, mean over passing runs), of the planned trajectory at its rows and motions (Table I, mm, largest over the runs), BF neighbourhood and BF layer sizes (min / median):**\n")
print("| Scenario | BF planned | IK-Global planned | IK-Seq planned | BF dev mm | IK-Global dev mm | IK-Seq dev mm | BF planned dev mm | IK-Global planned dev mm | IK-Seq planned dev mm | BF W | BF layer min/median |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for s in order:
    if (s,"bf") not in by: continue
    out=[names[s][0]]
    for p in P:
        v=[float(r["planned_cost_s"]) for r in by[(s,p)] if r["planned_cost_s"]]
        out.append("%.2f"%(sum(v)/len(v)) if v else "Failure")
    for p in P:
        m=mean(by[(s,p)],"max_target_deviation_m"); out.append("%.1f"%(1000*m) if m else "-")
    for p in P:
        v=[float(r.get("planned_max_target_deviation_m") or -1) for r in by[(s,p)]]
        out.append("%.1f"%(1000*max(v)) if v and max(v)>=0 else "-")
    b=by[(s,"bf")][0]; out.append(b["bf_neighbourhood"] or "-"); out.append((b["layer_min"]+"/"+b["layer_median"]) if b["layer_min"] else "-")
    print("| "+" | ".join(out)+" |")
