"""Shots on the move: the artifact's release state on a moving, turning robot, and the flywheel speed and
heading that put it through the aim point (issue 18, part 2; docs/design.md §5).

**Release state** (:func:`release_state`). The launcher's exit point sits at r = (``launcher_x_in``,
``launcher_y_in``) in the robot frame (:class:`~basebot_plan.params.ShooterParams`, an ASSUMPTION; (0, 0)
by default). For a robot at ``(x, y, h)`` with field velocity ``(vx, vy, omega)``::

    p_L = (x, y) + R(h) r                          launcher position (field frame, in)
    u_L = (vx, vy) + omega x R(h) r                its velocity: (vx - omega r_y', vy + omega r_x')
    v_artifact = v0 (cos(theta) cos h, cos(theta) sin h, sin(theta)) + (u_L, 0) / 12    (ft/s)

with (r_x', r_y') = R(h) r, theta the launch angle and v0 = ticks / K the flywheel's exit speed relative
to the launcher (K = :func:`~basebot_plan.robot.ballistics.ticks_per_ft_s`; the launcher fires along the
robot's +x axis, the shot planner's ASSUMPTION). The launcher point moves only horizontally.

**The shot** (:func:`moving_shot_solution`). With the aim point A (ft) and its height y above the launcher,
the artifact flies (no drag) ``p_L + (v0 cos(theta) e(h) + u_L) t`` horizontally and
``v0 sin(theta) t - g t^2 / 2`` up. It passes through the aim point after the flight time tau when::

    p_L(h) + (v0 cos(theta) e(h) + u_L(h)) tau = A          (two horizontal equations)
    v0 sin(theta) tau - g tau^2 / 2 = y                      (one vertical)

three equations in the heading h, the speed v0 and tau. For a fixed h (p_L, u_L fixed) they reduce to one:
with D(tau) = A - p_L - u_L tau, the target as seen from the frame moving with the launcher point,
``tan(theta) |D(tau)| - y = g tau^2 / 2``; then ``h = atan2(D)`` and ``v0 = |D| / (cos(theta) tau)``. The
solver scans that scalar equation for its roots (brentq on each bracket), iterates h to a fixed point (p_L
and u_L turn with h), and finishes with Newton on the three equations (exact Jacobian) to a residual below
1e-9 ft. When that does not converge (a launcher far off the centre, a fast turn: the fixed point contracts
by about |r| (1 + omega tau) / |D|), it scans a full turn of headings for sign changes of the aim error
atan2(D) - h and polishes each with Newton, keeping the one nearest the given heading. At rest with the
launcher at the centre it is eq. 9: tau^2 = 2 m / g, v0 = d / (cos(theta) tau).

**Validity.** The moving-frame margin ``m = tan(theta) |D(tau)| - y`` (ft, eq. 10 in the launcher's frame;
it equals g tau^2 / 2 at a solution) must be at least ``margin_ft``: the target below the launch line as
the launcher sees it. A shot with no root at any heading is ``"not_below_launch_line"``, one whose
launcher no heading can aim is ``"no_solution"``. The flywheel speed
K v0 must lie in [``min_flywheel_ticks_per_s``, usable maximum]. Of several roots, the shortest flight
that keeps the margin is taken (the one that becomes eq. 9's at rest).

Units: field positions inches, velocities in/s and rad/s; the ballistics feet (docs/design.md §1).
Arguments are checked on entry (a :class:`~basebot_plan.errors.ParameterError` naming the argument):
poses as :func:`~basebot_plan._checks.pose_vector` (positions within +-1e6 in, headings within +-1e3 rad),
velocities within +-1e6 in/s (rad/s), flywheel speeds in [0, K 1e6] ticks/s, ``goal``, ``field``,
``robot`` and ``height_ft`` as :mod:`basebot_plan.shots.arguments` says, ``margin_ft`` in [0, 1e6].
The casadi release planner along a trajectory is :func:`basebot_plan.shots.moving_plan.plan_moving_release`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .._checks import (
    MAX_HEADING_RAD,
    MAX_MOTION,
    MAX_POSITION_IN,
    broadcast_together,
    finite_array,
    nonnegative_scalar,
    pose_vector,
    scalar_or_array,
    single_vector,
)
from ..errors import InfeasibleShotError, ParameterError, SolverError
from ..field import Field, Goal
from ..geometry import rotate_cos_sin, wrap_angle_float
from ..params import IN_PER_FT, RobotParams, ShooterParams
from ..robot.ballistics import MAX_LENGTH_FT, MAX_SPEED_FT_S, MIN_DISTANCE_FT, ticks_per_ft_s
from .arguments import field_or_default, goal_or_default, height_or_default, robot_or_default
from .feasibility import DEFAULT_MARGIN_FT, ShotFailure, flywheel_failures

SCAN_POINTS = 512
"""Samples of the scalar flight-time equation scanned for sign changes before each root is refined."""
MAX_FIXED_POINT_ITERATIONS = 100
"""Most fixed-point steps on the heading (each a few digits closer with a launcher near the centre)."""
RESIDUAL_TOL_FT = 1e-9
"""Largest miss of the three equations (ft, relative to the distance for long shots) a solution may keep."""
HEADING_SCAN_POINTS = 180
"""Headings (over a full turn) scanned for the aim when the fixed point does not converge."""
MIN_SPEED_FT_S = 1e-3
"""Slowest exit speed (ft/s) a solution may have: below it the heading no longer steers the artifact."""


# --- the formulas, once each: operators only (numpy, floats, casadi); no checks ------------------------


def launcher_point_expr(x, y, heading, vx, vy, omega, offset_x, offset_y, cos, sin):
    """The launcher's field position and velocity ``(p_x, p_y, u_x, u_y)`` (module doc), in the units given
    (positions and offsets alike, velocities per second). ``cos``, ``sin``: ``np.cos``, ``math.cos`` or
    ``ca.cos`` and the sines, so that the same formula serves numpy, floats and casadi symbols."""
    rx, ry = rotate_cos_sin(offset_x, offset_y, cos(heading), sin(heading))
    return x + rx, y + ry, vx - omega * ry, vy + omega * rx


def intercept_residual_expr(
    px, py, ux, uy, heading, speed_ft_s, time_of_flight_s, aim_x, aim_y, height_ft, shooter, cos, sin
):
    """The three equations of the module doc as residuals (ft): where the artifact is after the flight
    time, minus the aim point (x, y) and the aim height. Everything in feet and seconds."""
    theta = shooter.launch_angle_rad
    horizontal = speed_ft_s * math.cos(theta)
    hx = horizontal * cos(heading) + ux
    hy = horizontal * sin(heading) + uy
    rise = speed_ft_s * math.sin(theta) * time_of_flight_s
    return (
        px + hx * time_of_flight_s - aim_x,
        py + hy * time_of_flight_s - aim_y,
        rise - 0.5 * shooter.gravity_ft_per_s2 * time_of_flight_s * time_of_flight_s - height_ft,
    )


def min_time_of_flight_s(margin_ft: float, shooter: ShooterParams) -> float:
    """sqrt(2 margin / g): the moving-frame margin at a solution is g tau^2 / 2 (module doc)."""
    return math.sqrt(2.0 * margin_ft / shooter.gravity_ft_per_s2)


# --- the release state -------------------------------------------------------------------------------


@dataclass(frozen=True)
class ReleaseState:
    """The artifact as it leaves the launcher (module doc). Arrays have the broadcast sample shape
    (...) of the inputs, with a trailing axis where noted; floats for a single state.

    Attributes:
        launcher_xy_in: (..., 2) the launcher's field position p_L (in).
        launcher_vel_in_per_s: (..., 2) the launcher point's field velocity u_L = v + omega x R(h) r (in/s).
        artifact_vel_ft_s: (..., 3) the artifact's initial field velocity ``[x, y, up]`` (ft/s).
        heading_rad: the heading it is fired along (rad).
        speed_ft_s: v0, the exit speed relative to the launcher (ft/s).
        ticks_per_s: the flywheel speed K v0 (ticks/s).
    """

    launcher_xy_in: np.ndarray
    launcher_vel_in_per_s: np.ndarray
    artifact_vel_ft_s: np.ndarray
    heading_rad: np.ndarray | float
    speed_ft_s: np.ndarray | float
    ticks_per_s: np.ndarray | float

    @property
    def launcher_xy_ft(self) -> np.ndarray:
        """(..., 2) the launcher's field position in feet, where the artifact's flight starts."""
        return self.launcher_xy_in / IN_PER_FT


def release_state_unchecked(
    pose_field: np.ndarray, vel_field: np.ndarray, ticks_per_s, shooter: ShooterParams
) -> ReleaseState:
    """:func:`release_state` on checked arrays (pose, velocity (..., 3), ticks (...)); no checks."""
    x, y, h = np.moveaxis(np.asarray(pose_field, dtype=float), -1, 0)
    vx, vy, omega = np.moveaxis(np.asarray(vel_field, dtype=float), -1, 0)
    px, py, ux, uy = launcher_point_expr(
        x, y, h, vx, vy, omega, shooter.launcher_x_in, shooter.launcher_y_in, np.cos, np.sin
    )
    ticks = np.asarray(ticks_per_s, dtype=float) + 0.0 * h
    v0 = ticks / ticks_per_ft_s(shooter)
    theta = shooter.launch_angle_rad
    horizontal = v0 * math.cos(theta)
    artifact = np.stack(
        [
            horizontal * np.cos(h) + ux / IN_PER_FT,
            horizontal * np.sin(h) + uy / IN_PER_FT,
            v0 * math.sin(theta) + 0.0 * h,
        ],
        axis=-1,
    )
    return ReleaseState(
        np.stack([px, py], axis=-1),
        np.stack([ux, uy], axis=-1),
        artifact,
        scalar_or_array(h + 0.0),
        scalar_or_array(v0),
        scalar_or_array(ticks),
    )


def release_state(
    pose_field: np.ndarray,
    vel_field: np.ndarray,
    ticks_per_s: np.ndarray | float,
    *,
    robot: RobotParams | None = None,
) -> ReleaseState:
    """The launcher's field position and the artifact's initial velocity for a robot state (module doc).

    Args:
        pose_field: (..., 3) ``[x_in, y_in, heading_rad]``; positions within +-1e6 in, headings +-1e3 rad.
        vel_field: (..., 3) ``[vx_in_per_s, vy_in_per_s, omega_rad_per_s]`` in the field frame, within +-1e6.
        ticks_per_s: (...) the flywheel speed (ticks/s), in [0, K 1e6]; broadcasts with the states.
        robot: the shooter (launch angle, K and the launcher offset); the tuned BaseBot by default.

    Returns:
        A :class:`ReleaseState` of the broadcast shape.
    """
    shooter = robot_or_default(robot).shooter
    pose = finite_array(pose_field, "pose_field", last_dim=3)
    vel = finite_array(vel_field, "vel_field", last_dim=3, max_abs=MAX_MOTION)
    ticks = finite_array(ticks_per_s, "ticks_per_s", max_abs=ticks_per_ft_s(shooter) * MAX_SPEED_FT_S)
    if pose.size and np.abs(pose[..., :2]).max() > MAX_POSITION_IN:
        raise ParameterError(f"pose_field x_in, y_in must be within +-{MAX_POSITION_IN:g} in")
    if pose.size and np.abs(pose[..., 2]).max() > MAX_HEADING_RAD:
        raise ParameterError(f"pose_field heading_rad must be within +-{MAX_HEADING_RAD:g} rad")
    if ticks.size and ticks.min() < 0.0:
        raise ParameterError(f"ticks_per_s must be >= 0 everywhere, got {ticks[ticks < 0.0].flat[0]:g}")
    pose, vel = broadcast_together(pose_field=pose, vel_field=vel)
    broadcast_together(pose_field=pose[..., 0], ticks_per_s=ticks)
    return release_state_unchecked(pose, vel, ticks, shooter)


# --- the shot: speed, heading and flight time -----------------------------------------------------------


@dataclass(frozen=True)
class MovingShotSolution:
    """The flywheel speed and heading that put a moving robot's artifact through the aim point.

    Attributes:
        feasible: True iff ``failures`` is empty.
        failures: every failing condition (:class:`~basebot_plan.shots.feasibility.ShotFailure`:
            ``"not_below_launch_line"``, ``"flywheel_above_max"``, ``"flywheel_below_min"``, or
            ``"no_solution"``: no heading aims it).
        heading_rad: the aim heading, the robot's heading at release (rad), the given heading plus
            ``heading_offset_rad``; NaN when there is no solution.
        heading_offset_rad: the aim heading minus the given pose's heading, in [-pi, pi) (rad).
        speed_ft_s: v0 relative to the launcher (ft/s); ticks_per_s: K v0.
        time_of_flight_s: tau, release to the aim point (s).
        margin_ft: the moving-frame margin tan(theta) |D(tau)| - y (ft; module doc).
        distance_ft: |D(tau)|, the horizontal flight relative to the launcher point (ft).
        release: the :class:`ReleaseState` at the aim heading and speed (None without a solution).
        residual_ft: the largest miss of the three equations at the answer (ft).
    """

    feasible: bool
    failures: tuple[ShotFailure, ...]
    heading_rad: float
    heading_offset_rad: float
    speed_ft_s: float
    ticks_per_s: float
    time_of_flight_s: float
    margin_ft: float
    distance_ft: float
    release: ReleaseState | None
    residual_ft: float

    def raise_if_infeasible(self) -> None:
        """Raise :class:`InfeasibleShotError` with the first reason and every message."""
        if self.failures:
            first = self.failures[0]
            raise InfeasibleShotError(first.reason, "; ".join(f.message for f in self.failures), first.amount)


@dataclass(frozen=True)
class _Problem:
    """One shot, in feet: the robot state, the launcher offset, the aim point and height."""

    x: float
    y: float
    vx: float
    vy: float
    omega: float
    offset_x: float
    offset_y: float
    aim_x: float
    aim_y: float
    height: float
    shooter: ShooterParams

    def launcher(self, heading: float) -> tuple[float, float, float, float]:
        return launcher_point_expr(
            self.x,
            self.y,
            heading,
            self.vx,
            self.vy,
            self.omega,
            self.offset_x,
            self.offset_y,
            math.cos,
            math.sin,
        )

    def residual(self, z: np.ndarray) -> np.ndarray:
        h, v0, tau = (float(v) for v in z)
        px, py, ux, uy = self.launcher(h)
        return np.array(
            intercept_residual_expr(
                px,
                py,
                ux,
                uy,
                h,
                v0,
                tau,
                self.aim_x,
                self.aim_y,
                self.height,
                self.shooter,
                math.cos,
                math.sin,
            )
        )

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """d(residual)/d(h, v0, tau): p_L' = J R r, u_L' = -omega R r, e' = (-sin h, cos h)."""
        h, v0, tau = (float(v) for v in z)
        theta = self.shooter.launch_angle_rad
        c, s = math.cos(h), math.sin(h)
        rx, ry = rotate_cos_sin(self.offset_x, self.offset_y, c, s)
        _, _, ux, uy = self.launcher(h)
        ch = v0 * math.cos(theta)
        return np.array(
            [
                [-ry + (-ch * s - self.omega * rx) * tau, math.cos(theta) * c * tau, ch * c + ux],
                [rx + (ch * c - self.omega * ry) * tau, math.cos(theta) * s * tau, ch * s + uy],
                [0.0, math.sin(theta) * tau, v0 * math.sin(theta) - self.shooter.gravity_ft_per_s2 * tau],
            ]
        )


