"""Re-scoring a calibration's draw finds every stored score that is not the model's."""

from __future__ import annotations

from dataclasses import replace

import pytest

from core.calibration import CalibrationFile, Provenance, calibrate_missions, scenario_digest
from core.calibration_verify import verify
from core.prompt.builder import PromptBuilder, load_templates
from core.scenario.loader import load
from core.truth.distributions import draw
from core.world.decisions import decisions
from tests.llm.deterministic import DeterministicTestBackend

KITCHEN = load("kitchen")
BUILDER = PromptBuilder(KITCHEN, decisions(KITCHEN), load_templates())


@pytest.fixture(scope="module")
def stored() -> CalibrationFile:
    missions = [d.sample.mission for d in draw(KITCHEN, "paper", 4, 3, unique_only=True)]
    scorer = DeterministicTestBackend()
    calibration, scores = calibrate_missions(KITCHEN, missions, scorer, BUILDER, 0.25)
    return CalibrationFile(
        calibration=calibration,
        provenance=Provenance(
            "heracles",
            scorer.model,
            "option_likelihood",
            BUILDER.digest,
            "kitchen",
            scenario_digest(KITCHEN),
        ),
        distribution="paper",
        seed=4,
        missions=tuple(m.id for m in missions),
        scores=scores,
    )


def test_the_models_own_calibration_verifies(stored: CalibrationFile) -> None:
    verdict = verify(stored, KITCHEN, DeterministicTestBackend(), BUILDER)
    assert verdict.mismatch is None
    assert verdict.missions == 3 and verdict.steps == sum(len(s) for s in stored.scores)
    assert verdict.largest == 0.0


def test_a_floored_score_is_named_by_mission_and_step(stored: CalibrationFile) -> None:
    scores = [list(s) for s in stored.scores]
    scores[1][2] = max(scores[1][2], 0.5) + 0.01
    edited = replace(stored, scores=tuple(tuple(s) for s in scores))
    verdict = verify(edited, KITCHEN, DeterministicTestBackend(), BUILDER)
    assert verdict.mismatch is not None
    assert verdict.mismatch.startswith(f"mission 2 ({stored.missions[1]}), step 3:")
    assert verdict.missions == 1


def test_a_draw_that_is_not_the_files_is_named(stored: CalibrationFile) -> None:
    edited = replace(stored, missions=(stored.missions[0], "elsewhere", stored.missions[2]))
    verdict = verify(edited, KITCHEN, DeterministicTestBackend(), BUILDER)
    assert verdict.mismatch == (
        f"mission 2 of the draw is {stored.missions[1]!r}, the file names 'elsewhere'"
    )


def test_scores_within_the_tolerance_agree(stored: CalibrationFile) -> None:
    shifted = tuple(tuple(min(1.0, g + 1e-6) for g in s) for s in stored.scores)
    verdict = verify(replace(stored, scores=shifted), KITCHEN, DeterministicTestBackend(), BUILDER)
    assert verdict.mismatch is None and 0.0 < verdict.largest <= 1e-6 + 1e-12
