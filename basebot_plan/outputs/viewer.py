"""An interactive viewer of a planned routine: one self-contained HTML file (plotly, issue 9).

The file embeds plotly.js (no CDN, no network: it opens offline from disk) and holds, in the field frame
of :func:`~basebot_plan.outputs.plots.plot_routine`: the walls, launch zones, goals' bases and spike rows; the
path coloured by speed; the shots (flywheel speed, distance and margin in the hover text); and the
robot's footprint, with a line from its centre to its front, animated along the plan by a time slider
and a play button (one plotly frame every ``frame_every_s``). Underneath, on one time axis with a cursor
that follows the slider: speed, the four wheel speeds with their limit lines, and the angular rate with
its limit lines (and the tracking error of ``followed`` when given).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from .._checks import in_range, instance_of
from .._files import check_path, write_atomic
from ..errors import ParameterError
from ..footprint import footprint_corners
from ..routines.records import RoutinePlan

FIELD_RGB = (222, 226, 214)
"""The field mat's colour in the viewer (a browser test looks for it in a screenshot)."""

DIV_ID = "basebot-viewer"
"""The id of the plotly graph's ``div`` in the HTML file."""

FOOTPRINT_TRACE = "footprint"
"""The name of the animated footprint trace."""

_ALLIANCE_RGB = {"red": "rgb(214, 39, 40)", "blue": "rgb(31, 119, 180)"}
_WHEELS = ("FL", "BL", "BR", "FR")
_SAMPLE_HZ = 50.0  # profile and path samples; plenty for a 30 s routine, a few hundred kB of data


def view_routine(
    plan: RoutinePlan, path: str | os.PathLike, *, followed=None, frame_every_s: float = 0.1
) -> Path:
    """Write the interactive viewer of ``plan`` to ``path`` (an ``.html`` file, written atomically).

    Args:
        plan: a :class:`~basebot_plan.routines.records.RoutinePlan`.
        path: the HTML file to write (suffix ``.html`` or ``.htm``); its folder must exist.
        followed: a :class:`~basebot_plan.drive.follower.FollowLog` of the plan: its path (true pose,
            else the estimate) is drawn dashed on the field and its tracking error (in) under the
            angular rate.
        frame_every_s: one animation frame every this many seconds of the plan (s), in [0.02, 2]; the
            last frame is the plan's end.

    Returns:
        ``path`` as a :class:`~pathlib.Path`.

    Raises:
        ParameterError: a bad argument, or a folder that is missing or cannot be written.
    """
    instance_of(plan, RoutinePlan, "plan")
    path = check_path(path, "path")
    if path.suffix.lower() not in (".html", ".htm"):
        raise ParameterError(f"path must end in .html or .htm, got {str(path)!r}")
    frame_every_s = in_range(frame_every_s, "frame_every_s", 0.02, 2.0, "s")
    fig = routine_figure(plan, followed=followed, frame_every_s=frame_every_s)
    html = fig.to_html(
        include_plotlyjs=True,
        full_html=True,
        div_id=DIV_ID,
        auto_play=False,
        config={"displaylogo": False, "scrollZoom": True},
    )
    return write_atomic(path, lambda handle: handle.write(html.encode("utf-8")))


def routine_figure(plan: RoutinePlan, *, followed=None, frame_every_s: float = 0.1) -> go.Figure:
    """The viewer's :class:`plotly.graph_objects.Figure` (arguments as for :func:`view_routine`)."""
    if followed is not None:
        from ..drive.follower import FollowLog

        instance_of(followed, FollowLog, "followed", "pass plan.follow()'s log, or None")
    traj, field = plan.trajectory, plan.field
    t = np.linspace(0.0, traj.duration, max(2, int(traj.duration * _SAMPLE_HZ) + 1))
    state = traj.sample(t)
    speed = np.hypot(*state.vel_field[:, :2].T)
    fig = make_subplots(
        rows=4,
        cols=1,
        row_heights=[0.58, 0.14, 0.14, 0.14],
        vertical_spacing=0.05,
        specs=[[{}], [{}], [{}], [{"secondary_y": True}]],  # the tracking error (in) beside deg/s
    )
    _add_field(fig, field)
    _add_path(fig, plan, t, state.pose_field, speed, followed)
    _add_shots(fig, plan)
    _add_profiles(fig, plan, t, state, speed, followed)
    _add_robot(fig, plan, frame_every_s)
    pad = 4.0
    fig.update_xaxes(
        range=[field.x_min_in - pad, field.x_max_in + pad], title_text="x (in, toward the audience)", row=1
    )
    fig.update_yaxes(
        range=[field.y_min_in - pad, field.y_max_in + pad],
        scaleanchor="x",
        scaleratio=1.0,
        title_text="y (in, red wall to blue wall)",
        row=1,
    )
    for row in (3, 4):
        fig.update_xaxes(matches="x2", row=row)
    fig.update_xaxes(title_text="time (s)", row=4)
    for row, title in ((2, "speed (in/s)"), (3, "wheel speed (in/s)"), (4, "angular rate (deg/s)")):
        fig.update_yaxes(title_text=title, row=row, secondary_y=False)
    fig.update_layout(
        title={"text": _title(plan), "x": 0.5},
        template="plotly_white",
        height=1250,
        margin={"l": 70, "r": 30, "t": 60, "b": 140},
        legend={"x": 1.02, "y": 0.6, "yanchor": "top"},
        hovermode="closest",
    )
    return fig


