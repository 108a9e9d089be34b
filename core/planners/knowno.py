"""KnowNo: the whole mission in one prompt, conformal sets, help when unsure, no Sigma_unc.

A halt or a block ends the mission (:meth:`core.runner.Run.whole_mission`). Without help it
still forms its sets at the benchmark's level and takes the top-scored decision.
"""

from __future__ import annotations

from core.planners.registry import Look, ScoringPlanner, WithoutHelp
from core.prompt.style import PromptStyle
from core.set_rules import CONFORMAL

COLOUR = "#d62728"

SPEC = ScoringPlanner(
    name="knowno",
    look=Look("KnowNo", COLOUR),
    prompts=PromptStyle.MISSION,
    loop=lambda run: run.whole_mission(),
    sets=CONFORMAL,
    asks=True,
    without_help=WithoutHelp(
        "knowno_no_help", Look("KnowNo (no help)", COLOUR, hatch="//"), sets=True
    ),
)