def _flight_time_roots(prob: _Problem, heading: float) -> tuple[np.ndarray, float]:
    """The positive roots (ascending) of f(tau) = tan(theta) |A - p_L - u_L tau| - y - g tau^2 / 2 at a
    fixed heading, and the largest f found (ft; <= 0 when there is no root)."""
    px, py, ux, uy = prob.launcher(heading)
    dx, dy = prob.aim_x - px, prob.aim_y - py
    tan_t, g, y = math.tan(prob.shooter.launch_angle_rad), prob.shooter.gravity_ft_per_s2, prob.height
    speed = math.hypot(ux, uy)
    start = tan_t * math.hypot(dx, dy) - y
    # beyond t_hi, g t^2 / 2 outgrows tan(theta) (|D0| + |u| t) - y: no root
    t_hi = 1.01 * (tan_t * speed + math.sqrt((tan_t * speed) ** 2 + 2.0 * g * max(start, 0.0))) / g + 1e-9

    def f(t):
        return tan_t * np.hypot(dx - ux * t, dy - uy * t) - y - 0.5 * g * t * t

    ts = np.linspace(0.0, t_hi, SCAN_POINTS + 1)
    values = f(ts)
    positive = values > 0.0
    brackets = np.flatnonzero(positive[:-1] != positive[1:])
    roots = [brentq(f, ts[i], ts[i + 1], xtol=1e-15) for i in brackets]
    return np.array([r for r in roots if r > 0.0]), float(values.max())


