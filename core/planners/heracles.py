"""HERACLEs (Algorithm 1): sub-task by sub-task, conformal sets, help when unsure, Sigma_unc.

The symbolic planner proposes a sub-task, the LLM scores its decisions on a sub-task prompt,
the robot asks for help when the prediction set is not one decision, and a halted or
blocked sub-task goes to Sigma_unc so that another is proposed (:meth:`core.runner.Run.heracles`).
Without help (no calibration) it takes the top-scored decision: "HERACLEs (no CP)".
"""

from __future__ import annotations

from core.planners.registry import Look, ScoringPlanner, WithoutHelp
from core.prompt.style import PromptStyle
from core.set_rules import CONFORMAL

COLOUR = "#1f77b4"

SPEC = ScoringPlanner(
    name="heracles",
    look=Look("HERACLEs", COLOUR),
    prompts=PromptStyle.SUBTASKS,
    loop=lambda run: run.heracles(),
    sets=CONFORMAL,
    asks=True,
    without_help=WithoutHelp("heracles_no_cp", Look("HERACLEs (no CP)", COLOUR), sets=False),
)
