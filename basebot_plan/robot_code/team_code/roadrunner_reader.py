"""RoadRunner 1.0 ``actionBuilder`` chains read into drives, turns, waits and the team's actions, with
RoadRunner's own geometry (road-runner 1.0 ``Builders.kt`` and ``Actions.kt``; docs/import.md):

- ``splineTo*`` is a quintic Hermite in its own parameter from the pose before to the call's position,
  first derivatives the tangents times the chord length |p1 - p0| at both ends (RoadRunner's "tangent
  magnitude"), second derivatives zero (``PositionPathSeqBuilder.splineTo``); ``strafeTo*``, ``lineToX*``
  and ``lineToY*`` are lines (``lineToX`` along the current tangent to x; ``strafeTo`` sets the tangent to
  its chord).
- Heading: no suffix follows the tangent with the offset it starts with (``TangentPath``; on a line,
  constant), ``ConstantHeading`` keeps it, ``LinearHeading`` turns linearly in arc length the shorter way
  (``LinearHeadingPath``), ``SplineHeading`` is a quintic in u = s / L from (0, rate L, accel L^2) to
  (wrap(target - start), rate L, accel L^2), each end's rate and acceleration taken from the neighbouring
  segment, or from the path's tangent where that is a spline heading too or the path's end
  (``SplineHeadingPath``, ``PosePathSeqBuilder.splineUntil``).
- RoadRunner starts a new trajectory, and stops, where the position or the tangent jumps (more than 1e-6
  rad: ``setTangent`` to another direction, a ``strafeTo`` in a new direction) and where the heading's
  rate or acceleration jumps between two segments that are not spline headings; and at every ``turn``,
  ``turnTo``, ``waitSeconds``, ``stopAndAdd`` and ``endTrajectory``. A new trajectory starts with its
  tangent along the robot's heading (``TrajectoryBuilder(beginPose)``).
"""

from __future__ import annotations

import math

import numpy as np

from ...geometry import wrap_angle_float
from .curves import HeadingSpec, Piece, PieceGeometry, TeamPath, angle_derivatives, hermite_quintic_points
from .model import Drive, LimitFound, TeamAction, TeamAuto, TurnInPlace, WaitStill
from .source import Call, SourceFile
from .values import AccelLimit, Pose2, Vec, VelLimit, is_number

TANGENT_TOL_RAD = 1e-6
"""RoadRunner's continuity tolerance: a tangent or heading rate that jumps by more than this starts a new
trajectory (``Builders.kt``)."""

_MOTIONS = {
    "lineToX": ("lineToX", "tangent"),
    "lineToXConstantHeading": ("lineToX", "constant"),
    "lineToXLinearHeading": ("lineToX", "linear"),
    "lineToXSplineHeading": ("lineToX", "spline"),
    "lineToY": ("lineToY", "tangent"),
    "lineToYConstantHeading": ("lineToY", "constant"),
    "lineToYLinearHeading": ("lineToY", "linear"),
    "lineToYSplineHeading": ("lineToY", "spline"),
    "strafeTo": ("strafeTo", "tangent"),
    "strafeToConstantHeading": ("strafeTo", "constant"),
    "strafeToLinearHeading": ("strafeTo", "linear"),
    "strafeToSplineHeading": ("strafeTo", "spline"),
    "splineTo": ("splineTo", "tangent"),
    "splineToConstantHeading": ("splineTo", "constant"),
    "splineToLinearHeading": ("splineTo", "linear"),
    "splineToSplineHeading": ("splineTo", "spline"),
}
"""Each motion call: (its position path, its heading)."""
_OTHER = (
    "setTangent setReversed turn turnTo waitSeconds endTrajectory fresh stopAndAdd afterTime afterDisp build"
).split()
LIMIT_NAMES = {
    "maxWheelVel": ("limits", "max_wheel_speed_in_per_s"),
    "minProfileAccel": ("limits", "min_accel_in_per_s2"),
    "maxProfileAccel": ("limits", "max_accel_in_per_s2"),
    "maxAngVel": ("limits", "max_angular_speed_rad_per_s"),
    "maxAngAccel": ("limits", "max_angular_accel_rad_per_s2"),
    "inPerTick": ("drive", "in_per_tick"),
    "lateralInPerTick": ("drive", "lateral_in_per_tick"),
    "trackWidthTicks": ("drive", "track_width_ticks"),
    "kS": ("feedforward", "ks_volts"),
    "kV": ("feedforward", "kv_volts_per_tick_per_s"),
    "kA": ("feedforward", "ka_volts_per_tick_per_s2"),
}
"""The quickstart ``MecanumDrive.Params`` fields the reader takes as the team's limits, and the robot
file's keys they set."""