def _choose_root(roots: np.ndarray, tau_min: float) -> float:
    """The shortest flight that keeps the margin, else the longest (the closest to keeping it)."""
    keeping = roots[roots >= tau_min]
    return float(keeping[0]) if keeping.size else float(roots[-1])


def _fixed_point(
    prob: _Problem, heading: float, tau_min: float, iterations: int
) -> tuple[np.ndarray | None, float]:
    """(h, v0, tau) after up to ``iterations`` steps on the heading (module doc), or (None, the best f)
    when a heading has no root."""
    theta = prob.shooter.launch_angle_rad
    for _ in range(iterations):
        roots, best = _flight_time_roots(prob, heading)
        if roots.size == 0:
            return None, best
        tau = _choose_root(roots, tau_min)
        px, py, ux, uy = prob.launcher(heading)
        dx, dy = prob.aim_x - px - ux * tau, prob.aim_y - py - uy * tau
        new = heading + wrap_angle_float(math.atan2(dy, dx) - heading)
        step, heading = abs(new - heading), new
        if step <= 1e-12 * max(1.0, abs(heading)):
            break
    return np.array([heading, math.hypot(dx, dy) / (math.cos(theta) * tau), tau]), best


def _converged(z: np.ndarray, residual_ft: float, tol_ft: float) -> bool:
    """A solution: the equations met within ``tol_ft``, fired forward (v0 >= MIN_SPEED_FT_S), tau > 0."""
    return bool(residual_ft <= tol_ft and z[1] >= MIN_SPEED_FT_S and z[2] > 0.0)


