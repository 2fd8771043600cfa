"""Shots: launch feasibility, scoring windows and maps, and the shot planner (casadi), and
the region a free path may shoot from.

::

    from basebot_plan.shots import ShotPlanner, feasibility_map, shot_feasibility
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            [
                "DistanceInterval",
                "FeasibilityMap",
                "RangeTolerance",
                "ScoringWindow",
                "ShotFeasibility",
                "feasibility_map",
                "feasible_distance_interval",
                "opening_heading_tolerance_rad",
                "range_tolerance",
                "scoring_window",
                "shot_feasibility",
            ],
            ".feasibility",
        ),
        **dict.fromkeys(
            ["ShotPlan", "ShotPlanner", "ShotSequence", "ShotWeights", "plan_shot", "plan_shot_sequence"],
            ".planner",
        ),
        "shot_region": ".regions",
    },
)
