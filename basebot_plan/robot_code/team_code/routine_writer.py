"""A team's auto as a routine file (``plan`` and ``export`` take it; docs/import.md).

Each drive becomes ``drive`` actions through the library's poses: every call's end pose, and between
them points of the library's own curve at most :data:`SAMPLE_STEP_IN` apart (and
:data:`SAMPLE_TURN_DEG` of heading or of direction of travel), because a routine's drive is this
project's spline through its waypoints and knows no tangents (so the spline keeps to the library's curve
within 0.05 in, a test measures it). The heading is ``constant`` where the library holds it, else
``spline`` through the library's headings at those points. A velocity override's cap becomes the drive's
``speed_in_per_s`` (one drive per run of pieces with the same cap). Where the library stops after a
drive (a new trajectory or path chain) and nothing else stops the robot there, a ``wait`` of 0 s keeps
the stop (delete it to let ``plan`` run on at speed). A turn becomes ``turn`` (in steps under 180 deg), a
wait ``wait``. The team's own actions are not read: one the library stops for (``stopAndAdd``) becomes a
``wait`` of 0 s (the robot stops there, as it does on the field; give it its time), a marker a comment at
its place. The routine does not shoot or intake for them.
"""

from __future__ import annotations

import math
import os
import tomllib

import numpy as np

from ..._checks import instance_of
from ..._files import check_path, write_atomic
from ...errors import ParameterError
from ...field import ALLIANCES, Field, load_field
from ...routines.routine import Routine
from ...routines.routine_file import routine_from_mapping
from .check import ImportCheck
from .model import Drive, TeamAction, TeamAuto, TurnInPlace, WaitStill

SAMPLE_STEP_IN = 3.0
"""The largest distance between two waypoints written for a drive (in)."""

SAMPLE_TURN_DEG = 15.0
"""The largest change of heading, or of the direction of travel, between two waypoints written for a drive
(deg)."""


def routine_text(auto: TeamAuto, name: str, alliance: str = "red", checked: ImportCheck | None = None) -> str:
    """The routine file (TOML) of ``auto`` (module docstring); with ``checked`` (:func:`~.check_team_auto`
    of it), its times and the limits the library's timing breaks as comments, at the top and per drive."""
    deg = math.degrees
    start = auto.start_pose
    lines = [
        f"# Read by basebot-plan import from {auto.source} ({auto.library}): the drives go through the",
        "# library's poses and points of its curves; the team's own actions are comments.",
    ]
    if checked is not None:
        lines.append(
            f"# On the library's geometry within the team's limits: {checked.ours_s:.2f} s with our timing, "
            f"{checked.library_s:.2f} s as {auto.library} times it (the team's actions not timed)."
        )
    lines += [
        f"name = {_quote(name)}",
        f'alliance = "{alliance}"',
        f"start = [{_num(start[0])}, {_num(start[1])}, {_num(deg(start[2]))}]",
    ]
    legs = {} if checked is None else {leg.index: leg for leg in checked.legs}
    for index, step in enumerate(auto.steps):
        if isinstance(step, Drive):
            leg = legs.get(index)
            if leg is not None:
                lines += ["", f"# ours {leg.ours_s:.2f} s, {auto.library}'s {leg.library_s:.2f} s"]
                lines += [f"# {auto.library}'s timing breaks {b}" for b in leg.breaks]
            lines += _drive_actions(step)
            if not _stops_next(auto.steps[index + 1 :]):
                lines += ["", f"[[actions]]  # the library stops here: {step.why_stop}", 'type = "wait"']
                lines.append("duration_s = 0.0  # delete this wait to let plan run on at speed")
        elif isinstance(step, TurnInPlace):
            parts = max(1, math.ceil(abs(step.angle_rad) / (math.pi - 1e-6)))
            for k in range(parts):
                heading = step.heading_rad + step.angle_rad * (k + 1) / parts
                lines += ["", f"[[actions]]  # line {step.line}: {step.call}", 'type = "turn"']
                lines.append(f"heading_deg = {_num(deg(heading))}")
        elif isinstance(step, WaitStill):
            lines += ["", f"[[actions]]  # line {step.line}: waitSeconds", 'type = "wait"']
            lines.append(f"duration_s = {_num(step.duration_s)}")
        elif isinstance(step, TeamAction):
            text = " ".join(step.text.split())
            if step.stops:
                lines += ["", f"[[actions]]  # line {step.line}: {text}", 'type = "wait"']
                lines.append("duration_s = 0.0  # the team's action stops the robot here: give it its time")
            else:
                lines += ["", f"# line {step.line}: {text} (the team's action, along the drive)"]
    return "\n".join(lines) + "\n"