def _aim_error(prob: _Problem, heading: float, tau_min: float) -> tuple[float, float]:
    """(atan2(D(tau)) - h wrapped, the largest f) at a fixed heading; the error is NaN without a flight."""
    roots, best = _flight_time_roots(prob, heading)
    if roots.size == 0:
        return math.nan, best
    tau = _choose_root(roots, tau_min)
    px, py, ux, uy = prob.launcher(heading)
    bearing = math.atan2(prob.aim_y - py - uy * tau, prob.aim_x - px - ux * tau)
    return wrap_angle_float(bearing - heading), best


def _heading_scan(prob: _Problem, heading: float, tau_min: float, tol_ft: float) -> tuple:
    """The fallback when the fixed point does not converge (a launcher far off the centre, or a fast turn):
    every sign change of the aim error over a full turn of headings, refined with brentq and polished with
    Newton. ``(z, residual, "")`` for the converged solution nearest ``heading``; else ``(None, amount,
    reason)``: no flight time at any heading (``"not_below_launch_line"``, by how much at best), or no
    heading that aims (``"no_solution"``)."""
    headings = heading + np.linspace(-math.pi, math.pi, HEADING_SCAN_POINTS + 1)
    scanned = [_aim_error(prob, h, tau_min) for h in headings]
    errors = np.array([e for e, _ in scanned])
    best = max(b for _, b in scanned)
    found = []
    for i in range(HEADING_SCAN_POINTS):
        a, b = errors[i], errors[i + 1]
        if (
            not (math.isfinite(a) and math.isfinite(b))
            or (a > 0.0) == (b > 0.0)
            or abs(a - b) > 0.5 * math.pi
        ):
            continue
        try:
            root = brentq(lambda h: _aim_error(prob, h, tau_min)[0], headings[i], headings[i + 1], xtol=1e-13)
        except (ValueError, RuntimeError):  # a heading inside the bracket without a flight
            continue
        z, _ = _fixed_point(prob, root, tau_min, 1)
        if z is not None:
            z, res = _newton(prob, z)
            if _converged(z, res, tol_ft):
                found.append((abs(wrap_angle_float(z[0] - heading)), z, res))
    if found:
        _, z, res = min(found, key=lambda item: item[0])
        return z, res, ""
    if best <= 0.0:
        return None, -best, "not_below_launch_line"
    return None, math.nan, "no_solution"


