"""What a tuning fit tells a team: the values in robot-file terms, the fit's quality, a TOML fragment
and a plot of data, fit and residuals.

Every fit of :mod:`basebot_plan.tune` becomes a :class:`TuneReport` (``report_forward`` ... below), so the
``basebot-plan tune`` command prints, writes and plots them all the same way::

    report = report_forward(fit_forward(read_ramp_log("forward-ramp.json")))
    print(report.text())
    report.write_fragment("tuned-forward.toml")  # load_robot("basebot.toml", "tuned-forward.toml")

Several logs of one kind (a team runs a ramp three times) give one report whose values are the mean of
the logs' (:func:`combine`), with each log's value and the spread beside it.
"""

from __future__ import annotations

import dataclasses
import math
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._checks import instance_of, items
from .._files import check_path, write_atomic
from ..errors import ParameterError


@dataclass(frozen=True)
class TunedValue:
    """One fitted value, named as the robot file names it.

    Attributes:
        section: the robot file's table (``"feedforward"``).
        key: its key (``"ks_volts"``).
        value: the value, in the key's unit.
        per_log: each log's value where several were combined (empty for one log).
    """

    section: str
    key: str
    value: float
    per_log: tuple[float, ...] = ()

    @property
    def spread(self) -> float | None:
        """The logs' sample standard deviation, ``None`` for fewer than two logs."""
        return float(np.std(self.per_log, ddof=1)) if len(self.per_log) > 1 else None


@dataclass(frozen=True)
class FitPanel:
    """One picture of a fit: the data with the fitted model(s) above, the residuals below.

    Attributes:
        title: what is fitted (``"forward ramp: applied volts against velocity"``).
        x_label, y_label: axis labels with units.
        x, y: every sample (n,).
        kept: the samples the fit used (n,); the rest are drawn grey.
        lines: the fitted models as ``(label, x, y)`` curves.
        residual_x, residuals: the fit's residuals (rows,) against ``residual_x`` (rows,).
        residual_x_label, residual_label: their axis labels.
        data_labels: the legend's names of the kept and the other samples.
    """

    title: str
    x_label: str
    y_label: str
    x: np.ndarray
    y: np.ndarray
    kept: np.ndarray
    lines: tuple[tuple[str, np.ndarray, np.ndarray], ...]
    residual_x: np.ndarray
    residuals: np.ndarray
    residual_x_label: str
    residual_label: str
    data_labels: tuple[str, str] = ("data", "excluded")


