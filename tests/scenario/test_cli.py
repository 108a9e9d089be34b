"""``heracles scenario``: thin commands over the core, errors as exit 2 without traceback."""

import json
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

import scenarios
from heracles_tui.cli import app

RUNNER = CliRunner()
HERACLES = str(Path(sys.executable).with_name("heracles"))


def test_validate_summarises_a_shipped_scenario() -> None:
    result = RUNNER.invoke(app, ["scenario", "validate", "kitchen"])
    assert result.exit_code == 0, result.output
    assert "scenario 'kitchen' is valid: 7 locations, 6 objects, 2 containers" in result.output
    assert "17 decisions" in result.output
    assert "unreachable on the true map: none." in result.output
    city = RUNNER.invoke(app, ["scenario", "validate", "city"])
    assert "unreachable on the true map: location_C." in city.output


def test_validate_reports_problems_with_exit_2_and_no_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(scenarios.text("city").replace("{object: cone_3,", "{object: cone_9,"))
    result = subprocess.run(
        [HERACLES, "scenario", "validate", str(bad)], capture_output=True, text=True, check=False
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert f"{bad}, line " in result.stderr
    assert "there is no object 'cone_9'" in result.stderr


def test_validate_warns_about_operator_judged_predicates(tmp_path: Path) -> None:
    judged = tmp_path / "judged.yaml"
    judged.write_text(
        scenarios.text("city").replace(
            "        text: Deliver traffic cone 4 to location A\n"
            "        goal: {deliver: {object: cone_4, to: location_A}}\n",
            "        text: Make the street safe\n",
        )
    )
    result = RUNNER.invoke(app, ["scenario", "validate", str(judged)])
    assert result.exit_code == 0
    assert "warning:" in result.stderr and "cone_4_to_A.pi1" in result.stderr


def test_decisions_lists_s_in_order() -> None:
    result = RUNNER.invoke(app, ["scenario", "decisions", "city"])
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert len(lines) == 13
    assert lines[0].split(maxsplit=1) == ["0", "go to location A"]
    rows = json.loads(RUNNER.invoke(app, ["scenario", "decisions", "kitchen", "--json"]).output)
    assert rows[14] == {
        "index": 14,
        "skill": "open",
        "argument": "fridge",
        "text": "open the fridge",
    }


def test_schema_prints_the_checked_in_schema() -> None:
    result = RUNNER.invoke(app, ["scenario", "schema"])
    checked_in = Path(scenarios.__file__).with_name("scenario.schema.json").read_text()
    assert result.output == checked_in


def test_ground_truth_prints_the_papers_city_plan() -> None:
    result = RUNNER.invoke(app, ["scenario", "ground-truth", "city", "--mission", "example_1"])
    assert result.exit_code == 0, result.output
    assert "accepted; set aside (unc): pi1, pi2." in result.output
    assert "pi1 cannot be completed from this state." in result.output
    assert "    2. pick up traffic cone 3\n" in result.output
    data = json.loads(
        RUNNER.invoke(
            app, ["scenario", "ground-truth", "city", "--mission", "example_1", "--json"]
        ).output
    )
    assert [s["status"] for s in data["subtasks"]] == [
        "infeasible",
        "infeasible",
        "feasible",
        "feasible",
    ]
    assert data["plan"][4:8] == ["remain idle"] * 3 + ["go to location D"]


def test_ground_truth_of_an_unknown_mission_names_the_known_ones() -> None:
    result = RUNNER.invoke(app, ["scenario", "ground-truth", "city", "--mission", "nope"])
    assert result.exit_code != 0
    assert "no mission 'nope'; its missions are: example_1" in str(result.exception)


def test_missions_without_a_distribution_lists_the_files_own() -> None:
    from core.scenario.loader import load

    kitchen = load("kitchen")
    result = RUNNER.invoke(app, ["scenario", "missions", "kitchen"])
    assert result.exit_code == 0, result.output
    heads = [line.split() for line in result.output.splitlines() if not line.startswith(" ")]
    assert [head[0] for head in heads] == [m.id for m in kitchen.missions]
    assert heads[0][1:3] == ["medium", "F"], "the difficulty its description states"
    assert heads[2][1:3] == ["F", "pi1"], "water_bottle_to_B states none: left blank"
    assert "        Medium; the paper's Example 1 in the kitchen" in result.output
    assert "        pi4: Deliver the apple to location A" in result.output
    rows = json.loads(RUNNER.invoke(app, ["scenario", "missions", "kitchen", "--json"]).output)
    assert [row["mission"]["id"] for row in rows] == [m.id for m in kitchen.missions]
    assert [row["difficulty"] for row in rows][:3] == ["medium", "easy", None]


def test_unique_only_without_a_distribution_is_refused() -> None:
    result = RUNNER.invoke(app, ["scenario", "missions", "kitchen", "--unique-only"])
    assert result.exit_code != 0
    assert "pass --distribution too" in str(result.exception)


def test_missions_samples_with_uniqueness() -> None:
    args = ["scenario", "missions", "kitchen", "--distribution", "medium", "--n", "4"]
    rows = json.loads(RUNNER.invoke(app, [*args, "--seed", "3", "--unique-only", "--json"]).output)
    assert len(rows) == 4 and all(row["unique"] for row in rows)
    assert all(row["template"] == "before" for row in rows)
    text = RUNNER.invoke(app, [*args, "--seed", "3"]).output
    assert "medium/" in text and "pi1: " in text


def test_bench_ground_truth_prints_a_table_of_medians() -> None:
    result = RUNNER.invoke(app, ["bench", "ground-truth", "--repeats", "1", "--samples", "1"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "| scenario | task | median ms | min ms | max ms | detail |"
    assert any(line.startswith("| city | mission ground truth: example_1 |") for line in lines)
    assert "| kitchen | reachability on the true map |" in result.output
