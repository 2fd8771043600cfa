"""Tuning from data: RoadRunner 1.0's tuning files read and fitted (reference Appendix B), the feedback
gains searched in simulation, and a ramp-logger simulator whose answers are known (docs/design.md §13).

::

    from basebot_plan.tune import read_ramp_log, fit_forward, fit_lateral, fit_angular

    forward = fit_forward(read_ramp_log("forward-ramp.json"))
    lateral = fit_lateral(read_ramp_log("lateral-ramp.json"), forward, in_per_tick=robot.drive.in_per_tick)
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
        **dict.fromkeys(["FeedforwardFit", "ForwardFit", "fit_forward", "held_volts"], ".forward"),
        **dict.fromkeys(["LateralFit", "SlopeFit", "fit_lateral"], ".lateral"),
        **dict.fromkeys(["AngularFit", "fit_angular"], ".angular"),
        **dict.fromkeys(["FlightLogFit", "fit_feedforward_flight_log", "fit_ka_step"], ".ka"),
        **dict.fromkeys(["fit_limelight", "read_limelight_csv"], ".limelight"),
        **dict.fromkeys(
            [
                "tune_feedback",
                "FeedbackTuning",
                "TuningSim",
                "AxisSearch",
                "OscillationCheck",
                "PathTracking",
                "detect_oscillation",
                "path_tracking",
            ],
            ".feedback",
        ),
        **dict.fromkeys(
            [
                "simulate_ramp",
                "write_ramp_json",
                "write_ramp_csv",
                "draw_true_robot",
                "with_finer_encoders",
                "make_sample_files",
                "RAMP_KINDS",
            ],
            ".ramp_sim",
        ),
        **dict.fromkeys(
            [
                "TuneReport",
                "TunedValue",
                "FitPanel",
                "combine",
                "report_forward",
                "report_lateral",
                "report_angular",
                "report_feedback",
                "report_ka",
                "report_limelight",
            ],
            ".report",
        ),
    },
)