def read_roadrunner(file: SourceFile) -> TeamAuto:
    """The RoadRunner auto in ``file``: every ``actionBuilder`` chain (and every chain that continues a
    builder variable, ``tab1.endTrajectory().fresh()...``) in source order, one after another.

    Raises:
        ProblemFileError: no chain, a call the reader does not take (naming it, its line and the calls
            it takes), a value it cannot read, a chain in a loop, or chains that do not continue each
            other.
    """
    chains = file.chains(frozenset({"actionBuilder"}), builder_variables=True)
    if not chains:
        raise file.error(None, "no drive.actionBuilder(...) chain found: is this a RoadRunner 1.0 auto?")
    builder = _Builder(file)
    ends: dict[str, np.ndarray] = {}
    start_pose = None
    for chain in chains:
        first = chain.calls[0]
        if chain.continues:
            pose = ends.get(chain.continues)
            if pose is None:
                raise file.error(
                    first.token, f"{chain.continues} is used before its chain is built", first.name
                )
            builder.continue_from(pose, first)
            calls = chain.calls
        else:
            pose = file.argument(first, 0) if first.spans else None
            if not isinstance(pose, Pose2):
                raise file.error(first.token, "actionBuilder takes the start pose, a Pose2d", first.name)
            pose = np.array([pose.x, pose.y, pose.heading])
            if start_pose is None:
                start_pose = pose
                builder.start(pose)
            else:
                builder.continue_from(pose, first)
            calls = chain.calls[1:]
        for call in calls:
            builder.call(call)
        builder.stop("the chain ends")
        if chain.variable:
            ends[chain.variable] = builder.pose.copy()
    if not builder.steps:
        raise file.error(chains[0].calls[0].token, "the actionBuilder chains hold no motion", "actionBuilder")
    return TeamAuto(
        file.source, "roadrunner", start_pose, tuple(builder.steps), _limits(file), tuple(builder.notes)
    )


def _limits(file: SourceFile) -> tuple[LimitFound, ...]:
    out = []
    for name in LIMIT_NAMES:
        starts = file.constants.declared.get(name)
        if starts:
            token = file.tokens[starts[0] - 2]
            value = file.constants.value(token)
            if is_number(value):
                out.append(LimitFound(name, float(value), token.line))
    return tuple(out)


