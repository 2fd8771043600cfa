"""The angular-ramp fit: trackWidthTicks and the dead-wheel offsets from an angular-ramp log.

RoadRunner's AngularRampLogger turns counter-clockwise on the ramp p = min(0.1 t, 0.9): left motors -p,
right +p. The project's kinematics (docs/design.md §3, reference §4.4 eq. 38, §4.6-4.7) in tick units,
for a turn in place at omega (rad/s, the IMU's z rate):

- each wheel turns at c * trackWidthTicks * omega ticks/s (left wheels backwards), with c = 1 on a
  mecanum drive (w = inPerTick * trackWidthTicks, each wheel's rotation term w * omega) and c = 1/2 on a
  tank drive (RoadRunner's ``TankKinematics``, whose track width is the wheels' full distance apart);
- a parallel dead wheel reads parYTicks * omega (parYTicks = -y_par / inPerTick) and a perpendicular one
  perpXTicks * omega (perpXTicks = x_perp / inPerTick); with three dead wheels, each parallel wheel k
  its own parkYTicks (RoadRunner's ``ThreeDeadWheelLocalizer``: par0YTicks, par1YTicks).

The wheels obey the feedforward model (reference §4.2.1; the plant of ``drive/sim.py``),
u = k_S sign(w) + k_V w + k_A dw/dt with u = V_batt * mean_k(s_k p_k), the turning component of the
applied volts (s = -1 left, +1 right; exact by linearity). With w = c T omega, as in the lateral fit
(:mod:`basebot_plan.tune.lateral`, its (3)), the acceleration goes to the measured side:

    (u - k_S sign(omega)) / k_V = c T (omega + tau domega/dt),       tau = k_A / k_V (s)            (1)

Over windows [t_i, t_j] of ``window_s``, each divided by its length (the rate integrated by trapezoids,
positions differenced, velocities for the derivative), every fit is a least-squares line through the
origin (``numpy.linalg.lstsq``, exact; RoadRunner's page's regressions without its rounding):

    track width:     (int u dt - k_S int sign dt) / (c k_V T_w)
                         = T * (int omega dt + tau (omega_j - omega_i)) / T_w                      (2)
    dead wheel k:    (P_k,j - P_k,i) / T_e  =  slope_k * int omega dt / T_w
    drive encoders:  (W_j - W_i) / (c T_e)  =  T_enc * int omega dt / T_w,
                     W = (mean right - mean left) / 2

RoadRunner's page multiplies its dead-wheel track width by 2, and its drive-encoder one by 1/2, when
``type`` is ``'mecanum'``, which the upper-case ``"MECANUM"`` of the saved files never equals; the
factors here (c) follow the kinematics instead, which RoadRunner's ``MecanumKinematics`` and
``TankKinematics`` define.

The regressor (omega) carries the IMU's noise, averaged over each window; its attenuation of a slope,
1 / (1 + var(noise) / mean(x^2)), is below 1e-4 for a gyro's 0.01 rad/s on this ramp.

The drive encoders (``left``/``right``; RoadRunner records them only when they are the localizer, in
which case T_enc is trackWidthTicks straight from the kinematics, without the feedforward) also give k_S,
k_V and k_A of the drive motors in their ticks, fitted as the forward ramp is
(:func:`~basebot_plan.tune.forward.fit_forward`'s two- and three-term fits on W). Where a log holds
dead wheels too, T_enc is in motor-encoder ticks: times the motor's inches per tick and divided by
inPerTick it is trackWidthTicks measured without the feedforward, a check of the fit above (they differ
where the feedforward, fitted driving forward, does not hold when the robot turns).

Kept samples: |omega| >= ``min_rate_fraction`` * max |omega| and every |p_k| < ``max_power`` (the forward
fit's rule); windows hold only kept samples. The log is refused when another axis of the IMU turned more
than +z (RoadRunner's page's check: the hub's orientation is set wrong) or the robot turned clockwise.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .._checks import positive_scalar
from ..errors import ParameterError
from ..params import FeedforwardParams
from .data import EncoderTrack, RampLog
from .forward import ForwardFit, feedforward_lstsq, three_term_fit, trapezoid_integrals
from .lateral import SlopeFit, check_ramp_args, kept_samples, kept_windows, slope_through_origin

#: c, the share of c * trackWidthTicks * omega each wheel turns at, by drive type (module docstring).
ROTATION_SHARE = {"MECANUM": 1.0, "TANK": 0.5}


@dataclass(frozen=True)
class AngularFit:
    """:func:`fit_angular`'s result. Slopes are in ticks per radian; every :class:`SlopeFit` has x in rad/s
    and y in ticks/s.

    Attributes:
        track_width: (2)'s first line: x the lag-corrected yaw rate, y the wheel speed the volts hold
            (divided by c); slope trackWidthTicks.
        par: one fit per parallel dead wheel (``par0``, ``par1``): slope its parYTicks.
        perp: one fit per perpendicular dead wheel: slope perpXTicks.
        drive_track_width: the drive encoders' kinematic fit, slope T_enc (their ticks per radian), or
            ``None`` without ``left`` and ``right`` encoders.
        drive_feedforward: k_S, k_V, k_A of the drive motors from their encoders (in their ticks), or
            ``None`` without them.
        kept: which samples the windows use (n,).
        t_s: sample times (n,) (s).
        ang_vel_rad_per_s: the IMU's z rate (n,) (rad/s).
        applied_volts: u, the turning component of the applied volts (n,) (V).
        drive_type: ``"MECANUM"`` or ``"TANK"``.
        in_per_tick: the inPerTick used (in per tick).
        window_s: the windows' length (s).
    """

    track_width: SlopeFit
    par: tuple[SlopeFit, ...]
    perp: tuple[SlopeFit, ...]
    drive_track_width: SlopeFit | None
    drive_feedforward: ForwardFit | None
    kept: np.ndarray
    t_s: np.ndarray
    ang_vel_rad_per_s: np.ndarray
    applied_volts: np.ndarray
    drive_type: str
    in_per_tick: float
    window_s: float

    @property
    def track_width_ticks(self) -> float:
        """trackWidthTicks, the robot file's ``[drive] track_width_ticks``."""
        return self.track_width.slope

    @property
    def track_width_in(self) -> float:
        """w = inPerTick * trackWidthTicks (in), the rotation coefficient of eq. 38 (docs/design.md §3)."""
        return self.in_per_tick * self.track_width.slope

    @property
    def par_y_ticks(self) -> float:
        """parYTicks of a two-dead-wheel robot, the robot file's ``[odometry] par_y_ticks``."""
        return self._only(self.par, "par", "par0_y_ticks and par1_y_ticks, or AngularFit.par")

    @property
    def perp_x_ticks(self) -> float:
        """perpXTicks, the robot file's ``[odometry] perp_x_ticks``."""
        return self._only(self.perp, "perp", "AngularFit.perp")

    @property
    def par0_y_ticks(self) -> float:
        """par0YTicks of a three-dead-wheel robot (two parallel wheels)."""
        return self._pair(0)

    @property
    def par1_y_ticks(self) -> float:
        """par1YTicks of a three-dead-wheel robot (two parallel wheels)."""
        return self._pair(1)

    @property
    def drive_track_width_ticks(self) -> float | None:
        """T_enc, the drive encoders' ticks per radian (trackWidthTicks where they are the localizer)."""
        return None if self.drive_track_width is None else self.drive_track_width.slope

    def _only(self, fits: tuple[SlopeFit, ...], group: str, instead: str) -> float:
        if len(fits) != 1:
            raise ParameterError(f"the log has {len(fits)} {group} dead wheels, not 1: use {instead}")
        return fits[0].slope

    def _pair(self, k: int) -> float:
        if len(self.par) != 2:
            raise ParameterError(
                f"the log has {len(self.par)} par dead wheels, not 2 (three dead wheels): use par_y_ticks"
            )
        return self.par[k].slope


