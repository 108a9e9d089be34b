"""The generative baselines (CMAS with N = 1, ProgPrompt) on the paper benchmark's missions.

They run without help beside HERACLEs and SayCan: the same validation missions, the same
symbolic executor, the same horizon H = T x K, the same model through the same cache, and
the same shared prompt parts (CMAS) as SayCan is scored from. Besides success and model time
per plan, each run says why it failed: a hallucinated action (text that names no action of
S) or wrong valid actions (:class:`core.generative.episode.Failure`).
"""

from __future__ import annotations

from collections.abc import Callable

from core.generative.episode import Failure, GenerativeOutcome, GenerativeSetup
from core.grounding import ground_mission
from core.scenario.model import Mission
from core.truth.executor import SymbolicExecutor
from heracles_bench.paper.protocol import Bench
from heracles_bench.paper.rates import Outcome

Planner = Callable[[GenerativeSetup], GenerativeOutcome]
"""A generative planner's algorithm (:attr:`core.planners.registry.GenerativePlanner.plan`)."""


def run(bench: Bench, mission: Mission, planner: Planner) -> GenerativeOutcome:
    """``planner`` on ``mission``, on a fresh symbolic executor of the bench's scenario."""
    scenario = bench.scenario
    setup = GenerativeSetup(
        scenario=scenario,
        mission=ground_mission(scenario, mission.formula, mission.predicates),
        decisions=bench.grounded.decisions,
        executor=SymbolicExecutor(scenario, unreachable=bench.grounded.unreachable),
        builder=bench.builder,
        backend=bench.scorer,
    )
    return planner(setup)


def as_outcome(outcome: GenerativeOutcome) -> Outcome:
    """The run as the rates count it: no help, one decision per action taken."""
    return Outcome(outcome.success, outcome.actions, 0, outcome.seconds)


def failures(outcomes: list[GenerativeOutcome]) -> dict[str, int]:
    """How many of the runs failed in each way."""
    return {kind.value: sum(o.failure is kind for o in outcomes) for kind in Failure}