def _solve(prob: _Problem, heading: float, tau_min: float, tol_ft: float) -> tuple:
    """``(z, residual, "")`` with z = (h, v0, tau), or ``(None, amount, reason)`` (:func:`_heading_scan`):
    two heading steps and Newton; if Newton does not reach ``tol_ft``, the full fixed point and Newton;
    then the scan of every heading (with the launcher at the centre the heading changes nothing but the
    aim, so a heading without a flight time means none has one)."""
    z, best = _fixed_point(prob, heading, tau_min, 2)
    centred = prob.offset_x == 0.0 and prob.offset_y == 0.0
    if z is None and centred:
        return None, -best, "not_below_launch_line"
    if z is not None:
        polished, res = _newton(prob, z)
        if _converged(polished, res, tol_ft):
            return polished, res, ""
        z, _ = _fixed_point(prob, float(z[0]), tau_min, MAX_FIXED_POINT_ITERATIONS)
        if z is not None:
            polished, res = _newton(prob, z)
            if _converged(polished, res, tol_ft):
                return polished, res, ""
    return _heading_scan(prob, heading, tau_min, tol_ft)


def _newton(prob: _Problem, z: np.ndarray) -> tuple[np.ndarray, float]:
    """Newton on the three equations from ``z``; the best iterate and its largest residual (ft)."""
    best, best_res = z, float(np.max(np.abs(prob.residual(z))))
    for _ in range(8):
        if best_res == 0.0:
            break
        try:
            z = z - np.linalg.solve(prob.jacobian(z), prob.residual(z))
        except np.linalg.LinAlgError:
            break
        res = float(np.max(np.abs(prob.residual(z))))
        if not res < best_res:
            break
        best, best_res = z, res
    return best, best_res


