"""ProgPrompt, registered as a generative planner (:mod:`core.generative.progprompt`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from core.planners.registry import GenerativePlanner, Look

if TYPE_CHECKING:
    from core.generative.episode import GenerativeOutcome, GenerativeSetup


def _plan(setup: GenerativeSetup) -> GenerativeOutcome:
    from core.generative import progprompt  # imported when it runs: see core.planners.registry

    return progprompt.plan(setup)


SPEC = GenerativePlanner(name="progprompt", look=Look("ProgPrompt", "#8c564b"), plan=_plan)
