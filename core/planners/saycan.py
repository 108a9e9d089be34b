"""SayCan: the whole mission in one prompt, its top-scored decision at every step, no help.

It needs no calibration and asks nobody, whatever the help policy
(:meth:`core.runner.Run.whole_mission`, :class:`core.set_rules.TopDecision`).
"""

from __future__ import annotations

from core.planners.registry import Look, ScoringPlanner, WithoutHelp
from core.prompt.style import PromptStyle
from core.set_rules import TOP_DECISION

LOOK = Look("SayCan", "#2ca02c")

SPEC = ScoringPlanner(
    name="saycan",
    look=LOOK,
    prompts=PromptStyle.MISSION,
    loop=lambda run: run.whole_mission(),
    sets=TOP_DECISION,
    asks=False,
    without_help=WithoutHelp("saycan", LOOK, sets=False),
)
