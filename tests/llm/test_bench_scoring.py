"""The scoring benchmark's decisions, its JSON shape, and the CLI's handling of bad models."""

import dataclasses
import statistics
import subprocess
import sys
from pathlib import Path

from core.llm.option_likelihood import OptionLikelihood
from heracles_bench import scoring
from tests.llm.deterministic import DeterministicTestBackend


def test_the_decisions_are_the_builders_prompts_along_a_ground_truth_plan() -> None:
    options, subtasks = scoring.kitchen_decisions()
    assert len(options) == 17
    assert len(set(options)) == 17
    assert [len(s.plan) for s in subtasks] == [7, 7]
    for subtask in subtasks:
        assert subtask.prompt.endswith("\nStep 1:")
        assert len(subtask.appended) == len(subtask.plan) - 1
        for k, (decision, appended) in enumerate(
            zip(subtask.plan[:-1], subtask.appended, strict=True)
        ):
            assert appended.startswith(" " + decision.text + "\n")
            assert appended.endswith(f"Step {k + 2}:")
    assert "Task: Deliver Coke can 2 to location A." in subtasks[0].prompt
    assert "Forbidden until the task is done: Deliver the apple to location A." in (
        subtasks[0].prompt
    )
    assert "Task: Deliver the apple to location A." in subtasks[1].prompt


def test_the_json_object_has_exactly_the_agreed_fields() -> None:
    backend = DeterministicTestBackend()
    backend.load()
    result = scoring.run(
        backend, OptionLikelihood(), max_decisions=7, dtype="float32", floor_s=0.05
    )
    other = dataclasses.replace(result, dtype="bfloat16", floor_s=0.025)
    record = scoring.to_json([result, other])
    figures = {
        "model",
        "options",
        "decisions",
        "naive",
        "cached",
        "speedup",
        "max_abs_prob_diff",
        "dtype",
        "floor_s",
        "median_ratio_to_floor",
        "subtask_first_decision_s",
    }
    assert set(record) == figures | {"dtypes"}
    assert result.openings == (0,)
    assert record["subtask_first_decision_s"] == result.cached.latencies[0]
    assert record["dtype"] == "float32" and record["floor_s"] == 0.05
    ratios = [latency / 0.05 for latency in result.cached.latencies]
    assert record["median_ratio_to_floor"] == statistics.median(ratios)
    assert set(record["dtypes"]) == {"float32", "bfloat16"}
    for dtype, entry in record["dtypes"].items():
        assert set(entry) == figures | {"max_abs_prob_diff_to_first"} and entry["dtype"] == dtype
    assert record["dtypes"]["bfloat16"]["median_ratio_to_floor"] == 2 * statistics.median(ratios)
    assert record["options"] == 17
    assert record["decisions"] == 7
    for path in ("naive", "cached"):
        assert set(record[path]) == {"median_decision_s", "tokens_forwarded"}
        assert isinstance(record[path]["median_decision_s"], float)
        assert isinstance(record[path]["tokens_forwarded"], int)
    assert record["max_abs_prob_diff"] == 0.0
    assert isinstance(record["speedup"], float)
    text = scoring.report([result, other], "Model load: none.")
    assert f"kitchen mission {scoring.MISSION}" in text
    assert "deterministic-test-scorer" in text
    assert "floor (one token's forward pass, median): 25.0 ms" in text
    slower = dataclasses.replace(
        other,
        cached=dataclasses.replace(
            other.cached, latencies=tuple(2 * x for x in other.cached.latencies)
        ),
    )
    assert "median cached decision 2.00x slower than float32" in scoring.report(
        [result, slower], ""
    )
    assert "median cached decision 1.00x faster than float32" in text


def test_a_bad_model_path_is_a_one_line_error_with_exit_status_2(tmp_path: Path) -> None:
    script = "from heracles_tui.cli import main; main()"
    missing = tmp_path / "nothing.gguf"
    result = subprocess.run(
        [sys.executable, "-c", script, "bench", "scoring", "--model", str(missing)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert "--model" in result.stderr
