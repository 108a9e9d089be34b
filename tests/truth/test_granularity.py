"""Table 3's missions: the same four deliveries as four formulas of coarser predicates."""

import pytest

from core.scenario.loader import load
from core.scenario.model import Deliver, Mission
from core.truth.distributions import GRANULARITY, sample
from core.truth.ground_truth import mission_truth
from core.world.state import initial_state

KITCHEN = load("kitchen")


def _deliveries(mission: Mission) -> list[tuple[str, str]]:
    return [
        (c.object, c.to)
        for p in mission.predicates.values()
        if p.goal is not None
        for c in p.goal.conditions
        if isinstance(c, Deliver)
    ]


def test_draws_are_four_distinct_objects_each_moved_elsewhere_and_reproducible() -> None:
    drawn = [_deliveries(sample(KITCHEN, "phi_1", 2000, i).mission) for i in range(5)]
    assert drawn == [_deliveries(sample(KITCHEN, "phi_1", 2000, i).mission) for i in range(5)]
    assert len({tuple(d) for d in drawn}) == 5
    start = initial_state(KITCHEN)
    for todo in drawn:
        assert len({obj for obj, _ in todo}) == 4
        for obj, to in todo:
            place = start.place_of(obj)
            assert place is not None and place.location != to


@pytest.mark.parametrize(("formula", "grouping"), GRANULARITY.items())
def test_every_formula_does_the_same_deliveries_in_the_same_total_horizon(
    formula: str, grouping: tuple[int, ...]
) -> None:
    mission = sample(KITCHEN, formula, 2000, 0).mission
    assert mission.formula == " & ".join(f"F pi{i}" for i in range(1, len(grouping) + 1))
    horizons = [KITCHEN.horizon_of(p) for p in mission.predicates.values()]
    assert horizons == [KITCHEN.horizon * size for size in grouping]
    assert sorted(_deliveries(mission)) == sorted(
        _deliveries(sample(KITCHEN, "phi_1", 2000, 0).mission)
    )
    truth = mission_truth(KITCHEN, mission)
    assert truth.accepted and len(truth.plan) == 4 * KITCHEN.horizon
    for obj, to in _deliveries(mission):
        place = truth.state.place_of(obj)
        assert place is not None and place.location == to


def test_a_grouped_predicate_names_every_delivery_and_says_in_any_order() -> None:
    mission = sample(KITCHEN, "phi_3", 2000, 0).mission
    pi1 = mission.predicates["pi1"].text
    names = [
        f"{KITCHEN.object(o).name} to {KITCHEN.location(t).name}" for o, t in _deliveries(mission)
    ]
    assert pi1 == f"Deliver {names[0]}, {names[1]} and {names[2]}, in any order"
    assert mission.predicates["pi2"].text == f"Deliver {names[3]}"
