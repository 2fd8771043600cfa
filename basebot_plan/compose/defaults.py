"""compose's defaults, in a module of their own so that the command line reads them without importing
the search (the command's start-up stays quick)."""

DEFAULT_SLACK_S = 1.5
"""ASSUMPTION: the time a composed routine leaves unused of its limit (s), for what the plan does not
model (a slow start, a late artifact)."""
DEFAULT_CHECK_RUNS = 40
"""simulate's runs that check the winner: 40 runs of the 28 s goal-side winner took 15-18 s on two cores
(measured 2026-12-22) and gave its expected score within 0.3 points of the search's (59.15 against
58.91; the shots' spread is small where the planner shoots)."""