def fit_angular(
    log: RampLog,
    feedforward: FeedforwardParams | ForwardFit | None,
    *,
    in_per_tick: float,
    min_rate_fraction: float = 0.05,
    max_power: float = 0.99,
    window_s: float = 0.25,
) -> AngularFit:
    """trackWidthTicks, the dead wheels' offsets and what the drive encoders give, from an angular-ramp log
    (module docstring, (1), (2)).

    Args:
        log: an angular ramp (:func:`~basebot_plan.tune.data.read_ramp_log`).
        feedforward: k_S, k_V, k_A in tick units (:class:`~basebot_plan.params.FeedforwardParams` or a
            :func:`~basebot_plan.tune.forward.fit_forward` result); ``None`` where the log has drive
            encoders: their own fit (``drive_feedforward``) is used.
        in_per_tick: inPerTick (in per tick, > 0), for the results in inches.
        min_rate_fraction: samples turning slower than this fraction of the fastest are dropped, in [0, 1).
        max_power: samples where any |p| is at or above this are dropped as saturated, in (0, 1].
        window_s: the windows' length (s), > 0.

    Returns:
        An :class:`AngularFit`.

    Raises:
        ParameterError: bad arguments; not an angular ramp; no IMU rates; another IMU axis turned more than
            +z, or the robot turned clockwise; no rotation; saturated throughout; too few kept samples or
            windows; volts that never exceed k_S; a track width <= 0; ``feedforward=None`` without drive
            encoders; a drive-encoder k_V <= 0 (an encoder reversed).
    """
    # None is checked like the defaults here and replaced by the drive encoders' fit below
    ff_args = FeedforwardParams() if feedforward is None else feedforward
    ks, kv, ka = check_ramp_args(
        log, "angular-ramp", ff_args, min_rate_fraction, max_power, window_s, "min_rate_fraction"
    )
    in_per_tick = positive_scalar(in_per_tick, "in_per_tick")
    if log.drive_type not in ROTATION_SHARE:
        raise ParameterError(f"{log.source}: drive type {log.drive_type!r}, expected MECANUM or TANK")
    share = ROTATION_SHARE[log.drive_type]
    omega = _yaw_rate(log)
    signs = np.array([_turn_sign(name, log.source) for name in log.power_names])
    volts = log.voltage_volts * (log.power @ signs) / signs.size
    t = log.t_s
    kept = kept_samples(omega, log.power, min_rate_fraction, max_power, log.source, "IMU's z rate")
    i, j = kept_windows(t, kept, window_s, log.source)
    t_mid = 0.5 * (t[i] + t[j])
    span = t[j] - t[i]
    rate = trapezoid_integrals(t, omega, i, j) / span

    def dead_wheel(e: EncoderTrack) -> SlopeFit:
        return slope_through_origin(rate, (e.pos_ticks[j] - e.pos_ticks[i]) / (e.t_s[j] - e.t_s[i]), t_mid)

    left, right = log.group("left"), log.group("right")
    drive_tw = drive_ff = None
    if left and right:
        pos, vel, t_enc = _turning_wheel(left, right)
        speed = (pos[j] - pos[i]) / (t_enc[j] - t_enc[i])
        drive_tw = slope_through_origin(rate, speed / share, t_mid)
        drive_ff = _drive_feedforward(pos, vel, t_enc, volts, kept, window_s, log.source)
        if feedforward is None:
            best = drive_ff.best
            ka = best.ka_volts_per_tick_per_s2 or 0.0
            ks, kv = best.ks_volts, best.kv_volts_per_tick_per_s
    elif feedforward is None:
        raise ParameterError(
            f"{log.source}: feedforward=None needs the drive encoders (left, right) in the log; give the "
            "robot file's [feedforward] or fit_forward's result"
        )
    y = (trapezoid_integrals(t, volts, i, j) - ks * trapezoid_integrals(t, np.sign(omega), i, j)) / (
        share * kv * span
    )
    if not np.any(y > 0.0):
        raise ParameterError(
            f"{log.source}: the turning volts never exceed k_S = {ks:g} V in the kept windows: the "
            "feedforward says the wheels do not turn; check feedforward"
        )
    x = rate + (ka / kv) * (omega[j] - omega[i]) / span
    track_width = slope_through_origin(x, y, t_mid)
    if not track_width.slope > 0.0:
        raise ParameterError(f"{log.source}: trackWidthTicks came out {track_width.slope:.3g}, not positive")
    return AngularFit(
        track_width=track_width,
        par=tuple(dead_wheel(e) for e in log.group("par")),
        perp=tuple(dead_wheel(e) for e in log.group("perp")),
        drive_track_width=drive_tw,
        drive_feedforward=drive_ff,
        kept=kept,
        t_s=t,
        ang_vel_rad_per_s=omega,
        applied_volts=volts,
        drive_type=log.drive_type,
        in_per_tick=in_per_tick,
        window_s=float(window_s),
    )


