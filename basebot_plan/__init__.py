"""basebot-plan: plan and check autonomous routines for the BaseBot FTC mecanum robot.

The verbs a team uses are at the top level; everything else lives in three namespaces::

    import basebot_plan as bp

    traj = bp.plan_path(waypoints, heading=bp.Face(goal_xy))    # plan, check, follow
    print(bp.validate(traj))
    log = bp.follow(traj, bp.SimDrive(initial_pose_field=traj.start_pose_field))

    bp.robot.launch_speed_ft_s(10.0)    # the reference's models and parameters (basebot_plan.robot)
    bp.plan.feasibility_map()           # shots, paths, moves, constraints (basebot_plan.plan)
    bp.drive.read_flight_recorder_log   # the follower, drives and robot logs (basebot_plan.drive)

Names are loaded on first use, so importing the package is quick. Units: inches, seconds and
radians, except where a name says otherwise (``distance_ft``).
"""

from ._lazy import lazy_exports

__version__ = "0.1.0"

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            [
                "BasebotError",
                "DriveCallError",
                "DriveFaultError",
                "GameRuleError",
                "InfeasiblePathError",
                "InfeasibleShotError",
                "LogFormatError",
                "ParameterError",
                "ProblemFileError",
                "RoutineInfeasibleError",
                "SolverError",
                "TrackingDivergedError",
            ],
            ".errors",
        ),
        "RobotParams": ".params",
        "load_robot": ".params",
        "load_field": ".field",
        **dict.fromkeys(["Constant", "Face", "Linear", "Spline", "Tangent"], ".plan.paths"),
        "plan_routine": ".plan.routine_planner",
        "load_routine": ".plan.routine_file",
        "plan_path": ".plan.timing",
        "optimize_path": ".plan.optimal",
        "turn": ".plan.moves",
        "move_to": ".plan.moves",
        "plan_shot": ".plan.shot_planner",
        "shot_feasibility": ".plan.shots",
        "Trajectory": ".plan.trajectory",
        "validate": ".plan.trajectory",
        "follow": ".drive.follower",
        "SimDrive": ".drive.sim",
        "ReplayDrive": ".drive.replay",
    },
    subpackages=("robot", "plan", "drive", "tune"),
)
