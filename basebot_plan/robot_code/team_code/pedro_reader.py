"""Pedro Pathing 2.x ``pathBuilder()`` chains (and single paths, ``p = new Path(curve)`` with
``p.setLinearHeadingInterpolation(...)``) read into drives, with Pedro's own geometry: each
``addPath`` a Bezier curve through its control points (``BezierLine``: 2, ``BezierCurve``: any number),
its heading set by the interpolation that follows it (``setLinearHeadingInterpolation(start, end[,
end_t])``: linear in the curve's parameter t the shorter way, reaching ``end`` at ``end_t``;
``setConstantHeadingInterpolation``; ``setTangentHeadingInterpolation``, with ``setReversed`` the
tangent + pi; ``setHeadingInterpolation(HeadingInterpolator.linear/constant/tangent/facingPoint(...))``;
none: the tangent, Pedro's default).

Pedro's frame is turned into the field frame with :func:`~basebot_plan.robot_code.pedro_paths.pedro_to_field`,
the inverse of the map ``export --format pedro`` writes with. Each chain is one drive from rest to rest
(Pedro moves on between the paths of a chain and stops at its end); the chains run in the order the file
builds them. Where a path's heading starts away from the heading the robot has (a new chain, or a
linear interpolation that does not start where the last ended), the robot turns in place first.
"""

from __future__ import annotations

import math

import numpy as np

from ...geometry import turn_offset, wrap_angle_float
from ..pedro_paths import pedro_to_field
from .curves import HeadingSpec, Piece, PieceGeometry, TeamPath
from .expressions import interpolation
from .model import Drive, LimitFound, TeamAction, TeamAuto, TurnInPlace
from .source import Call, SourceFile
from .values import Bezier, Interpolation, PedroPose, is_number

HEADING_JUMP_TOL_RAD = 1e-6
"""A path whose heading starts further than this from the robot's is preceded by a turn in place."""

_SETTINGS = (
    "addParametricCallback addTemporalCallback addPoseCallback addCallback setGlobalDeceleration "
    "setBrakingStrength setBrakingStart setTValueConstraint setVelocityConstraint setTranslationalConstraint "
    "setHeadingConstraint setTimeoutConstraint setConstraints setNoDeceleration setGlobalConstraints"
).split()
_TAKES = [
    "addPath",
    "setLinearHeadingInterpolation",
    "setConstantHeadingInterpolation",
    "setTangentHeadingInterpolation",
    "setHeadingInterpolation",
    "setReversed",
    "build",
    *_SETTINGS,
]
_HEADING_SETTERS = _TAKES[1:6]
"""What a single ``Path`` takes after it is made (``path.setLinearHeadingInterpolation(...)``)."""
LIMIT_CALLS = {
    "xVelocity": "forward speed at full power (in/s)",
    "yVelocity": "strafe speed at full power (in/s)",
    "forwardZeroPowerAcceleration": "deceleration with the motors off, forward (in/s^2, negative)",
    "lateralZeroPowerAcceleration": "deceleration with the motors off, sideways (in/s^2, negative)",
    "maxPower": "the drive power Pedro follows at (0 to 1)",
}
"""The Pedro constants (``FollowerConstants``, ``MecanumConstants``) the reader takes as the team's limits."""


def read_pedro(file: SourceFile) -> TeamAuto:
    """The Pedro auto in ``file``: every ``pathBuilder()`` chain and every single ``new Path(...)``, in
    source order.

    Raises:
        ProblemFileError: no chain, a call or value the reader does not take (naming it and its line),
            a chain inside a loop, or a path that does not start where the one before it ends.
    """
    chains = file.chains(frozenset({"pathBuilder"})) + file.path_statements(frozenset(_HEADING_SETTERS))
    chains.sort(key=lambda chain: chain.first)
    if not chains:
        raise file.error(None, "no follower.pathBuilder() chain found: is this a Pedro Pathing 2.x auto?")
    start = _start_pose(file, chains[0].calls)
    start[2] = wrap_angle_float(float(start[2]))
    pose = start.copy()
    steps: list = []
    notes: list[str] = []
    for chain in chains:
        paths = _paths(file, chain.calls[1:])
        if not paths:
            raise file.error(chain.calls[0].token, "this pathBuilder() chain adds no path", "pathBuilder")
        pieces: list[Piece] = []
        for bezier, interp, reversed_, call in paths:
            points = pedro_to_field(np.array([[p.x, p.y] for p in bezier.points]))
            gap = float(np.hypot(*(points[0] - pose[:2])))
            if gap > 1e-6:
                raise file.error(
                    call.token,
                    f"this path starts at field ({points[0][0]:.3f}, {points[0][1]:.3f}) but the robot is at "
                    f"({pose[0]:.3f}, {pose[1]:.3f}), {gap:.3f} in away: the reader follows paths that "
                    "continue each other (start each path at the last one's end pose)",
                    call.name,
                )
            spec = _heading(interp, reversed_, points, float(pose[2]))
            if abs(spec.start - pose[2]) > HEADING_JUMP_TOL_RAD:
                if pieces:
                    steps.append(_drive(pieces, call.line, "Pedro turns toward the next path's heading"))
                    pieces = []
                angle = spec.start - float(pose[2])
                steps.append(
                    TurnInPlace(float(pose[0]), float(pose[1]), float(pose[2]), angle, call.line, "turn")
                )
                notes.append(
                    f"line {call.line}: the path's heading starts {math.degrees(angle):.1f} deg from the "
                    "robot's: "
                    "read as a turn in place before it"
                )
            piece = Piece(points, spec, call.line, call.name)
            pieces.append(piece)
            geometry = PieceGeometry(piece)
            pose = geometry.derivatives(np.array([geometry.length_in]))[0][0]
        steps.append(_drive(pieces, chain.calls[0].line, "the PathChain ends"))
        steps += [
            TeamAction(f"{c.name}: {file.text(*c.spans[-1])}", c.line, False)
            for c in chain.calls
            if c.name.startswith("add") and c.name.endswith("Callback") and c.spans
        ]
    return TeamAuto(file.source, "pedro", start, tuple(steps), _limits(file), tuple(notes))