def _add_path(fig: go.Figure, plan: RoutinePlan, t, pose_field, speed, followed) -> None:
    """The planned path (a thin line under markers coloured by speed), the followed path, the start."""
    x, y = pose_field[:, 0], pose_field[:, 1]
    fig.add_trace(
        go.Scatter(x=x, y=y, mode="lines", line={"color": "rgba(90, 90, 90, 0.5)", "width": 1}, name="path"),
        row=1,
        col=1,
    )
    if followed is not None:
        actual = _followed_pose(followed)
        fig.add_trace(
            go.Scatter(
                x=actual[:, 0],
                y=actual[:, 1],
                mode="lines",
                line={"color": "rgb(214, 39, 40)", "dash": "dash", "width": 2},
                name="followed",
            ),
            row=1,
            col=1,
        )
    fig.add_trace(
        go.Scatter(
            x=x,
            y=y,
            mode="markers",
            marker={
                "color": speed,
                "colorscale": "Viridis",
                "size": 4,
                "colorbar": {"title": {"text": "speed (in/s)"}, "len": 0.36, "y": 0.98, "yanchor": "top"},
            },
            customdata=np.stack([t, speed, _leg_labels(plan, t)], axis=-1),
            hovertemplate=(
                "t = %{customdata[0]:.2f} s<br>%{customdata[1]:.1f} in/s<br>"
                "%{customdata[2]}<extra>path</extra>"
            ),
            name="speed",
            showlegend=False,
        ),
        row=1,
        col=1,
    )
    start = plan.trajectory.start_pose_field
    fig.add_trace(
        go.Scatter(
            x=[start[0]], y=[start[1]], mode="markers", marker={"color": "black", "size": 8}, name="start"
        ),
        row=1,
        col=1,
    )


def _leg_labels(plan: RoutinePlan, t: np.ndarray) -> np.ndarray:
    """The label of the leg each time ``t`` falls in (the plan's typed legs, read as they are)."""
    starts = np.array([leg.start_s for leg in plan.timeline])
    labels = np.array([f"action {leg.index}: {leg.label}" for leg in plan.timeline], dtype=object)
    if not len(starts):
        return np.full(len(t), "", dtype=object)
    return labels[np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)]


def _add_robot(fig: go.Figure, plan: RoutinePlan, frame_every_s: float) -> None:
    """The footprint, its heading line and a time cursor on each profile: traces, then one frame every
    ``frame_every_s`` (and at the end) that moves them, and the slider and buttons that play them."""
    traj, robot = plan.trajectory, plan.trajectory.robot
    frame_t = np.append(np.arange(0.0, traj.duration, frame_every_s), traj.duration)
    frame_pose = traj.sample(frame_t).pose_field
    corners = footprint_corners(frame_pose, robot)
    front = frame_pose[:, :2] + 0.5 * robot.footprint.length_in * np.stack(
        [np.cos(frame_pose[:, 2]), np.sin(frame_pose[:, 2])], axis=-1
    )
    cursor_y = _cursor_ranges(fig)
    first = len(fig.data)
    fig.add_trace(_footprint_trace(corners[0]), row=1, col=1)
    fig.add_trace(_heading_trace(frame_pose[0], front[0]), row=1, col=1)
    for row, (lo, hi) in zip((2, 3, 4), cursor_y, strict=True):
        fig.add_trace(_cursor_trace(0.0, lo, hi), row=row, col=1)
    fig.frames = [
        go.Frame(
            name=_frame_name(time_s),
            traces=list(range(first, len(fig.data))),
            data=[
                _footprint_trace(corners[k]),
                _heading_trace(frame_pose[k], front[k]),
                *(_cursor_trace(time_s, lo, hi) for lo, hi in cursor_y),
            ],
        )
        for k, time_s in enumerate(frame_t)
    ]
    _add_controls(fig, frame_t, frame_every_s)