@dataclass(frozen=True)
class TuneReport:
    """A fit's result for people and files.

    Attributes:
        kind: ``"forward"``, ``"lateral"``, ``"angular"``, ``"kA"``, ``"feedback"``, ``"limelight"``.
        sources: the files fitted.
        values: the fitted values, robot-file keys.
        quality: ``(name, value)`` pairs: R^2, RMS residuals, samples kept (per log where combined).
        notes: sentences worth reading (the two-term fit's k_S beside the three-term one; a spread).
        panels: what :meth:`plot` draws.
    """

    kind: str
    sources: tuple[str, ...]
    values: tuple[TunedValue, ...]
    quality: tuple[tuple[str, float], ...]
    notes: tuple[str, ...]
    panels: tuple[FitPanel, ...]

    def value(self, key: str) -> float:
        """The value of ``key`` (``"ks_volts"``)."""
        for v in self.values:
            if v.key == key:
                return v.value
        raise ParameterError(
            f"{self.kind} report has no value {key!r}; it has {[v.key for v in self.values]}"
        )

    def fragment(self) -> str:
        """The values as a robot-file fragment (TOML) that ``load_robot(robot_file, fragment)`` lays over
        a robot file: one table per section, full-precision floats (``repr``), and a comment naming the
        fit and its sources."""
        lines = [f"# basebot-plan tune {self.kind}: {', '.join(Path(s).name for s in self.sources)}"]
        for section in dict.fromkeys(v.section for v in self.values):
            lines.append(f"\n[{section}]")
            lines += [f"{v.key} = {float(v.value)!r}" for v in self.values if v.section == section]
        return "\n".join(lines) + "\n"

    def write_fragment(self, path: str | Path) -> Path:
        """Write :meth:`fragment` to ``path`` atomically."""
        path = check_path(path, "path")
        text = self.fragment().encode("utf-8")
        return write_atomic(path, lambda handle: handle.write(text))

    def text(self) -> str:
        """The report as plain text (what the command prints)."""
        out = [f"{self.kind} fit of {', '.join(self.sources)}"]
        width = max(len(f"{v.section}.{v.key}") for v in self.values) if self.values else 0
        for v in self.values:
            spread = f"   (+- {v.spread:.4g} over {len(v.per_log)} logs)" if v.spread is not None else ""
            out.append(f"  {f'{v.section}.{v.key}':<{width}} = {v.value:.6g}{spread}")
        out += [f"  {name}: {_fmt(value)}" for name, value in self.quality]
        for note in self.notes:
            out.append(f"\n{note}" if "\n" in note else f"  note: {note}")
        return "\n".join(out)

    def to_dict(self) -> dict:
        """JSON-ready: kind, sources, values ``{section: {key: value}}``, per-log values, quality, notes."""
        values: dict[str, dict[str, float]] = {}
        for v in self.values:
            values.setdefault(v.section, {})[v.key] = float(v.value)
        return {
            "kind": self.kind,
            "sources": list(self.sources),
            "values": values,
            "per_log": {f"{v.section}.{v.key}": list(v.per_log) for v in self.values if v.per_log},
            "quality": {name: _json_number(value) for name, value in self.quality},
            "notes": list(self.notes),
        }

    def plot(self, path: str | Path | None = None):
        """The panels side by side, data and fit above, residuals below; written atomically to ``path``
        when given. Returns the :class:`matplotlib.figure.Figure`."""
        from matplotlib.figure import Figure

        from ..outputs.plots import save_figure_atomic

        if not self.panels:
            raise ParameterError(f"the {self.kind} report has nothing to plot")
        n = len(self.panels)
        fig = Figure(figsize=(5.5 * n, 6.5), layout="constrained")
        axes = fig.subplots(2, n, squeeze=False, height_ratios=[2.2, 1.0])
        for k, panel in enumerate(self.panels):
            top, bottom = axes[0, k], axes[1, k]
            kept = np.asarray(panel.kept, dtype=bool)
            kept_label, other_label = panel.data_labels
            if (~kept).any():
                top.plot(panel.x[~kept], panel.y[~kept], ".", color="0.6", ms=4, label=other_label)
            top.plot(panel.x[kept], panel.y[kept], ".", color="tab:blue", ms=3, label=kept_label)
            for (label, lx, ly), color in zip(
                panel.lines, ("tab:red", "tab:green", "tab:purple"), strict=False
            ):
                order = np.argsort(lx)
                top.plot(np.asarray(lx)[order], np.asarray(ly)[order], "-", color=color, lw=1.8, label=label)
            top.set(
                title=textwrap.fill(panel.title, 48),
                xlabel=panel.x_label,
                ylabel=textwrap.fill(panel.y_label, 40),
            )
            top.legend(fontsize=8)
            top.grid(alpha=0.3)
            bottom.plot(panel.residual_x, panel.residuals, ".", color="tab:blue", ms=3)
            bottom.axhline(0.0, color="k", lw=0.8)
            bottom.set(xlabel=panel.residual_x_label, ylabel=panel.residual_label)
            bottom.grid(alpha=0.3)
        fig.suptitle(f"basebot-plan tune {self.kind}: {', '.join(Path(s).name for s in self.sources)}")
        if path is not None:
            save_figure_atomic(fig, path)
        return fig


def _fmt(value: float) -> str:
    return f"{value:d}" if isinstance(value, int) else f"{value:.6g}"


def _json_number(value: float) -> float | int | None:
    return value if isinstance(value, int) or math.isfinite(value) else None


def combine(reports: Sequence[TuneReport]) -> TuneReport:
    """One report from several of one kind with the same values: each value the mean of the reports',
    with every report's value kept (:attr:`TunedValue.per_log`); quality items and notes prefixed by
    their log; every panel kept.

    Raises:
        ParameterError: no reports, kinds differ, or the reports fit different values.
    """
    reports = items(reports, "reports", "TuneReport")
    for i, r in enumerate(reports):
        instance_of(r, TuneReport, f"reports[{i}]")
    if not reports:
        raise ParameterError("combine needs at least one report")
    if len(reports) == 1:
        return reports[0]
    first = reports[0]
    keys = [(v.section, v.key) for v in first.values]
    for r in reports[1:]:
        if r.kind != first.kind or [(v.section, v.key) for v in r.values] != keys:
            raise ParameterError(
                f"cannot combine a {r.kind} fit of {[v.key for v in r.values]} with a {first.kind} fit of "
                f"{[v.key for v in first.values]} ({', '.join(r.sources)})"
            )
    values = []
    for i, (section, key) in enumerate(keys):
        each = tuple(float(r.values[i].value) for r in reports)
        values.append(TunedValue(section, key, float(np.mean(each)), each))
    names = [Path(r.sources[0]).name for r in reports]
    return TuneReport(
        kind=first.kind,
        sources=tuple(s for r in reports for s in r.sources),
        values=tuple(values),
        quality=tuple(
            (f"{name}: {q}", value) for name, r in zip(names, reports, strict=True) for q, value in r.quality
        ),
        notes=tuple(f"{name}: {note}" for name, r in zip(names, reports, strict=True) for note in r.notes),
        panels=tuple(p for r in reports for p in r.panels),
    )


