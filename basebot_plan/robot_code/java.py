"""What the Java exporters (Pedro Pathing, RoadRunner) share: argument checks, where a trajectory
segment sits on a routine's timeline, and the geometric tests that pick a leg's Java call."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import instance_of
from ..errors import ParameterError
from ..motion.trajectory import Trajectory
from ..routines.records import RoutinePlan

STRAIGHT_TOL_IN = 1e-3
"""A leg is straight when every point of it is within this of its chord (in): 25 micrometres, far below
what a robot drives to, and above the 3e-4 in by which a spike row's pass strays from its line where it
is part of a joined path (one quintic refitted through the whole chain, routines/chain.py)."""

MOVING_TOL_IN_PER_S = 1e-6
"""A segment ends (or starts) moving when its translational speed there is above this (in/s): the plan
runs on into the next segment at speed (docs/design.md §10)."""

STILL_TOL = 1e-9
"""A segment stands still (a hold or a turn in place) when its position moves less than this (in);
a turn in place is one whose heading changes by more than this (rad)."""

_JAVA_NAME = re.compile(r"[A-Za-z_$][A-Za-z0-9_$]*")
_JAVA_KEYWORDS = frozenset(
    "abstract assert boolean break byte case catch char class const continue default do double else enum "
    "extends final finally float for goto if implements import instanceof int interface long native new "
    "package private protected public return short static strictfp super switch synchronized this throw "
    "throws transient try void volatile while true false null var record yield".split()
)


def java_class_name(class_name: object) -> str:
    """``class_name`` if it is a Java identifier and not a keyword, else a ParameterError."""
    if (
        not isinstance(class_name, str)
        or not _JAVA_NAME.fullmatch(class_name)
        or class_name in _JAVA_KEYWORDS
    ):
        raise ParameterError(f"class_name must be a Java identifier, got {class_name!r}")
    return class_name


def class_name_for_file(path: str | os.PathLike) -> str:
    """The class a ``.java`` file must declare: Java names a public class after its file, so
    ``MyAuto.java`` holds ``MyAuto``.

    Raises:
        ParameterError: the file does not end in ``.java``, or its name is not a Java class name (the
            message names the file and suggests one, ``my-auto.java`` -> ``MyAuto.java``).
    """
    file = Path(path)
    suggestion = _suggest_class_name(file.stem if file.suffix == ".java" else file.name)
    if file.suffix != ".java":
        raise ParameterError(
            f"{str(path)!r} must end in .java: a Java class lives in a file named after it, e.g. "
            f"{suggestion}.java"
        )
    name = file.stem
    if not _JAVA_NAME.fullmatch(name) or name in _JAVA_KEYWORDS:
        raise ParameterError(
            f"{str(path)!r}: Java names a class after its file, and {name!r} is not a Java class name "
            f"(letters, digits, _ or $, not starting with a digit, not a keyword); name the file e.g. "
            f"{suggestion}.java"
        )
    return name


def _suggest_class_name(text: str) -> str:
    """A Java class name made of the letters and digits of ``text``: ``my-auto`` -> ``MyAuto``."""
    name = "".join(w[:1].upper() + w[1:] for w in re.findall(r"[A-Za-z0-9]+", text)) or "BasebotAuto"
    return "Auto" + name if name[0].isdigit() else name


def plan_and_trajectory(plan_or_trajectory: object) -> tuple[RoutinePlan | None, Trajectory]:
    """``(plan, its trajectory)`` for a RoutinePlan, ``(None, trajectory)`` for a Trajectory."""
    if isinstance(plan_or_trajectory, RoutinePlan):
        return plan_or_trajectory, plan_or_trajectory.trajectory
    return None, instance_of(plan_or_trajectory, Trajectory, "plan_or_trajectory")


def java_comment(text: str) -> str:
    """``text`` safe inside a Java comment: one line, no ``*/``."""
    return text.replace("*/", "* /").replace("\n", " ")


@dataclass(frozen=True)
class PlanPart:
    """Where a segment of the routine's trajectory is: the action's index and label, the leg part
    (``"drive"``, ``"intake"``, ``"feed"``, ...) and its speed cap (in/s, or ``None``)."""

    index: int
    label: str
    part: str
    speed_cap_in_per_s: float | None = None

    def note(self) -> str:
        """`` (action i, label: part)``, for a comment."""
        return f" (action {self.index}, {self.label}: {self.part})"


def parts_of_segments(plan: RoutinePlan | None) -> dict[int, PlanPart]:
    """``{id(segment): PlanPart}`` for every segment of the plan's trajectory, read off its typed legs
    (each :class:`~basebot_plan.routines.records.LegPart` holds the trajectory piece it drives);
    empty without a plan."""
    if plan is None:
        return {}
    return {
        id(segment): PlanPart(leg.index, leg.label, part.what, part.speed_cap_in_per_s)
        for leg in plan.timeline
        for part in leg.parts
        for segment in part.trajectory.segments
    }


def note(where: PlanPart | None) -> str:
    """:meth:`PlanPart.note`, or ``""`` without a plan."""
    return "" if where is None else where.note()


def end_speeds(segment) -> tuple[float, float]:
    """A segment's translational speed (in/s) at its start and at its end."""
    vel = segment.sample_field(np.array([0.0, float(segment.duration)]))[1]
    return float(np.hypot(*vel[0, :2])), float(np.hypot(*vel[1, :2]))


