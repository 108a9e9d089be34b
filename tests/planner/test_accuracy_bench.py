"""The accuracy benchmark covers every difficulty and prompt style with consistent counts."""

import math
import shutil
from pathlib import Path

import pytest

from benchmarks.accuracy import DIFFICULTIES, measure, table
from core.llm.letter_mcqa import LetterMcqa
from core.prompt.builder import load_templates
from tests.planner.scripted import ScriptedBackend

SHIPPED = Path(__file__).parents[2] / "core" / "prompt" / "templates"


def test_every_difficulty_and_prompt_style_is_measured_over_whole_plans() -> None:
    rows = measure(ScriptedBackend({}), missions=1, seed=5)
    assert [(r.difficulty, r.method) for r in rows] == [
        (d, m) for d in DIFFICULTIES for m in ("heracles", "knowno")
    ]
    # The scripted scorer always favours "remain idle": only HERACLEs' padding steps are
    # right, and the whole-mission plan, sub-tasks back to back, has none.
    for row in rows:
        assert row.missions == 1 and row.steps > 0
        if row.method == "heracles":
            assert row.steps % 7 == 0 and 0.0 < row.top1 < 1.0
        else:
            assert row.top1 == 0.0
    assert "| hard | whole mission (KnowNo/SayCan) | 1 |" in table(rows, "scripted")


def test_the_mean_negative_log_likelihood_is_that_of_the_ground_truth() -> None:
    # Favoured "remain idle" has log-likelihood 0 and the 16 others -6, so the ground truth
    # scores 1 / (1 + 16 e^-6) on padding steps and e^-6 / (1 + 16 e^-6) elsewhere.
    right = math.log(1 + 16 * math.exp(-6))
    wrong = 6 + right
    for row in measure(ScriptedBackend({}), missions=1, seed=5):
        expected = row.top1 * right + (1 - row.top1) * wrong
        assert row.nll == pytest.approx(expected, rel=1e-9)


def test_the_templates_prompt_styles_and_mode_are_the_ones_asked_for(tmp_path: Path) -> None:
    copy = tmp_path / "templates"
    shutil.copytree(SHIPPED, copy)
    system = copy / "system.txt"
    system.write_text("A marked system part.\n" + system.read_text())
    backend = ScriptedBackend({})
    rows = measure(
        backend,
        missions=1,
        seed=5,
        templates=load_templates(copy),
        methods=("heracles",),
        mode=LetterMcqa(),
    )
    assert [r.method for r in rows] == ["heracles"] * len(DIFFICULTIES)
    assert backend.scored_prompts
    assert all(p.startswith("A marked system part.\n") for p in backend.scored_prompts)
    assert all(p.endswith("\nAnswer:") for p in backend.scored_prompts)
