"""``basebot-plan replay``: a run from the real robot read back (a FlightRecorder ``.log`` as the sampled
RoadRunner export writes it, or the documented drive CSV), its odometry replayed by this project's
localizer (:func:`~basebot_plan.drive.replay.replay_localization`): how far the robot was from its target,
and how well the replay agrees with what the robot estimated.
"""

from __future__ import annotations

import argparse
import json
import math

from .options import add_robot_option


def _cmd_replay(args: argparse.Namespace) -> int:
    from ..drive.replay import ReplayDrive, replay_localization
    from ..params import load_robot

    robot = load_robot(*args.robot) if args.robot else None
    log = ReplayDrive.from_file(args.log).log
    comparison = replay_localization(log, robot)
    duration_s = float(log.time_s[-1] - log.time_s[0]) if len(log.time_s) else 0.0
    numbers = {
        "samples": len(log.time_s),
        "duration_s": duration_s,
        "max_position_error_to_target_in": comparison.max_position_error_to_target_in,
        "final_position_error_to_target_in": comparison.final_position_error_to_target_in,
        "max_position_difference_in": comparison.max_position_difference_in,
        "max_heading_difference_deg": math.degrees(comparison.max_heading_difference_rad),
    }
    if args.json:
        print(json.dumps({"log": args.log, **numbers}, indent=2))
        return 0
    print(f"{args.log}: {numbers['samples']} samples over {duration_s:.2f} s")
    print(
        f"  tracking error to the logged target: max {numbers['max_position_error_to_target_in']:.3f} in, "
        f"at the end {numbers['final_position_error_to_target_in']:.3f} in (the replayed pose)"
    )
    print(
        "  replayed odometry against the robot's estimate: max "
        f"{numbers['max_position_difference_in']:.3f} in, {numbers['max_heading_difference_deg']:.3f} deg "
        "(NaN: the log holds no estimate)"
    )
    return 0


def add_replay(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "replay",
        help="read back a run from the robot (FlightRecorder .log or drive CSV): tracking error, odometry",
    )
    p.add_argument("log", help="a FlightRecorder .log (the roadrunner-sampled export writes one) or a .csv")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_robot_option(p)
    p.set_defaults(handler=_cmd_replay)
