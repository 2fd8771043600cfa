"""ruckig, wrapped for the moves: one calculation, its failures as errors, its profiles as numpy phases.

:func:`solve_ruckig` runs one ruckig calculation and turns any failure into a one-line
:class:`~basebot_plan.errors.InfeasiblePathError` carrying ruckig's ``Result`` (docs/design.md §9), naming
the caller's arguments (:func:`inputs_text`) and the axis ruckig blames. :class:`Phases` holds one degree of
freedom of the solved trajectory as constant-jerk phases and evaluates them vectorised, and bounds their
speed, acceleration and position exactly. Used by the drive moves (:mod:`.moves`) and the flywheel
spin-up (:mod:`.spinup`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import ruckig

from ..errors import InfeasiblePathError


@dataclass(frozen=True)
class Phases:
    """One ruckig degree of freedom as constant-jerk phases: start times (K,) and start states (K,).

    The last phase starts at the profile's end with the final state and zero jerk.
    """

    starts: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    j: np.ndarray

    @classmethod
    def from_profile(cls, profile: ruckig.Profile, duration_s: float) -> Phases:
        """The phases of ``profile``; the final state (ruckig's exact target) holds from ``duration_s``
        on, so sampling at the trajectory's duration returns the target, not a rounded sum."""
        brake = profile.brake
        table = np.array(
            [
                [0.0, *brake.t, *profile.t],
                [*brake.p, *profile.p[:7], profile.pf],
                [*brake.v, *profile.v[:7], profile.vf],
                [*brake.a, *profile.a[:7], profile.af],
                [*brake.j, *profile.j, 0.0],
            ]
        )
        starts = np.cumsum(table[0])
        starts[-1] = max(duration_s, starts[-2])
        return cls(starts, table[1], table[2], table[3], table[4])

    @classmethod
    def constant(cls, position: float) -> Phases:
        """A degree of freedom that stays at ``position`` (at rest)."""
        zero = np.zeros(1)
        return cls(zero, np.array([position]), zero, zero, zero)

    def evaluate(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration (N,) at times (N,): p + v dt + a dt^2/2 + j dt^3/6."""
        k = np.searchsorted(self.starts, t_s, side="right") - 1
        np.clip(k, 0, self.starts.size - 1, out=k)
        dt = t_s - self.starts[k]
        p0, v0, a0, j = self.p[k], self.v[k], self.a[k], self.j[k]
        pos = p0 + dt * (v0 + dt * (0.5 * a0 + dt * j / 6.0))
        vel = v0 + dt * (a0 + 0.5 * dt * j)
        return pos, vel, a0 + dt * j

    def extremes(self) -> tuple[float, float, float, float]:
        """The largest |v| and |a| and the lowest and highest position over the profile, exactly.

        a is linear within a phase, so it peaks at phase starts; v peaks there or where a = 0 inside a
        phase (at v0 - a0^2 / (2 j)); p where v = 0 inside a phase (the roots of v0 + a0 t + j t^2 / 2).
        Computed here, not taken from ruckig's ``position_extrema``, which can miss a turning point
        inside a phase (ruckig issue #215). Plain floats: at most 15 phases, too few for numpy to pay.
        """
        p, v, a, j, starts = (x.tolist() for x in (self.p, self.v, self.a, self.j, self.starts))
        speed, accel, low, high = max(map(abs, v)), max(map(abs, a)), min(p), max(p)
        ends = starts[1:]  # the last phase (the final state) has no end: zip stops before it
        for p0, v0, a0, j0, t0, t1 in zip(p, v, a, j, starts, ends, strict=False):
            d = t1 - t0
            if j0 != 0.0:
                if 0.0 < -a0 / j0 < d:
                    speed = max(speed, abs(v0 - 0.5 * a0 * a0 / j0))
                disc = a0 * a0 - 2.0 * j0 * v0
                if disc < 0.0:
                    continue
                roots = ((-a0 + math.sqrt(disc)) / j0, (-a0 - math.sqrt(disc)) / j0)
            elif a0 != 0.0:
                roots = (-v0 / a0,)
            else:
                continue
            for t in roots:
                if 0.0 < t < d:
                    turn_p = p0 + t * (v0 + t * (0.5 * a0 + t * j0 / 6.0))
                    low, high = min(low, turn_p), max(high, turn_p)
        return speed, accel, low, high

    def min_velocity(self) -> float:
        """The lowest velocity over the profile: at phase starts and where a = 0 inside a phase."""
        durations = np.diff(self.starts)
        j = self.j[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_star = np.where(j != 0.0, -self.a[:-1] / j, -1.0)
        inside = (t_star > 0.0) & (t_star < durations)
        v_star = self.v[:-1] + t_star * (self.a[:-1] + 0.5 * t_star * j)
        return float(min(self.v.min(), v_star[inside].min(initial=np.inf)))


def solve_ruckig(
    inp: ruckig.InputParameter, what: str, inputs: Callable[[], str], axes: tuple[str, ...]
) -> ruckig.Trajectory:
    """Run ruckig; any failure becomes a one-line :class:`InfeasiblePathError` naming ``inputs()`` (the
    caller's arguments, formatted) and the axis ruckig names (``axes``: one name per DoF), and
    carrying ruckig's ``Result`` (or its integer code where the binding has no member for it, e.g. -101,
    a duration beyond ruckig's numerical range)."""
    dofs = inp.degrees_of_freedom
    traj = ruckig.Trajectory(dofs)
    try:
        result = ruckig.Ruckig(dofs).calculate(inp, traj)
    except ruckig.RuckigError as exc:
        reason = next((line.strip() for line in str(exc).splitlines() if line.strip()), "invalid input")
        reason = reason.removeprefix("[ruckig] ").rstrip(":. ").removesuffix(" input")
        dof = re.search(r"dof:? (\d+)", reason, re.IGNORECASE)
        if dof and int(dof.group(1)) < len(axes):
            reason += f"; DoF {dof.group(1)} is {axes[int(dof.group(1))]}"
        raise InfeasiblePathError(
            f"{what} from {inputs()}: ruckig rejects it ({reason})",
            return_code=ruckig.Result.ErrorInvalidInput,
        ) from None
    except ValueError as exc:  # a Result code the Python binding has no member for
        code = str(exc).split()[0]
        raise InfeasiblePathError(
            f"{what} from {inputs()}: ruckig fails with code {code} (no trajectory within its numerical "
            f"range; is a velocity or acceleration far beyond the limits?)",
            return_code=int(code) if code.lstrip("-").isdigit() else None,
        ) from None
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise InfeasiblePathError(f"{what} from {inputs()}: ruckig fails with {result}", return_code=result)
    return traj


def inputs_text(**named: object) -> Callable[[], str]:
    """Arguments as ``name=[...]`` for an error message (3 decimals), formatted only if one is raised."""
    return lambda: ", ".join(
        f"{k}={np.round(np.asarray(v, dtype=float), 3).tolist()}" for k, v in named.items()
    )
