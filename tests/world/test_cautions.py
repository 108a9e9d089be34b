"""Marks on prediction-set members: failed preconditions and Sigma_unsafe completions."""

from __future__ import annotations

from core.scenario.loader import load
from core.world.cautions import caution
from core.world.decisions import by_text
from core.world.outcome import Done
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import apply

KITCHEN = load("kitchen")
MISSION = KITCHEN.mission("a_can_then_the_apple")
PREDICATES = dict(MISSION.predicates)


def _after(*texts: str) -> SymbolicState:
    state = initial_state(KITCHEN)
    for text in texts:
        outcome = apply(KITCHEN, state, by_text(KITCHEN, text))
        assert isinstance(outcome, Done)
        state = outcome.state
    return state


def _caution(state: SymbolicState, text: str, unsafe: frozenset[str] = frozenset()) -> str | None:
    return caution(KITCHEN, PREDICATES, state, by_text(KITCHEN, text), unsafe)


def test_a_decision_that_can_be_done_and_is_allowed_has_no_mark() -> None:
    state = _after("go to the table")
    assert _caution(state, "pick up the apple", frozenset({"pi4"})) is None
    assert _caution(state, "go to location A") is None


def test_preconditions_that_fail_say_which() -> None:
    holding = _after("go to the table", "pick up the apple")
    assert _caution(holding, "pick up Coke can 2") == (
        "The apple is already in the gripper; put it down first."
    )
    assert _caution(_after(), "put down") == "The robot holds nothing to put down."
    shelf = "The tin can is at the shelf; go there first."
    assert _caution(_after(), "pick up the tin can") == shelf


def test_completing_a_sigma_unsafe_predicate_is_marked() -> None:
    at_a = _after("go to the table", "pick up the apple", "go to location A")
    assert _caution(at_a, "put down", frozenset({"pi4"})) == (
        "completes pi4, which Sigma_unsafe forbids now"
    )
    assert _caution(at_a, "put down", frozenset()) is None
