"""Export a plan (and a simulated run of it) as a WPILOG file for AdvantageScope.

:func:`export_wpilog` samples the plan with :func:`~basebot_plan.outputs.table.sample_table` and writes
one WPILOG (the WPILib data log format, written with robotpy-wpiutil's ``DataLogWriter``) atomically:
a temp folder beside the target, then :func:`~basebot_plan._files.write_atomic` (docs/design.md §7).

Entries (``ENTRIES``: name -> WPILOG type string), one record per sample unless said otherwise:

- ``/Plan/Pose`` (``struct:Pose2d``): the planned pose, metres and radians (1 in = 0.0254 m), with the
  WPILib struct schemas (``/.schema/struct:Pose2d``, ``Translation2d``, ``Rotation2d``), so AdvantageScope
  draws the robot on its field.
- ``/Plan/WheelSpeedsInPerS`` (``double[]``, 4): the wheel speeds, FL BL BR FR (in/s).
- ``/Plan/WheelPowers`` (``double[]``, 4): the feedforward powers, FL BL BR FR (fraction of the nominal
  battery voltage, unclipped; reference eq. 28-30).
- ``/Plan/FlywheelTicksPerS`` (``double``): the flywheel target (ticks/s).
- ``/Plan/Activity`` (``int64``): the table's activity code (``ACTIVITY_CODES``: 0 none, 1 shoot,
  2 intake).
- ``/Plan/Event`` (``string``): one record per event, ``"shoot_start"``, ``"release"`` (one per
  artifact), ``"shoot_end"``, ``"intake_start"``, ``"intake_end"``, at the event's time.
- with ``follow_log``: ``/Sim/EstimatedPose`` and ``/Sim/TruePose`` (``struct:Pose2d``, metres,
  radians), one record per control loop; ``/Sim/TruePose`` only when the log has true poses (a simulator).

Every entry's metadata is a JSON object with its ``unit`` (and the wheel ``order``); the file's extra
header is a JSON object naming the writer, its version, the routine and the frame.

Frame: AdvantageScope's default for FTC fields (2024-2025 to 2026-2027, so DECODE) is "Center/Rotated":
origin at the field centre, +X to the right as seen from the red alliance wall, angles counter-clockwise
(AdvantageScope docs, "Coordinate Systems"). That is the FTC field frame this project plans in
(docs/design.md §1), so poses are written unchanged apart from the unit: x_m = 0.0254 x_in,
y_m = 0.0254 y_in, heading in radians (WPILib's ``Rotation2d`` keeps it wrapped to (-pi, pi]).

Time: the plan's clock, t_us = round(t_s 1e6), in records written in time order. The writer reads a
timestamp of 0 as "now" (the wall clock), so a record at t = 0 is written at ``MIN_TIMESTAMP_US`` = 1 us,
as are the schema and start records.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .._checks import optional_instance
from .._files import check_path, read_error, write_atomic
from ..drive.follower import FollowLog
from ..errors import ParameterError
from ..motion.trajectory import Trajectory
from ..params import RobotParams
from ..routines.records import RoutinePlan
from .table import ACTIVITY_CODES, sample_table

METRES_PER_INCH = 0.0254
MIN_TIMESTAMP_US = 1
"""The earliest timestamp written (us): DataLogWriter takes 0 to mean the current wall-clock time."""
INSTALL_HINT = "pip install basebot-plan[wpilog]"

_POSE = "struct:Pose2d"
ENTRIES = {
    "/Plan/Pose": _POSE,
    "/Plan/WheelSpeedsInPerS": "double[]",
    "/Plan/WheelPowers": "double[]",
    "/Plan/FlywheelTicksPerS": "double",
    "/Plan/Activity": "int64",
    "/Plan/Event": "string",
    "/Sim/EstimatedPose": _POSE,
    "/Sim/TruePose": _POSE,
}
"""Every entry :func:`export_wpilog` can write -> its WPILOG type string."""

_WHEEL_ORDER = "FL BL BR FR"
_METADATA = {
    "/Plan/Pose": {"unit": "m, m, rad"},
    "/Plan/WheelSpeedsInPerS": {"unit": "in/s", "order": _WHEEL_ORDER},
    "/Plan/WheelPowers": {
        "unit": "fraction of the nominal battery voltage, unclipped",
        "order": _WHEEL_ORDER,
    },
    "/Plan/FlywheelTicksPerS": {"unit": "ticks/s"},
    "/Plan/Activity": {"unit": "code", "codes": {str(k): v for k, v in ACTIVITY_CODES.items()}},
    "/Plan/Event": {"unit": "event kind"},
    "/Sim/EstimatedPose": {"unit": "m, m, rad"},
    "/Sim/TruePose": {"unit": "m, m, rad"},
}
_FRAME = "FTC field frame (AdvantageScope Center/Rotated): origin at the centre, metres, radians CCW"


def timestamps_us(t_s: np.ndarray) -> np.ndarray:
    """(N,) int64 WPILOG timestamps of the (N,) times ``t_s`` (s): ``max(round(t_s 1e6), 1)`` (us)."""
    return np.maximum(np.rint(np.asarray(t_s, dtype=float) * 1e6).astype(np.int64), MIN_TIMESTAMP_US)


def export_wpilog(
    plan_or_trajectory: RoutinePlan | Trajectory,
    path: str | os.PathLike,
    *,
    period_s: float = 0.01,
    follow_log: FollowLog | None = None,
    robot: RobotParams | None = None,
) -> Path:
    """Write ``plan_or_trajectory`` (and ``follow_log``) to the WPILOG ``path`` atomically; returns it.

    Args:
        plan_or_trajectory: a :class:`RoutinePlan` or a :class:`Trajectory` (no flywheel, no events).
        path: the file (conventionally ``.wpilog``); its folder must exist.
        period_s: sampling period of the ``/Plan`` entries (s), as for
            :func:`~basebot_plan.outputs.table.sample_table`.
        follow_log: a run of the plan (``plan.follow()``): its estimated and true poses as ``/Sim``
            entries, on the same clock; ``None`` writes the plan alone.
        robot: the robot for the wheel speeds and powers (the trajectory's by default).

    Raises:
        ParameterError: a bad argument, a missing folder, a file that cannot be written, or
            robotpy-wpiutil / robotpy-wpimath not installed (``pip install basebot-plan[wpilog]``).
    """
    path = check_path(path, "path")
    follow_log = optional_instance(follow_log, FollowLog, "follow_log", "pass plan.follow()'s result")
    folder = path.resolve().parent
    if not folder.is_dir():
        raise ParameterError(f"path's folder {str(folder)!r} does not exist")
    wpiutil, pose2d = _import_wpilib()
    table = sample_table(plan_or_trajectory, period_s=period_s, robot=robot)

    try:
        scratch_folder = tempfile.TemporaryDirectory(prefix=f".{path.name}.", dir=folder)
    except OSError as exc:
        raise ParameterError(f"cannot write {str(path)!r}: {read_error(exc)}") from exc
    with scratch_folder as scratch:
        scratch_file = os.path.join(scratch, "log.wpilog")
        _write_log(wpiutil, pose2d, scratch_file, table, follow_log)

        def copy(handle) -> None:
            with open(scratch_file, "rb") as source:
                shutil.copyfileobj(source, handle)

        write_atomic(path, copy)
    return path


def _import_wpilib():
    try:
        import wpiutil
        import wpiutil.log  # noqa: F401  (DataLogWriter's base class lives there)
        import wpiutil.wpistruct  # noqa: F401
        from wpimath.geometry import Pose2d
    except ImportError as exc:
        raise ParameterError(
            f"export_wpilog needs robotpy-wpiutil and robotpy-wpimath ({exc}); {INSTALL_HINT}"
        ) from exc
    return wpiutil, Pose2d


def _write_log(wpiutil, pose2d, filename: str, table, follow_log: FollowLog | None) -> None:
    """Write every record to ``filename`` in time order (ties: the order the entries are listed in)."""
    from .._version import __version__

    header = {"writer": "basebot-plan", "version": __version__, "source": table.header["source"]}
    header |= {"routine": table.header["routine"], "field": table.header["field"], "frame": _FRAME}
    writer = wpiutil.DataLogWriter(filename, json.dumps(header))
    try:
        writer.addStructSchema(pose2d, MIN_TIMESTAMP_US)
        pack = wpiutil.wpistruct.pack
        streams = _streams(table, follow_log)
        ids = {
            name: writer.start(name, ENTRIES[name], json.dumps(_METADATA[name]), MIN_TIMESTAMP_US)
            for name in streams
        }
        append = {
            _POSE: lambda i, v, t: writer.appendRaw(i, pack(pose2d(*v)), t),
            "double[]": writer.appendDoubleArray,
            "double": writer.appendDouble,
            "int64": writer.appendInteger,
            "string": writer.appendString,
        }
        records = [
            (int(t), rank, k)
            for rank, (name, (t_us, _)) in enumerate(streams.items())
            for k, t in enumerate(t_us.tolist())
        ]
        records.sort()
        names = list(streams)
        calls = [(ids[name], append[ENTRIES[name]], streams[name][1]) for name in names]
        for t_us, rank, k in records:
            entry, call, values = calls[rank]
            call(entry, values[k], t_us)
        writer.flush()
    finally:
        writer.stop()


def _streams(table, follow_log: FollowLog | None) -> dict[str, tuple[np.ndarray, list]]:
    """Each entry's (N,) timestamps (us) and its N values, as the writer's append takes them."""
    t_us = timestamps_us(table["t_s"])
    pose_in = np.stack([table["x_in"], table["y_in"], table["heading_rad"]], axis=1)
    streams = {
        "/Plan/Pose": (t_us, _poses_m(pose_in)),
        "/Plan/WheelSpeedsInPerS": (t_us, _rows(table, "wheel_in_per_s")),
        "/Plan/WheelPowers": (t_us, _rows(table, "power")),
        "/Plan/FlywheelTicksPerS": (t_us, table["flywheel_ticks_per_s"].tolist()),
        "/Plan/Activity": (t_us, table["activity"].tolist()),
        "/Plan/Event": (
            timestamps_us(np.array([e.t_s for e in table.events])),
            [e.kind for e in table.events],
        ),
    }
    if follow_log is not None:
        sim_us = timestamps_us(follow_log.time_s)
        streams["/Sim/EstimatedPose"] = (sim_us, _poses_m(follow_log.estimated_pose_field))
        if follow_log.true_pose_field is not None:
            streams["/Sim/TruePose"] = (sim_us, _poses_m(follow_log.true_pose_field))
    return streams


def _poses_m(pose_in: np.ndarray) -> list[tuple[float, float, float]]:
    """(N, 3) poses (in, in, rad) -> N tuples (m, m, rad)."""
    scaled = np.asarray(pose_in, dtype=float) * np.array([METRES_PER_INCH, METRES_PER_INCH, 1.0])
    return [tuple(row) for row in scaled.tolist()]


def _rows(table, suffix: str) -> list[list[float]]:
    return np.stack([table[f"{w}_{suffix}"] for w in ("fl", "bl", "br", "fr")], axis=1).tolist()
