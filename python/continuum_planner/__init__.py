"""continuum_planner: smooth path planning for multisection continuum arms (docs/python.md).

NumPy arrays in and out, SI units (metres, seconds). Bad input raises ValueError with the
library's message; planning, validation and retiming release the GIL, so threads plan at once.
"""

from ._core import (
    ArmModel,
    IkResult,
    PlanResult,
    RetimeResult,
    Scenario,
    Trajectory,
    ValidationResult,
    backbone_points,
    plan_settings,
    plan_trace,
    read_trajectory,
    retime,
    scenario,
    scenarios,
    solve_ik,
    tip_jacobian,
    tip_position,
    validate,
    write_trajectory,
)

__all__ = [
    "ArmModel",
    "IkResult",
    "PlanResult",
    "RetimeResult",
    "Scenario",
    "Trajectory",
    "ValidationResult",
    "backbone_points",
    "plan_settings",
    "plan_trace",
    "read_trajectory",
    "retime",
    "scenario",
    "scenarios",
    "solve_ik",
    "tip_jacobian",
    "tip_position",
    "validate",
    "write_trajectory",
]
