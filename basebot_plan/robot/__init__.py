"""The reference's models of the robot, pure math, and the parameters they take.

Ballistics (§1), the Limelight assist (§2), PID (§3), feedforward (§3.3, §4.2), the holonomic
controller (§4.3), mecanum kinematics (§4.4) and two-dead-wheel odometry (§4.7)::

    from basebot_plan.robot import launch_speed_ft_s, MecanumKinematics, MotionLimits
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            [
                "ControllerGains",
                "DriveModel",
                "FeedforwardParams",
                "IN_PER_FT",
                "Footprint",
                "MotionLimits",
                "OdometryParams",
                "RobotParams",
                "SafetyParams",
                "ShooterParams",
                "VisionParams",
            ],
            "..params",
        ),
        **dict.fromkeys(
            [
                "LaunchSolution",
                "apex_height_ft",
                "descent_angle_rad",
                "flywheel_ticks_per_s",
                "launch_solution",
                "launch_speed_ft_s",
                "launch_speed_sensitivity",
                "min_speed_distance_ft",
                "motor_rpm",
                "ticks_per_s_for_distance",
                "time_of_flight_s",
                "validity_margin_ft",
            ],
            ".ballistics",
        ),
        **dict.fromkeys(
            [
                "CurveFit",
                "combined_rotation",
                "empirical_motor_speed",
                "fit_empirical_curve",
                "steering_assist",
            ],
            ".vision",
        ),
        "PID": ".pid",
        "PIDF": ".pid",
        "MotorFeedforward": ".feedforward",
        "WheelPowers": ".feedforward",
        "HolonomicCommand": ".holonomic",
        "HolonomicController": ".holonomic",
        "MecanumKinematics": ".kinematics",
        "TwoDeadWheelLocalizer": ".odometry",
    },
)
