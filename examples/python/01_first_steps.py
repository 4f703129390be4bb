#!/usr/bin/env python3
"""A first tour of continuum_planner, written from docs/python.md alone.

The arm and its kinematics (the Jacobian checked against central finite differences), inverse
kinematics, a traced built-in scenario, a point-to-point plan among spheres of our own, the
dynamic validation and the retime, a trajectory file written and read back, a ValueError from
bad input, and two Python threads planning at once.

Run from the repository root after building the package:
    PYTHONPATH=build/python python3 examples/python/01_first_steps.py
Exits 0 when every check holds, 1 (with the failed check) otherwise.
"""

import os
import sys
import tempfile
import threading

import numpy as np

import continuum_planner as cp

# A small reachability map keeps the tour fast; plan_trace's default is 4,000,000 FK samples.
FAST = {"reach_samples": 200_000}


def check(condition, what):
    if not condition:
        raise SystemExit(f"FAILED: {what}")
    print(f"ok  {what}", flush=True)


def kinematics(arm):
    q = np.array([0.01, -0.005, 0.003, 0.008, -0.006, 0.002])  # (L12, L13, L22, L23, L32, L33) [m]
    straight = cp.tip_position(arm, np.zeros(6))
    check(np.allclose(straight, [0.0, 0.0, arm.total_length_m], atol=1e-12),
          f"straight arm's tip on the z axis at {arm.total_length_m} m")
    points = cp.backbone_points(arm, q, 5)
    check(points.shape == (16, 3), "backbone_points(n=5) is (16, 3)")
    check(np.allclose(points[-1], cp.tip_position(arm, q)), "the backbone ends at the tip")

    J = cp.tip_jacobian(arm, q)
    h = 1e-6
    J_fd = np.empty((3, 6))
    for j in range(6):
        step = np.zeros(6)
        step[j] = h
        J_fd[:, j] = (cp.tip_position(arm, q + step) - cp.tip_position(arm, q - step)) / (2 * h)
    error = np.abs(J - J_fd).max()
    check(J.shape == (3, 6) and error < 1e-6,
          f"tip_jacobian equals central differences (largest difference {error:.1e} m/m)")


def inverse_kinematics(arm):
    target = cp.tip_position(arm, [0.015, -0.005, 0.006, 0.008, -0.01, 0.004])
    ik = cp.solve_ik(arm, np.zeros(6), target, tol=1e-4)
    check(ik.converged and ik.status == "converged", f"IK converged in {ik.iterations} iterations")
    reached = np.linalg.norm(cp.tip_position(arm, ik.q) - target)
    check(reached <= 1e-4 and abs(reached - ik.error) < 1e-9,
          f"IK's configuration reaches the target ({reached * 1e3:.3f} mm = ik.error)")
    return ik


def traced_scenario(arm):
    name = next(n for n in cp.scenarios() if not cp.scenario(n).point_to_point)
    shape = cp.scenario(name)
    plan = cp.plan_trace(arm, shape.waypoints, shape.obstacles,
                         safety_margin_m=shape.safety_margin_m, **FAST)
    check(plan.outcome == "planned", f"traced '{name}' ({len(shape.waypoints)} waypoints): "
          f"{plan.cost_s:.2f} s planned in {plan.planning_time_s:.2f} s")
    check(plan.configurations.shape == (len(plan.times), 6) and np.all(np.diff(plan.times) > 0),
          "the trajectory's times strictly increase, one configuration per row")
    check(plan.max_target_deviation_m >= 0, f"the tip stays within "
          f"{plan.max_target_deviation_m * 1e3:.1f} mm of the target polyline")
    return plan


