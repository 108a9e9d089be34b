"""``bench paper --quick`` runs CMAS and ProgPrompt beside SayCan, with a scripted writer.

The writer is the test scorer with fixed texts (tests/llm/scripted_writer.py): CMAS always
writes a valid action that gets nowhere, ProgPrompt a program whose third line is no action,
so the two kinds of failure land in their own columns. Its numbers mean nothing; the real
model's quick run is tests/cli/test_paper_bench.py.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from core.llm.cached_backend import CachedBackend, ScoreStore
from heracles_bench.paper import experiment, report
from tests.llm.scripted_writer import ScriptedWriter

PROGRAM = "    go_to('the table')\n    pick_up('the apple')\n    walk('the kitchen')\n"


def _write(prompt: str) -> str:
    return PROGRAM if "def do_the_mission" in prompt else " go to the table\nStep"


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], Path]:
    root = tmp_path_factory.mktemp("generative")
    scorer = CachedBackend(ScriptedWriter(_write), ScoreStore(root / "scores.sqlite"))
    results = experiment.run(scorer, experiment.QUICK, lambda phase, done, total: None)
    report.write(results, root / "out")
    return results, root / "out"


def test_both_generative_planners_run_every_quick_mission(
    quick: tuple[dict[str, Any], Path],
) -> None:
    results, _ = quick
    for method in ("cmas", "progprompt"):
        rows = [r for r in results["no_help"] if r["method"] == method]
        assert sum(r["missions"] for r in rows) == results["validation_scenarios"] == 3
        assert {r["difficulty"] for r in rows} == {"easy", "medium", "hard"}
        assert results["runtime"]["llm_seconds_per_plan"][method] >= 0.0
    assert results["no_help_failures"] == {
        "cmas": {"hallucinated": 0, "wrong": 3, "blocked": 0},
        "progprompt": {"hallucinated": 3, "wrong": 0, "blocked": 0},
    }


def test_the_no_help_table_shows_them_with_their_failures(
    quick: tuple[dict[str, Any], Path],
) -> None:
    _, out = quick
    tables = (out / "tables.md").read_text()
    assert "| CMAS (N = 1) | 0.0% | 0.0% | 0.0% | 0.0 | 0 / 3 |" in tables
    assert "| ProgPrompt | 0.0% | 0.0% | 0.0% | 0.0 | 3 / 0 |" in tables
    assert "| SayCan |" in tables and "chooses from S" in tables
    assert "| LLM time per plan, ProgPrompt, no help |" in tables
