"""A scenario and a mission made ready to run, once: what every part of a run shares.

A run needs the scenario's decisions, the places its true world makes unreachable, the
mission's parsed formula and DFA, each predicate's horizon T_n and the mission in English
(for the whole-mission baselines). :func:`ground` computes them once; the session hands them
to the runner, the prompt builder, the executor and the oracle, and the console shows the
run's own DFA, instead of each part computing them again from the scenario and the formula
text.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from core.ltl.ast import Formula
from core.ltl.dfa import Dfa, build_dfa
from core.ltl.natural import to_english
from core.ltl.parser import parse
from core.scenario.model import Mission, Predicate, Scenario
from core.truth.reachability import unreachable_locations
from core.world.decisions import Decision, decisions


@dataclass(frozen=True, slots=True)
class GroundedScenario:
    """A scenario with its decisions and the places its true world makes unreachable."""

    scenario: Scenario
    decisions: tuple[Decision, ...]
    unreachable: frozenset[str]
    """Places the robot cannot reach in the true world (blocked by unknown obstacles)."""


def ground_scenario(scenario: Scenario) -> GroundedScenario:
    """``scenario`` with its decisions and unreachable places."""
    return GroundedScenario(scenario, tuple(decisions(scenario)), unreachable_locations(scenario))


@dataclass(frozen=True, slots=True)
class GroundedMission:
    """What is planned for: the parsed formula, its DFA, the predicates, each one's horizon
    T_n and the mission in English."""

    formula: Formula
    dfa: Dfa
    predicates: Mapping[str, Predicate]
    horizons: Mapping[str, int]
    """Decisions each predicate's sub-task gets (``Scenario.horizon_of``)."""
    english: str
    """The mission in English, for the whole-mission baselines."""


def ground_mission(
    scenario: Scenario, formula: str, predicates: Mapping[str, Predicate]
) -> GroundedMission:
    """The formula (text) over ``predicates`` made ready to plan for in ``scenario``."""
    parsed = parse(formula)
    return GroundedMission(
        parsed,
        build_dfa(parsed),
        predicates,
        {name: scenario.horizon_of(p) for name, p in predicates.items()},
        to_english(parsed, {n: p.text for n, p in predicates.items()}),
    )


@dataclass(frozen=True, slots=True)
class Grounding:
    """A run's grounded scenario and mission."""

    scenario: GroundedScenario
    mission: GroundedMission


def ground(scenario: Scenario, mission: Mission) -> Grounding:
    """``mission`` in ``scenario``, made ready to run."""
    return Grounding(
        ground_scenario(scenario), ground_mission(scenario, mission.formula, mission.predicates)
    )