def point_to_point(arm, start):
    goal = np.array([0.25, 0.15, 0.6])
    start_tip = cp.tip_position(arm, start)
    middle = (start_tip + goal) / 2
    spheres = np.array([[middle[0], middle[1], middle[2], 0.05],
                        [0.4, -0.3, 0.5, 0.08]])  # x, y, z, radius [m]
    plan = cp.plan_trace(arm, [start_tip, goal], spheres, start=start, point_to_point=True,
                         **FAST)
    check(plan.outcome == "planned", f"point to point around {len(spheres)} spheres: "
          f"{plan.cost_s:.2f} s, {len(plan.times)} rows")
    check(np.allclose(plan.configurations[0], start), "it starts at the start configuration")
    check(np.linalg.norm(plan.tips[-1] - goal) <= 0.011,
          f"it ends {np.linalg.norm(plan.tips[-1] - goal) * 1e3:.2f} mm from the goal")
    clearance = min(np.linalg.norm(plan.tips - s[:3], axis=1).min() - s[3] for s in spheres)
    check(clearance >= 0.01, f"the tip keeps {clearance * 1e3:.1f} mm from every sphere")
    return plan


def validation_and_retime(arm, plan):
    v = cp.validate(arm, plan.times, plan.configurations)
    check(v.verdict == "pass" and v.rms_m < 0.01,
          f"validated: {v.duration_s:.2f} s (planned {v.planned_duration_s:.2f} s), "
          f"RMS {v.rms_m * 1e3:.2f} mm, {v.simulations} simulations")
    check(v.duration_s >= plan.cost_s - 1e-9, "the validated duration is at least the planned one")
    r = cp.retime(arm, plan.times, plan.configurations)
    check(r.passed and r.duration_s <= v.duration_s,
          f"retimed over the same path: {r.duration_s:.2f} s ({r.added_rows} rows added), "
          f"RMS {r.rms_m * 1e3:.2f} mm")
    check(np.array_equal(r.configurations[0], plan.configurations[0])
          and np.array_equal(r.configurations[-1], plan.configurations[-1]),
          "the retimed trajectory starts and ends where the plan does")
    again = cp.validate(arm, r.times, r.configurations)
    check(again.passed, f"and passes the validation itself ({again.duration_s:.2f} s)")


def files(arm, plan):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "plan.csv")
        cp.write_trajectory(path, plan.times, plan.configurations)
        back = cp.read_trajectory(path)
    check(np.array_equal(back.times, plan.times)
          and np.array_equal(back.configurations, plan.configurations),
          "a trajectory written and read back is the same to the bit")
    check(np.allclose(back.tips, plan.tips, atol=1e-12), "its tips are the planned tips")


def bad_input(arm):
    cases = {
        "NaN in a configuration": lambda: cp.tip_position(arm, [np.nan, 0, 0, 0, 0, 0]),
        "a configuration of 5": lambda: cp.tip_position(arm, np.zeros(5)),
        "an infeasible configuration": lambda: cp.tip_position(arm, [1.0, 0, 0, 0, 0, 0]),
        "no waypoints": lambda: cp.plan_trace(arm, np.zeros((0, 3))),
        "an unknown setting": lambda: cp.plan_trace(arm, [[0, 0, 0.8]], no_such_setting=1),
    }
    for what, call in cases.items():
        try:
            call()
        except ValueError as error:
            check(str(error) != "", f"{what}: ValueError '{error}'")
        else:
            check(False, f"{what}: ValueError")


def two_threads(arm, start):
    goals = [np.array([0.25, 0.15, 0.6]), np.array([-0.2, 0.2, 0.65])]
    start_tip = cp.tip_position(arm, start)

    def plan(goal):
        return cp.plan_trace(arm, [start_tip, goal], start=start, point_to_point=True, **FAST)

    sequential = [plan(g) for g in goals]
    concurrent = [None, None]

    def worker(i):
        concurrent[i] = plan(goals[i])

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    check(all(np.array_equal(c.configurations, s.configurations)
              for c, s in zip(concurrent, sequential)),
          "two threads planning at once give the sequential plans")


def main():
    arm = cp.ArmModel()
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "arm.json")
        with open(path, "w") as f:
            f.write(arm.to_json())
        same = cp.ArmModel.from_json(path)
    check(same.total_length_m == arm.total_length_m, "ArmModel.from_json(to_json()) is the arm")
    kinematics(arm)
    ik = inverse_kinematics(arm)
    traced_scenario(arm)
    plan = point_to_point(arm, ik.q)
    validation_and_retime(arm, plan)
    files(arm, plan)
    bad_input(arm)
    two_threads(arm, ik.q)
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
