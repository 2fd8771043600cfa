"""Running the benchmark: every case, or those a name picks, with a progress bar on request."""

from __future__ import annotations

from ..errors import ParameterError
from .cases import CASES
from .measure import BenchRow, run_case

MAX_REPEATS = 10_000
"""Most timed repeats :func:`run_all` takes per case."""


def run_all(names: list[str] | None = None, repeats: int = 20, *, progress: bool = False) -> list[BenchRow]:
    """Run every case (or those whose name contains one of ``names``, case-insensitively).

    With ``progress``, a bar on stderr (tqdm) counts the cases, names the one running and estimates the
    time left; each case takes at most about ``2 * BUDGET_S`` of timing plus its set-up.

    Raises:
        ParameterError: ``repeats`` not an integer in [1, MAX_REPEATS], ``names`` not a list of strings,
            or no case matching ``names`` (the message lists the case names).
    """
    from .._checks import integer_in, items

    repeats = integer_in(repeats, "repeats", 1, MAX_REPEATS)
    if names is not None:
        names = list(items(names, "names", "strings"))
        if not all(isinstance(n, str) for n in names):
            raise ParameterError(f"names must be strings, got {names!r}")
    chosen = [c for c in CASES if not names or any(n.lower() in c.name.lower() for n in names)]
    if not chosen:
        raise ParameterError(
            f"no benchmark case matches {names!r}; the cases are: {'; '.join(c.name for c in CASES)}"
        )
    import sys

    from tqdm import tqdm

    rows = []
    bar = tqdm(chosen, desc="bench", unit="case", disable=not progress, file=sys.stderr)
    with bar:
        for case in bar:
            bar.set_postfix_str(case.name[:60])
            rows.append(run_case(case, repeats=repeats))
    return rows
