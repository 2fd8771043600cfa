"""``plan --watch``: plan again each time a file the plan reads changes, in the same process.

The first plan pays for starting Python and importing toppra, scipy and casadi (about 1.5 s, most of it
the imports); every plan after it costs only the planning (the bench's "default routine planned end to
end", about 0.25 s). The files are looked at every :data:`WATCH_POLL_S`: a change of modification time
or size (an editor's save, also one that writes a new file and renames it over the old) starts a
re-plan once the file is there again.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence

WATCH_POLL_S = 0.25
"""How often (s) the watched files are looked at."""


def _stamp(path: str) -> tuple[int, int] | None:
    """The file's modification time (ns) and size, or None while it is missing."""
    try:
        status = os.stat(path)
    except OSError:
        return None
    return status.st_mtime_ns, status.st_size


def watch(
    paths: Sequence[str],
    run: Callable[[Sequence[str]], None],
    *,
    poll_s: float = WATCH_POLL_S,
    stop: Callable[[], bool] = lambda: False,
    sleep: Callable[[float], None] = time.sleep,
) -> None:
    """``run(())`` now, then ``run(changed)`` after each change of any of ``paths`` (the changed ones),
    until ``stop()`` is true (looked at after each poll) or the caller interrupts (KeyboardInterrupt
    passes through). A file that vanishes (mid-save) is waited for; its return counts as its change."""
    stamps = {path: _stamp(path) for path in paths}
    run(())
    while not stop():
        sleep(poll_s)
        now = {path: _stamp(path) for path in paths}
        changed = [p for p in paths if now[p] != stamps[p] and now[p] is not None]
        stamps.update({p: now[p] for p in changed})
        if changed:
            run(changed)
