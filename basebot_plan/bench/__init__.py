"""``basebot-plan bench``: medians of the planner's hot operations, with ratios against baselines.

Each :class:`BenchCase` times one operation and, optionally, a baseline measured in the same process
(a plain-numpy or direct-library version of the same work), so the ratio column does not depend on
how fast the machine is. Each target comes from docs/design.md §8's table or from the issue that asked
for the feature (the ``target from`` column says which); a row says whether its median meets its target.
Tests never assert wall-clock time; this table is where speed is measured.

Every case is timed for at most :data:`BUDGET_S` (then again for its baseline), so a large ``repeats``
bounds the run; :func:`run_all` shows a progress bar with an estimate of the time left on request.
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["BUDGET_S", "BenchCase", "BenchRow", "format_table", "run_case"], ".measure"),
        **dict.fromkeys(["CASES", "TUNE_SAMPLES"], ".cases"),
        **dict.fromkeys(["MAX_REPEATS", "run_all"], ".run"),
    },
)
