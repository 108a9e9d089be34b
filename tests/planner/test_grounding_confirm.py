"""What both front ends ask an operator about a text's goal, and the console's written mission
(fixed scorers, no language model)."""

from __future__ import annotations

import pytest

from core.conformal import Calibration, calibrate
from core.errors import UserError
from core.goal_grounding.confirm import (
    WRITTEN_MISSION_ID,
    Grounder,
    offered_goals,
    set_heading,
    take,
    written_mission,
)
from core.goal_grounding.grounder import load_grounding_template
from core.scenario.loader import load
from core.scenario.model import Deliver, Goal, Scenario
from tests.llm.deterministic import DeterministicTestBackend

KITCHEN = load("kitchen")
TEMPLATE = load_grounding_template()
FREE = "Bring the apple over to location A"
APPLE_TO_A = Goal(deliver=Deliver(object="apple", to="location_A"))
SURE = calibrate([0.02] * 19, 0.05)
"""Only a goal of confidence 0.98 or more is in the set."""


def _grounder(calibration: Calibration = SURE, scenario: Scenario = KITCHEN) -> Grounder:
    scorer = DeterministicTestBackend({"Deliver the apple to location A": 60.0})
    return Grounder(scenario, scorer, TEMPLATE, calibration)


def test_a_set_of_one_goal_is_offered_alone_and_taken_by_its_number() -> None:
    grounding = _grounder().ground(FREE)
    [offered] = offered_goals(grounding)
    assert (offered.number, offered.sentence, offered.in_set) == (
        1,
        "Deliver the apple to location A",
        True,
    )
    assert offered.score > 0.98
    assert set_heading(grounding) == "grounding set at 95% is one goal"
    taken = take("a", grounding, 1)
    assert taken.goal == APPLE_TO_A
    assert (taken.note.confirmed, taken.note.text, taken.note.offered) == (
        "operator",
        FREE,
        ("Deliver the apple to location A",),
    )
    assert take("a", grounding, 1, by_flag=True).note.confirmed == "yes"
    with pytest.raises(ValueError, match="goal 2 is not offered"):
        take("a", grounding, 2)
    with pytest.raises(ValueError, match="goal 0 is not offered"):
        take("a", grounding, 0)


def test_an_unsure_or_empty_set_says_so_and_offers_the_best_first() -> None:
    flat = Grounder(KITCHEN, DeterministicTestBackend(), TEMPLATE, Calibration(0.05, (1.0,), 1.0))
    wide = flat.ground(FREE)
    size = len(wide.members)
    assert size > 1 and set_heading(wide) == (
        f"grounding set at 95% is {size} goals; the model is unsure which"
    )
    offered = offered_goals(wide)
    assert [g.number for g in offered] == list(range(1, size + 1))
    assert all(g.in_set for g in offered)
    assert [g.score for g in offered] == sorted((g.score for g in offered), reverse=True)
    strict = Grounder(KITCHEN, DeterministicTestBackend(), TEMPLATE, calibrate([0.0] * 19, 0.05))
    empty = strict.ground(FREE)
    assert set_heading(empty).startswith("grounding set at 95% is empty")
    assert offered_goals(empty) and not any(g.in_set for g in offered_goals(empty))
    second = take("a", wide, 2)
    assert second.goal == wide.scores.candidates[wide.offered[1]].goal


def test_a_written_mission_takes_the_scenarios_goals_and_the_grounded_ones() -> None:
    own = "Deliver Coke can 2 to location A"
    taken = {"a": take("a", _grounder().ground(FREE), 1)}
    written = written_mission(KITCHEN, "F a & (!a U b)", {"a": FREE, "b": own}, taken)
    mission = written.mission
    assert mission.id == WRITTEN_MISSION_ID and mission.formula == "F a & (!a U b)"
    assert mission.predicates["a"].goal == APPLE_TO_A and mission.predicates["a"].text == FREE
    assert mission.predicates["b"].goal == Goal(deliver=Deliver(object="coke_2", to="location_A"))
    assert written.groundings == (taken["a"].note,)


def test_a_written_mission_refuses_a_text_without_its_goal() -> None:
    taken = {"a": take("a", _grounder().ground(FREE), 1)}
    with pytest.raises(UserError, match="b has no text"):
        written_mission(KITCHEN, "F a & F b", {"a": FREE, "b": "  "}, taken)
    with pytest.raises(UserError, match="b has no goal yet for its text"):
        written_mission(KITCHEN, "F a & F b", {"a": FREE, "b": "Park at the shelf"}, taken)
    rewritten = {"a": "Bring the apple over to location B"}
    with pytest.raises(UserError, match="a has no goal yet for its text"):
        written_mission(KITCHEN, "F a", rewritten, taken)  # taken for the text before
