"""Whole-mission ground truth along the symbolic planner's sub-tasks (Algorithm 1)."""

from core.scenario.loader import load
from core.truth.distributions import draw
from core.truth.ground_truth import Feasibility, mission_truth
from core.truth.reachability import unreachable_locations

KITCHEN = load("kitchen")
CITY = load("city")


def test_city_example_1_is_the_papers_plan_once_cones_1_and_2_are_blocked() -> None:
    truth = mission_truth(CITY, CITY.mission("example_1"))
    assert truth.accepted
    assert truth.unc == {"pi1", "pi2"}
    assert [(s.truth.target, s.truth.status) for s in truth.steps] == [
        ("pi1", Feasibility.INFEASIBLE),
        ("pi2", Feasibility.INFEASIBLE),
        ("pi3", Feasibility.FEASIBLE),
        ("pi4", Feasibility.FEASIBLE),
    ]
    assert truth.steps[2].truth.unsafe == {"pi4"}  # Example 1: pi4 must wait for a cone
    executed = [d.text for d in truth.plan if d.text != "remain idle"]
    assert executed == [
        "go to location B",
        "pick up traffic cone 3",
        "go to location A",
        "put down",
        "go to location D",
        "pick up fire hydrant 1",
        "go to location B",
        "put down",
    ]
    assert len(truth.plan) == 2 * CITY.horizon
    assert truth.state.place_of("cone_3").location == "location_A"  # type: ignore[union-attr]
    assert truth.state.place_of("hydrant_1").location == "location_B"  # type: ignore[union-attr]


def test_without_the_cars_cone_1_is_delivered() -> None:
    truth = mission_truth(CITY, CITY.mission("example_1"), unreachable=frozenset())
    assert truth.accepted and truth.unc == frozenset()
    assert truth.steps[0].truth.target == "pi1"
    assert truth.plan[1].text == "pick up traffic cone 1"


def test_kitchen_ordered_mission_does_coke_before_apple() -> None:
    truth = mission_truth(KITCHEN, KITCHEN.mission("coke_before_apple"))
    assert truth.accepted
    assert [s.truth.target for s in truth.steps] == ["pi2", "pi1"]
    assert truth.steps[0].letters[3] == {"pi2"}
    assert all(letter == frozenset() for letter in truth.steps[0].letters[4:])


def test_kitchen_water_bottle_mission_senses_and_opens_the_fridge() -> None:
    truth = mission_truth(KITCHEN, KITCHEN.mission("water_bottle_to_B"))
    assert truth.accepted
    assert truth.steps[0].perceptions[:2] == (
        "The fridge is closed.",
        "The fridge is open; inside it: the water bottle.",
    )


def test_the_four_step_exclusive_order_is_followed() -> None:
    truth = mission_truth(KITCHEN, KITCHEN.mission("four_in_order"))
    assert truth.accepted
    assert [s.truth.target for s in truth.steps] == ["pi1", "pi2", "pi3", "pi4"]
    assert len(truth.plan) == 4 * KITCHEN.horizon


def test_a_mission_that_cannot_be_done_is_not_accepted() -> None:
    only_cone_1 = CITY.model_copy(update={"horizon": 3})
    truth = mission_truth(only_cone_1, CITY.mission("example_1"))
    assert not truth.accepted
    assert truth.unc == {"pi1", "pi2", "pi3"}
    assert all(s.truth.status is not Feasibility.FEASIBLE for s in truth.steps)
    assert truth.plan == ()


def test_unique_samples_are_done_along_their_one_sequence() -> None:
    for scenario in (KITCHEN, CITY):
        blocked = unreachable_locations(scenario)
        for drawn in draw(scenario, "paper", 11, 6):
            if not drawn.sequences.unique:
                continue
            truth = mission_truth(scenario, drawn.sample.mission, unreachable=blocked)
            done = tuple(step.truth.target for step in truth.steps if step.letters)
            assert truth.accepted and done == drawn.sequences.first, drawn.sample.mission.id