def _launch_failures(margin: float, margin_req: float, ticks: float, shooter: ShooterParams) -> list:
    failures = []
    if margin < margin_req:
        failures.append(
            ShotFailure(
                "not_below_launch_line",
                margin_req - margin,
                "ft",
                f"the moving-frame margin tan(theta) |D| - y = {margin:.4f} ft is below {margin_req:g} ft",
            )
        )
    return failures + flywheel_failures(ticks, shooter)


def _no_solution(amount: float, reason: str) -> MovingShotSolution:
    if reason == "not_below_launch_line":
        message = (
            "no flight reaches the aim point: the target is above the launch line as the moving launcher "
            f"sees it at every flight time and heading (by at least {amount:.4g} ft)"
        )
        failure = ShotFailure(reason, amount, "ft", message)
    else:
        message = "no heading aims the artifact at the aim point (the launcher is too far off the centre)"
        failure = ShotFailure(reason, math.inf, "rad", message)
    nan = math.nan
    return MovingShotSolution(False, (failure,), nan, nan, nan, nan, nan, nan, nan, None, nan)


def shot_from_state(
    pose: np.ndarray,
    vel: np.ndarray,
    aim_xy_in: np.ndarray,
    height_ft: float,
    margin_ft: float,
    shooter: ShooterParams,
    heading_guess_rad: float | None = None,
) -> MovingShotSolution:
    """:func:`moving_shot_solution` on checked values (pose, velocity (3,), the aim point (2,) in inches),
    starting the heading at ``heading_guess_rad`` (the bearing from the centre by default); no checks.

    Raises:
        SolverError: ``"no_convergence"`` when the three equations keep a residual above
            :data:`RESIDUAL_TOL_FT` (relative to the distance).
    """
    prob = _Problem(
        pose[0] / IN_PER_FT,
        pose[1] / IN_PER_FT,
        vel[0] / IN_PER_FT,
        vel[1] / IN_PER_FT,
        float(vel[2]),
        shooter.launcher_x_in / IN_PER_FT,
        shooter.launcher_y_in / IN_PER_FT,
        aim_xy_in[0] / IN_PER_FT,
        aim_xy_in[1] / IN_PER_FT,
        height_ft,
        shooter,
    )
    if heading_guess_rad is None:
        bearing = math.atan2(prob.aim_y - prob.y, prob.aim_x - prob.x)
        heading_guess_rad = pose[2] + wrap_angle_float(bearing - pose[2])
    tau_min = min_time_of_flight_s(margin_ft, shooter)
    tol = RESIDUAL_TOL_FT * max(1.0, math.hypot(prob.aim_x - prob.x, prob.aim_y - prob.y))
    with np.errstate(all="ignore"):
        z, res, reason = _solve(prob, float(heading_guess_rad), tau_min, tol)
    if z is None:
        return _no_solution(res, reason)
    if not _converged(z, res, tol):  # a guard: _solve returns converged answers only
        raise SolverError(
            f"the moving shot from pose_field {pose.tolist()} at vel_field {vel.tolist()} did not converge: "
            f"residual {res:.3g} ft, speed {z[1]:.4g} ft/s, flight {z[2]:.4g} s",
            status="no_convergence",
            last_iterate=z,
        )
    offset = wrap_angle_float(float(z[0]) - float(pose[2]))
    heading, speed, tau = float(pose[2]) + offset, float(z[1]), float(z[2])
    ticks = ticks_per_ft_s(shooter) * speed
    px, py, ux, uy = prob.launcher(heading)
    distance = math.hypot(prob.aim_x - px - ux * tau, prob.aim_y - py - uy * tau)
    margin = math.tan(shooter.launch_angle_rad) * distance - height_ft
    failures = tuple(_launch_failures(margin, margin_ft, ticks, shooter))
    release = release_state_unchecked(np.array([pose[0], pose[1], heading]), vel, ticks, shooter)
    return MovingShotSolution(
        not failures, failures, heading, offset, speed, ticks, tau, margin, distance, release, res
    )