def _title(plan: RoutinePlan) -> str:
    verdict = "feasible" if plan.feasible else f"NOT feasible ({len(plan.checks)} failing checks)"
    return (
        f"{plan.routine.name} ({plan.routine.alliance}): {plan.total_time_s:.2f} s of "
        f"{plan.routine.time_limit_s:g} s, {verdict}, score {plan.estimated_score}"
    )


def _add_field(fig: go.Figure, field) -> None:
    """The mat inside the walls, the launch zones (dashed), the goals' bases and the spike rows."""
    mat = "rgb({}, {}, {})".format(*FIELD_RGB)
    fig.add_shape(
        type="rect",
        x0=field.x_min_in,
        x1=field.x_max_in,
        y0=field.y_min_in,
        y1=field.y_max_in,
        fillcolor=mat,
        line={"color": "black", "width": 2},
        layer="below",
        row=1,
        col=1,
    )
    for zone in field.launch_zones:
        fig.add_shape(
            type="path",
            path=_svg_path(zone.polygon.vertices),
            line={"color": "black", "dash": "dash", "width": 1.2},
            layer="below",
            row=1,
            col=1,
        )
        cx, cy = zone.polygon.centroid_in
        fig.add_annotation(x=cx, y=cy, text=f"{zone.name} zone", showarrow=False, row=1, col=1)
    for goal in field.goals.values():
        colour = _ALLIANCE_RGB.get(goal.alliance, "gray")
        fig.add_shape(
            type="path",
            path=_svg_path(goal.footprint.vertices),
            fillcolor=colour,
            opacity=0.6,
            line={"width": 0},
            layer="below",
            row=1,
            col=1,
        )
    for row in field.spike_rows:
        colour = _ALLIANCE_RGB.get(row.alliance, "gray")
        for bx, by in row.ball_positions_in:
            fig.add_shape(
                type="circle",
                x0=bx - 2.5,
                x1=bx + 2.5,
                y0=by - 2.5,
                y1=by + 2.5,
                fillcolor=colour,
                opacity=0.7,
                line={"width": 0},
                row=1,
                col=1,
            )


def _svg_path(vertices) -> str:
    points = np.asarray(vertices, dtype=float)
    return "M " + " L ".join(f"{x:.3f},{y:.3f}" for x, y in points) + " Z"


def _add_shots(fig: go.Figure, plan: RoutinePlan) -> None:
    if not plan.shots:
        return
    poses = np.array([shot.pose_field for shot in plan.shots])
    text = [
        f"shot {i + 1} (action {shot.index}): {shot.ticks_per_s:.0f} ticks/s flywheel<br>"
        f"{shot.distance_ft:.2f} ft to the goal, margin {shot.margin_ft:.2f} ft, "
        f"headroom {shot.flywheel_headroom_ticks_per_s:.0f} ticks/s, {shot.balls} artifacts"
        for i, shot in enumerate(plan.shots)
    ]
    fig.add_trace(
        go.Scatter(
            x=poses[:, 0],
            y=poses[:, 1],
            mode="markers",
            marker={"symbol": "star", "size": 16, "color": "rgb(255, 127, 14)", "line": {"width": 1}},
            hovertext=text,
            hoverinfo="text",
            name="shot pose",
        ),
        row=1,
        col=1,
    )


