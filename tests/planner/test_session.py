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
