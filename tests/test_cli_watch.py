"""``basebot-plan plan --watch``: a plan again after each change of the files it reads."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from basebot_plan.cli.watch import watch
from basebot_plan.routines.routine_file import DEFAULT_ROUTINE_PATH


def test_watch_runs_again_for_each_change_and_waits_for_a_file_saved_by_rename(tmp_path):
    routine, robot = tmp_path / "routine.toml", tmp_path / "robot.toml"
    routine.write_text("a", encoding="utf-8")
    robot.write_text("b", encoding="utf-8")
    runs, polls = [], []

    def edit(_poll_s: float) -> None:  # each poll: what an editor did since the last one
        polls.append(_poll_s)
        step = len(polls)
        if step == 2:
            routine.write_text("a, longer", encoding="utf-8")
        elif step == 4:  # saved as a new file renamed over the old: missing for one poll
            routine.unlink()
        elif step == 5:
            (tmp_path / "new.toml").write_text("a, again", encoding="utf-8")
            os.replace(tmp_path / "new.toml", routine)
        elif step == 6:
            robot.write_text("b, tuned", encoding="utf-8")

    watch([str(routine), str(robot)], runs.append, poll_s=0.01, stop=lambda: len(polls) >= 8, sleep=edit)
    assert runs == [(), [str(routine)], [str(routine)], [str(robot)]]
    assert set(polls) == {0.01}


def _read_until(proc: subprocess.Popen, marker: str, timeout_s: float = 60.0) -> str:
    """stdout of ``proc`` up to and including the first line holding ``marker``."""
    seen, deadline = [], time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        assert line, "the watch ended early:\n" + "".join(seen) + proc.stderr.read()
        seen.append(line)
        if marker in line:
            return "".join(seen)
    raise AssertionError(f"no {marker!r} within {timeout_s} s:\n" + "".join(seen))


def _time_and_score(text: str) -> tuple[float, float]:
    """The total time and the score of the plan printed in ``text``."""
    found = re.search(r"  (\d+\.\d\d) s of 30 s \(slack [^)]*\), estimated score (\d+)", text)
    return float(found.group(1)), float(found.group(2))


def test_plan_watch_plans_again_after_an_edit_reports_a_bad_one_and_stops_cleanly(tmp_path):
    routine = tmp_path / "auto.toml"
    text = Path(str(DEFAULT_ROUTINE_PATH)).read_text(encoding="utf-8")
    routine.write_text(text, encoding="utf-8")
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    cmd = [sys.executable, "-m", "basebot_plan", "plan", str(routine), "--watch"]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        # Ctrl-C's signal as a terminal sends it: a suite run in the background (as CI may) leaves SIGINT
        # ignored, and a child would inherit that
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        first = _read_until(proc, "-- planned in")
        assert "Red goal side: preload and two spike rows (red): feasible" in first
        assert f"watching {routine}" in first
        # an edit the planner takes: the last row and its volley dropped, so fewer scored
        time.sleep(0.05)  # a new modification time even on a coarse clock
        cut = text[: text.rindex('[[actions]]\ntype = "intake"\nrow = "middle"')]
        routine.write_text(cut.replace('name = "Red goal side', 'name = "Edited'), encoding="utf-8")
        second = _read_until(proc, "-- planned in")
        assert f"{routine} changed, planning again" in second
        assert "Edited: preload and two spike rows (red)" in second
        assert "intake middle" in first and "intake middle" not in second
        # the line comparing it with the first, from the two plans' own summary lines
        (t1, s1), (t2, s2) = (_time_and_score(text) for text in (first, second))
        assert (
            f"-- against the last plan: {t1:.2f} -> {t2:.2f} s ({t2 - t1:+.2f} s), score {s1:g} -> {s2:g}"
            in (second)
        )
        assert t2 < t1 and s2 < s1
        # a broken edit: its one-line error, and the watch goes on
        routine.write_text(cut + "[[actions]]\ntype = 'fly'\n", encoding="utf-8")
        third = _read_until(proc, "-- planned in")
        assert "changed, planning again" in third
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0
    assert "basebot-plan: error:" in err and "actions[" in err and "stopped watching" in err


def test_plan_watch_refuses_a_file_that_is_not_there(tmp_path, capsys):
    from basebot_plan.cli import main

    missing = tmp_path / "typo.toml"
    assert main(["plan", str(missing), "--watch"]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"basebot-plan: error: --watch: no such file {missing}") and err.count("\n") == 1
    robot = tmp_path / "robot.toml"
    assert main(["plan", "--watch", "--robot", str(robot)]) == 1
    assert f"no such file {robot}" in capsys.readouterr().err