def _add_profiles(fig: go.Figure, plan: RoutinePlan, t, state, speed, followed) -> None:
    limits = plan.trajectory.robot.limits
    fig.add_trace(
        go.Scatter(x=t, y=speed, line={"color": "rgb(44, 160, 44)"}, name="speed", showlegend=False),
        row=2,
        col=1,
    )
    for k, name in enumerate(_WHEELS):
        fig.add_trace(
            go.Scatter(x=t, y=state.wheel_speeds[:, k], line={"width": 1}, name=f"wheel {name}"), row=3, col=1
        )
    for sign in (1.0, -1.0):
        fig.add_hline(
            y=sign * limits.max_wheel_speed_in_per_s, line={"color": "black", "dash": "dash"}, row=3, col=1
        )
    fig.add_trace(
        go.Scatter(
            x=t,
            y=np.degrees(state.vel_field[:, 2]),
            line={"color": "rgb(148, 103, 189)"},
            name="angular rate (deg/s)",
        ),
        row=4,
        col=1,
    )
    for sign in (1.0, -1.0):
        fig.add_hline(
            y=sign * np.degrees(limits.max_angular_speed_rad_per_s),
            line={"color": "rgb(148, 103, 189)", "dash": "dot"},
            row=4,
            col=1,
        )
    if followed is not None:
        error_in = np.hypot(*(followed.target_pose_field[:, :2] - _followed_pose(followed)[:, :2]).T)
        fig.add_trace(
            go.Scatter(
                x=followed.time_s, y=error_in, line={"color": "rgb(214, 39, 40)"}, name="tracking error (in)"
            ),
            row=4,
            col=1,
            secondary_y=True,
        )
        fig.update_yaxes(title_text="tracking error (in)", row=4, col=1, secondary_y=True)


def _followed_pose(followed) -> np.ndarray:
    return followed.true_pose_field if followed.true_pose_field is not None else followed.estimated_pose_field


def _cursor_ranges(fig: go.Figure) -> list[tuple[float, float]]:
    """The y span of each profile row's data and limit lines, for the time cursor."""
    spans = []
    for axis in ("y2", "y3", "y4"):
        values = [np.asarray(trace.y, dtype=float) for trace in fig.data if trace.yaxis == axis]
        values += [np.array([shape.y0]) for shape in fig.layout.shapes if shape.yref == axis]
        flat = np.concatenate(values)
        spans.append((float(np.nanmin(flat)), float(np.nanmax(flat))))
    return spans


def _footprint_trace(corners: np.ndarray) -> go.Scatter:
    closed = np.vstack([corners, corners[:1]]).round(3)
    return go.Scatter(
        x=closed[:, 0].tolist(),
        y=closed[:, 1].tolist(),
        mode="lines",
        fill="toself",
        fillcolor="rgba(60, 60, 60, 0.25)",
        line={"color": "rgb(40, 40, 40)", "width": 2},
        name=FOOTPRINT_TRACE,
        hoverinfo="skip",
    )


def _heading_trace(pose: np.ndarray, front: np.ndarray) -> go.Scatter:
    return go.Scatter(
        x=[round(float(pose[0]), 3), round(float(front[0]), 3)],
        y=[round(float(pose[1]), 3), round(float(front[1]), 3)],
        mode="lines",
        line={"color": "rgb(40, 40, 40)", "width": 3},
        name="heading",
        showlegend=False,
        hoverinfo="skip",
    )


def _cursor_trace(time_s: float, lo: float, hi: float) -> go.Scatter:
    return go.Scatter(
        x=[round(float(time_s), 3)] * 2,
        y=[lo, hi],
        mode="lines",
        line={"color": "rgba(0, 0, 0, 0.6)", "width": 1},
        showlegend=False,
        hoverinfo="skip",
    )


def _frame_name(time_s: float) -> str:
    return f"{time_s:.2f}"


def _add_controls(fig: go.Figure, frame_t: np.ndarray, frame_every_s: float) -> None:
    """A time slider (one step per frame) and play / pause buttons."""
    still = {"mode": "immediate", "frame": {"duration": 0, "redraw": False}, "transition": {"duration": 0}}
    steps = [
        {"method": "animate", "label": f"{time_s:.1f} s", "args": [[_frame_name(time_s)], still]}
        for time_s in frame_t
    ]
    play = {
        "fromcurrent": True,
        "frame": {"duration": round(1000.0 * frame_every_s), "redraw": False},
        "transition": {"duration": 0},
    }
    fig.update_layout(
        sliders=[
            {
                "steps": steps,
                "active": 0,
                "x": 0.08,
                "len": 0.92,
                "y": 0.0,
                "yanchor": "top",
                "pad": {"t": 50},
                "ticklen": 0,
                "minorticklen": 0,
                "font": {"color": "rgba(0, 0, 0, 0)"},  # one label per frame would overlap
                "currentvalue": {"prefix": "t = ", "font": {"size": 14, "color": "rgb(40, 40, 40)"}},
            }
        ],
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.0,
                "y": 0.0,
                "xanchor": "left",
                "yanchor": "top",
                "pad": {"t": 60},
                "buttons": [
                    {"label": "play", "method": "animate", "args": [None, play]},
                    {"label": "pause", "method": "animate", "args": [[None], still]},
                ],
            }
        ],
    )
