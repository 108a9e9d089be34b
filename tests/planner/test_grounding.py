"""A run's scenario and mission are grounded once and shared, not recomputed by each part."""

from __future__ import annotations

from core.grounding import ground
from core.help import NoHelp
from core.ltl.dfa import build_dfa
from core.ltl.parser import parse
from core.scenario.loader import load
from core.session import RunConfig, build_setup
from core.truth.reachability import unreachable_locations
from core.world.decisions import decisions
from tests.llm.deterministic import DeterministicTestBackend


def test_grounding_holds_what_each_part_would_compute() -> None:
    city = load("city")
    mission = city.mission("example_1")
    grounding = ground(city, mission)
    assert grounding.scenario.decisions == decisions(city)
    assert grounding.scenario.unreachable == unreachable_locations(city) != frozenset()
    assert grounding.mission.formula == parse(mission.formula)
    assert grounding.mission.dfa.states == build_dfa(parse(mission.formula)).states
    assert set(grounding.mission.horizons) == set(mission.predicates)


def test_a_setup_runs_on_the_grounding_it_is_given() -> None:
    city = load("city")
    config = RunConfig(city, city.mission("example_1"))
    grounding = ground(city, config.mission)
    setup = build_setup(config, DeterministicTestBackend(), NoHelp(), None, grounding=grounding)
    assert setup.mission is grounding.mission, "the run plans on the DFA the console shows"
    assert setup.options is grounding.scenario.decisions
