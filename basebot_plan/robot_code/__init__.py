"""Robot code: the Java a team drops into TeamCode (RoadRunner 1.0 and Pedro Pathing).

::

    from basebot_plan.robot_code import export_pedro, export_roadrunner
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["export_roadrunner"], ".roadrunner"),
        **dict.fromkeys(["export_pedro", "field_to_pedro", "pedro_to_field"], ".pedro"),
    },
)
