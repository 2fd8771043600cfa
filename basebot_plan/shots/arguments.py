"""The arguments every shot function shares, checked and defaulted in one place: the field, the goal, the
robot, the zone rule, the launch zones and the aim height.

Each raises a :class:`~basebot_plan.errors.ParameterError` naming the argument: ``field``, ``goal`` and
``robot`` must be a :class:`~basebot_plan.field.Field`, a :class:`~basebot_plan.field.Goal` and a
:class:`~basebot_plan.params.RobotParams` (or ``None`` for the defaults); ``zones`` any iterable of
:class:`~basebot_plan.field.LaunchZone`, read once; positions within +-1e6 in.
"""

from __future__ import annotations

from collections.abc import Iterable

from .._checks import MAX_POSITION_IN, finite_scalar, instance_of, items, optional_instance, params_or_default
from ..errors import ParameterError
from ..field import ZONE_RULES, Field, Goal, LaunchZone, load_field
from ..params import RobotParams, ShooterParams
from ..robot.ballistics import MAX_LENGTH_FT, checked_shooter


def field_or_default(field: object) -> Field:
    """``field`` (the default DECODE field if None), its walls within +-MAX_POSITION_IN."""
    field = optional_instance(field, Field, "field", "read one with load_field(path)")
    if field is None:
        return load_field()
    walls = (field.x_min_in, field.x_max_in, field.y_min_in, field.y_max_in)
    if not all(abs(w) <= MAX_POSITION_IN for w in walls):
        raise ParameterError(
            f"field {field.name!r} walls must be within +-{MAX_POSITION_IN:g} in, got {walls}"
        )
    return field


def goal_or_default(goal: object, field: Field) -> Goal:
    """``goal``, or the field's red goal if None."""
    goal = optional_instance(goal, Goal, "goal", "pass field.goal('red') or field.goal('blue')")
    if goal is None:
        return field.goal("red")
    if not all(abs(c) <= MAX_POSITION_IN for c in goal.aim_xy_in):
        raise ParameterError(f"goal aim_xy_in must be within +-{MAX_POSITION_IN:g} in, got {goal.aim_xy_in}")
    return goal


def robot_or_default(robot: object) -> RobotParams:
    """``robot`` (the tuned BaseBot if None), its shooter checked as the ballistic model needs."""
    robot = params_or_default(robot, RobotParams, "robot")
    checked_shooter(robot.shooter)
    return robot


def zone_rule_or_default(zone_rule: str | None, field: Field) -> str:
    """``zone_rule``, or the field file's launch rule for ``None``."""
    if zone_rule is None:
        return field.rules.zone_rule
    if not isinstance(zone_rule, str) or zone_rule not in ZONE_RULES:
        raise ParameterError(f"zone_rule must be one of {list(ZONE_RULES)} or None, got {zone_rule!r}")
    return zone_rule


def zones_or_default(field: Field, zones: Iterable[LaunchZone] | None) -> tuple[LaunchZone, ...]:
    """The launch zones to use: the field's by default; ``()`` means anywhere on the field."""
    if zones is None:
        return field.launch_zones
    return tuple(
        instance_of(z, LaunchZone, f"zones[{i}]", "get one with field.zone(name), e.g. field.zone('near')")
        for i, z in enumerate(items(zones, "zones", "LaunchZone objects"))
    )


def height_or_default(height_ft: object, shooter: ShooterParams) -> float:
    """``height_ft``, the aim height above the launcher (ft, within +-MAX_LENGTH_FT), or the shooter's."""
    if height_ft is None:
        return shooter.target_height_ft
    return finite_scalar(height_ft, "height_ft", max_abs=MAX_LENGTH_FT)
