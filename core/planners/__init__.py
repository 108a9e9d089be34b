"""The planners: one module each, registered here in the order the paper's tables list them.

A planner module builds one spec (:mod:`core.planners.registry`) and the tuple below
registers it: a new planner is one module and one line. Each planner's "without help"
variant is the same planner with the help policy ``none`` (:class:`core.choices.HelpPolicy`).
"""

from __future__ import annotations

from core.planners import cmas, heracles, knowno, progprompt, saycan
from core.planners.registry import GENERATIVE, PLANNERS, calibrated_in, look, planner, register

for _module in (heracles, saycan, knowno, cmas, progprompt):
    register(_module.SPEC)

__all__ = ["GENERATIVE", "PLANNERS", "calibrated_in", "look", "planner", "register"]
