"""Figures, written atomically: a temp file in the target folder, then ``os.replace``, so an interrupted
run never leaves half a file (docs/design.md §7).

Figures are plain :class:`matplotlib.figure.Figure` objects, not pyplot figures: the library never
chooses a backend (a notebook shows them inline; the command line only writes files) and nothing
stays registered with pyplot once a figure is dropped.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Patch, Polygon

from .._files import write_atomic
from ..errors import ParameterError
from ..field import Field, Goal
from ..motion.trajectory import Trajectory
from ..shots.feasibility import FeasibilityMap


def save_figure_atomic(fig: Figure, path: str | Path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix) atomically (``_files.write_atomic``)."""
    path = Path(path)
    if not path.suffix:
        raise ParameterError(f"path must have a file suffix such as .png, got {str(path)!r}")
    return write_atomic(path, lambda handle: fig.savefig(handle, format=path.suffix.lstrip("."), dpi=dpi))


def plot_feasibility_map(fmap: FeasibilityMap, field: Field, path: str | Path | None = None) -> Figure:
    """The field with required flywheel ticks/s where a shot is feasible, the rest shaded.

    Draws the launch zones, both goals' bases and aim points, and the robot-centre region where a shot
    at ``fmap.goal`` is feasible (colour = ticks/s); infeasible cells are grey. Writes ``path``
    atomically when given. Returns the figure.
    """
    fig = Figure(figsize=(7.0, 6.0))
    ax = fig.subplots()
    extent = (field.x_min_in, field.x_max_in, field.y_min_in, field.y_max_in)
    ax.imshow(
        np.where(fmap.feasible, np.nan, 1.0),
        origin="lower",
        extent=extent,
        cmap="Greys",
        vmin=0.0,
        vmax=3.0,
        interpolation="nearest",
    )
    image = ax.imshow(
        np.where(fmap.feasible, fmap.ticks_per_s, np.nan),
        origin="lower",
        extent=extent,
        cmap="viridis",
        interpolation="nearest",
    )
    fig.colorbar(image, ax=ax, label="flywheel ticks/s")
    _draw_field(ax, field, highlight=fmap.goal, label_zones=True)
    ax.set_title(
        f"Feasible shots at the {fmap.goal.alliance} goal\n({fmap.zone_rule} rule, "
        f"margin {fmap.margin_req_ft:g} ft; grey = infeasible)",
        fontsize=10,
    )
    if path is not None:
        save_figure_atomic(fig, path)
    return fig


def _draw_field(ax, field: Field, *, highlight: Goal | None = None, label_zones: bool = False) -> None:
    """Walls, launch zones and goals (bases and aim points) on ``ax``, in the field frame."""
    for zone in field.launch_zones:
        ax.add_patch(
            Polygon(
                zone.polygon.vertices,
                closed=True,
                fill=False,
                edgecolor="black",
                linestyle="--",
                linewidth=1.2,
            )
        )
        if label_zones:
            ax.annotate(f"{zone.name} zone", zone.polygon.centroid_in, ha="center", fontsize=8)
    for goal in field.goals.values():
        colour = "tab:red" if goal.alliance == "red" else "tab:blue"
        ax.add_patch(Polygon(goal.footprint.vertices, closed=True, color=colour, alpha=0.6))
        ax.plot(
            *goal.aim,
            marker="x",
            color=colour,
            markersize=9,
            markeredgewidth=2.5 if goal is highlight else 1.0,
        )
    ax.set_xlim(field.x_min_in, field.x_max_in)
    ax.set_ylim(field.y_min_in, field.y_max_in)
    ax.set_aspect("equal")
    ax.set_xlabel("x (in, toward the audience)")
    ax.set_ylabel("y (in, red wall to blue wall)")


def plot_trajectory(
    trajectory: Trajectory,
    field: Field,
    path: str | Path | None = None,
    *,
    arrow_every_s: float = 0.25,
) -> Figure:
    """A trajectory on the field (heading arrows every ``arrow_every_s``) and its four wheel speeds.

    The right panel shows FL, BL, BR, FR wheel speeds (in/s) against time with the +-limit lines of
    the trajectory's robot's limits. Writes ``path`` atomically when given.
    """
    limits = trajectory.robot.limits
    t = np.linspace(0.0, trajectory.duration, max(2, int(trajectory.duration * 200) + 1))
    state = trajectory.sample(t)
    fig = Figure(figsize=(12.0, 5.0))
    ax_field, ax_wheels = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.3]})
    _draw_field(ax_field, field)
    ax_field.plot(state.pose_field[:, 0], state.pose_field[:, 1], color="tab:green")
    marks = trajectory.sample(np.arange(0.0, trajectory.duration + 1e-9, arrow_every_s)).pose_field
    ax_field.quiver(
        marks[:, 0],
        marks[:, 1],
        np.cos(marks[:, 2]),
        np.sin(marks[:, 2]),
        angles="xy",
        scale_units="xy",
        scale=0.1,
        width=0.005,
        color="tab:green",
    )
    ax_field.set_title(
        f"path ({trajectory.duration:.2f} s; arrows: heading every {arrow_every_s:g} s)", fontsize=10
    )
    for i, name in enumerate(("FL", "BL", "BR", "FR")):
        ax_wheels.plot(t, state.wheel_speeds[:, i], label=name)
    v_max = limits.max_wheel_speed_in_per_s
    for sign in (1.0, -1.0):
        ax_wheels.axhline(sign * v_max, color="black", linestyle=":", linewidth=1.0)
    ax_wheels.set_xlabel("time (s)")
    ax_wheels.set_ylabel("wheel speed (in/s)")
    ax_wheels.set_title(f"wheel speeds (limit +-{v_max:g} in/s)", fontsize=10)
    ax_wheels.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    if path is not None:
        save_figure_atomic(fig, path)
    return fig