class _Builder:
    """RoadRunner's builder state while the calls are read (module docstring)."""

    def __init__(self, file: SourceFile):
        self.file = file
        self.steps: list = []
        self.notes: list[str] = []
        self.pieces: list[dict] = []
        self.markers: list[tuple[int, TeamAction]] = []  # (pieces before it, marker) along the drive read
        self.pose = np.zeros(3)
        self.tangent = 0.0

    def start(self, pose: np.ndarray) -> None:
        self.pose, self.tangent = pose.copy(), float(pose[2])

    def continue_from(self, pose: np.ndarray, call: Call) -> None:
        """A later chain must start where the one before it ends."""
        gap = float(np.hypot(*(pose[:2] - self.pose[:2])))
        turn = abs(wrap_angle_float(float(pose[2] - self.pose[2])))
        if gap > 1e-6 or turn > 1e-6:
            raise self.file.error(
                call.token,
                f"this chain starts at ({pose[0]:g}, {pose[1]:g}, {math.degrees(pose[2]):g} deg) but the one "
                f"before it ends at ({self.pose[0]:g}, {self.pose[1]:g}, "
                f"{math.degrees(self.pose[2]):g} deg): "
                "the reader runs the chains one after another (a file with alternatives chosen at run time: "
                "keep one of them)",
                call.name,
            )
        self.tangent = float(self.pose[2])

    def call(self, call: Call) -> None:
        name = call.name
        if name in _MOTIONS:
            self.motion(call, *_MOTIONS[name])
        elif name == "setTangent":
            self.set_tangent(self.number(call, 0), call)
        elif name == "setReversed":
            reversed_ = self.boolean(call)
            self.set_tangent(float(self.pose[2]) + (math.pi if reversed_ else 0.0), call)
        elif name in ("turn", "turnTo"):
            self.stop(f"{name} at line {call.line}")
            value = self.number(call, 0)
            if len(call.spans) > 1:
                self.notes.append(
                    f"line {call.line}: {name}'s TurnConstraints override is not read: the turn is timed "
                    "within the team's limits"
                )
            angle = value if name == "turn" else wrap_angle_float(value - float(self.pose[2]))
            self.steps.append(TurnInPlace(*(float(v) for v in self.pose), angle, call.line, name))
            self.pose[2] += angle
            self.tangent = float(self.pose[2])
        elif name == "waitSeconds":
            self.stop(f"waitSeconds at line {call.line}")
            duration = self.number(call, 0)
            if duration < 0.0:
                raise self.file.error(call.token, f"waitSeconds({duration:g}) must be >= 0", name)
            self.steps.append(WaitStill(duration, call.line))
        elif name in ("endTrajectory", "fresh", "build"):
            self.stop(f"{name} at line {call.line}")
        elif name in ("stopAndAdd", "afterTime", "afterDisp"):
            stops = name == "stopAndAdd"
            if stops:
                self.stop(f"stopAndAdd at line {call.line}")
            lo, hi = call.spans[-1] if call.spans else (0, 0)
            action = TeamAction(f"{name}: {self.file.text(lo, hi)}", call.line, stops)
            if self.pieces:
                self.markers.append((len(self.pieces), action))
            else:
                self.steps.append(action)
        else:
            raise self.file.error(
                call.token,
                f".{name}(...) is not a builder call the reader takes: it reads {sorted(_MOTIONS)} and "
                f"{_OTHER}; move the team's own code into stopAndAdd(...) or a marker",
                name,
            )

    def number(self, call: Call, index: int) -> float:
        if index >= len(call.spans):
            raise self.file.error(call.token, f"{call.name} needs argument {index + 1}", call.name)
        value = self.file.argument(call, index)
        if not is_number(value):
            raise self.file.error(
                call.token, f"argument {index + 1} of {call.name} must be a number", call.name
            )
        return float(value)

    def boolean(self, call: Call) -> bool:
        lo, hi = call.spans[0] if call.spans else (0, 0)
        text = self.file.text(lo, hi)
        if text not in ("true", "false"):
            raise self.file.error(call.token, f"setReversed takes true or false, got {text!r}", call.name)
        return text == "true"

    def set_tangent(self, tangent: float, call: Call) -> None:
        if abs(wrap_angle_float(tangent - self.tangent)) > TANGENT_TOL_RAD:
            self.flush(f"setTangent at line {call.line} turns the direction of travel")
        self.tangent = tangent

    def motion(self, call: Call, base: str, kind: str) -> None:
        file = self.file
        nargs = 1 if base in ("lineToX", "lineToY", "strafeTo") and kind in ("tangent", "constant") else 2
        if len(call.spans) < nargs:
            raise file.error(call.token, f"{call.name} needs {nargs} argument(s)", call.name)
        target_heading = None
        p0 = self.pose[:2].copy()
        if base in ("lineToX", "lineToY"):
            value = self.number(call, 0)
            c, s = math.cos(self.tangent), math.sin(self.tangent)
            along = c if base == "lineToX" else s
            if abs(along) <= TANGENT_TOL_RAD:
                other = "lineToY" if base == "lineToX" else "lineToX"
                raise file.error(
                    call.token, f"{call.name}: the tangent is orthogonal to the axis; use {other}", base
                )
            k = (value - p0[0 if base == "lineToX" else 1]) / along
            p1 = p0 + k * np.array([c, s])
            if kind in ("linear", "spline"):
                target_heading = self.number(call, 1)
        else:
            where = file.argument(call, 0)
            if base == "splineTo" and kind in ("linear", "spline"):
                if not isinstance(where, Pose2):
                    raise file.error(call.token, f"{call.name} takes a Pose2d and a tangent", call.name)
                target_heading = where.heading
            elif not isinstance(where, Vec):
                raise file.error(call.token, f"{call.name} takes a Vector2d first", call.name)
            elif kind in ("linear", "spline"):
                target_heading = self.number(call, 1)
            p1 = np.array([where.x, where.y])
        chord = p1 - p0
        dist = float(np.hypot(*chord))
        if dist < 1e-9:
            raise file.error(call.token, f"{call.name} goes nowhere: it ends where it starts", call.name)
        if base == "splineTo":
            end_tangent = self.number(call, 1)
            d0 = dist * np.array([math.cos(self.tangent), math.sin(self.tangent)])
            d1 = dist * np.array([math.cos(end_tangent), math.sin(end_tangent)])
            points, begin_tangent = hermite_quintic_points(p0, d0, p1, d1), self.tangent
        else:
            begin_tangent = end_tangent = math.atan2(chord[1], chord[0])
            points = np.array([p0, p1])
        jump = wrap_angle_float(begin_tangent - self.tangent)
        if abs(jump) > TANGENT_TOL_RAD:
            self.flush(f"the tangent jumps by {math.degrees(jump):.1f} deg at {call.name} (line {call.line})")
        extra = [file.argument(call, i) for i in range(nargs, len(call.spans))]
        vel = next((a for a in extra if isinstance(a, VelLimit)), None)
        accel = next((a for a in extra if isinstance(a, AccelLimit)), None)
        if len(extra) != (vel is not None) + (accel is not None):
            raise file.error(
                call.token, f"{call.name}: its extra arguments must be vel/accel constraints", call.name
            )
        self.pieces.append(
            {
                "points": points,
                "kind": kind,
                "target": target_heading,
                "call": call,
                "vel": vel,
                "accel": accel,
            }
        )
        self.pose[:2] = p1
        self.pose[2] = self._end_heading(self.pieces[-1], float(self.pose[2]), begin_tangent)
        self.tangent = end_tangent

    def _end_heading(self, piece: dict, start: float, begin_tangent: float) -> float:
        piece["start"], piece["begin_tangent"] = start, begin_tangent
        if piece["kind"] == "constant":
            return start
        if piece["kind"] in ("linear", "spline"):
            return start + wrap_angle_float(piece["target"] - start)
        geometry = PieceGeometry(Piece(piece["points"], _tangent_spec(piece)))
        s = np.linspace(0.0, geometry.length_in, 65)
        return float(np.unwrap(geometry.derivatives(s)[0][:, 2])[-1])

    def stop(self, why: str) -> None:
        """The robot stops here: the drive so far (if any) ends."""
        self.flush(why)
        self.tangent = float(self.pose[2])

    def flush(self, why: str) -> None:
        if not self.pieces:
            return
        groups = _heading_groups(self.pieces, why)
        end = 0
        for k, (group, reason) in enumerate(groups):
            pieces = tuple(p["piece"] for p in group)
            self.steps.append(
                Drive(
                    TeamPath(pieces),
                    tuple(p["vel"] for p in group),
                    tuple(p["accel"] for p in group),
                    group[0]["call"].line,
                    reason,
                )
            )
            start, end = end, end + len(group)
            last = k == len(groups) - 1
            # a marker counts from the end of the calls before it: it belongs to the drive of the next call
            self.steps += [m for n, m in self.markers if start <= n < end or (last and n >= end)]
        self.pieces, self.markers = [], []


