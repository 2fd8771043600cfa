"""The shooting commands: ``shot`` (one distance's launch speed and flywheel speed), ``feasibility``
(where on the field a shot is feasible) and ``shoot`` (the best shot pose from a pose).
"""

from __future__ import annotations

import argparse
import json

from ..errors import ParameterError
from .options import add_force_option, add_from_pose_option, add_robot_option
from .output_rule import check_output


def _cmd_shot(args: argparse.Namespace) -> int:
    import math

    from ..params import ShooterParams, load_robot
    from ..robot import ballistics as bal

    shooter = load_robot(*args.robot).shooter if args.robot else ShooterParams()
    d, h = args.distance_ft, args.height_ft
    speed = bal.launch_speed_ft_s(d, h, shooter=shooter)
    ticks = bal.flywheel_ticks_per_s(speed, shooter=shooter)
    usable = shooter.usable_max_flywheel_ticks_per_s
    result = {
        "distance_ft": d,
        "height_ft": shooter.target_height_ft if h is None else h,
        "launch_angle_deg": shooter.launch_angle_deg,
        "launch_speed_ft_s": speed,
        "motor_rpm": bal.motor_rpm(speed, shooter=shooter),
        "ticks_per_s": ticks,
        "margin_ft": bal.validity_margin_ft(d, h, shooter=shooter),
        "time_of_flight_s": bal.time_of_flight_s(d, h, shooter=shooter),
        "apex_height_ft": bal.apex_height_ft(d, h, shooter=shooter),
        "descent_angle_deg": math.degrees(bal.descent_angle_rad(d, h, shooter=shooter)),
        "sensitivity_ft_s_per_ft": bal.launch_speed_sensitivity(d, h, shooter=shooter),
        "usable_max_ticks_per_s": usable,
        "within_flywheel_limit": ticks <= usable,
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return 0 if result["within_flywheel_limit"] else 1
    r = result
    print(
        f"shot at {d:g} ft to a target {r['height_ft']:g} ft above the launcher "
        f"({r['launch_angle_deg']:g} deg launch)"
    )
    print(f"  launch speed    {r['launch_speed_ft_s']:.3f} ft/s")
    print(f"  motor speed     {r['motor_rpm']:.1f} rpm")
    print(f"  flywheel        {r['ticks_per_s']:.1f} ticks/s (usable max {usable:g})")
    print(f"  time of flight  {r['time_of_flight_s']:.3f} s")
    print(f"  apex            {r['apex_height_ft']:.3f} ft above the launcher")
    descent = r["descent_angle_deg"]
    print(
        f"  at the target   {abs(descent):.2f} deg {'below' if descent >= 0 else 'above'} horizontal"
        f" ({'descending' if descent >= 0 else 'still rising'})"
    )
    print(f"  margin          {r['margin_ft']:.3f} ft below the launch line")
    print(f"  dv0/dd          {r['sensitivity_ft_s_per_ft']:.4f} (ft/s)/ft")
    if not r["within_flywheel_limit"]:
        print(
            f"  NOT feasible: {ticks:.1f} ticks/s is above the flywheel's usable maximum {usable:g} "
            f"(by {ticks - usable:.1f} ticks/s)"
        )
    return 0 if r["within_flywheel_limit"] else 1


def add_shot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shot", help="launch speed, motor rpm and flywheel ticks/s for a distance (§1)")
    p.add_argument("--distance-ft", type=float, required=True, help="horizontal distance to the target (ft)")
    p.add_argument(
        "--height-ft",
        type=float,
        default=None,
        help="target height above the launcher (ft; default: the robot's target_height_ft)",
    )
    add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_shot)


