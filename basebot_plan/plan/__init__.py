"""Planning on the field: shots (casadi), paths and their timing (toppra), moves (ruckig), trajectories.

::

    from basebot_plan.plan import ShotPlanner, feasibility_map, SpeedCap, Trajectory
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            [
                "AllianceZone",
                "ConvexPolygon",
                "Field",
                "GameRules",
                "Gate",
                "Goal",
                "KeepOutZone",
                "LaunchZone",
                "ScoringPoints",
                "SpikeRow",
                "StartPose",
                "load_field",
            ],
            "..field",
        ),
        **dict.fromkeys(["FieldCollision", "field_collisions"], ".field_check"),
        **dict.fromkeys(["StandardPath", "STANDARD_PATHS"], ".standard_paths"),
        **dict.fromkeys(
            [
                "OptimalResult",
                "OptimalSegment",
                "PassPoint",
                "PassPose",
                "PassRegion",
                "optimize_path",
                "shot_region",
            ],
            ".optimal",
        ),
        **dict.fromkeys(
            ["Action", "DriveTo", "GateVisit", "Intake", "Park", "Routine", "Shoot", "Turn", "Wait"],
            ".routine",
        ),
        **dict.fromkeys(["load_routine", "routine_from_mapping"], ".routine_file"),
        **dict.fromkeys(["GameState", "ScoreParts", "Volley"], ".game"),
        **dict.fromkeys(
            ["Leg", "LegKind", "LegPart", "RoutineCheck", "RoutinePlan", "ShotRecord", "plan_routine"],
            ".routine_planner",
        ),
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
                "TractionAccel",
                "WheelAccel",
                "WheelSpeed",
                "WheelVoltage",
                "default_constraints",
            ],
            ".constraints",
        ),
        **dict.fromkeys(["GridOptions", "PathSegment", "plan_path", "time_path"], ".timing"),
        **dict.fromkeys(["MotionState", "SpinUp", "flywheel_spinup", "move_to", "replan", "turn"], ".moves"),
        **dict.fromkeys(["Trajectory", "TrajectorySample", "ValidationReport", "validate"], ".trajectory"),
    },
)