_PART_COLOURS = {
    "drive": "tab:green",
    "turn": "tab:olive",
    "intake": "tab:cyan",
    "flywheel": "tab:orange",
    "feed": "tab:red",
    "wait": "tab:gray",
}


def plot_routine(
    plan, path: str | Path | None = None, *, followed=None, footprint_every_s: float = 1.0
) -> Figure:
    """A planned routine: the field, the path coloured by speed, footprints, shots, a timeline strip,
    and the profiles (speed, wheel speeds against their limit, angular rate, tracking error).

    Args:
        plan: a :class:`~basebot_plan.routines.records.RoutinePlan`.
        path: write the figure here (atomically) when given.
        followed: a :class:`~basebot_plan.drive.follower.FollowLog` of the plan, for the tracking error.
        footprint_every_s: outline the robot's footprint every this many seconds.
    """
    traj = plan.trajectory
    t = np.linspace(0.0, traj.duration, max(2, int(traj.duration * 100) + 1))
    state = traj.sample(t)
    speed = np.hypot(*state.vel_field[:, :2].T)
    fig = Figure(figsize=(15.0, 8.0), layout="constrained")
    grid = fig.add_gridspec(4, 2, width_ratios=[1.15, 1.0], height_ratios=[1.0, 1.0, 1.0, 0.45])
    _draw_routine_map(
        fig, fig.add_subplot(grid[0:3, 0]), plan, state.pose_field[:, :2], speed, footprint_every_s
    )
    _draw_timeline(fig.add_subplot(grid[3, 0]), plan)
    _draw_profiles(fig, grid, t, state, speed, traj.robot.limits, followed)
    if path is not None:
        save_figure_atomic(fig, path)
    return fig


def _draw_routine_map(fig: Figure, ax, plan, points, speed, footprint_every_s: float) -> None:
    """The field panel of :func:`plot_routine`: the spike rows, the path (``points`` (M, 2)) coloured by
    ``speed`` (M,), the footprint every ``footprint_every_s``, the start and the shots, and the verdict."""
    from matplotlib.collections import LineCollection

    from ..footprint import footprint_corners

    traj, field = plan.trajectory, plan.field
    goal = field.goal(plan.routine.alliance)
    _draw_field(ax, field, highlight=goal, label_zones=True)
    for row in getattr(field, "spike_rows", ()):
        colour = "tab:red" if row.alliance == "red" else "tab:blue"
        for x, y in np.asarray(row.ball_positions_in):
            ax.add_patch(_circle((x, y), 2.5, colour))
    segments = np.stack([points[:-1], points[1:]], axis=1)
    lines = LineCollection(segments, array=speed[:-1], cmap="viridis", linewidth=2.5)
    ax.add_collection(lines)
    fig.colorbar(lines, ax=ax, label="speed (in/s)", shrink=0.8)
    marks = traj.sample(np.arange(0.0, traj.duration + 1e-9, footprint_every_s)).pose_field
    for corners in footprint_corners(marks, traj.robot):
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor="0.35", linewidth=0.8))
    start = traj.start_pose_field
    ax.plot(*start[:2], marker="o", color="black", linestyle="none", label="start")
    for i, shot in enumerate(plan.shots):
        x, y = shot.pose_field[:2]
        dx, dy = (goal.aim_xy_in - shot.pose_field[:2]) * 0.35
        ax.annotate(
            "",
            (x + dx, y + dy),
            (x, y),
            arrowprops={"arrowstyle": "->", "color": "tab:orange", "linewidth": 1.5},
        )
        ax.plot(
            x,
            y,
            marker="*",
            color="tab:orange",
            markersize=13,
            linestyle="none",
            label="shot pose" if i == 0 else None,
        )
    failing = len(plan.checks)
    verdict = (
        "feasible"
        if plan.feasible
        else f"NOT feasible ({failing} check{'s' if failing > 1 else ''} fail{'' if failing > 1 else 's'})"
    )
    ax.set_title(
        f"{plan.routine.name} ({plan.routine.alliance}): {plan.total_time_s:.2f} s of "
        f"{plan.routine.time_limit_s:g} s, {verdict}",
        fontsize=10,
    )
    ax.legend(loc="lower left", fontsize=8)


