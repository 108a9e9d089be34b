"""``heracles bench accuracy --json`` on a scenario file of one's own, with the default model."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from heracles_tui.cli import app

ROOT = Path(__file__).parents[2]


@pytest.mark.slow
def test_bench_accuracy_scores_a_file_outside_scenarios_and_prints_its_schema(
    tmp_path: Path,
) -> None:
    spec = yaml.safe_load((ROOT / "heracles_bench" / "heldout" / "workshop.yaml").read_text())
    spec["missions"] = spec["missions"][:1]
    own = tmp_path / "mine.yaml"
    own.write_text(yaml.safe_dump(spec))
    result = CliRunner().invoke(
        app,
        ["bench", "accuracy", "--scenario", str(own), "--source", "file", "--json"],
    )
    assert result.exit_code == 0, result.output
    document = json.loads(result.output)
    assert set(document) == {"model", "scenario", "source", "rows"}
    assert "adapter" in document["model"], "the adapted model is the default"
    assert document["scenario"] == "workshop" and document["source"] == "file"
    assert [(r["difficulty"], r["method"]) for r in document["rows"]] == [
        ("file", "heracles"),
        ("file", "knowno"),
    ]
    for row in document["rows"]:
        assert row["missions"] == 1 and row["steps"] > 0 and 0.0 <= row["top1"] <= 1.0


def test_bench_accuracy_refuses_a_seed_outside_its_range() -> None:
    result = CliRunner().invoke(app, ["bench", "accuracy", "--seed", "0"])
    assert result.exit_code != 0
    assert "not an accuracy seed" in str(result.exception or result.output)
