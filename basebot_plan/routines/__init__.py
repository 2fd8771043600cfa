"""Routines: routine files, the game's state and score (spike rows, the gate, the ramp), the routine
planner and its plan's records.

::

    from basebot_plan.routines import load_routine, plan_routine, GameState
"""

from .._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(
            ["Action", "DriveTo", "GateVisit", "Intake", "Park", "Routine", "Shoot", "Turn", "Wait"],
            ".routine",
        ),
        **dict.fromkeys(["load_routine", "routine_from_mapping"], ".routine_file"),
        **dict.fromkeys(["GameState", "ScoreParts", "Volley"], ".game"),
        **dict.fromkeys(
            ["Leg", "LegKind", "LegPart", "RoutineCheck", "RoutinePlan", "ShotRecord"], ".records"
        ),
        "plan_routine": ".planner",
    },
)
