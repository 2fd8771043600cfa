"""Reading a team's existing auto (RoadRunner 1.0 builder chains, Pedro Pathing 2.x path chains) without
running it: its geometry as the library draws it, re-timed and checked, and written as a routine file
(docs/import.md).

::

    from basebot_plan.robot_code.team_code import check_team_auto, read_team_code, write_routine
"""

from ..._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        **dict.fromkeys(["read_team_code", "LIBRARIES"], ".reader"),
        **dict.fromkeys(["check_team_auto", "team_robot", "ImportCheck", "LegCheck", "LimitBreak"], ".check"),
        **dict.fromkeys(["write_routine", "routine_text"], ".routine_writer"),
        **dict.fromkeys(["TeamAuto", "Drive", "TurnInPlace", "WaitStill", "TeamAction"], ".model"),
    },
)
