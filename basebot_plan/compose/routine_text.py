"""The composed routine as a routine file: TOML in the shipped files' form, with a header saying how it
was composed (README.md, "Composing routines").

Every number is written with two decimals, and the poses were rounded to them before anything was
planned, so the file reads back to exactly the routine that was planned.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .search import Step
from .stages import GATE, PRELOAD


def routine_name(alliance: str, start: str, steps: Sequence[Step], park: bool) -> str:
    """``"Composed: red goal_side, preload, goal_side, middle, gate, leave"``."""
    return f"Composed: {alliance} {start}, {summary(steps, park)}"


def summary(steps: Sequence[Step], park: bool) -> str:
    """The sources in order, and ``leave`` where it parks: ``"preload, goal_side, gate, leave"``."""
    return ", ".join([s.source for s in steps] + (["leave"] if park else []))


def routine_text(
    *,
    header: Sequence[str],
    alliance: str,
    start: str,
    time_limit_s: float,
    preloaded: int,
    preload_colours: str,
    motif: str | None,
    steps: Sequence[Step],
    park: bool,
    poses: Sequence[tuple[float, float, float]],
    pose_labels: Sequence[str],
) -> str:
    """The routine file's text: ``header`` as comment lines, the routine's keys, then one ``[[actions]]``
    table per action (a volley's pose in degrees, with what it is in a comment)."""
    lines = [f"# {line}" if line else "#" for line in header]
    lines += [
        "",
        f'name = "{routine_name(alliance, start, steps, park)}"',
        f'alliance = "{alliance}"',
        f'start = "{start}"',
        f"time_limit_s = {time_limit_s:.2f}",
        f"preloaded = {preloaded}",
    ]
    if preloaded:
        lines.append(f'preload_colours = "{preload_colours}"')
    if motif:
        lines.append(f'motif = "{motif}"')
    for step in steps:
        if step.source == GATE:
            lines += ["", "[[actions]]", 'type = "gate"']
        elif step.source != PRELOAD:
            lines += ["", "[[actions]]", 'type = "intake"', f'row = "{step.source}"']
        x, y, heading = poses[step.pose]
        lines += [
            "",
            "[[actions]]",
            'type = "shoot"',
            f"balls = {step.balls}",
            f"pose = [{x:.2f}, {y:.2f}, {math.degrees(heading):.2f}]   # {pose_labels[step.pose]}",
        ]
    if park:
        lines += ["", "[[actions]]", 'type = "park"', 'where = "leave"']
    return "\n".join(lines) + "\n"
