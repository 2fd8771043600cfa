"""Shots: launch feasibility, scoring windows and maps, and the shot planner (casadi), the region a free
path may shoot from, and a shot's scoring probability (ShotModel; its flight is shots.flight's).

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
                "ShotFeasibility",
                "feasibility_map",
                "feasible_distance_interval",
                "opening_heading_tolerance_rad",
                "shot_feasibility",
            ],
            ".feasibility",
        ),
        **dict.fromkeys(["RangeTolerance", "ScoringWindow", "range_tolerance", "scoring_window"], ".scoring"),
        **dict.fromkeys(
            ["ShotPlan", "ShotPlanner", "ShotSequence", "plan_shot", "plan_shot_sequence"],
            ".planner",
        ),
        "ShotWeights": ".shot_nlp",
        **dict.fromkeys(
            ["MovingShotSolution", "ReleaseState", "moving_shot_solution", "release_state"], ".moving"
        ),
        **dict.fromkeys(
            ["MovingRelease", "MovingReleasePlan", "ReleaseWeights", "plan_moving_release"], ".moving_plan"
        ),
        "shot_region": ".regions",
        "ShotModel": ".spread",
    },
)
