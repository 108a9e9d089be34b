"""CMAS with one robot, registered as a generative planner (:mod:`core.generative.cmas`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from core.planners.registry import GenerativePlanner, Look

if TYPE_CHECKING:
    from core.generative.episode import GenerativeOutcome, GenerativeSetup


def _plan(setup: GenerativeSetup) -> GenerativeOutcome:
    from core.generative import cmas  # imported when it runs: see core.planners.registry

    return cmas.plan(setup)


SPEC = GenerativePlanner(name="cmas", look=Look("CMAS (N = 1)", "#9467bd"), plan=_plan)