def _stops_next(rest: tuple) -> bool:
    """Whether what follows a drive stops the robot anyway (a turn, a wait, a ``stopAndAdd``) or nothing
    follows; markers along the drive are looked past."""
    for step in rest:
        if isinstance(step, TeamAction) and not step.stops:
            continue
        return isinstance(step, TurnInPlace | WaitStill | TeamAction)
    return True


def _drive_actions(drive: Drive) -> list[str]:
    path = drive.path
    out = []
    runs: list[tuple[float | None, list[int]]] = []
    for k, vel in enumerate(drive.vel_limits):
        cap = None if vel is None else vel.translational_in_per_s
        if runs and runs[-1][0] == cap:
            runs[-1][1].append(k)
        else:
            runs.append((cap, [k]))
    for cap, pieces in runs:
        waypoints = []
        for k in pieces:
            lo, hi = float(path.knots_s[k]), float(path.knots_s[k + 1])
            q, dq, _ = path.derivatives(np.linspace(lo, hi, 257))
            travel = np.unwrap(np.arctan2(dq[:, 1], dq[:, 0]))
            turned = max(np.abs(np.diff(q[:, 2])).sum(), np.abs(np.diff(travel)).sum())
            n = max(
                1, math.ceil((hi - lo) / SAMPLE_STEP_IN), math.ceil(math.degrees(turned) / SAMPLE_TURN_DEG)
            )
            waypoints += list(path.eval(np.linspace(lo, hi, n + 1)[1:]))
        kinds = {path.pieces[k].heading.kind for k in pieces}
        heading = "constant" if kinds == {"constant"} else "spline"
        calls = ", ".join(dict.fromkeys(path.pieces[k].call for k in pieces))
        out += ["", f"[[actions]]  # line {path.pieces[pieces[0]].line}: {calls}", 'type = "drive"']
        out.append(f'heading = "{heading}"')
        if cap is not None:
            out.append(f"speed_in_per_s = {_num(cap)}")
        out.append("waypoints = [")
        out += [f"    [{_num(w[0])}, {_num(w[1])}, {_num(math.degrees(w[2]))}]," for w in waypoints]
        out.append("]")
    return out


def _num(value: float) -> str:
    """A TOML float that reads back to the same double."""
    return repr(float(value))


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'


def write_routine(
    auto: TeamAuto,
    path: str | os.PathLike | None = None,
    *,
    name: str | None = None,
    alliance: str | None = None,
    field: Field | None = None,
    checked: ImportCheck | None = None,
) -> Routine:
    """The routine of ``auto``, read back from its own text by the routine-file reader (so what is
    written loads), and written atomically to ``path`` when given (``name``, ``checked``: as
    :func:`routine_text` takes them; ``alliance``: the one the coordinates are written for, by default red
    for a start at y >= 0, blue below; ``field``: the field it is read against, DECODE's by default).

    Raises:
        ProblemFileError: the routine does not load (a pose outside the field, ...), naming the key.
        ParameterError: an argument of the wrong type, or ``path`` cannot be written.
    """
    instance_of(auto, TeamAuto, "auto", "read one with read_team_code(path)")
    if checked is not None:
        instance_of(checked, ImportCheck, "checked", "make it with check_team_auto(auto)")
    name = (
        f"Imported from {os.path.basename(auto.source)}" if name is None else instance_of(name, str, "name")
    )
    if alliance is not None and alliance not in ALLIANCES:
        raise ParameterError(f"alliance must be one of {list(ALLIANCES)} or None, got {alliance!r}")
    if alliance is None:  # red's goal, rows and gate are at y > 0 on the DECODE field, blue's mirrored
        alliance = "red" if auto.start_pose[1] >= 0.0 else "blue"
    text = routine_text(auto, name, alliance, checked)
    field = load_field() if field is None else instance_of(field, Field, "field", "use load_field()")
    routine = routine_from_mapping(tomllib.loads(text), str(path or "<imported routine>"), field)
    if path is not None:
        write_atomic(check_path(path, "path"), lambda handle: handle.write(text.encode("utf-8")))
    return routine
