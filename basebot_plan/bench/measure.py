"""Timing one benchmark case and tabulating the timings: :class:`BenchCase` (what is timed, its
baseline and its target), :func:`run_case` (the medians, with the garbage collector off and a time
budget) and :func:`format_table` (the report, with the baselines and the targets' sources).
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

from ..errors import ParameterError


@dataclass(frozen=True)
class BenchCase:
    """One row of the benchmark.

    Attributes:
        name: what is timed, as it reads in the table.
        setup: builds the inputs once (untimed) and returns ``(run, baseline)``: zero-argument
            callables; ``baseline`` may be ``None``.
        target_s: the target for the median, in seconds (``None`` = no target).
        target_from: where the target comes from (``"docs/design.md §8"``, ``"issue 9"``); required with a
            target.
        baseline_name: what the baseline is, for the table's footnote.
        max_repeats: at most this many timed repeats, whatever the run asks (slow cases), or ``None``.
        warm_up: run once untimed first (imports, caches); off for cases that take seconds.
    """

    name: str
    setup: Callable[[], tuple[Callable[[], object], Callable[[], object] | None]]
    target_s: float | None = None
    baseline_name: str = ""
    max_repeats: int | None = None
    warm_up: bool = True
    target_from: str = ""

    def __post_init__(self) -> None:
        if self.target_s is not None and not self.target_from:
            raise ParameterError(f"bench case {self.name!r}: a target needs target_from, where it comes from")


@dataclass(frozen=True)
class BenchRow:
    """Timings of one case, in seconds."""

    name: str
    median_s: float
    min_s: float
    max_s: float
    repeats: int
    baseline_median_s: float | None
    target_s: float | None
    baseline_name: str
    target_from: str = ""

    @property
    def ratio(self) -> float | None:
        """median / baseline median (``None`` without a baseline)."""
        if self.baseline_median_s is None:
            return None
        return self.median_s / self.baseline_median_s

    @property
    def meets_target(self) -> bool | None:
        return None if self.target_s is None else self.median_s <= self.target_s


def _time(fn: Callable[[], object], repeats: int, budget_s: float, warm_up: bool = True) -> list[float]:
    """Wall times of ``fn``; the garbage collector is off while timing, as in :mod:`timeit`, so one
    case's leftovers do not bill the next one's collections."""
    if warm_up:
        fn()  # imports, first-call caches of the libraries, casadi JIT
    times: list[float] = []
    gc.collect()
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        start = time.perf_counter()
        while len(times) < repeats:
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
            if time.perf_counter() - start > budget_s and len(times) >= 3:
                break
    finally:
        if was_enabled:
            gc.enable()
    return times


BUDGET_S = 5.0
"""Timing of one case (and again of its baseline) stops after this many seconds (and 3 repeats)."""


def run_case(case: BenchCase, repeats: int = 20, budget_s: float = BUDGET_S) -> BenchRow:
    """Time ``case`` ``repeats`` times (fewer if its time budget runs out, at least 3)."""
    run, baseline = case.setup()
    repeats = repeats if case.max_repeats is None else min(repeats, case.max_repeats)
    times = _time(run, repeats, budget_s, case.warm_up)
    base = statistics.median(_time(baseline, repeats, budget_s)) if baseline is not None else None
    return BenchRow(
        case.name,
        statistics.median(times),
        min(times),
        max(times),
        len(times),
        base,
        case.target_s,
        case.baseline_name,
        case.target_from,
    )


def _fmt_time(seconds: float | None) -> str:
    if seconds is None:
        return "-"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.3f} s"


def format_table(rows: list[BenchRow]) -> str:
    """A plain-text table of the rows, with the baselines and the targets' sources listed underneath."""
    header = ["case", "median", "min", "max", "n", "baseline", "ratio", "target", "ok", "target from"]
    body = [
        [
            r.name,
            _fmt_time(r.median_s),
            _fmt_time(r.min_s),
            _fmt_time(r.max_s),
            str(r.repeats),
            _fmt_time(r.baseline_median_s),
            "-" if r.ratio is None else f"{r.ratio:.2f}",
            _fmt_time(r.target_s),
            {None: "-", True: "yes", False: "NO"}[r.meets_target],
            r.target_from or "-",
        ]
        for r in rows
    ]
    widths = [max(len(line[i]) for line in [header, *body]) for i in range(len(header))]
    lines = [
        "  ".join(cell.ljust(width) for cell, width in zip(line, widths, strict=True)).rstrip()
        for line in [header, [("-" * w) for w in widths], *body]
    ]
    notes = [f"  {r.name}: baseline = {r.baseline_name}" for r in rows if r.baseline_name]
    sources = [
        "targets: the median each row should meet; 'ok' says whether it does on this machine now.",
        "  docs/design.md §8: the table of targets there;",
        "  issue N: the issue that asked for the feature (its commit message has the time measured then).",
    ]
    if not any(r.target_s is not None for r in rows):
        sources = []
    return "\n".join(
        lines + (["", "baselines:", *notes] if notes else []) + (["", *sources] if sources else [])
    )
