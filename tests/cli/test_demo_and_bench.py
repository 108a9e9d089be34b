"""``heracles demo`` (the ``make run`` job for now) and ``heracles bench ltl`` run and report."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from core.ltl.examples import SHAPES
from heracles_tui.cli import app

runner = CliRunner()


def test_the_demo_walks_through_example_1() -> None:
    result = runner.invoke(app, ["demo"])
    assert result.exit_code == 0, result.output
    for step in ("deliver fire hydrant 1 to location B", "Sigma_unsafe", "Sigma_unc", "yes"):
        assert step in result.stdout


def test_the_ltl_benchmark_reports_medians_for_every_shape() -> None:
    result = runner.invoke(app, ["bench", "ltl", "--json", "--repeats", "1", "--queries", "5"])
    assert result.exit_code == 0, result.output
    document = json.loads(result.stdout)
    assert document["spot"] is True
    rows = document["formulas"]
    assert [row["formula"] for row in rows] == [shape.formula for shape in SHAPES]
    for row in rows:
        assert row["build"] > 0 and row["query"] > 0 and row["spot"] > 0
        assert row["states"] >= row["spot_states"]


def test_the_ltl_benchmark_table() -> None:
    result = runner.invoke(app, ["bench", "ltl", "--repeats", "1", "--queries", "5"])
    assert result.exit_code == 0, result.output
    assert "sequence of 6" in result.stdout
    assert "÷paper" in result.stdout


def test_the_ltl_benchmark_builds_wide_conjunctions_next_to_spot() -> None:
    """Issue 15: ``rows`` holds ours and Spot's build times, shapes then F a0 & ... & F a5."""
    arguments = ["bench", "ltl", "--json", "--repeats", "1", "--queries", "5", "--wide", "6"]
    result = runner.invoke(app, [*arguments, "--wide-repeats", "1"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["rows"]
    assert [row["formula"] for row in rows[:-1]] == [shape.formula for shape in SHAPES]
    widest = rows[-1]
    assert widest["formula"] == " & ".join(f"F a{i}" for i in range(6))
    assert (widest["atoms"], widest["states"], widest["spot_states"]) == (6, 64, 64)
    for row in rows:
        assert {"formula", "atoms", "states", "ours_s", "spot_s"} <= set(row)
        assert row["ours_s"] > 0 and row["spot_s"] > 0