def _tangent_spec(piece: dict) -> HeadingSpec:
    return HeadingSpec(
        "tangent", piece["start"], offset=wrap_angle_float(piece["start"] - piece["begin_tangent"])
    )


def _eager_spec(piece: dict) -> HeadingSpec:
    kind, start = piece["kind"], piece["start"]
    if kind == "tangent":
        return _tangent_spec(piece)
    if kind == "constant":
        return HeadingSpec("constant", start)
    return HeadingSpec("linear_s", start, delta=wrap_angle_float(piece["target"] - start))


def _heading_groups(pieces: list[dict], why: str) -> list[tuple[list[dict], str]]:
    """Resolve each piece's heading (spline headings from their neighbours) and cut the run where the
    heading's rate or acceleration jumps between two segments that are not spline headings."""
    for p in pieces:
        if p["kind"] != "spline":
            p["piece"] = Piece(p["points"], _eager_spec(p), p["call"].line, p["call"].name)
    ends = [_jets(p) for p in pieces]
    for k, p in enumerate(pieces):
        if p["kind"] == "spline":
            geometry = PieceGeometry(Piece(p["points"], HeadingSpec("constant", 0.0)))
            length = geometry.length_in
            before = (
                ends[k - 1][1] if k > 0 and pieces[k - 1]["kind"] != "spline" else _tangent_jet(geometry, 0.0)
            )
            after = (
                ends[k + 1][0]
                if k + 1 < len(pieces) and pieces[k + 1]["kind"] != "spline"
                else _tangent_jet(geometry, length)
            )
            delta = wrap_angle_float(p["target"] - p["start"])
            coeffs = spline_heading_coefficients(
                (0.0, before[0] * length, before[1] * length**2),
                (delta, after[0] * length, after[1] * length**2),
            )
            p["piece"] = Piece(
                p["points"],
                HeadingSpec("spline_s", p["start"], coeffs=coeffs),
                p["call"].line,
                p["call"].name,
            )
    groups, current = [], [pieces[0]]
    for k in range(1, len(pieces)):
        a, b = pieces[k - 1], pieces[k]
        if a["kind"] != "spline" and b["kind"] != "spline":
            (r0, c0), (r1, c1) = ends[k - 1][1], ends[k][0]
            if abs(r1 - r0) > TANGENT_TOL_RAD or abs(c1 - c0) > TANGENT_TOL_RAD:
                groups.append(
                    (
                        current,
                        f"the heading's rate jumps from {r0:.4g} to {r1:.4g} rad/in at {b['call'].name} "
                        f"(line {b['call'].line})",
                    )
                )
                current = []
        current.append(b)
    groups.append((current, why))
    return groups


