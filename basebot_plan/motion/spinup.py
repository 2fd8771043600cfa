"""The flywheel's spin-up: a time-optimal, jerk-limited speed change with ruckig (velocity control).

:func:`flywheel_spinup` gives the :class:`SpinUp` profile from the flywheel's speed now to the speed a
shot needs, under the shooter's acceleration and jerk limits (:class:`~basebot_plan.params.ShooterParams`);
its duration is when the shooter is ready. A failed calculation raises
:class:`~basebot_plan.errors.InfeasiblePathError` carrying ruckig's ``Result`` (docs/design.md §9).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import ruckig

from .._checks import finite_array, nonnegative_scalar, params_or_default
from ..errors import ParameterError
from ..params import ShooterParams
from .ruckig_profiles import Phases, inputs_text, solve_ruckig


@dataclass(frozen=True)
class SpinUp:
    """A jerk-limited flywheel speed profile (ticks/s), rest acceleration at both ends.

    Attributes:
        duration_s: time until the flywheel reaches the target speed (the shooter is ready).
        current_ticks_per_s, target_ticks_per_s: start and target speeds.
        max_accel_ticks_per_s2, max_jerk_ticks_per_s3: the limits used (ShooterParams ASSUMPTIONS).
    """

    duration_s: float
    current_ticks_per_s: float
    target_ticks_per_s: float
    max_accel_ticks_per_s2: float
    max_jerk_ticks_per_s3: float
    _phases: Phases = field(repr=False)

    def sample(self, t_s: np.ndarray | float) -> np.ndarray | float:
        """Flywheel speed (ticks/s) at times ``t_s`` (...); clamped to [0, duration_s]."""
        t = finite_array(t_s, "t_s")
        _, speed, _ = self._phases.evaluate(np.clip(t.reshape(-1), 0.0, self.duration_s))
        return float(speed[0]) if t.ndim == 0 else speed.reshape(t.shape)


def flywheel_spinup(
    current_ticks_per_s: float, target_ticks_per_s: float, *, shooter: ShooterParams | None = None
) -> SpinUp:
    """Time-optimal flywheel speed change under acceleration and jerk limits (ruckig, velocity control).

    From rest acceleration to rest acceleration, the closed form is T = dv / A + A / J when
    dv >= A^2 / J, else T = 2 sqrt(dv / J) (dv = |target - current|, A and J from ``shooter``:
    ``flywheel_max_accel_ticks_per_s2``, ``flywheel_max_jerk_ticks_per_s3``, both ASSUMPTIONS).

    Args:
        current_ticks_per_s: the flywheel's speed now (ticks/s, >= 0).
        target_ticks_per_s: the speed to shoot at (ticks/s, at most ``max_flywheel_ticks_per_s``).
        shooter: the flywheel limits; the tuned shooter by default.

    Raises:
        ParameterError: a speed that is negative, not finite, or a target above
            ``shooter.max_flywheel_ticks_per_s``.
        InfeasiblePathError: ruckig fails.
    """
    shooter = params_or_default(shooter, ShooterParams, "shooter")
    current = nonnegative_scalar(current_ticks_per_s, "current_ticks_per_s")
    target = nonnegative_scalar(target_ticks_per_s, "target_ticks_per_s")
    if target > shooter.max_flywheel_ticks_per_s:
        raise ParameterError(
            f"target_ticks_per_s must be <= max_flywheel_ticks_per_s "
            f"({shooter.max_flywheel_ticks_per_s}), got {target}"
        )
    inp = ruckig.InputParameter(1)
    inp.control_interface = ruckig.ControlInterface.Velocity
    inp.current_velocity = [current]
    inp.target_velocity = [target]
    inp.max_velocity = [max(shooter.max_flywheel_ticks_per_s, current)]
    inp.max_acceleration = [shooter.flywheel_max_accel_ticks_per_s2]
    inp.max_jerk = [shooter.flywheel_max_jerk_ticks_per_s3]
    traj = solve_ruckig(
        inp,
        "flywheel_spinup",
        inputs_text(current_ticks_per_s=current, target_ticks_per_s=target),
        ("the flywheel speed",),
    )
    phases = Phases.from_profile(traj.profiles[0][0], traj.duration)
    return SpinUp(
        traj.duration,
        current,
        target,
        shooter.flywheel_max_accel_ticks_per_s2,
        shooter.flywheel_max_jerk_ticks_per_s3,
        phases,
    )
