"""Skill effects, perception text and events on the symbolic state."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.scenario.loader import load
from core.scenario.model import (
    At,
    ContainerStatus,
    Deliver,
    Goal,
    Holding,
    Open,
    Predicate,
    Scenario,
    Skill,
)
from core.world.decisions import by_text, decisions
from core.world.goals import achieved
from core.world.outcome import Blocked, Done
from core.world.state import Place, SymbolicState, initial_state
from core.world.symbolic import apply, events, where_is

KITCHEN = load("kitchen")
CITY = load("city")


def _run(scenario: Scenario, texts: list[str]) -> tuple[SymbolicState, list[str]]:
    state, seen = initial_state(scenario), []
    for text in texts:
        outcome = apply(scenario, state, by_text(scenario, text))
        assert isinstance(outcome, Done), outcome
        state = outcome.state
        seen.append(outcome.perception)
    return state, seen


def _failure(scenario: Scenario, texts: list[str], last: str) -> str:
    state, _ = _run(scenario, texts)
    outcome = apply(scenario, state, by_text(scenario, last))
    assert isinstance(outcome, Blocked)
    return outcome.reason


def test_initial_state() -> None:
    state = initial_state(KITCHEN)
    assert state.robot is None and state.holding is None
    assert state.place_of("water_bottle") == Place("by_fridge", "fridge")
    assert state.place_of("apple") == Place("table")
    assert state.open == frozenset() and state.sensed == frozenset()
    assert state.belief("fridge") is None
    assert initial_state(CITY).robot == "depot"


def test_arriving_senses_the_container() -> None:
    state, perceived = _run(KITCHEN, ["go to the fridge"])
    assert perceived == ["The fridge is closed."]
    assert state.belief("fridge") is ContainerStatus.CLOSED
    assert state.belief("drawer") is None


def test_opening_reveals_the_contents() -> None:
    state, perceived = _run(KITCHEN, ["go to the fridge", "open the fridge", "open the fridge"])
    assert perceived[1:] == [
        "The fridge is open; inside it: the water bottle.",
        "The fridge is already open.",
    ]
    assert state.belief("fridge") is ContainerStatus.OPEN


def test_an_open_container_is_reported_on_arrival() -> None:
    _, perceived = _run(
        KITCHEN,
        [
            "go to the fridge",
            "open the fridge",
            "pick up the water bottle",
            "go to the table",
            "go to the fridge",
        ],
    )
    assert perceived[-1] == "The fridge is open and empty."


def test_nothing_is_picked_from_a_closed_container() -> None:
    assert _failure(KITCHEN, ["go to the drawer"], "pick up the pen") == (
        "The pen is inside the drawer, which is closed; open it first."
    )


def test_preconditions_are_explained() -> None:
    assert (
        _failure(KITCHEN, [], "pick up the apple") == "The apple is at the table; go there first."
    )
    assert _failure(KITCHEN, ["go to the table", "pick up the apple"], "pick up Coke can 2") == (
        "The apple is already in the gripper; put it down first."
    )
    assert (
        _failure(KITCHEN, ["go to the table"], "put down") == "The robot holds nothing to put down."
    )
    assert _failure(KITCHEN, ["go to the table"], "open the fridge") == (
        "The fridge is used from the fridge; go there first."
    )


def test_put_down_leaves_the_object_at_the_current_location() -> None:
    state, _ = _run(
        KITCHEN,
        [
            "go to the fridge",
            "open the fridge",
            "pick up the water bottle",
            "go to location B",
            "put down",
        ],
    )
    assert state.place_of("water_bottle") == Place("location_B")
    assert state.holding is None
    assert where_is(KITCHEN, state, "water_bottle") == "The water bottle is at location B."
    assert where_is(KITCHEN, state, "pen") == "The pen is in the drawer."


def test_remain_idle_changes_nothing() -> None:
    state = initial_state(KITCHEN)
    assert apply(KITCHEN, state, by_text(KITCHEN, "remain idle")) == Done(state, "")


def test_state_invariants_are_enforced() -> None:
    with pytest.raises(ValueError, match="held object, and only it"):
        SymbolicState(None, "apple", (("apple", Place("table")),), frozenset(), frozenset())
    with pytest.raises(ValueError, match="held object, and only it"):
        SymbolicState(None, None, (("apple", None),), frozenset(), frozenset())
    with pytest.raises(ValueError, match="exactly one place"):
        SymbolicState(
            None, None, (("apple", Place("a")), ("apple", Place("b"))), frozenset(), frozenset()
        )


def _all_goals(scenario: Scenario) -> dict[str, Predicate]:
    """One predicate for every goal the scenario can state, and one without a goal."""
    found: dict[str, Predicate] = {"judged": Predicate(text="Tidy up")}
    for obj in scenario.objects:
        found[f"hold_{obj.id}"] = Predicate(text="t", goal=Goal(holding=Holding(object=obj.id)))
        for loc in scenario.locations:
            found[f"{obj.id}_to_{loc.id}"] = Predicate(
                text="t", goal=Goal(deliver=Deliver(object=obj.id, to=loc.id))
            )
    for loc in scenario.locations:
        found[f"at_{loc.id}"] = Predicate(text="t", goal=Goal(at=At(location=loc.id)))
    for container in scenario.containers:
        found[f"open_{container.id}"] = Predicate(
            text="t", goal=Goal(open=Open(container=container.id))
        )
    return found


def test_events_report_the_goals_that_became_true() -> None:
    predicates = _all_goals(KITCHEN)
    before, _ = _run(KITCHEN, ["go to the table", "pick up the apple"])
    after, _ = _run(
        KITCHEN, ["go to the table", "pick up the apple", "go to location A", "put down"]
    )
    middle, _ = _run(KITCHEN, ["go to the table", "pick up the apple", "go to location A"])
    assert events(predicates, before, middle) == {"at_location_A"}
    assert events(predicates, middle, after) == {"apple_to_location_A"}
    assert events(predicates, after, after) == frozenset()


@settings(max_examples=60, deadline=None)
@given(
    scenario=st.sampled_from([KITCHEN, CITY]),
    choices=st.lists(st.integers(min_value=0, max_value=16), max_size=25),
)
def test_random_decision_sequences_keep_the_invariants(
    scenario: Scenario, choices: list[int]
) -> None:
    options = decisions(scenario)
    predicates = _all_goals(scenario)
    state = initial_state(scenario)
    objects = {obj.id for obj in scenario.objects}
    for choice in choices:
        decision = options[choice % len(options)]
        outcome = apply(scenario, state, decision)
        assert apply(scenario, state, decision) == outcome
        if isinstance(outcome, Blocked):
            assert outcome.reason.endswith(".")
            continue
        after = outcome.state
        assert {obj for obj, _ in after.places} == objects
        assert len(after.places) == len(objects)
        held = [obj for obj, place in after.places if place is None]
        assert held == ([after.holding] if after.holding else [])
        for _, place in after.places:
            if place is not None and place.container is not None:
                assert place.location == scenario.container(place.container).location
        if decision.skill is Skill.PICK_UP:
            place = state.place_of(after.holding or "")
            assert place is not None
            assert place.container is None or place.container in state.open
        for container in after.sensed:
            assert after.belief(container) == (
                ContainerStatus.OPEN if container in after.open else ContainerStatus.CLOSED
            )
        letter = events(predicates, state, after)
        for name in letter:
            goal = predicates[name].goal
            assert goal is not None
            assert achieved(goal, after) and not achieved(goal, state)
        for name, predicate in predicates.items():
            if (
                predicate.goal
                and achieved(predicate.goal, after)
                and not achieved(predicate.goal, state)
            ):
                assert name in letter
        state = after
