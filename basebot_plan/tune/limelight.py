"""The Limelight curve from measurements: A, B, C of v_motor = A exp(B t_a) + C (reference §2.4 eq. 19,
tuned §2.5 eq. 21) fitted to measured (t_a, speed) pairs read from a CSV.

The fit is :func:`basebot_plan.robot.vision.fit_empirical_curve` (least squares with IPOPT), its result
the :class:`~basebot_plan.robot.vision.CurveFit`; this module reads the measurements.

CSV (UTF-8): lines starting with ``#`` and blank lines are skipped; the first other line is a header
naming the columns ``ta_percent`` (the Limelight's target area, percent of the image, 0-100) and
``speed`` (the motor speed that scored from there, in the robot code's units: the tuned curve's are a
power fraction), in any order, each once; other columns are ignored. Then one row per measurement::

    # shots from the practice field, 2026-12-12
    ta_percent,speed
    0.35,0.661
    1.20,0.572
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from .._files import check_path, read_csv_lines
from ..drive.drive_log import csv_cells
from ..errors import LogFormatError, ParameterError
from ..robot.vision import CurveFit, fit_empirical_curve

#: The columns :func:`read_limelight_csv` needs.
LIMELIGHT_COLUMNS = ("ta_percent", "speed")


def read_limelight_csv(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """The measured (t_a, speed) pairs of a Limelight CSV (module doc).

    Args:
        path: the CSV file (str or os.PathLike).

    Returns:
        ``(ta_percent, speed)``, each (N,), in file order.

    Raises:
        ParameterError: ``path`` is not a str or os.PathLike.
        LogFormatError: the file cannot be read or is not UTF-8; no header; a column missing or
            repeated; a row with too few cells, or a cell that is not a finite number (naming the file,
            the column and the line); no data rows.
    """
    path = check_path(path, "path")
    numbered = read_csv_lines(path, "Limelight CSV")
    if not numbered:
        raise LogFormatError(f"{path}: no header row; expected the columns {','.join(LIMELIGHT_COLUMNS)}")
    header_line, header_text = numbered[0]
    header = [h.strip() for h in csv_cells(header_text, path, header_line)]
    index = {}
    for name in LIMELIGHT_COLUMNS:
        count = header.count(name)
        if count != 1:
            problem = "missing" if count == 0 else f"appears {count} times"
            raise LogFormatError(
                f"{path}, line {header_line}: column '{name}' {problem}; the header is {header}, expected "
                f"each of {list(LIMELIGHT_COLUMNS)} once",
                offset=header_line,
            )
        index[name] = header.index(name)
    values = {name: [] for name in LIMELIGHT_COLUMNS}
    for n, text in numbered[1:]:
        cells = csv_cells(text, path, n)
        for name, j in index.items():
            cell = cells[j].strip() if j < len(cells) else ""
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise LogFormatError(
                    f"{path}, line {n}: column '{name}': {cell!r} is not a finite number", offset=n
                )
            values[name].append(value)
    if not values["speed"]:
        raise LogFormatError(f"{path}: no data rows after the header (line {header_line})")
    return np.array(values["ta_percent"]), np.array(values["speed"])


def fit_limelight(path_or_arrays: str | os.PathLike | tuple[np.ndarray, np.ndarray]) -> CurveFit:
    """A, B, C of eq. 19 from a Limelight CSV (module doc) or from ``(ta_percent, speed)`` arrays.

    Args:
        path_or_arrays: a CSV file (str or os.PathLike), or a pair ``(ta_percent, speed)`` of (N,) arrays.

    Returns:
        :func:`~basebot_plan.robot.vision.fit_empirical_curve`'s :class:`~basebot_plan.robot.vision.CurveFit`.

    Raises:
        ParameterError: neither a path nor a pair; what fit_empirical_curve refuses (fewer than 3
            samples, t_a outside [0, 100] % or constant, shapes that differ).
        LogFormatError: the CSV cannot be read (:func:`read_limelight_csv`).
        SolverError: IPOPT did not converge.
    """
    if isinstance(path_or_arrays, str | os.PathLike | Path):
        ta_percent, speed = read_limelight_csv(path_or_arrays)
    elif isinstance(path_or_arrays, tuple | list) and len(path_or_arrays) == 2:
        ta_percent, speed = path_or_arrays
    else:
        raise ParameterError(
            "path_or_arrays must be a CSV path or a pair (ta_percent, speed), got "
            f"{type(path_or_arrays).__name__}"
        )
    return fit_empirical_curve(ta_percent, speed)
