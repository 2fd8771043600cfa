"""Driving a trajectory: the reference's control loop (§4.8) on a simulated drive or on robot logs.

::

    from basebot_plan.drive import SimDrive, ReplayDrive, read_flight_recorder_log, AimAssist
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["FollowLog", "FollowMetrics", "Release", "follow"], ".follower"),
        "AimAssist": ".follow_options",
        **dict.fromkeys(["Drive", "DriveReading", "Feeder"], ".interface"),
        "ReadingMonitor": ".monitor",
        **dict.fromkeys(["LimelightReading", "SimDrive", "SimLimelight"], ".sim"),
        **dict.fromkeys(["FlightRecorderLog", "read_flight_recorder_log"], ".flight_recorder"),
        **dict.fromkeys(["DriveLog", "drive_log_from_flight_log", "read_drive_csv"], ".drive_log"),
        **dict.fromkeys(["ReplayComparison", "ReplayDrive", "replay_localization"], ".replay"),
    },
)
