"""Outputs a person or a tool reads: the sampled table (CSV/JSON), WPILOG for AdvantageScope, plots and
the interactive viewer.

::

    from basebot_plan.outputs import export_table, plot_routine, view_routine
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["SampledTable", "export_table", "read_table", "sample_table"], ".table"),
        **dict.fromkeys(["export_wpilog"], ".wpilog"),
        **dict.fromkeys(
            ["plot_feasibility_map", "plot_monte_carlo", "plot_routine", "plot_trajectory"], ".plots"
        ),
        **dict.fromkeys(["routine_figure", "view_routine"], ".viewer"),
    },
)