def _drive(pieces: list[Piece], line: int, why: str) -> Drive:
    return Drive(TeamPath(tuple(pieces)), (None,) * len(pieces), (None,) * len(pieces), line, why)


def _start_pose(file: SourceFile, first_chain: tuple[Call, ...]) -> np.ndarray:
    """``setStartingPose(pose)`` in field terms, else the first path's start (its heading's start)."""
    for call in file.calls_named("setStartingPose"):
        value = file.argument(call, 0) if call.spans else None
        if isinstance(value, PedroPose):
            return pedro_to_field(np.array([value.x, value.y, value.heading]))
        raise file.error(
            call.token, "setStartingPose takes a Pose the file gives (new Pose(x, y, heading))", call.name
        )
    bezier, interp, reversed_, _ = _paths(file, first_chain[1:])[0]
    points = pedro_to_field(np.array([[p.x, p.y] for p in bezier.points]))
    heading = _heading(interp, reversed_, points, 0.0).start
    return np.array([points[0][0], points[0][1], heading])


def _paths(
    file: SourceFile, calls: tuple[Call, ...]
) -> list[tuple[Bezier, Interpolation | None, bool, Call]]:
    """(curve, interpolation, reversed, its addPath call) per ``addPath`` of a chain."""
    out: list[list] = []
    for call in calls:
        name = call.name
        if name == "addPath":
            value = file.argument(call, 0) if len(call.spans) == 1 else None
            if not isinstance(value, Bezier):
                raise file.error(
                    call.token, "addPath takes one new BezierLine(...) or new BezierCurve(...) of Poses", name
                )
            out.append([value, None, False, call])
            continue
        if name in _SETTINGS or name == "build":
            continue
        if name not in _TAKES:
            raise file.error(
                call.token,
                f".{name}(...) is not a PathBuilder call the reader takes: it reads {_TAKES}",
                name,
            )
        if not out:
            raise file.error(
                call.token, f"{name} comes before any addPath: it sets the last path's heading", name
            )
        if name == "setReversed":
            text = file.text(*call.spans[0]) if call.spans else "true"
            out[-1][2] = text != "false"
        elif name == "setTangentHeadingInterpolation":
            out[-1][1] = Interpolation("tangent")
        elif name == "setHeadingInterpolation":
            value = file.argument(call, 0) if len(call.spans) == 1 else None
            if not isinstance(value, Interpolation):
                raise file.error(call.token, "setHeadingInterpolation takes a HeadingInterpolator", name)
            out[-1][1] = value
        else:
            kind = "linear" if name == "setLinearHeadingInterpolation" else "constant"
            values = [file.argument(call, i) for i in range(len(call.spans))]
            if not all(is_number(v) for v in values):
                raise file.error(call.token, f"{name} takes numbers (radians, Pedro's frame)", name)
            out[-1][1] = interpolation(kind, [float(v) for v in values], _Where(file), call.token)
    return [tuple(p) for p in out]  # type: ignore[misc]


class _Where:
    """What :func:`~.expressions.interpolation` reports its errors through."""

    def __init__(self, file: SourceFile):
        self.file = file

    def error(self, message: str, token):
        return self.file.error(token, message, token.text)


def _heading(
    interp: Interpolation | None, reversed_: bool, points: np.ndarray, current: float
) -> HeadingSpec:
    """The path's heading in the field frame, its start on the branch nearest ``current`` (rad)."""
    kind = "tangent" if interp is None else interp.kind

    def near(heading_pedro: float) -> float:
        field = heading_pedro + math.pi / 2
        return field + float(turn_offset(field, current))

    if kind == "constant":
        return HeadingSpec("constant", near(interp.start))
    if kind == "linear":
        return HeadingSpec(
            "linear_t",
            near(interp.start),
            delta=wrap_angle_float(interp.end - interp.start),
            end_t=interp.end_t,
        )
    if kind == "facing":
        target = pedro_to_field(np.array([interp.point.x, interp.point.y]))
        d = target - points[0]
        raw = math.atan2(d[1], d[0])
        return HeadingSpec(
            "facing", raw + float(turn_offset(raw, current)), point=(float(target[0]), float(target[1]))
        )
    offset = math.pi if reversed_ else 0.0
    d = points[1] - points[0]
    raw = math.atan2(d[1], d[0]) + offset
    return HeadingSpec("tangent", raw + float(turn_offset(raw, current)), offset=offset)


def _limits(file: SourceFile) -> tuple[LimitFound, ...]:
    out = []
    for name in LIMIT_CALLS:
        for call in file.calls_named(name):
            if len(call.spans) == 1:
                value = file.argument(call, 0)
                if is_number(value):
                    out.append(LimitFound(name, float(value), call.line))
    return tuple(out)