def _feedforward_values(fit, *, fitted_ka: bool = True) -> tuple[list[TunedValue], list[str]]:
    """k_S, k_V (and k_A where the three-term fit found it and ``fitted_ka``) of a fit with a two-term
    and a three-term fit (:class:`~basebot_plan.tune.forward.BestOfTwoFits`), and a note: the two-term
    fit's values beside them, or why there is no three-term fit."""
    best, two, three = fit.best, fit.two_term, fit.three_term
    values = [
        TunedValue("feedforward", "ks_volts", best.ks_volts),
        TunedValue("feedforward", "kv_volts_per_tick_per_s", best.kv_volts_per_tick_per_s),
    ]
    if three is None:
        return values, [f"kA not fitted: {fit.three_term_reason}"]
    if fitted_ka:
        values.append(TunedValue("feedforward", "ka_volts_per_tick_per_s2", three.ka_volts_per_tick_per_s2))
    note = (
        f"the two-term fit P = kS sign(v) + kV v (RoadRunner's page) would give kS {two.ks_volts:.4g} V "
        f"({_pct(two.ks_volts, three.ks_volts)}) and kV {two.kv_volts_per_tick_per_s:.4g} "
        f"({_pct(two.kv_volts_per_tick_per_s, three.kv_volts_per_tick_per_s)}): it reads kA a as kS"
    )
    return values, [note]


def report_forward(fit) -> TuneReport:
    """The report of a :class:`~basebot_plan.tune.forward.ForwardFit`: k_S, k_V (and k_A where the
    three-term fit could tell it) of :attr:`~basebot_plan.tune.forward.ForwardFit.best`, the two-term
    fit beside it."""
    from .forward import ForwardFit

    if not isinstance(fit, ForwardFit):
        raise ParameterError(f"fit must be a ForwardFit, got {type(fit).__name__}")
    best, two = fit.best, fit.two_term
    values, notes = _feedforward_values(fit, fitted_ka=not fit.ka_given)
    quality: list[tuple[str, float]] = [
        ("samples kept", int(fit.kept.sum())),
        ("samples", int(fit.kept.size)),
        ("two-term R^2", two.r_squared),
        ("two-term RMS residual (V)", _rms(two.residuals_volts)),
    ]
    if fit.ka_given:
        notes.insert(
            0,
            f"kA given ({fit.three_term.ka_volts_per_tick_per_s2:.4g} V per tick/s^2), not fitted: kS and kV "
            "fitted with kA a moved to the measured side",
        )
    if fit.three_term is not None:
        quality += [
            ("three-term R^2", fit.three_term.r_squared),
            ("three-term RMS residual (V)", _rms(fit.three_term.residuals_volts)),
        ]
    else:
        notes[-1] += (
            "; kS is the two-term fit's, high by kA times the ramp's acceleration (give kA with --known-ka, "
            "or fit it with tune kA)"
        )
    v = fit.vel_ticks_per_s
    line_v = np.linspace(v[fit.kept].min(), v[fit.kept].max(), 50)
    lines = [("two-term fit", line_v, two.steady_volts(line_v))]
    if fit.three_term is not None:
        lines.append(("windowed fit, steady (a = 0)", line_v, fit.three_term.steady_volts(line_v)))
    panel = FitPanel(
        title="forward ramp: applied volts against velocity",
        x_label="velocity (ticks/s)",
        y_label="power x battery (V)",
        x=v,
        y=fit.applied_volts,
        kept=fit.kept,
        lines=tuple(lines),
        residual_x=best.row_t_s,
        residuals=best.residuals_volts,
        residual_x_label="time (s)",
        residual_label=f"{'three' if fit.three_term is not None else 'two'}-term residual (V)",
    )
    return TuneReport("forward", (_source(fit),), tuple(values), tuple(quality), tuple(notes), (panel,))