def _draw_timeline(strip, plan) -> None:
    """The timeline strip of :func:`plot_routine`: each step's parts as bars, against the time limit."""
    for entry in plan.timeline:
        at = entry.start_s
        for part in entry.parts:
            strip.barh(
                0, part.duration_s, left=at, color=_PART_COLOURS.get(part.what, "black"), edgecolor="white"
            )
            at += part.duration_s
        strip.annotate(str(entry.index), (entry.start_s, 0.45), fontsize=7)
    strip.axvline(plan.routine.time_limit_s, color="black", linestyle="--", linewidth=1.0)
    strip.set_xlim(0.0, max(plan.routine.time_limit_s, plan.total_time_s) * 1.02)
    strip.set_yticks([])
    strip.set_xlabel("time (s); dashed: the time limit")
    handles = [Patch(color=c, label=w) for w, c in _PART_COLOURS.items()]
    strip.legend(
        handles=handles, ncol=6, fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0), frameon=False
    )


def _draw_profiles(fig: Figure, grid, t, state, speed, limits, followed) -> None:
    """The right column of :func:`plot_routine`: speed, wheel speeds against their limit, and angular
    rate against its limit with, given a follow log, the tracking error beside it."""
    ax_speed = fig.add_subplot(grid[0, 1])
    ax_speed.plot(t, speed, color="tab:green")
    ax_speed.set_ylabel("speed (in/s)")
    ax_wheels = fig.add_subplot(grid[1, 1], sharex=ax_speed)
    for k, name in enumerate(("FL", "BL", "BR", "FR")):
        ax_wheels.plot(t, state.wheel_speeds[:, k], label=name, linewidth=1.0)
    for sign in (1.0, -1.0):
        ax_wheels.axhline(
            sign * limits.max_wheel_speed_in_per_s, color="black", linestyle="--", linewidth=1.0
        )
    ax_wheels.set_ylabel("wheel speed (in/s)")
    ax_wheels.legend(ncol=4, fontsize=7)
    ax_rate = fig.add_subplot(grid[2, 1], sharex=ax_speed)
    ax_rate.plot(t, np.degrees(state.vel_field[:, 2]), color="tab:purple", label="angular rate (deg/s)")
    for sign in (1.0, -1.0):
        ax_rate.axhline(
            sign * np.degrees(limits.max_angular_speed_rad_per_s),
            color="tab:purple",
            linestyle=":",
            linewidth=1.0,
        )
    ax_rate.set_ylabel("angular rate (deg/s)")
    if followed is not None:
        _draw_tracking_error(ax_rate, followed)
    ax_rate.set_xlabel("time (s)")
    ax_rate.legend(fontsize=7)


def _draw_tracking_error(ax_rate, followed) -> None:
    """The distance (in) from the target to the followed pose (true if logged, else estimated), on an
    axis of its own beside ``ax_rate``."""
    target = followed.target_pose_field[:, :2]
    actual = (
        followed.true_pose_field if followed.true_pose_field is not None else followed.estimated_pose_field
    )
    ax_error = ax_rate.twinx()  # inches beside degrees per second: an axis of its own
    ax_error.plot(
        followed.time_s,
        np.hypot(*(target - actual[:, :2]).T),
        color="tab:red",
        label="tracking error (in)",
    )
    ax_error.set_ylabel("tracking error (in)", color="tab:red")
    ax_error.legend(fontsize=7, loc="lower right")


def _circle(centre, radius: float, colour: str) -> Circle:
    return Circle(centre, radius, color=colour, alpha=0.7)


def plot_monte_carlo(report, path: str | Path | None = None) -> Figure:
    """A Monte Carlo report (:func:`~basebot_plan.simulate.simulate`): each shot's probability of scoring,
    and the spread over the runs of the tracking error, the end-pose error and the total time."""
    fig = Figure(figsize=(12.0, 7.0), layout="constrained")
    (ax_shots, ax_track), (ax_end, ax_time) = fig.subplots(2, 2)
    shots = np.arange(1, len(report.shot_probability) + 1)
    ax_shots.bar(shots, report.shot_probability, color="tab:orange")
    ax_shots.set_ylim(0.0, 1.05)
    ax_shots.set_xticks(shots)
    ax_shots.set_xlabel("shot")
    ax_shots.set_ylabel("probability of scoring")
    ax_shots.set_title(
        f"{report.runs} runs, seed {report.seed}, kV/kA mismatch +-{100 * report.mismatch:g} %; "
        f"expected score {report.expected_score:.2f}",
        fontsize=10,
    )
    for ax, values, label in (
        (ax_track, [r.max_tracking_error_in for r in report.results], "max tracking error (in)"),
        (ax_end, [r.end_position_error_in for r in report.results], "end position error (in)"),
        (ax_time, [r.duration_s for r in report.results], "total time of the follow (s)"),
    ):
        ax.hist(values, bins=min(30, max(5, report.runs // 3)), color="tab:blue")
        ax.axvline(np.percentile(values, 95), color="black", linestyle="--", linewidth=1.0, label="p95")
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        ax.legend(fontsize=8)
    if path is not None:
        save_figure_atomic(fig, path)
    return fig
