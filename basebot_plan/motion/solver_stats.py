"""What a casadi ``nlpsol`` solve reports, read in one place: its return status, whether it succeeded,
its iterations, and whether IPOPT called the problem infeasible.

Used by the free-path optimizer (:mod:`basebot_plan.motion.optimal`, IPOPT) and the shot planner
(:mod:`basebot_plan.shots.planner`, casadi's SQP method with IPOPT behind it). ``success`` is casadi's own
flag: for IPOPT it is ``Solve_Succeeded``, ``Solved_To_Acceptable_Level`` or ``Feasible_Point_Found`` (the
last only for square problems, which neither planner builds).
"""

from __future__ import annotations

from dataclasses import dataclass

INFEASIBLE_STATUSES = ("Infeasible_Problem_Detected", "Local_Infeasibility")
"""IPOPT's return statuses for a problem it finds infeasible (rather than failing to solve)."""


@dataclass(frozen=True)
class SolverStats:
    """One solve's report.

    Attributes:
        status: the solver's return status (IPOPT's ``return_status``, e.g. ``"Solve_Succeeded"``).
        success: whether the solver reports success.
        iterations: its iteration count (0 when it reports none).
    """

    status: str
    success: bool
    iterations: int

    @property
    def infeasible(self) -> bool:
        """Whether IPOPT found the problem infeasible (:data:`INFEASIBLE_STATUSES`)."""
        return self.status in INFEASIBLE_STATUSES


def solver_stats(solver) -> SolverStats:
    """The report of ``solver``'s (a casadi ``nlpsol`` function's) last solve."""
    stats = solver.stats()
    return SolverStats(str(stats["return_status"]), bool(stats["success"]), int(stats.get("iter_count", 0)))