def _source(fit) -> str:
    return fit.source or "<log>"


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if np.size(x) else float("nan")


def _pct(value: float, reference: float) -> str:
    return f"{100.0 * (value - reference) / reference:+.1f} %" if reference else "n/a"


def _slope_panel(title: str, fit, x_label: str, y_label: str, line_label: str) -> FitPanel:
    """A :class:`~basebot_plan.tune.lateral.SlopeFit` (rows are windows) as a panel."""
    span = np.array([0.0, float(np.max(fit.x))]) if np.size(fit.x) else np.zeros(2)
    return FitPanel(
        title=title,
        x_label=x_label,
        y_label=y_label,
        x=fit.x,
        y=fit.y,
        kept=np.ones(np.shape(fit.x), dtype=bool),
        lines=((line_label, span, fit.slope * span),),
        residual_x=fit.t_s,
        residuals=fit.residuals,
        residual_x_label="time (s)",
        residual_label=f"residual ({y_label.rsplit('(', 1)[-1].rstrip(')')})",
    )


#: A slope fit's line through the origin is suspect when a line with an intercept would cross zero this
#: far from it, as a fraction of the largest y: the feedforward used is likely not the robot's.
MAX_INTERCEPT_FRACTION = 0.01


def _intercept_note(fit, what: str) -> list[str]:
    """A note when the data of a slope fit (through the origin) would rather have an intercept: the
    k_S (and k_V) that made its x are probably not this robot's."""
    x, y = np.asarray(fit.x), np.asarray(fit.y)
    if x.size < 3 or not np.ptp(x) > 0.0:
        return []
    intercept = float(np.polyfit(x, y, 1)[1])
    if abs(intercept) <= MAX_INTERCEPT_FRACTION * float(np.max(np.abs(y))):
        return []
    return [
        f"the {what} does not run through zero (a line with an intercept crosses at {intercept:.3g}): the "
        "kS, kV, kA used are probably not this robot's; fit its forward ramp first (--forward FILE)"
    ]


def report_lateral(fit, source: str = "") -> TuneReport:
    """The report of a :class:`~basebot_plan.tune.lateral.LateralFit`: ``[drive] lateral_in_per_tick``."""
    from .lateral import LateralFit

    if not isinstance(fit, LateralFit):
        raise ParameterError(f"fit must be a LateralFit, got {type(fit).__name__}")
    panel = _slope_panel(
        "lateral ramp: strafe speed against the wheel speed the volts hold",
        fit.fit,
        "wheel speed (V - kS - kA a) / kV (ticks/s)",
        "lag-corrected strafe speed (in/s)",
        f"lateralInPerTick {fit.lateral_in_per_tick:.6g}",
    )
    return TuneReport(
        "lateral",
        (source or "<log>",),
        (TunedValue("drive", "lateral_in_per_tick", fit.lateral_in_per_tick),),
        (
            ("windows", int(np.size(fit.fit.x))),
            ("samples kept", int(fit.kept.sum())),
            ("R^2", fit.fit.r_squared),
            ("RMS residual (in/s)", _rms(fit.fit.residuals)),
        ),
        (
            f"lateral multiplier m = inPerTick / lateralInPerTick = {fit.lateral_multiplier:.4f}",
            *_intercept_note(fit.fit, "strafe speed against wheel speed"),
        ),
        (panel,),
    )


