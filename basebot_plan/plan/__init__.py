"""Planning on the field: shots (casadi), paths and their timing (toppra), moves (ruckig), trajectories.

::

    from basebot_plan.plan import ShotPlanner, feasibility_map, SpeedCap, Trajectory
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["ConvexPolygon", "Field", "Goal", "LaunchZone", "load_field"], "..field"),
        **dict.fromkeys(
            [
                "DistanceInterval",
                "FeasibilityMap",
                "KeepOut",
                "RangeTolerance",
                "ScoringWindow",
                "ShotFeasibility",
                "feasibility_map",
                "feasible_distance_interval",
                "range_tolerance",
                "scoring_window",
                "shot_feasibility",
            ],
            ".shots",
        ),
        **dict.fromkeys(
            ["ShotPlan", "ShotPlanner", "ShotSequence", "ShotWeights", "plan_shot", "plan_shot_sequence"],
            ".shot_planner",
        ),
        **dict.fromkeys(
            ["Constant", "Face", "GeometricPath", "HeadingMode", "Linear", "Spline", "Tangent", "make_path"],
            ".paths",
        ),
        **dict.fromkeys(
            [
                "AngularAccel",
                "AngularSpeed",
                "LateralAccel",
                "PathConstraint",
                "SpeedCap",
                "TangentialAccel",
                "WheelAccel",
                "WheelSpeed",
                "default_constraints",
            ],
            ".constraints",
        ),
        **dict.fromkeys(["GridOptions", "PathSegment", "plan_path", "time_path"], ".timing"),
        **dict.fromkeys(["MotionState", "SpinUp", "flywheel_spinup", "move_to", "replan", "turn"], ".moves"),
        **dict.fromkeys(["Trajectory", "TrajectorySample", "ValidationReport", "validate"], ".trajectory"),
    },
)