def _jets(p: dict) -> tuple[tuple[float, float], tuple[float, float]]:
    """(rate, acceleration) of a non-spline piece's heading in s at its start and end (rad/in, rad/in^2)."""
    if p["kind"] == "spline":
        return (0.0, 0.0), (0.0, 0.0)
    geometry = PieceGeometry(p["piece"])
    _, dq, ddq = geometry.derivatives(np.array([0.0, geometry.length_in]))
    return (float(dq[0, 2]), float(ddq[0, 2])), (float(dq[1, 2]), float(ddq[1, 2]))


def _tangent_jet(geometry: PieceGeometry, s: float) -> tuple[float, float]:
    """The path tangent's rate and acceleration in s at s (RoadRunner's ``posPath[s, 4].drop(1)``)."""
    p_s, p_ss, p_sss = geometry.translation_derivatives(np.array([s]))
    rate, accel = angle_derivatives(p_s, p_ss, p_sss)
    return float(rate[0]), float(accel[0])


def spline_heading_coefficients(begin: tuple[float, float, float], end: tuple[float, float, float]) -> tuple:
    """The power-basis coefficients (u^0 .. u^5) of RoadRunner's ``QuinticSpline1d(begin, end)``: value,
    first and second derivative in u at u = 0 and u = 1 (``Curves.kt``)."""
    b0, b1, b2 = begin
    e0, e1, e2 = end
    a = -6.0 * b0 - 3.0 * b1 - 0.5 * b2 + 6.0 * e0 - 3.0 * e1 + 0.5 * e2
    b = 15.0 * b0 + 8.0 * b1 + 1.5 * b2 - 15.0 * e0 + 7.0 * e1 - e2
    c = -10.0 * b0 - 6.0 * b1 - 1.5 * b2 + 10.0 * e0 - 4.0 * e1 + 0.5 * e2
    return (b0, b1, 0.5 * b2, c, b, a)
