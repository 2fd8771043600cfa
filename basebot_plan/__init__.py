"""basebot-plan: plan and check autonomous routines for the BaseBot FTC mecanum robot.

The public API, importable from the top level::

    from basebot_plan import RobotParams, launch_speed_ft_s, MecanumKinematics

Units: inches, seconds and radians, except where a name says otherwise (``distance_ft``).
"""

from types import ModuleType as _ModuleType

from .errors import (
    BasebotError,
    InfeasiblePathError,
    InfeasibleShotError,
    ParameterError,
    ProblemFileError,
    SolverError,
)
from .params import (
    ControllerGains,
    DriveModel,
    FeedforwardParams,
    Footprint,
    MotionLimits,
    OdometryParams,
    RobotParams,
    ShooterParams,
    VisionParams,
    load_robot,
)
from .robot.kinematics import MecanumKinematics

# --- robot models (foundation) ---
from .robot.ballistics import (
    LaunchSolution,
    flywheel_ticks_per_s,
    launch_solution,
    launch_speed_ft_s,
    min_speed_distance_ft,
    motor_rpm,
    ticks_per_s_for_distance,
    ticks_per_s_from_positions,
)
from .robot.vision import (
    CurveFit,
    combined_rotation,
    empirical_motor_speed,
    fit_empirical_curve,
    steering_assist,
)
from .robot.feedforward import MotorFeedforward, WheelPowers
from .robot.holonomic import HolonomicCommand, HolonomicController
from .robot.odometry import TwoDeadWheelLocalizer
from .robot.pid import PID, PIDF

# --- planning: paths, timing, moves, trajectories ---
from .plan.constraints import (
    AngularAccel,
    AngularSpeed,
    LateralAccel,
    PathConstraint,
    SpeedCap,
    TangentialAccel,
    WheelAccel,
    WheelSpeed,
    default_constraints,
)
from .plan.moves import MotionState, SpinUp, flywheel_spinup, move_to, replan, turn
from .plan.paths import Constant, Face, GeometricPath, Linear, Spline, Tangent, make_path, reversed_tangent
from .plan.timing import GridOptions, PathSegment, plan_path, time_path
from .plan.trajectory import Trajectory, TrajectorySample, ValidationReport, validate

# --- planning: shots and field ---
from .field import ConvexPolygon, Field, Goal, LaunchZone, load_field
from .plan.shot_planner import ShotPlan, ShotPlanner, ShotSequence, ShotWeights, plan_shot, plan_shot_sequence
from .plan.shots import (
    DistanceInterval,
    FeasibilityMap,
    KeepOut,
    RangeTolerance,
    ScoringWindow,
    ShotFeasibility,
    feasibility_map,
    feasible_distance_interval,
    range_tolerance,
    scoring_window,
    shot_feasibility,
)

# --- drive: simulation, replay, follower ---
from .drive.follower import AimAssist, FollowLog, FollowMetrics, follow
from .drive.interface import Drive, DriveReading
from .drive.replay import (
    DriveLog,
    FlightRecorderLog,
    LogFormatError,
    ReplayComparison,
    ReplayDrive,
    drive_log_from_flight_log,
    read_drive_csv,
    read_flight_recorder_log,
    replay_localization,
)
from .drive.sim import LimelightReading, SimDrive, SimLimelight

__all__ = sorted(
    name
    for name, value in globals().items()
    if not name.startswith("_") and not isinstance(value, _ModuleType)
)
