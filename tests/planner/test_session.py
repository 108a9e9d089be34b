"""Choosing a run's mission from a scenario."""

from __future__ import annotations

from dataclasses import replace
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


def test_a_calibration_draw_is_cached_and_serves_any_alpha(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from core.session import RunConfig, calibration_for, prompt_builder
    from tests.planner.scripted import ScriptedBackend

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    kitchen = load(SCENARIOS / "kitchen.yaml")
    config = RunConfig(
        scenario=kitchen,
        mission=kitchen.missions[0],
        alpha=0.5,
        calibration_m=2,
        distribution="easy",
        calibration_out=tmp_path / "out.json",
    )
    first_scorer = ScriptedBackend({})
    first = calibration_for(config, first_scorer, prompt_builder(config))
    assert first_scorer.sessions and (tmp_path / "out.json").is_file()
    again_scorer = ScriptedBackend({})
    stricter = replace(config, alpha=0.4, calibration_out=None)
    again = calibration_for(stricter, again_scorer, prompt_builder(stricter))
    assert again_scorer.sessions == []
    assert again.scores == first.scores and again.calibration.alpha == 0.4
    other_draw = replace(stricter, seed=7)
    calibration_for(other_draw, again_scorer, prompt_builder(other_draw))
    assert again_scorer.sessions
    fresh = ScriptedBackend({})
    calibration_for(stricter, fresh, prompt_builder(stricter), cache=False)
    assert fresh.sessions  # heracles calibrate always scores anew
