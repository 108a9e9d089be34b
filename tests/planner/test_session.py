"""Choosing a run's mission from a scenario."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.errors import UserError
from core.scenario.loader import load
from core.session import select_mission

SCENARIOS = Path(__file__).parents[2] / "scenarios"


def test_a_formula_over_predicates_that_missions_define_differently_is_refused() -> None:
    kitchen = load(SCENARIOS / "kitchen.yaml")
    with pytest.raises(UserError, match="define differently"):
        select_mission(kitchen, None, "F pi1")
    city = load(SCENARIOS / "city.yaml")
    chosen = select_mission(city, "mine", "F pi3 & F pi4")
    assert chosen.id == "mine" and set(chosen.predicates) == {"pi3", "pi4"}
    with pytest.raises(UserError, match="which no mission"):
        select_mission(city, None, "F nope")


def test_pred_gives_formula_atoms_by_the_text_of_a_scenario_sub_task() -> None:
    kitchen = load(SCENARIOS / "kitchen.yaml")
    named = {"a": "open the FRIDGE.", "pi1": "Deliver  the apple to location A"}
    chosen = select_mission(kitchen, None, "F a & F pi1", named)
    fridge = next(p for m in kitchen.missions for p in m.predicates.values() if "fridge" in p.text)
    assert chosen.predicates["a"] == fridge and chosen.predicates["a"].goal is not None
    assert chosen.predicates["pi1"].text == "Deliver the apple to location A"
    free = select_mission(kitchen, None, "F a", {"a": "Fly to the moon"})
    assert free.predicates["a"].text == "Fly to the moon" and free.predicates["a"].goal is None


@pytest.mark.parametrize(
    ("formula", "named", "message"),
    [
        ("F a", {"a": "x", "b": "y"}, "texts were given for b, which the formula"),
        (None, {"a": "Open the fridge"}, "no formula was given; give the formula as well"),
        ("F a", {}, "which no mission of scenario 'kitchen' defines.*the sub-task text of a"),
        ("F pi1", {}, "define differently; say which you mean by giving the sub-task text of pi1"),
        ("F a", {"a": "Open the \x1b[8mfridge"}, r"predicate a=\.\.\.: the text holds the control"),
        ("F a", {"a": "Open the \u202efridge"}, r"the text holds the bidirectional .* U\+202E"),
        ("F a", {"a\x9b": "Open the fridge"}, r"predicate a\\x9b=\.\.\.: the name holds"),
        ("F a", {"a": "Open the\u200b fridge"}, r"the text holds the invisible .* U\+200B"),
        ("F a", {"a": "Open the fr\u0456dge"}, "mixes Latin and Cyrillic letters in the word"),
    ],
)
def test_a_malformed_pred_is_refused(
    formula: str | None, named: dict[str, str], message: str
) -> None:
    kitchen = load(SCENARIOS / "kitchen.yaml")
    with pytest.raises(UserError, match=message):
        select_mission(kitchen, None, formula, named)
