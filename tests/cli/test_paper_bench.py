"""``heracles bench paper --quick`` with the real model on an empty score cache, then cached.

THE SLOW ONE: it loads the embedded model and scores a few hundred decisions (about two to
three minutes on two shared cores). It checks the output's structure and internal
consistency, never particular values.
"""

from __future__ import annotations

import json
import struct
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from heracles_tui.cli import app

pytestmark = pytest.mark.slow

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
FIGURES = (
    "success_vs_target.png",
    "help_vs_target.png",
    "accuracy_no_help.png",
    "granularity.png",
)


def _quick(out: Path, cache: Path) -> dict[str, Any]:
    arguments = ["bench", "paper", "--quick", "--out", str(out), "--score-cache", str(cache)]
    result = CliRunner().invoke(app, [*arguments, "--threads", "1"])
    assert result.exit_code == 0, result.output
    assert "QUICK" in result.stdout
    document: dict[str, Any] = json.loads((out / "results.json").read_text())
    return document


def _rate(value: object) -> bool:
    return isinstance(value, float | int) and 0.0 <= value <= 1.0


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return width, height


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], dict[str, Any], Path]:
    root = tmp_path_factory.mktemp("paper")
    cache = root / "cache" / "scores.sqlite"
    first = _quick(root / "first", cache)
    second = _quick(root / "second", cache)
    return first, second, root / "first"


def test_the_record_has_every_part_with_rates_in_range(
    runs: tuple[dict[str, Any], dict[str, Any], Path],
) -> None:
    results, _, _ = runs
    assert results["quick"] is True
    assert isinstance(results["model"], str) and results["model"]
    assert results["validation_scenarios"] == sum(results["difficulties"].values()) > 0
    assert isinstance(results["calibration_draws"], int) and results["calibration_draws"] > 0
    help_rows = {(r["method"], r["target"]) for r in results["help"]}
    assert help_rows == {(m, t) for m in ("heracles", "knowno") for t in (0.9, 0.95)}
    for row in [*results["help"], *results["sweep"], *results["expert_help"], results["city"]]:
        assert all(_rate(row[key]) for key in ("success", "help_mission", "help_step"))
        assert (row["help_step"] > 0) == (row["help_mission"] > 0)
    assert [r["target"] for r in results["expert_help"]] == [0.9, 0.95]
    for row in [*results["help"], *results["expert_help"]]:
        assert row["missions"] == results["validation_scenarios"]
        assert row["rescued_by_help"] <= min(row["success"], row["help_mission"]) + 1e-12
    assert {(r["method"], r["target"]) for r in results["sweep"]} >= help_rows
    modes = {(r["mode"], r["target"]): r for r in results["subtask_modes"]}
    assert set(modes) == {(m, t) for m in ("padded", "finish_at_goal") for t in (0.9, 0.95)}
    for target in (0.9, 0.95):
        padded, finishing = modes["padded", target], modes["finish_at_goal", target]
        assert all(_rate(finishing[key]) for key in ("success", "help_mission", "help_step"))
        assert finishing["decisions"] <= padded["decisions"], "no idling after the goal"
    formulas = [(r["formula"], r["grouping"], r["predicates"]) for r in results["granularity"]]
    assert formulas == [
        ("phi_1", "1+1+1+1", 4),
        ("phi_2", "2+1+1", 3),
        ("phi_3", "3+1", 2),
        ("phi_4", "4", 1),
    ]
    for row in results["granularity"]:
        assert all(_rate(row[key]) for key in ("success", "help_mission", "help_step"))
        assert (row["help_step"] > 0) == (row["help_mission"] > 0)
        assert row["missions"] == results["granularity"][0]["missions"] > 1


def test_no_help_rows_cover_every_scenario_once_per_method(
    runs: tuple[dict[str, Any], dict[str, Any], Path],
) -> None:
    results, _, _ = runs
    methods = {"heracles_no_cp", "saycan", "knowno_no_help", "cmas", "progprompt"}
    assert {r["method"] for r in results["no_help"]} == methods
    for method in methods:
        rows = [r for r in results["no_help"] if r["method"] == method]
        assert sum(r["missions"] for r in rows) == results["validation_scenarios"]
        assert all(_rate(r["accuracy"]) for r in rows)
        assert {r["difficulty"] for r in rows} <= {"easy", "medium", "hard"}
    # Every failed generative run failed in one named way.
    for method in ("cmas", "progprompt"):
        rows = [r for r in results["no_help"] if r["method"] == method]
        failed = sum(round((1 - r["accuracy"]) * r["missions"]) for r in rows)
        assert sum(results["no_help_failures"][method].values()) == failed
    # KnowNo without help takes the top-scored decision at every step, as SayCan does.
    accuracy = {(r["method"], r["difficulty"]): r["accuracy"] for r in results["no_help"]}
    for (method, difficulty), value in accuracy.items():
        if method == "saycan":
            assert accuracy["knowno_no_help", difficulty] == value


def test_city_spec_length_and_runtime_are_consistent(
    runs: tuple[dict[str, Any], dict[str, Any], Path],
) -> None:
    results, _, _ = runs
    city = results["city"]
    assert city["scenarios"] == sum(city["difficulties"].values()) > 0
    assert 0.0 <= city["rescued"] <= city["success"]
    assert [r["difficulty"] for r in results["spec_length"]] == ["easy", "medium", "hard"]
    for row in results["spec_length"]:
        natural, state = row["natural_length"], row["state_length"]
        assert state["occurrences"] > natural["occurrences"] >= natural["atoms"] > 0
        assert state["operators"] > natural["operators"] > 0
    runtime = results["runtime"]
    assert runtime["model_load_seconds"] > 0
    assert runtime["decision_seconds_median"] > 0
    assert runtime["planner_seconds_per_subtask"] > 0
    assert results["scores"]["model_calls"] > 0


def test_tables_and_figures_are_written_and_labelled_quick(
    runs: tuple[dict[str, Any], dict[str, Any], Path],
) -> None:
    _, _, out = runs
    tables = (out / "tables.md").read_text()
    headings = [line for line in tables.splitlines() if line.startswith("#")]
    assert len(headings) == 9
    assert all("QUICK" in heading for heading in headings)
    for name in FIGURES:
        width, height = _png_size(out / name)
        assert width > 300 and height > 200


def test_a_fully_cached_run_loads_no_model_and_gives_the_same_figures(
    runs: tuple[dict[str, Any], dict[str, Any], Path],
) -> None:
    first, second, _ = runs
    assert second["scores"]["model_calls"] == 0
    assert second["runtime"]["model_load_seconds"] is None
    for key in ("help", "sweep", "expert_help", "no_help", "subtask_modes", "city", "spec_length"):
        assert second[key] == first[key]
