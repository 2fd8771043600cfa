"""Where a shot can be taken, as a region the free-path optimizer can pass through or stop in."""

from __future__ import annotations

from .._checks import instance_of, params_or_default
from ..field import Field, load_field
from ..motion.passes import PassRegion
from ..params import IN_PER_FT, RobotParams
from .feasibility import feasible_distance_interval


def shot_region(
    field: Field | None = None,
    *,
    alliance: str = "red",
    zone: str = "near",
    robot: RobotParams | None = None,
    heading_tol_rad: float = 0.0,
    stop: bool = True,
) -> PassRegion:
    """The shot planner's conditions (docs/design.md §5, center rule) as a :class:`PassRegion`.

    The robot's centre in the launch zone ``zone``, the heading facing ``alliance``'s aim point, at a
    distance within the feasible shot interval of eq. 9-10 and the flywheel range
    (:func:`~basebot_plan.shots.feasibility.feasible_distance_interval`, default margin), at rest by default.

    Args:
        field: the field (the default DECODE field if None).
        alliance: whose goal, ``"red"`` or ``"blue"``.
        zone: the launch zone's name in the field.
        robot: the shooter values (the tuned BaseBot if None).
        heading_tol_rad: the largest angle between the heading and the bearing to the aim point.
        stop: come to rest there (a shot is taken at rest).

    Returns:
        A :class:`PassRegion` for ``optimize_path``'s ``passes``.

    Raises:
        ParameterError: an unknown zone or alliance, a bad tolerance.
        InfeasibleShotError: no distance can score with this shooter.
    """
    field = load_field() if field is None else instance_of(field, Field, "field")
    robot = params_or_default(robot, RobotParams, "robot")
    interval = feasible_distance_interval(shooter=robot.shooter)
    return PassRegion(
        field.zone(zone).polygon,
        face_in=tuple(field.goal(alliance).aim),
        heading_tol_rad=heading_tol_rad,
        distance_range_in=(interval.d_lo_ft * IN_PER_FT, interval.d_hi_ft * IN_PER_FT),
        stop=stop,
    )