def _cmd_feasibility(args: argparse.Namespace) -> int:
    from ..field import load_field
    from ..params import load_robot
    from ..shots.feasibility import feasibility_map, feasible_distance_interval

    check_output(args.output)
    image = args.outputs.stage(args.output, "-o/--output")
    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    fmap = feasibility_map(field, field.goal(args.alliance), robot)
    interval = feasible_distance_interval(shooter=robot.shooter if robot else None)
    summary = {
        "alliance": args.alliance,
        "feasible_fraction": float(fmap.feasible.mean()),
        "d_lo_ft": interval.d_lo_ft,
        "d_hi_ft": interval.d_hi_ft,
        "min_speed_distance_ft": interval.min_speed_distance_ft,
        "output": args.output,
    }
    if args.output:
        from ..outputs.plots import plot_feasibility_map  # matplotlib, only for the image

        plot_feasibility_map(fmap, field, image)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"{args.alliance} goal: feasible on {100 * summary['feasible_fraction']:.1f} % of the field; "
            f"distance interval [{interval.d_lo_ft:.3f}, {interval.d_hi_ft:.3f}] ft, least sensitive at "
            f"{interval.min_speed_distance_ft:.3f} ft"
            + (f"; map written to {args.output}" if args.output else "")
        )
    return 0


def add_feasibility(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("feasibility", help="map where on the field a shot is feasible")
    p.add_argument("--alliance", choices=["red", "blue"], default="red", help="the goal (default red)")
    p.add_argument("-o", "--output", metavar="PNG", help="write the map to this image file")
    add_force_option(p)
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_feasibility)


def _cmd_shoot(args: argparse.Namespace) -> int:
    import math

    from ..field import load_field
    from ..geometry import heading_deg as wrapped_deg  # degrees, wrapped to (-180, 180]
    from ..params import load_robot
    from ..shots.planner import ShotPlanner

    field = load_field(args.field)
    robot = load_robot(*args.robot) if args.robot else None
    x, y, heading_deg = args.from_pose
    for name, value, low, high in (
        ("x_in", x, field.x_min_in, field.x_max_in),
        ("y_in", y, field.y_min_in, field.y_max_in),
    ):
        if not low <= value <= high:
            raise ParameterError(
                f"--from {name} = {value:g} is off the field: the {field.name} field spans "
                f"[{low:g}, {high:g}] in"
            )
    shot = ShotPlanner(field, robot, field.goal(args.alliance)).plan([x, y, math.radians(heading_deg)])
    turn_deg = abs(wrapped_deg(shot.pose_field[2] - math.radians(heading_deg)))
    result = {
        "alliance": args.alliance,
        "pose": {
            "x_in": shot.pose_field[0],
            "y_in": shot.pose_field[1],
            "heading_deg": wrapped_deg(shot.pose_field[2]),
        },
        "distance_ft": shot.distance_ft,
        "ticks_per_s": shot.ticks_per_s,
        "margin_ft": shot.margin_ft,
        "travel_time_s": shot.travel_time_s,
        "turn_deg": turn_deg,
        "turn_time_s": shot.turn_time_s,
        "time_away_s": shot.time_away_s,
        "spin_up_s": shot.spin_up_s,
        "zone": shot.zone,
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        p = result["pose"]
        print(
            f"best shot for the {args.alliance} goal from ({x:g}, {y:g}, {heading_deg:g} deg): "
            f"({p['x_in']:.1f}, {p['y_in']:.1f}) in, facing {p['heading_deg']:.1f} deg, "
            f"in the {shot.zone} zone"
        )
        print(
            f"  {shot.distance_ft:.2f} ft to the goal, {shot.ticks_per_s:.0f} ticks/s, "
            f"margin {shot.margin_ft:.2f} ft, "
            f"spin-up {shot.spin_up_s:.2f} s"
        )
        print(
            f"  about {shot.time_away_s:.2f} s away: drive {shot.travel_time_s:.2f} s and a {turn_deg:.1f} "
            f"deg turn {shot.turn_time_s:.2f} s, at the same time"
        )
    return 0


def add_shoot(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("shoot", help="the best shot pose (casadi) from a pose")
    add_from_pose_option(p, "where the robot is, on the field")
    p.add_argument("--alliance", choices=["red", "blue"], default="red", help="the goal (default red)")
    p.add_argument("--field", metavar="PATH", help="field file (default: the DECODE field)")
    add_robot_option(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(handler=_cmd_shoot)