def runs_on(previous, segment) -> bool:
    """True when ``previous`` ends moving and ``segment`` starts at that speed: the plan does not stop
    between them (a join at speed, docs/design.md §10)."""
    if previous is None:
        return False
    speed = end_speeds(previous)[1]
    return speed > MOVING_TOL_IN_PER_S and abs(end_speeds(segment)[0] - speed) <= 1e-6 * max(1.0, speed)


def within_chord(points_xy: np.ndarray, start_xy: np.ndarray, end_xy: np.ndarray) -> bool:
    """Every point (N, 2) within :data:`STRAIGHT_TOL_IN` of the line through ``start_xy`` and ``end_xy``."""
    chord = end_xy - start_xy
    normal = np.array([-chord[1], chord[0]]) / np.hypot(*chord)
    return bool(np.max(np.abs((points_xy - start_xy) @ normal)) <= STRAIGHT_TOL_IN)


def segment_still(segment, pose0: np.ndarray) -> bool:
    """True when the segment's translation stays at ``pose0`` (a hold or a turn in place)."""
    poses = segment.sample_field(np.linspace(0.0, segment.duration, 9))[0]
    return bool(np.max(np.abs(poses[:, :2] - pose0[:2])) <= STILL_TOL)


def segment_straight(segment, pose0: np.ndarray, pose1: np.ndarray) -> bool:
    """True when the segment's translation runs along the chord from ``pose0`` to ``pose1``."""
    poses = segment.sample_field(np.linspace(0.0, segment.duration, 33))[0][:, :2]
    return within_chord(poses, pose0[:2], pose1[:2])


def free_path_pieces(segment) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, float, float]]:
    """An :class:`~basebot_plan.motion.OptimalSegment` as the curve pieces a Java path is built
    of: per interval that moves (its chord longer than :data:`STILL_TOL`), the exact quadratic Bezier
    control points of its translation (constant acceleration: P0 = q_k, P1 = q_k + v_k dt / 2,
    P2 = q_{k+1}), each (2,), and its start and end headings (rad)."""
    t, q, v = segment.t_knots_s, segment.pose_knots, segment.vel_knots
    out = []
    for k in range(len(t) - 1):
        if np.hypot(*(q[k + 1, :2] - q[k, :2])) <= STILL_TOL:
            continue
        dt = t[k + 1] - t[k]
        out.append(
            (q[k, :2], q[k, :2] + 0.5 * dt * v[k, :2], q[k + 1, :2], float(q[k, 2]), float(q[k + 1, 2]))
        )
    return out


def free_path_knots(segment, min_step_in: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Knots of an :class:`~basebot_plan.motion.OptimalSegment` for a spline through them: the
    poses (M, 3) about ``min_step_in`` apart (the last always kept) after the first, and the direction
    of travel at each (M,) (rad): the velocity's where the robot moves, else the chord's to the next
    knot. The first entry is the start (its tangent the first direction of travel)."""
    q, v = segment.pose_knots, segment.vel_knots
    keep = [0]
    for k in range(1, len(q)):
        if np.hypot(*(q[k, :2] - q[keep[-1], :2])) >= min_step_in or k == len(q) - 1:
            keep.append(k)
    poses = q[keep]
    tangents = []
    for i, k in enumerate(keep):
        if np.hypot(*v[k, :2]) > 1e-6:
            tangents.append(math.atan2(v[k, 1], v[k, 0]))
        else:
            a, b = (poses[i], poses[i + 1]) if i + 1 < len(keep) else (poses[i - 1], poses[i])
            tangents.append(math.atan2(b[1] - a[1], b[0] - a[0]))
    return poses, np.array(tangents)
