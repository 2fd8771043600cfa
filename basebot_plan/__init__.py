"""basebot-plan: plan and check autonomous routines for the BaseBot FTC mecanum robot.

The verbs a team uses are at the top level; everything else lives in a namespace per job, each folder
of the package::

    import basebot_plan as bp

    traj = bp.plan_path(waypoints, heading=bp.Face(goal_xy))    # plan, check, follow
    print(bp.validate(traj))
    log = bp.follow(traj, bp.SimDrive(initial_pose_field=traj.start_pose_field))

    bp.robot.launch_speed_ft_s(10.0)      # the reference's models and parameters
    bp.shots.feasibility_map()            # launch feasibility, scoring windows, the shot planner
    bp.motion.SpeedCap(0.0, 10.0, 20.0)   # paths, constraints, timing, moves, free paths
    bp.routines.GameState                 # routine files, the game's state and score, the planner
    bp.drive.read_flight_recorder_log     # the follower, drives and robot logs
    bp.outputs.export_table               # the sampled table, WPILOG, plots, the viewer
    bp.robot_code.export_pedro            # Java for RoadRunner and Pedro Pathing
    bp.footprint.KeepOutCircle                  # the robot's footprint against the field

Names are loaded on first use, so importing the package is quick. Units: inches, seconds and
radians, except where a name says otherwise (``distance_ft``).
"""

from ._lazy import lazy_exports
from ._version import __version__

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
        **dict.fromkeys(["Constant", "Face", "Linear", "Spline", "Tangent"], ".motion.paths"),
        "plan_routine": ".routines.planner",
        "load_routine": ".routines.routine_file",
        "plan_path": ".motion.timing",
        "optimize_path": ".motion.optimal",
        "turn": ".motion.moves",
        "move_to": ".motion.moves",
        "plan_shot": ".shots.planner",
        "shot_feasibility": ".shots.feasibility",
        "Trajectory": ".motion.trajectory",
        "validate": ".motion.validation",
        "follow": ".drive.follower",
        "SimDrive": ".drive.sim",
        "ReplayDrive": ".drive.replay",
    },
    subpackages=(
        "field",
        "footprint",
        "robot",
        "shots",
        "motion",
        "drive",
        "routines",
        "robot_code",
        "outputs",
        "simulate",
        "compose",
        "tune",
    ),
)
