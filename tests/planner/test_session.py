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
    first = calibration_for(config, first_scorer, prompt_builder(config, first_scorer))
    assert first_scorer.sessions and (tmp_path / "out.json").is_file()
    again_scorer = ScriptedBackend({})
    stricter = replace(config, alpha=0.4, calibration_out=None)
    again = calibration_for(stricter, again_scorer, prompt_builder(stricter, again_scorer))
    assert again_scorer.sessions == []
    assert again.scores == first.scores and again.calibration.alpha == 0.4
    other_draw = replace(stricter, seed=7)
    calibration_for(other_draw, again_scorer, prompt_builder(other_draw, again_scorer))
    assert again_scorer.sessions
    fresh = ScriptedBackend({})
    calibration_for(stricter, fresh, prompt_builder(stricter, fresh), cache=False)
    assert fresh.sessions  # heracles calibrate always scores anew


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
        ("F a", {"a": "x", "b": "y"}, "--pred names b, which the formula"),
        (None, {"a": "Open the fridge"}, "pass --formula as well"),
        ("F a", {}, "which no mission of scenario 'kitchen' defines.*--pred a=TEXT"),
        ("F pi1", {}, "define differently; say which you mean with --pred pi1=TEXT"),
        ("F a", {"a": "Open the \x1b[8mfridge"}, r"--pred a=\.\.\.: the text holds the control"),
        ("F a", {"a": "Open the \u202efridge"}, r"the text holds the bidirectional .* U\+202E"),
        ("F a", {"a\x9b": "Open the fridge"}, r"--pred a\\x9b=\.\.\.: the name holds"),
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


@pytest.mark.parametrize("dtype", ["float32", "bfloat16"])
@pytest.mark.parametrize("padded", [False, True])
def test_the_default_model_reads_the_shipped_calibration_without_scoring(
    padded: bool, dtype: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """In either dtype, which ``--dtype auto`` picks by the CPU."""
    from core.llm.choice import backend_for
    from core.session import (
        RunConfig,
        calibration_for,
        calibration_source,
        prompt_builder,
    )

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    scorer = backend_for(None, dtype=dtype)  # not loaded: computing a calibration would fail
    for name in ("kitchen", "city"):
        scenario = load(SCENARIOS / f"{name}.yaml")
        config = RunConfig(scenario=scenario, mission=scenario.missions[0], padded=padded)
        builder = prompt_builder(config, scorer)
        shipped = calibration_source(config, scorer, builder.digest)
        assert shipped is not None and shipped.parent.name == "calibrations"
        result = calibration_for(config, scorer, builder, cache=False)
        assert len(result.scores) == config.calibration_m
        assert result.provenance.model == scorer.model and result.provenance.padded is padded


def test_a_cached_calibration_whose_signature_fails_is_refused_not_passed_over(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Passing over it would calibrate anew in silence; someone changed the file."""
    import json

    from core.session import RunConfig, calibration_for, prompt_builder
    from core.signing import SignatureError
    from tests.planner.scripted import ScriptedBackend

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    kitchen = load(SCENARIOS / "kitchen.yaml")
    config = RunConfig(
        scenario=kitchen, mission=kitchen.missions[0], calibration_m=2, distribution="easy"
    )
    scorer = ScriptedBackend({})
    calibration_for(config, scorer, prompt_builder(config, scorer))
    (cached,) = (tmp_path / "cache").rglob("*.json")
    record = json.loads(cached.read_text())
    record["seed"] = 1 - record["seed"]
    cached.write_text(json.dumps(record, indent=1) + "\n")
    with pytest.raises(SignatureError, match=rf"{cached}: the calibration file's signature"):
        calibration_for(config, scorer, prompt_builder(config, scorer))
