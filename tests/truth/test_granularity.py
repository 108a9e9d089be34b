"""Table 3's missions: the same four deliveries as four formulas of coarser predicates."""

import pytest

from core.scenario.loader import load
from core.truth.ground_truth import mission_truth
from core.world.state import initial_state
from heracles_bench.paper.granularity import GROUPINGS, deliveries, grouped_mission

KITCHEN = load("kitchen")


def test_draws_are_four_distinct_objects_each_moved_elsewhere_and_reproducible() -> None:
    drawn = deliveries(KITCHEN, 5, 2000)
    assert drawn == deliveries(KITCHEN, 5, 2000)
    assert len(set(drawn)) == 5
    start = initial_state(KITCHEN)
    for todo in drawn:
        assert len({obj for obj, _ in todo}) == 4
        for obj, to in todo:
            place = start.place_of(obj)
            assert place is not None and place.location != to


@pytest.mark.parametrize(("formula", "grouping"), GROUPINGS)
def test_every_formula_does_the_same_deliveries_in_the_same_total_horizon(
    formula: str, grouping: tuple[int, ...]
) -> None:
    todo = deliveries(KITCHEN, 1, 2000)[0]
    mission = grouped_mission(KITCHEN, formula, todo, grouping)
    assert mission.formula == " & ".join(f"F pi{i}" for i in range(1, len(grouping) + 1))
    horizons = [KITCHEN.horizon_of(p) for p in mission.predicates.values()]
    assert horizons == [KITCHEN.horizon * size for size in grouping]
    truth = mission_truth(KITCHEN, mission)
    assert truth.accepted and len(truth.plan) == 4 * KITCHEN.horizon
    for obj, to in todo:
        place = truth.state.place_of(obj)
        assert place is not None and place.location == to


def test_a_grouped_predicate_names_every_delivery_and_says_in_any_order() -> None:
    todo = (("apple", "location_A"), ("pen", "table"))
    text = grouped_mission(KITCHEN, "m", todo, (2,)).predicates["pi1"].text
    assert text == "Deliver the apple to location A and the pen to the table, in any order"
    single = grouped_mission(KITCHEN, "m", todo, (1, 1)).predicates["pi2"].text
    assert single == "Deliver the pen to the table"


def test_a_grouping_that_does_not_cover_the_deliveries_is_refused() -> None:
    with pytest.raises(ValueError, match="does not cover"):
        grouped_mission(KITCHEN, "m", (("apple", "location_A"),), (2,))
