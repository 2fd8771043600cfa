"""Compose the best routine: the planner chooses what to do in the 30 s (README.md, "Composing routines").

::

    from basebot_plan.compose import compose

    best = compose(alliance="red", start="goal_side", motif="GPP")
    print(best.expected.total, best.plan.total_time_s)
    best.write("best.toml")
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["DEFAULT_CHECK_RUNS", "DEFAULT_SLACK_S"], ".defaults"),
        "compose": ".composer",
        **dict.fromkeys(["ComposeStats", "ComposedCandidate", "ComposedRoutine"], ".results"),
        **dict.fromkeys(["ExpectedScore", "expected_points", "expected_score"], ".expected"),
        **dict.fromkeys(["max_translation_speed_in_per_s", "min_time_s"], ".bounds"),
    },
)