def moving_shot_solution(
    pose_field: np.ndarray,
    vel_field: np.ndarray,
    *,
    goal: Goal | None = None,
    field: Field | None = None,
    robot: RobotParams | None = None,
    height_ft: float | None = None,
    margin_ft: float = DEFAULT_MARGIN_FT,
) -> MovingShotSolution:
    """The flywheel speed and heading that put the artifact through the aim point from a moving robot.

    Solves the three equations of the module doc in (heading, v0, tau), the launcher turning with the
    heading, and checks the answer's validity (moving-frame margin, flywheel range). The robot's position
    and velocity (including omega) are those at release; only its heading is chosen, starting from the
    bearing nearest the given heading, so ``heading_offset_rad`` is how far the robot must turn from
    ``pose_field``'s heading to aim.

    Args:
        pose_field: (3,) ``[x_in, y_in, heading_rad]`` at release.
        vel_field: (3,) ``[vx_in_per_s, vy_in_per_s, omega_rad_per_s]`` at release, each within +-1e6.
        goal: the goal aimed at; the field's red goal by default.
        field: the default DECODE field if None.
        robot: the shooter (and its launcher offset); the tuned BaseBot by default.
        height_ft: the aim height above the launcher (ft), within +-1e6; the shooter's by default.
        margin_ft: the required moving-frame margin (ft), in [0, 1e6].

    Returns:
        A :class:`MovingShotSolution` (infeasible is an answer: its ``failures`` say why).

    Raises:
        ParameterError: a bad argument, or the robot's centre on the aim point.
        SolverError: the equations did not converge (``"no_convergence"``).
    """
    pose = pose_vector(pose_field, "pose_field")
    vel = single_vector(vel_field, "vel_field", max_abs=MAX_MOTION)
    field = field_or_default(field)
    goal = goal_or_default(goal, field)
    shooter = robot_or_default(robot).shooter
    y = height_or_default(height_ft, shooter)
    margin = nonnegative_scalar(margin_ft, "margin_ft", max_abs=MAX_LENGTH_FT)
    aim = np.asarray(goal.aim_xy_in, dtype=float)
    if math.hypot(*(aim - pose[:2])) < MIN_DISTANCE_FT * IN_PER_FT:
        raise ParameterError(f"pose_field {pose.tolist()} is on the aim point {goal.aim_xy_in}")
    return shot_from_state(pose, vel, aim, y, margin, shooter)
