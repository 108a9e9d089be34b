"""``heracles sessions``: one line a log with its state, a damaged log's reason under it."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from heracles_tui.cli import app
from tests.planner.replayed import cut_short

RUNNER = CliRunner()


@pytest.fixture
def folder(example_1_log: Path, tmp_path: Path) -> Path:
    """A finished log, one cut off mid-line and a damaged one."""
    shutil.copy(example_1_log, tmp_path / "finished.jsonl")
    cut_short(example_1_log, tmp_path / "killed.jsonl", 12, partial=20)
    (tmp_path / "damaged.jsonl").write_text('{"type": "header"}\nnot json\n{"type": "x"}\n')
    return tmp_path


def test_the_listing_has_a_line_per_log_and_the_reason_a_log_is_damaged(folder: Path) -> None:
    result = RUNNER.invoke(app, ["sessions", "--dir", str(folder)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0].split() == ["started", "scenario", "mission", "steps", "help", "state", "log"]
    rows = {line.split()[-1]: line.split() for line in lines[1:] if str(folder) in line}
    assert rows[str(folder / "finished.jsonl")][1:3] == ["city", "example_1"]
    assert rows[str(folder / "finished.jsonl")][-2] == "finished"
    assert rows[str(folder / "killed.jsonl")][-2] == "resumable"
    assert rows[str(folder / "damaged.jsonl")][-2:] == ["damaged", str(folder / "damaged.jsonl")]
    damaged = lines.index(next(line for line in lines if line.endswith("damaged.jsonl")))
    assert lines[damaged + 1].startswith("    line 2: not a JSON object")
    assert "its last line was cut off" in result.output


def test_json_output_has_every_field(folder: Path) -> None:
    result = RUNNER.invoke(app, ["sessions", "--dir", str(folder), "--json"])
    assert result.exit_code == 0, result.output
    rows = {Path(row["path"]).name: row for row in json.loads(result.output)}
    assert set(rows) == {"finished.jsonl", "killed.jsonl", "damaged.jsonl"}
    finished = rows["finished.jsonl"]
    assert finished["state"] == "finished" and finished["mission"] == "example_1"
    assert finished["steps"] > 0 and finished["help_requests"] > 0
    assert rows["damaged.jsonl"]["state"] == "damaged" and rows["damaged.jsonl"]["steps"] is None


def test_an_empty_folder_says_so_and_a_missing_one_is_named(tmp_path: Path) -> None:
    result = RUNNER.invoke(app, ["sessions", "--dir", str(tmp_path)])
    assert result.exit_code == 0 and result.output == f"No session logs in {tmp_path}.\n"
    assert RUNNER.invoke(app, ["sessions", "--dir", str(tmp_path), "--json"]).output == "[]\n"
    missing = RUNNER.invoke(app, ["sessions", "--dir", str(tmp_path / "nope")])
    assert "no such folder" in str(missing.exception)