def report_angular(fit, source: str = "") -> TuneReport:
    """The report of an :class:`~basebot_plan.tune.angular.AngularFit`: ``[drive] track_width_ticks`` and,
    for two dead wheels, ``[odometry] par_y_ticks`` and ``perp_x_ticks`` (three dead wheels: par0YTicks
    and par1YTicks in the notes; the robot file models two)."""
    from .angular import AngularFit

    if not isinstance(fit, AngularFit):
        raise ParameterError(f"fit must be an AngularFit, got {type(fit).__name__}")
    values = [TunedValue("drive", "track_width_ticks", fit.track_width_ticks)]
    quality: list[tuple[str, float]] = [
        ("samples kept", int(fit.kept.sum())),
        ("track width R^2", fit.track_width.r_squared),
    ]
    notes = [
        f"w = inPerTick x trackWidthTicks = {fit.track_width_in:.4g} in (eq. 38)",
        *_intercept_note(fit.track_width, "wheel speed against yaw rate"),
    ]
    panels = [
        _slope_panel(
            "angular ramp: wheel speed against yaw rate",
            fit.track_width,
            "lag-corrected yaw rate (rad/s)",
            "wheel speed the volts hold (ticks/s)",
            f"trackWidthTicks {fit.track_width_ticks:.6g}",
        )
    ]
    wheels = [(f"par{i}", f) for i, f in enumerate(fit.par)] + [
        (f"perp{i}", f) for i, f in enumerate(fit.perp)
    ]
    if len(fit.par) == 1 and len(fit.perp) == 1:
        values += [
            TunedValue("odometry", "par_y_ticks", fit.par_y_ticks),
            TunedValue("odometry", "perp_x_ticks", fit.perp_x_ticks),
        ]
    elif wheels:
        notes.append(
            f"{len(fit.par)} parallel and {len(fit.perp)} perpendicular dead wheels: "
            + ", ".join(f"{name}: {f.slope:.6g} ticks/rad" for name, f in wheels)
            + "; the robot file models two dead wheels, so these are not in the fragment"
        )
    for name, f in wheels:
        quality.append((f"{name} R^2", f.r_squared))
        panels.append(
            _slope_panel(
                f"angular ramp: dead wheel {name} against yaw rate",
                f,
                "yaw rate (rad/s)",
                f"{name} velocity (ticks/s)",
                f"{'parYTicks' if name.startswith('par') else 'perpXTicks'} {f.slope:.6g}",
            )
        )
    if fit.drive_track_width_ticks is not None:
        notes.append(
            f"the drive encoders turn {fit.drive_track_width_ticks:.6g} of their ticks per radian "
            "(trackWidthTicks where they are the localizer)"
        )
    return TuneReport(
        "angular", (source or "<log>",), tuple(values), tuple(quality), tuple(notes), tuple(panels)
    )


def report_feedback(tuning) -> TuneReport:
    """The report of a :class:`~basebot_plan.tune.feedback.FeedbackTuning`: the found ``[gains]``, the
    tracking of both sets of gains on each path, and per axis a panel of the decay ratio against the gain
    (above) and the test manoeuvre's error at the found gain (below)."""
    from .feedback import GAIN_FIELDS, FeedbackTuning

    if not isinstance(tuning, FeedbackTuning):
        raise ParameterError(f"tuning must be a FeedbackTuning, got {type(tuning).__name__}")
    values = tuple(
        TunedValue("gains", name, float(getattr(tuning.found_gains, name))) for name in GAIN_FIELDS
    )
    quality: list[tuple[str, float]] = []
    for axis in tuning.axes:
        quality.append((f"{axis.axis}: first gain that oscillates (1/s)", float(axis.oscillating_gain_per_s)))
    panels = []
    for axis in tuning.axes:
        ratios = np.array([np.nan if c.decay_ratio is None else c.decay_ratio for c in axis.checks])
        unit = "rad" if axis.axis == "heading" else "in"
        panels.append(
            FitPanel(
                title=f"{axis.axis}: swing-back ratio against gain (found {axis.found_gain_per_s:.3g} /s)",
                x_label="gain (1/s)",
                y_label="decay ratio |p2| / |p0|",
                x=axis.gains_per_s,
                y=np.nan_to_num(ratios, nan=0.0),
                kept=np.array([not c.oscillates for c in axis.checks]),
                lines=(
                    ("oscillation threshold", axis.gains_per_s[[0, -1]], np.full(2, tuning.max_decay_ratio)),
                    (
                        "found gain",
                        np.full(2, axis.found_gain_per_s),
                        np.array([0.0, tuning.max_decay_ratio]),
                    ),
                ),
                data_labels=("does not oscillate", "oscillates"),
                residual_x=np.arange(axis.found_error.size) / tuning.sim.loop_hz,
                residuals=axis.found_error,
                residual_x_label="time (s)",
                residual_label=f"step error at the found gain ({unit})",
            )
        )
    return TuneReport(
        "feedback",
        ("simulation",),
        values,
        tuple(quality),
        (
            tuning.table(),
            f"found on the simulator at {tuning.sim.loop_hz:g} Hz with {tuning.sim.delay_loops} loop(s) from "
            "a reading to its powers (ASSUMPTIONs: --loop-hz, --delay-loops); the gains depend on that "
            "latency most, so try them on the robot and back off further if it oscillates",
        ),
        tuple(panels),
    )