def _yaw_rate(log: RampLog) -> np.ndarray:
    """The IMU's z rate (n,), refused unless +z is the axis that turned most."""
    rates = log.ang_vel_rad_per_s
    if rates is None or rates.ndim != 2 or rates.shape[1] != 3:
        raise ParameterError(f"{log.source}: no IMU rates (x, y, z): an angular ramp needs angVels")
    peaks = np.abs(rates).max(axis=0)
    axis = int(np.argmax(peaks))
    if peaks[axis] == 0.0:
        raise ParameterError(f"{log.source}: no rotation: every IMU rate is 0 (IMU stuck or not read?)")
    if axis != 2 and peaks[axis] > peaks[2]:
        raise ParameterError(
            f"{log.source}: the IMU's {'xyz'[axis]} rate peaks at {peaks[axis]:.3g} rad/s, above the z "
            f"rate's {peaks[2]:.3g}: the hub is mounted another way than the IMU orientation says; fix it "
            "and run again"
        )
    z = rates[:, 2]
    if -z.min() > z.max():
        raise ParameterError(
            f"{log.source}: the robot turned clockwise about +z (z rate down to {z.min():.3g} rad/s); the "
            "angular ramp turns counter-clockwise: fix the IMU orientation or the motor directions"
        )
    return z


