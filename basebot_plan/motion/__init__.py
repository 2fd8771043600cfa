"""Motion: paths, their constraints and timing (toppra), moves (ruckig), trajectories, free paths (casadi)
and the trajectory-level field check.

::

    from basebot_plan.motion import SpeedCap, Trajectory, make_path, optimize_path
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["FieldCollision", "field_collisions"], ".field_check"),
        **dict.fromkeys(["StandardPath", "STANDARD_PATHS"], ".standard_paths"),
        **dict.fromkeys(["OptimalResult", "optimize_path"], ".optimal"),
        "OptimalSegment": ".optimal_segment",
        **dict.fromkeys(["PassPoint", "PassPose", "PassRegion"], ".passes"),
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
        **dict.fromkeys(["MotionState", "move_to", "replan", "turn"], ".moves"),
        **dict.fromkeys(["SpinUp", "flywheel_spinup"], ".spinup"),
        **dict.fromkeys(["Trajectory", "TrajectorySample"], ".trajectory"),
        **dict.fromkeys(["LimitCheck", "ValidationReport", "validate"], ".validation"),
    },
)
