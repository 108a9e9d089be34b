"""Where a run's calibration comes from: a stored draw serves any alpha, a shipped one is read
without scoring, and a stored file someone changed is refused rather than passed over."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from core.calibration import CalibrationFile
from core.calibration_cache import CalibrationRequest, calibration_for, calibration_source
from core.errors import UserError
from core.llm.backend import ScoringBackend
from core.scenario.loader import load
from core.session import RunConfig, calibration_request, prompt_builder
from core.signing import SignatureError
from tests.planner.scripted import ScriptedBackend

SCENARIOS = Path(__file__).parents[1] / "scenarios"


@pytest.fixture
def config(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> RunConfig:
    """A kitchen run calibrating on two easy missions, saving to ``out.json``; an empty cache."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    kitchen = load(SCENARIOS / "kitchen.yaml")
    return RunConfig(
        scenario=kitchen,
        mission=kitchen.missions[0],
        alpha=0.5,
        calibration_m=2,
        distribution="easy",
        calibration_out=tmp_path / "out.json",
    )


def _request(config: RunConfig, scorer: ScoringBackend) -> CalibrationRequest:
    return calibration_request(config, scorer, prompt_builder(config, scorer).digest)


def _calibrated(
    config: RunConfig, scorer: ScoringBackend, *, cache: bool = True
) -> CalibrationFile:
    builder = prompt_builder(config, scorer)
    return calibration_for(_request(config, scorer), scorer, builder, cache=cache)


def test_a_calibration_draw_is_cached_and_serves_any_alpha(
    config: RunConfig, tmp_path: Path
) -> None:
    first_scorer = ScriptedBackend({})
    assert calibration_source(_request(config, first_scorer)) is None
    first = _calibrated(config, first_scorer)
    assert first_scorer.sessions and (tmp_path / "out.json").is_file()
    again_scorer = ScriptedBackend({})
    stricter = replace(config, alpha=0.4, calibration_out=None)
    (cached,) = (tmp_path / "cache" / "heracles" / "calibrations").glob("*.json")
    assert calibration_source(_request(stricter, again_scorer)) == cached
    again = _calibrated(stricter, again_scorer)
    assert again_scorer.sessions == []
    assert again.scores == first.scores and again.calibration.alpha == 0.4
    other_draw = replace(stricter, seed=7)
    assert calibration_source(_request(other_draw, again_scorer)) is None
    _calibrated(other_draw, again_scorer)
    assert again_scorer.sessions
    fresh = ScriptedBackend({})
    _calibrated(stricter, fresh, cache=False)
    assert fresh.sessions  # heracles calibrate always scores anew


def test_a_given_file_is_read_and_checked_instead_of_any_stored_draw(
    config: RunConfig, tmp_path: Path
) -> None:
    scorer = ScriptedBackend({})
    _calibrated(config, scorer)
    out = tmp_path / "out.json"
    given = replace(config, calibration=out, calibration_out=None, seed=7)
    assert calibration_source(_request(given, scorer)) == out
    read = _calibrated(given, scorer)
    assert read.seed == 0 and read.calibration.alpha == 0.5
    stricter = replace(given, alpha=0.4)
    with pytest.raises(
        UserError, match=r"calibrated for alpha = 0\.5, but the run asks for alpha = 0\.4"
    ):
        _calibrated(stricter, scorer)


@pytest.mark.parametrize("dtype", ["float32", "bfloat16"])
@pytest.mark.parametrize("padded", [False, True])
def test_the_default_model_reads_the_shipped_calibration_without_scoring(
    padded: bool, dtype: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """In either dtype, which ``--dtype auto`` picks by the CPU."""
    from core.llm.choice import backend_for

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    scorer = backend_for(None, dtype=dtype)  # not loaded: computing a calibration would fail
    for name in ("kitchen", "city"):
        scenario = load(SCENARIOS / f"{name}.yaml")
        config = RunConfig(scenario=scenario, mission=scenario.missions[0], padded=padded)
        builder = prompt_builder(config, scorer)
        request = calibration_request(config, scorer, builder.digest)
        shipped = calibration_source(request)
        assert shipped is not None and shipped.parent.name == "calibrations"
        result = calibration_for(request, scorer, builder, cache=False)
        assert len(result.scores) == config.calibration_m
        assert result.provenance.model == scorer.model and result.provenance.padded is padded


def test_a_cached_calibration_whose_signature_fails_is_refused_not_passed_over(
    config: RunConfig, tmp_path: Path
) -> None:
    """Passing over it would calibrate anew in silence; someone changed the file."""
    scorer = ScriptedBackend({})
    unsaved = replace(config, calibration_out=None)
    _calibrated(unsaved, scorer)
    (cached,) = (tmp_path / "cache").rglob("*.json")
    record = json.loads(cached.read_text())
    record["seed"] = 1 - record["seed"]
    cached.write_text(json.dumps(record, indent=1) + "\n")
    with pytest.raises(SignatureError, match=rf"{cached}: the calibration file's signature"):
        _calibrated(unsaved, scorer)


def test_without_a_distribution_a_run_draws_from_the_one_that_holds_its_kinds(
    config: RunConfig,
) -> None:
    kitchen = config.scenario
    scorer = ScriptedBackend({})
    opening = replace(config, mission=kitchen.mission("open_fridge_before_pen"), distribution=None)
    deliveries = replace(opening, mission=kitchen.mission("apple_to_A"))
    assert _request(opening, scorer).draw.distribution == "mixed"
    assert _request(deliveries, scorer).draw.distribution == "paper"
    assert _request(replace(opening, distribution="easy"), scorer).draw.distribution == "easy"
