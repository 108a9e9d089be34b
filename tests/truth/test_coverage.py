"""A calibration covers the kinds of sub-task its distribution draws, and says which of a
mission's sub-tasks lie outside them."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.scenario.loader import load
from core.scenario.model import Goal, Mission, Predicate, Scenario
from core.truth.coverage import (
    coverage_warning,
    covering_distribution,
    drawn_kinds,
    kind_of,
    uncovered,
)
from core.truth.distributions import DISTRIBUTIONS, sample
from core.truth.predicate_kinds import Kind

SCENARIOS = Path(__file__).parents[2] / "scenarios"


@pytest.fixture(scope="module")
def kitchen() -> Scenario:
    return load(SCENARIOS / "kitchen.yaml")


@pytest.mark.parametrize("distribution", sorted(DISTRIBUTIONS))
def test_every_drawn_mission_is_covered_by_its_own_distribution(
    kitchen: Scenario, distribution: str
) -> None:
    for index in range(12):
        mission = sample(kitchen, distribution, 0, index).mission
        assert uncovered(mission, distribution) == (), mission


def test_the_kinds_a_mixed_draw_holds_are_the_kinds_it_names(kitchen: Scenario) -> None:
    seen = {
        kind_of(p.goal)
        for index in range(40)
        for p in sample(kitchen, "mixed", 0, index).mission.predicates.values()
        if p.goal is not None
    }
    assert seen == drawn_kinds("mixed") == set(Kind)


def _mission(**goals: Goal | None) -> Mission:
    predicates = {
        name: Predicate(text=f"text of {name}", goal=goal) for name, goal in goals.items()
    }
    return Mission(id="m", formula=" & ".join(f"F {n}" for n in goals), predicates=predicates)


def test_a_paper_calibration_does_not_cover_a_group_or_being_at_a_place() -> None:
    deliver = Goal.model_validate({"deliver": {"object": "apple", "to": "location_A"}})
    group = Goal.model_validate({"all": [deliver.model_dump(exclude_none=True)] * 2})
    at = Goal.model_validate({"at": {"location": "location_B"}})
    mission = _mission(pi1=deliver, pi2=group, pi3=None, pi4=at)

    found = uncovered(mission, "paper")

    assert [(u.atom, u.kind) for u in found] == [("pi2", Kind.GROUP), ("pi4", Kind.AT)]
    assert uncovered(mission, "mixed") == ()
    assert [u.atom for u in uncovered(mission, "phi_2")] == ["pi4"]
    warning = coverage_warning(found, "paper", 0.1)
    assert "90% guarantee does not cover these sub-tasks" in warning
    assert "pi2 (a group of goals: 'text of pi2')" in warning
    assert "hold only a single delivery" in warning


HELD_OUT = Path(__file__).parents[2] / "heracles_bench" / "heldout"


def test_a_mission_calibrates_by_default_on_a_distribution_that_holds_all_its_kinds(
    kitchen: Scenario,
) -> None:
    deliveries = kitchen.mission("apple_to_A")
    opening = kitchen.mission("open_fridge_before_pen")
    assert covering_distribution(deliveries) == "paper"
    assert covering_distribution(opening) == "mixed"
    files = [SCENARIOS / "kitchen.yaml", SCENARIOS / "city.yaml", *sorted(HELD_OUT.glob("*.yaml"))]
    kinds_seen: set[Kind] = set()
    for path in files:
        for mission in load(path).missions:
            assert uncovered(mission, covering_distribution(mission)) == (), (path, mission.id)
            kinds_seen |= {kind_of(p.goal) for p in mission.predicates.values() if p.goal}
    assert kinds_seen == set(Kind), "the files hold every kind, so every branch is exercised"
