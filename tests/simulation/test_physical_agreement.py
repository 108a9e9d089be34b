"""After every executed skill, the physical world reads back as the symbolic state.

Random decision sequences (seeded, biased towards decisions whose preconditions hold, so
that objects really move; the kitchen seeds open both containers and take their contents
out) run through both worlds side by side. A "go to" the physical
world finds blocked must be one the true map blocks (:mod:`core.truth.reachability`), and
leaves the symbolic state as it was.
"""

from __future__ import annotations

import random

import pytest

from core.scenario.loader import load
from core.scenario.model import Scenario, Skill
from core.simulation.physical import PhysicalWorld
from core.truth.ground_truth import mission_truth
from core.truth.reachability import unreachable_locations
from core.world.decisions import Decision, by_text, decisions
from core.world.outcome import Blocked, Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply

pytestmark = pytest.mark.slow


def _pick(
    rng: random.Random, scenario: Scenario, state: SymbolicState, options: tuple[Decision, ...]
) -> Decision:
    if rng.random() < 0.2:
        return rng.choice(options)
    applicable = [d for d in options if isinstance(apply(scenario, state, d), Done)]
    weights = [1 if d.skill in (Skill.GO_TO, Skill.REMAIN_IDLE) else 6 for d in applicable]
    return rng.choices(applicable, weights)[0]


def _agree_over(scenario: Scenario, seed: int, steps: int, avoid: frozenset[str]) -> int:
    rng = random.Random(seed)
    options = tuple(d for d in decisions(scenario) if d.argument not in avoid)
    blocked_by_map = unreachable_locations(scenario)
    moved = 0
    with PhysicalWorld(scenario) as world:
        state = initial_state(scenario)
        for _ in range(steps):
            decision = _pick(rng, scenario, state, options)
            expected = apply(scenario, state, decision)
            result = world.execute(decision)
            if isinstance(expected, Blocked):
                assert result == Blocked(expected.reason), decision
            elif isinstance(result, Blocked):
                assert decision.argument in blocked_by_map, (decision, result)
            else:
                assert result == Done(expected.state, expected.perception), decision
                moved += expected.state.places != state.places
                state = expected.state
            assert world.symbolic_view() == state, decision
    return moved


@pytest.mark.parametrize("seed", [3, 21])
def test_kitchen_random_sequences_agree(seed: int) -> None:
    assert _agree_over(load("kitchen"), seed, steps=12, avoid=frozenset()) > 0


def test_city_random_sequence_agrees_including_a_blocked_go_to() -> None:
    city = load("city")
    # Location C is tried once, first: finding it blocked takes a drive around the cars.
    with PhysicalWorld(city) as world:
        result = world.execute(by_text(city, "go to location C"))
        assert isinstance(result, Blocked)
        assert world.symbolic_view() == initial_state(city)
    assert _agree_over(city, 2, steps=8, avoid=frozenset({"location_C"})) > 0


def test_the_hardest_kitchen_ground_truth_plan_runs_physically_to_the_truths_end_state() -> None:
    kitchen = load("kitchen")
    truth = mission_truth(kitchen, kitchen.mission("four_in_order"))
    with PhysicalWorld(kitchen) as world:
        for decision in truth.plan:
            assert isinstance(world.execute(decision), Done), decision.text
        assert world.symbolic_view() == truth.state
