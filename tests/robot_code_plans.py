"""What the robot-code tests share: every shipped routine planned for both alliances (once per session),
and javac run over generated files against the signature stubs in tests/java_stubs/.

javac is the system's (Debian's OpenJDK; .ci/run installs it when it is missing). A test that needs it
fails, never skips, when it is missing: a compile check that silently did not run is no check.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
STUBS = Path(__file__).resolve().parent / "java_stubs"
ROUTINES = sorted((REPO / "problems" / "routines").rglob("*.toml"))
ALLIANCES = ("red", "blue")


@functools.cache
def shipped_plan(routine: Path, alliance: str):
    """The shipped routine file planned for the alliance, as ``basebot-plan export`` plans it."""
    from basebot_plan.routines.planner import plan_routine
    from basebot_plan.routines.routine_file import load_routine

    return plan_routine(load_routine(routine), alliance=alliance)


def class_stem(routine: Path, alliance: str) -> str:
    """``red_goal_two_rows.toml``, ``"blue"`` -> ``RedGoalTwoRowsBlue``: a distinct Java name per plan."""
    words = re.findall(r"[A-Za-z0-9]+", f"{routine.stem} {alliance}")
    return "".join(w[:1].upper() + w[1:] for w in words)


def javac(files: list[Path], out: Path) -> subprocess.CompletedProcess:
    """Compile ``files`` in one javac run (Java 8, as the FTC SDK builds TeamCode) against the stubs;
    the test fails if javac is not installed."""
    compiler = shutil.which("javac")
    if compiler is None:
        pytest.fail("javac is not installed: apt-get install default-jdk-headless (.ci/run does)")
    out.mkdir(parents=True, exist_ok=True)
    # C1 only and the serial collector: javac is a short run, a third of the time of the default JIT
    command = [compiler, "-J-XX:TieredStopAtLevel=1", "-J-XX:+UseSerialGC", "--release", "8"]
    command += ["-Xlint:-options", "-implicit:none", "-encoding", "UTF-8"]
    command += ["-sourcepath", str(STUBS), "-d", str(out), *map(str, files)]
    return subprocess.run(command, capture_output=True, text=True, timeout=600)


README = (REPO / "README.md").read_text(encoding="utf-8")


# --- the plan's own values, for reading generated code back -----------------------------------------


def java_number(expr) -> float:
    """A javalang literal (with a leading ``-`` where there is one) as a float."""
    sign = -1.0 if "-" in (expr.prefix_operators or []) else 1.0
    return sign * float(expr.value)


def wrap(angle_rad):
    """Angles wrapped to (-pi, pi] (numpy-free of the package, so the tests check its wrap too)."""
    out = np.remainder(np.asarray(angle_rad, dtype=float) + np.pi, 2 * np.pi) - np.pi
    return np.where(out == -np.pi, np.pi, out)


@dataclass(frozen=True)
class PlanSegment:
    """One trajectory segment as the plan has it: its index, when it starts (s), how long it lasts (s),
    its start and end poses (3,), whether it moves (its position changes), the speed cap of the
    timeline part it belongs to (in/s or None), dense samples of it (t (M,), poses (M, 3)) and its
    translational speed at its end (in/s)."""

    index: int
    start_s: float
    duration_s: float
    pose0: np.ndarray
    pose1: np.ndarray
    moves: bool
    cap_in_per_s: float | None
    t_s: np.ndarray
    poses: np.ndarray
    end_speed_in_per_s: float

    def nearest(self, xy: np.ndarray) -> tuple[float, float, float]:
        """``(distance (in), heading there (rad, unwrapped), time into the segment (s))`` of the
        sampled point nearest ``xy``, refined on the chord between the two samples around it."""
        d = np.hypot(*(self.poses[:, :2] - xy).T)
        k = int(np.argmin(d))
        lo, hi = max(k - 1, 0), min(k + 1, len(d) - 1)
        best = (float(d[k]), float(self.poses[k, 2]), float(self.t_s[k]))
        for a, b in ((lo, k), (k, hi)):
            if a == b:
                continue
            p, q = self.poses[a], self.poses[b]
            chord = q[:2] - p[:2]
            u = float(np.clip(np.dot(xy - p[:2], chord) / max(np.dot(chord, chord), 1e-300), 0.0, 1.0))
            dist = float(np.hypot(*(p[:2] + u * chord - xy)))
            if dist < best[0]:
                best = (
                    dist,
                    float(p[2] + u * (q[2] - p[2])),
                    float(self.t_s[a] + u * (self.t_s[b] - self.t_s[a])),
                )
        return best

    def distance_to(self, points_xy: np.ndarray) -> np.ndarray:
        """Each point's (N, 2) distance to the sampled polyline (N,) (in)."""
        return np.array([self.nearest(p)[0] for p in points_xy])


def plan_segments(plan_or_trajectory, samples: int = 2001) -> list[PlanSegment]:
    """Every segment of a plan's trajectory (or of a bare trajectory, without caps) with its part's cap,
    read off the timeline's parts."""
    timeline = getattr(plan_or_trajectory, "timeline", ())
    trajectory = getattr(plan_or_trajectory, "trajectory", plan_or_trajectory)
    caps = {
        id(s): part.speed_cap_in_per_s
        for leg in timeline
        for part in leg.parts
        for s in part.trajectory.segments
    }
    out, t0 = [], 0.0
    for i, segment in enumerate(trajectory.segments):
        t = np.linspace(0.0, segment.duration, samples)
        poses, vel = segment.sample_field(t)[:2]
        moves = bool(np.max(np.hypot(*(poses[:, :2] - poses[0, :2]).T)) > 1e-9)
        end_speed = float(np.hypot(*vel[-1, :2]))
        cap = caps.get(id(segment))
        out.append(PlanSegment(i, t0, segment.duration, poses[0], poses[-1], moves, cap, t, poses, end_speed))
        t0 += segment.duration
    return out


def de_casteljau(points: np.ndarray, u: np.ndarray) -> np.ndarray:
    """A Bezier curve with control points (n + 1, 2) at u (M,) -> (M, 2), by repeated lerps (an oracle
    independent of the Bernstein form the exporter fits with)."""
    p = np.broadcast_to(points, (u.size, *points.shape)).copy()
    for _ in range(points.shape[0] - 1):
        p = (1.0 - u)[:, None, None] * p[:, :-1] + u[:, None, None] * p[:, 1:]
    return p[:, 0]
