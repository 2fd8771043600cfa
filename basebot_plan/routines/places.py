"""Where a routine's actions take the robot: the intake pass through a spike row, the parking pose, and
the first point an action drives to (docs/design.md §10)."""

from __future__ import annotations

import math

import numpy as np

from ..field import Field, SpikeRow
from ..footprint import footprint_depths_in, over_zone
from ..params import RobotParams
from .routine import DriveTo, GateVisit, Intake, Park, Shoot, Turn, Wait

ARTIFACT_RADIUS_IN = 2.5
"""Half the 5 in artifact (decode-field facts, corroborated)."""

INTAKE_CLEARANCE_IN = 1.0
"""ASSUMPTION: how far before the first artifact the intake pass starts, and past the last it ends (in)."""

PARK_GRID_IN = 3.0
"""The spacing of the poses a park is chosen from (in)."""


def row_pass(row: SpikeRow, robot: RobotParams) -> tuple[np.ndarray, np.ndarray]:
    """The intake pass through ``row``: its entry and exit poses (3,), on the field-centre side, facing
    the wall, the direction of travel through the row (ASSUMPTION: the intake is at the robot's front);
    from :data:`INTAKE_CLEARANCE_IN` before the first artifact until the front has passed the last."""
    balls = np.asarray(row.ball_positions_in)
    toward_wall = 1.0 if balls[:, 1].mean() > 0.0 else -1.0
    heading = math.pi / 2 * toward_wall
    half_length = robot.footprint.length_in / 2.0
    near = balls[:, 1].min() if toward_wall > 0 else balls[:, 1].max()  # the artifact nearest the centre
    far = balls[:, 1].max() if toward_wall > 0 else balls[:, 1].min()
    gap = half_length + ARTIFACT_RADIUS_IN + INTAKE_CLEARANCE_IN
    entry = np.array([row.x_in, near - toward_wall * gap, heading])
    exit_ = np.array(
        [row.x_in, far - toward_wall * (half_length - ARTIFACT_RADIUS_IN - INTAKE_CLEARANCE_IN), heading]
    )
    return entry, exit_


def park_pose(
    field: Field, robot: RobotParams, where: str, pose: np.ndarray, margin_in: float
) -> np.ndarray | None:
    """The nearest grid pose to ``pose`` (at its heading) for ``where``: its footprint grown by
    ``margin_in`` off every launch zone (``"leave"``), or its centre in the named zone; the footprint
    inside the walls and clear of keep-outs. ``None`` when there is none."""
    heading = float(pose[2])
    xs = np.arange(field.x_min_in, field.x_max_in + 1e-9, PARK_GRID_IN)
    ys = np.arange(field.y_min_in, field.y_max_in + 1e-9, PARK_GRID_IN)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    poses = np.column_stack([grid, np.full(len(grid), heading)])
    if where == "leave":
        ok = np.ones(len(grid), dtype=bool)
        for zone in field.launch_zones:
            ok &= ~over_zone(poses, zone.polygon, robot, "footprint", grow_in=margin_in)
    else:
        ok = over_zone(poses, field.zone(where).polygon, robot, "center")
    ok &= footprint_depths_in(poses, field, robot).clear
    if not ok.any():
        return None
    candidates = grid[ok]
    best = candidates[np.argmin(np.hypot(*(candidates - pose[:2]).T))]
    return np.array([best[0], best[1], heading])


def park_margin_in(action: Park, field: Field) -> float:
    """How far a park keeps the footprint off the launch zones (in): the action's or the field's leave
    margin for ``"leave"``, none for a zone."""
    if action.where != "leave":
        return 0.0
    return field.rules.leave_margin_in if action.margin_in is None else action.margin_in


def first_point(
    action: object, pose: np.ndarray, field: Field, robot: RobotParams, alliance: str
) -> np.ndarray | None:
    """Where ``action`` first drives to (x, y) from ``pose``, or ``None``: it does not drive (a shot,
    a turn, a wait, a park with no pose)."""
    if isinstance(action, Intake):
        return row_pass(field.spike_row(action.row, alliance), robot)[0][:2]
    if isinstance(action, GateVisit):
        return np.asarray(field.gate(alliance).push_pose_field, dtype=float)[:2]
    if isinstance(action, DriveTo):
        if action.to is not None:
            return field.start_pose(action.to, alliance)[:2]
        return np.asarray(action.waypoints_field[0], dtype=float)[:2]
    if isinstance(action, Park):
        if action.where == "base":
            return np.asarray(field.base(alliance).centroid_in, dtype=float)
        target = park_pose(field, robot, action.where, pose, park_margin_in(action, field))
        return None if target is None else target[:2]
    return None


def action_label(action: object) -> str:
    """A short description of ``action`` (a timeline line's and an error's)."""
    if isinstance(action, Shoot):
        return f"shoot {action.balls}" + ("" if action.pose_field is None else " (fixed pose)")
    if isinstance(action, Intake):
        return f"intake {action.row}"
    if isinstance(action, GateVisit):
        return "gate"
    if isinstance(action, DriveTo):
        return f"drive to {action.to}" if action.to else f"drive ({len(action.waypoints_field)} waypoints)"
    if isinstance(action, Turn):
        return f"turn to {math.degrees(action.heading_rad):.0f} deg"
    if isinstance(action, Wait):
        return f"wait {action.duration_s:g} s"
    return f"park {action.where}"