def report_ka(fit, source: str = "") -> TuneReport:
    """The report of a kA fit: a step test's :class:`~basebot_plan.tune.forward.ForwardFit`
    (:func:`~basebot_plan.tune.ka.fit_ka_step`) or a FlightRecorder log's
    :class:`~basebot_plan.tune.ka.FlightLogFit`: k_S, k_V, k_A with the two-term fit beside them."""
    from .forward import ForwardFit
    from .ka import FlightLogFit

    if isinstance(fit, ForwardFit):
        return dataclasses.replace(report_forward(fit), kind="kA")
    if not isinstance(fit, FlightLogFit):
        raise ParameterError(f"fit must be a ForwardFit or a FlightLogFit, got {type(fit).__name__}")
    best, two = fit.best, fit.two_term
    values, notes = _feedforward_values(fit)
    quality: list[tuple[str, float]] = [
        ("MECANUM_COMMAND messages used", int(fit.commands)),
        ("two-term R^2", two.r_squared),
    ]
    if fit.three_term is not None:
        quality.append(("three-term R^2", fit.three_term.r_squared))
    if fit.localizer == "MECANUM_LOCALIZER_INPUTS":
        notes.append(
            "from the drive encoders: kV and kA are per drive-encoder tick, the robot file's units only "
            "where its in_per_tick is the drive encoders'"
        )
    else:
        notes.append(
            "from the dead wheels and the IMU: kV and kA per dead-wheel tick, the robot file's units"
        )
    v = fit.wheel_vel_ticks_per_s[:-1].ravel()
    u = fit.loop_volts.ravel()
    known = np.isfinite(u)
    line_v = np.linspace(float(np.min(v[known])), float(np.max(v[known])), 50) if known.any() else np.zeros(2)
    panel = FitPanel(
        title=f"flight log ({fit.localizer}): applied volts against wheel velocity",
        x_label="wheel velocity (ticks/s)",
        y_label="loop's mean power x battery (V)",
        x=v[known],
        y=u[known],
        kept=fit.kept[:-1].ravel()[known],
        lines=(("two-term fit", line_v, two.steady_volts(line_v)),),
        residual_x=best.row_t_s if best.row_t_s is not None else np.arange(best.residuals_volts.size),
        residuals=best.residuals_volts,
        residual_x_label="time (s)" if best.row_t_s is not None else "row",
        residual_label="residual (V)",
    )
    return TuneReport(
        "kA", (source or fit.source or "<log>",), tuple(values), tuple(quality), tuple(notes), (panel,)
    )


def report_limelight(fit, ta_percent: np.ndarray, speed: np.ndarray, source: str = "") -> TuneReport:
    """The report of a Limelight curve fit (:class:`~basebot_plan.robot.vision.CurveFit` of eq. 19) with
    the measurements it was fitted to: ``[vision] curve_a``, ``curve_b``, ``curve_c``."""
    from ..robot.vision import CurveFit

    if not isinstance(fit, CurveFit):
        raise ParameterError(f"fit must be a CurveFit, got {type(fit).__name__}")
    ta = np.asarray(ta_percent, dtype=float)
    v = np.asarray(speed, dtype=float)
    line_ta = np.linspace(float(ta.min()), float(ta.max()), 100)
    model = fit.a * np.exp(fit.b * ta) + fit.c
    panel = FitPanel(
        title="Limelight: speed against target area (eq. 19)",
        x_label="target area t_a (%)",
        y_label="speed (the robot code's units: a power fraction for the tuned curve)",
        x=ta,
        y=v,
        kept=np.ones(ta.shape, dtype=bool),
        lines=(("A exp(B t_a) + C", line_ta, fit.a * np.exp(fit.b * line_ta) + fit.c),),
        residual_x=ta,
        residuals=v - model,
        residual_x_label="target area t_a (%)",
        residual_label="residual (speed units)",
    )
    return TuneReport(
        "limelight",
        (source or "<measurements>",),
        (
            TunedValue("vision", "curve_a", fit.a),
            TunedValue("vision", "curve_b", fit.b),
            TunedValue("vision", "curve_c", fit.c),
        ),
        (("samples", int(fit.n_samples)), ("RMS residual (speed)", fit.residual_rms)),
        (f"IPOPT: {fit.solver_status}",),
        (panel,),
    )
