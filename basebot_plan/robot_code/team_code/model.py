"""What the readers make of a team's auto: its start, then drives (from rest to rest, each a
:class:`~.curves.TeamPath` as the library draws it), turns in place, waits and the team's own actions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import TeamPath
from .values import AccelLimit, VelLimit


@dataclass(frozen=True)
class Drive:
    """A drive from rest to rest: the library profiles it as one, and stops at its end.

    Attributes:
        path: the library's geometry.
        vel_limits: per piece, the call's velocity override (``None``: the drive's default).
        accel_limits: per piece, the call's acceleration override (``None``: the default).
        line: the line of its first call.
        why_stop: why the library stops at its end (``"turnTo at line 12"``, ``"the tangent jumps by ..."``).
    """

    path: TeamPath
    vel_limits: tuple[VelLimit | None, ...]
    accel_limits: tuple[AccelLimit | None, ...]
    line: int
    why_stop: str = ""

    @property
    def start_pose(self) -> np.ndarray:
        return self.path.eval(np.array([0.0]))[0]

    @property
    def end_pose(self) -> np.ndarray:
        return self.path.eval(np.array([self.path.length_in]))[0]


@dataclass(frozen=True)
class TurnInPlace:
    """A turn in place by ``angle_rad`` (the sign is the way it turns) from ``heading_rad``, at (x, y)."""

    x_in: float
    y_in: float
    heading_rad: float
    angle_rad: float
    line: int
    call: str


@dataclass(frozen=True)
class WaitStill:
    """``waitSeconds``: stand still ``duration_s``."""

    duration_s: float
    line: int


@dataclass(frozen=True)
class TeamAction:
    """A call of the team's own (``stopAndAdd(shooter.fire())``, a marker): not run, its time unknown;
    ``stops``: the library stops the drive for it."""

    text: str
    line: int
    stops: bool


Step = Drive | TurnInPlace | WaitStill | TeamAction


@dataclass(frozen=True)
class LimitFound:
    """A drive limit the file sets: its name in the team's code, the value and the line."""

    name: str
    value: float
    line: int


@dataclass(frozen=True)
class TeamAuto:
    """A team's auto as read.

    Attributes:
        source: the file.
        library: ``"roadrunner"`` or ``"pedro"``.
        start_pose: (3,) the start, field frame (in, in, rad).
        steps: its drives, turns, waits and the team's actions, in order.
        limits: the drive limits the file sets (RoadRunner's ``maxWheelVel``..., Pedro's ``xVelocity``...).
        notes: what the reader assumed where the file leaves it open.
    """

    source: str
    library: str
    start_pose: np.ndarray
    steps: tuple[Step, ...]
    limits: tuple[LimitFound, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def drives(self) -> tuple[Drive, ...]:
        return tuple(s for s in self.steps if isinstance(s, Drive))
