"""The accuracy benchmark covers every difficulty and prompt style with consistent counts."""

import math
import shutil
from pathlib import Path

import pytest

from core.llm.backend import ScoringBackend
from core.llm.letter_mcqa import LetterMcqa
from core.prompt.builder import load_templates
from core.scenario.loader import load
from core.scenario.model import Mission
from heracles_bench.accuracy import DIFFICULTIES, Row, measure, missions_of, table, to_json
from tests.planner.scripted import ScriptedBackend

ROOT = Path(__file__).parents[2]
SHIPPED = ROOT / "core" / "prompt" / "templates"
KITCHEN = load("kitchen")


def _drawn(backend: ScoringBackend, **options: object) -> list[Row]:
    groups = missions_of(KITCHEN, "distribution", 1, 5)
    return measure(backend, KITCHEN, groups, **options)  # type: ignore[arg-type]


def test_every_difficulty_and_prompt_style_is_measured_over_whole_plans() -> None:
    rows = _drawn(ScriptedBackend({}))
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
    assert "| hard | whole mission (KnowNo/SayCan) | 1 |" in table(rows, "scripted", "kitchen")


def test_the_mean_negative_log_likelihood_is_that_of_the_ground_truth() -> None:
    # Favoured "remain idle" has log-likelihood 0 and the 16 others -6, so the ground truth
    # scores 1 / (1 + 16 e^-6) on padding steps and e^-6 / (1 + 16 e^-6) elsewhere.
    right = math.log(1 + 16 * math.exp(-6))
    wrong = 6 + right
    for row in _drawn(ScriptedBackend({})):
        expected = row.top1 * right + (1 - row.top1) * wrong
        assert row.nll == pytest.approx(expected, rel=1e-9)


def test_the_templates_prompt_styles_and_mode_are_the_ones_asked_for(tmp_path: Path) -> None:
    copy = tmp_path / "templates"
    shutil.copytree(SHIPPED, copy)
    system = copy / "system.txt"
    system.write_text("A marked system part.\n" + system.read_text())
    backend = ScriptedBackend({})
    rows = _drawn(backend, templates=load_templates(copy), methods=("heracles",), mode=LetterMcqa())
    assert [r.method for r in rows] == ["heracles"] * len(DIFFICULTIES)
    assert backend.scored_prompts
    assert all(p.startswith("A marked system part.\n") for p in backend.scored_prompts)
    assert all(p.endswith("\nAnswer:") for p in backend.scored_prompts)


def test_a_scenario_file_outside_scenarios_is_scored_on_its_own_missions(tmp_path: Path) -> None:
    copy = tmp_path / "workshop.yaml"
    shutil.copy(ROOT / "heracles_bench" / "heldout" / "workshop.yaml", copy)
    workshop = load(str(copy))
    groups = missions_of(workshop, "file", 1, 1000)
    assert [(d, [m.id for m in ms]) for d, ms in groups] == [
        ("file", [m.id for m in workshop.missions])
    ]
    rows = measure(ScriptedBackend({}), workshop, groups)
    document = to_json(rows, "scripted", workshop.name, "file")
    assert document["model"] == "scripted" and document["scenario"] == "workshop"
    assert document["source"] == "file"
    assert [(r["difficulty"], r["method"]) for r in document["rows"]] == [  # type: ignore[attr-defined]
        ("file", "heracles"),
        ("file", "knowno"),
    ]
    for row in document["rows"]:  # type: ignore[attr-defined]
        assert set(row) == {"difficulty", "method", "missions", "steps", "top1", "top1_any", "nll"}
        assert row["missions"] == len(workshop.missions) and row["steps"] > 0


def test_another_order_of_a_group_is_right_in_the_lenient_count_only() -> None:
    # The canonical plan takes the apple (written first), then the tin can; a scorer that
    # first goes for the tin can starts another shortest plan: wrong strictly, right
    # leniently. Its later steps follow the canonical prompts.
    mission = Mission.model_validate(
        {
            "id": "both",
            "formula": "F g",
            "predicates": {
                "g": {
                    "text": "Bring the apple and the tin can to location A",
                    "goal": {
                        "all": [
                            {"deliver": {"object": "apple", "to": "location_A"}},
                            {"deliver": {"object": "tin_can", "to": "location_A"}},
                        ]
                    },
                    "horizon": 8,
                }
            },
        }
    )
    task = "Bring the apple and the tin can to location A"
    steps = ["go to the shelf", "pick up the apple", "go to location A", "put down"]
    steps += ["go to the shelf", "pick up the tin can", "go to location A", "put down"]
    script = {task: [[text] for text in steps]}
    [row] = measure(ScriptedBackend(script), KITCHEN, [("file", [mission])], methods=("heracles",))
    assert row.steps == 8
    assert row.top1 == pytest.approx(7 / 8)
    assert row.top1_any == 1.0
