"""Tuning from ramp-logger data: reading RoadRunner 1.0's tuning files and fitting the feedforward.

::

    from basebot_plan.tune import read_ramp_log, fit_forward
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            [
                "EncoderTrack",
                "RampLog",
                "corrected_velocity",
                "read_ramp_log",
                "velocity_from_positions",
                "VELOCITY_WRAP_TICKS_PER_S",
            ],
            ".data",
        ),
        **dict.fromkeys(["FeedforwardFit", "ForwardFit", "fit_forward"], ".forward"),
    },
)