def _turn_sign(name: str, source: str) -> float:
    if name.startswith("leftPowers"):
        return -1.0
    if name.startswith("rightPowers"):
        return 1.0
    raise ParameterError(f"{source}: power '{name}' is not an angular-ramp power (leftPowers, rightPowers)")


def _turning_wheel(left, right) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The drive encoders' turning wheel W = (mean right - mean left) / 2: positions (n,) (ticks),
    velocities (n,) (ticks/s) and times (n,) (s)."""

    def half_difference(attr: str) -> np.ndarray:
        mean = [np.mean([getattr(e, attr) for e in group], axis=0) for group in (left, right)]
        return 0.5 * (mean[1] - mean[0])

    return half_difference("pos_ticks"), half_difference("vel_ticks_per_s"), left[0].t_s


def _drive_feedforward(pos, vel, t, volts, kept, window_s: float, source: str) -> ForwardFit:
    """k_S, k_V (and k_A) of the drive motors: the forward fit's two- and three-term fits on W."""
    use = kept & (vel != 0.0)
    sign = np.sign(vel)
    two = feedforward_lstsq(np.column_stack([sign[use], vel[use]]), volts[use], source)
    two = dataclasses.replace(two, row_t_s=t[use])
    three, reason = three_term_fit(t, pos, vel, sign, volts, use, window_s, source)
    return ForwardFit(
        two_term=two,
        three_term=three,
        three_term_reason=reason,
        kept=use,
        t_s=t,
        vel_ticks_per_s=vel,
        applied_volts=volts,
        window_s=float(window_s),
        source=source,
    )
