#!/usr/bin/env python3
"""Plan and validate with continuum_planner (docs/python.md).

Run from the repository root after building:
    PYTHONPATH=build/python python3 examples/python/plan_and_validate.py [OUT_DIR]

1. Traces the seed's small circle 2 with Sequential-IK and validates it in the dynamic model.
2. Plans obstacle trial 1 point to point from a start configuration, among its three spheres,
   and reports the body's smallest clearance from them by its backbone points.
3. Writes both trajectories as CSV files that `continuum-plan validate` reads.
"""

import os
import sys

import numpy as np

import continuum_planner as cp


def clearance_m(arm, configurations, obstacles):
    """Smallest distance [m] of the body (backbone grown by the body radius) to a sphere."""
    worst = np.inf
    for q in configurations:
        points = cp.backbone_points(arm, q, 32)
        for x, y, z, r in obstacles:
            d = np.linalg.norm(points - [x, y, z], axis=1).min() - r - arm.body_radius_m
            worst = min(worst, d)
    return worst


def main(out_dir):
    arm = cp.ArmModel()
    os.makedirs(out_dir, exist_ok=True)

    circle = cp.scenario("small-circle-2")
    traced = cp.plan_trace(arm, circle.waypoints, planner="ik-seq", threads=0)
    print(f"{circle.id}: {traced.outcome}, {traced.cubes} cubes, {len(traced.times)} rows, "
          f"planned {traced.cost_s:.2f} s in {traced.planning_time_s:.3f} s "
          f"(+{traced.setup_time_s:.1f} s for the reachability map)")
    check = cp.validate(arm, traced.times, traced.configurations, target=circle.waypoints)
    print(f"  validation: {check.verdict}, {check.duration_s:.2f} s at RMS "
          f"{check.rms_m * 1000:.1f} mm ({check.simulations} simulations), largest deviation "
          f"from the circle {check.max_target_deviation_m * 1000:.1f} mm")
    cp.write_trajectory(os.path.join(out_dir, "small-circle-2.csv"), traced.times,
                        traced.configurations)

    trial = cp.scenario("obstacle-trial-1")
    start = cp.solve_ik(arm, np.zeros(6), trial.waypoints[0]).q
    p2p = cp.plan_trace(arm, trial.waypoints, trial.obstacles, start=start, point_to_point=True,
                        safety_margin_m=trial.safety_margin_m, threads=0)
    if p2p.outcome != "planned":
        print(f"{trial.id}: {p2p.outcome}: {p2p.reason}")
        return 1
    print(f"{trial.id}: {p2p.outcome}, {len(p2p.times)} rows, planned {p2p.cost_s:.2f} s "
          f"(lower bound {p2p.lower_bound_s:.2f} s), final tip error {p2p.tip_error_m * 1000:.2f} mm")
    print(f"  clearance at the rows: {clearance_m(arm, p2p.configurations, trial.obstacles) * 1000:.1f} mm "
          f"(safety margin {trial.safety_margin_m * 1000:.0f} mm)")
    check = cp.validate(arm, p2p.times, p2p.configurations)
    print(f"  validation: {check.verdict}, {check.duration_s:.2f} s")
    cp.write_trajectory(os.path.join(out_dir, "obstacle-trial-1.csv"), p2p.times,
                        p2p.configurations)

    try:
        cp.plan_trace(arm, [[0.1, 0.0, float("nan")]])
    except ValueError as error:
        print(f"bad input is a ValueError: {error}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "results/python-example"))
