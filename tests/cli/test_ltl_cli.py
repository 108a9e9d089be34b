"""The ``heracles ltl`` contract (issue 2): JSON keys and values, tables, and bad input.

Run both through typer's runner (fast, in process) and as the installed console script, which
is what other tools call: bad input must exit 2 with one message on stderr, no traceback.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from core.ltl.dfa import MAX_APS, MAX_STATES
from core.ltl.examples import EXAMPLE_1
from core.ltl.parser import parse
from heracles_tui.cli import app
from tests.ltl.automata import guard_holds, letters

HERACLES = Path(sys.executable).with_name("heracles")
runner = CliRunner()


def _json(*args: str) -> Any:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_dfa_json_of_eventually() -> None:
    assert _json("ltl", "dfa", "F a") == {
        "formula": "F a",
        "aps": ["a"],
        "states": ["0", "1"],
        "initial": "0",
        "accepting": ["1"],
        "transitions": [
            {"source": "0", "target": "0", "guard": "!a"},
            {"source": "0", "target": "1", "guard": "a"},
            {"source": "1", "target": "1", "guard": "true"},
        ],
    }


def test_dfa_json_guards_parse_and_split_every_letter() -> None:
    document = _json("ltl", "dfa", "F pi4&(!pi4 U (pi1||pi2||pi3))")
    assert document["formula"] == "F pi4 & (!pi4 U (pi1 | pi2 | pi3))"
    assert document["aps"] == ["pi4", "pi1", "pi2", "pi3"]
    transitions = document["transitions"]
    for state in document["states"]:
        out = [parse(t["guard"]) for t in transitions if t["source"] == state]
        for letter in letters(["pi1", "pi2", "pi3", "pi4"]):
            assert sum(guard_holds(guard, letter) for guard in out) == 1


def test_quoted_atoms_stay_quoted_in_guards() -> None:
    document = _json("ltl", "dfa", 'F "deliver the coke"')
    assert document["aps"] == ["deliver the coke"]
    guards = {t["guard"] for t in document["transitions"]}
    assert guards == {'!"deliver the coke"', '"deliver the coke"', "true"}


def test_next_at_the_start_of_the_papers_example() -> None:
    assert _json("ltl", "next", EXAMPLE_1) == {
        "state": "0",
        "accepting": False,
        "next": "pi1",
        "unsafe": ["pi4"],
        "candidates": ["pi1", "pi2", "pi3"],
        "distance": 2,
    }


def test_next_with_an_uncertain_cone() -> None:
    document = _json("ltl", "next", EXAMPLE_1, "--unc", "pi1")
    assert (document["next"], document["candidates"]) == ("pi2", ["pi2", "pi3"])


def test_next_after_a_trace_with_an_idle_step() -> None:
    document = _json("ltl", "next", EXAMPLE_1, "--trace", "", "--trace", "pi2")
    assert document == {
        "state": "1",
        "accepting": False,
        "next": "pi4",
        "unsafe": [],
        "candidates": ["pi4"],
        "distance": 1,
    }
    done = _json("ltl", "next", EXAMPLE_1, "--trace", "pi3, pi4")
    assert (done["accepting"], done["next"], done["distance"]) == (True, None, 0)


def test_trace_letters_may_name_quoted_atoms_with_commas() -> None:
    mission = 'F "pick up cone 1, then cone 2" & F b'
    document = _json("ltl", "next", mission, "--trace", '"pick up cone 1, then cone 2",b')
    assert document["accepting"] is True


def test_tables_without_json() -> None:
    table = runner.invoke(app, ["ltl", "dfa", EXAMPLE_1])
    assert table.exit_code == 0
    assert "residual" in table.stdout
    assert "!pi4 & (pi1 | pi2 | pi3)" in table.stdout
    answer = runner.invoke(app, ["ltl", "next", EXAMPLE_1, "--unc", "pi1"])
    assert answer.exit_code == 0
    assert "pi_next" in answer.stdout
    assert "pi2" in answer.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["ltl", "dfa", "F (a"], "Syntax error"),
        (["ltl", "dfa", "G a"], "not co-safe"),
        (["ltl", "next", "F a", "--trace", "b"], "Unknown atom `b` in --trace step 1"),
        (["ltl", "next", "F a", "--unc", "b"], "Unknown atom `b` in --unc"),
        (["ltl", "dfa", "F a & F b & F c", "--max-states", "3"], "more than 3 states"),
        (["ltl", "next", "F a & F b", "--max-aps", "1"], "2 distinct atoms"),
    ],
)
def test_bad_input_is_a_user_error(args: list[str], message: str) -> None:
    result = runner.invoke(app, args)
    assert isinstance(result.exception, UserError)
    assert message in result.exception.message


@pytest.mark.parametrize(
    ("option", "value"), [("--max-aps", str(MAX_APS + 1)), ("--max-states", str(MAX_STATES + 1))]
)
def test_the_bounds_have_upper_bounds_themselves(option: str, value: str) -> None:
    result = runner.invoke(app, ["ltl", "dfa", "F a", option, value])
    assert result.exit_code == 2
    assert f"Invalid value for '{option}': {value} is not in the range" in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["ltl", "dfa", "F (a", "--json"], "Syntax error"),
        (["ltl", "next", "G a", "--json"], "not co-safe"),
        (["ltl", "next", "F a", "--trace", "a", "--trace", "c,a", "--json"], "step 2"),
        (["ltl", "next", "F a", "--unc", "z"], "Unknown atom `z`"),
        (["ltl", "dfa", "F a & F b & F c", "--max-states", "3"], "--max-states"),
    ],
)
def test_the_console_script_exits_2_with_one_message(args: list[str], message: str) -> None:
    result = subprocess.run([HERACLES, *args], capture_output=True, text=True, check=False)
    assert result.returncode == 2
    assert result.stdout == ""
    assert result.stderr.startswith("heracles: ")
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_the_console_script_prints_the_contract_json() -> None:
    command = [HERACLES, "ltl", "next", EXAMPLE_1, "--trace", "pi1", "--json"]
    result = subprocess.run(command, capture_output=True, text=True, check=True)
    assert json.loads(result.stdout)["next"] == "pi4"


def test_atoms_that_look_like_rich_markup_are_printed_as_written() -> None:
    table = runner.invoke(app, ["ltl", "dfa", 'F "[/x]" & F "[red]y"'])
    assert table.exit_code == 0, table.output
    assert '"[/x]"' in table.stdout and '"[red]y"' in table.stdout
    answer = runner.invoke(app, ["ltl", "next", 'F "[/b]"'])
    assert answer.exit_code == 0, answer.output
    assert '"[/b]"' in answer.stdout


@pytest.mark.parametrize(
    "formula", ['F "a\x1b[2Jb"', "F a\x9b31m", 'F "\u202eevil"', 'F "\x1b]0;title\x07"']
)
def test_the_console_script_never_echoes_a_control_character(formula: str) -> None:
    result = subprocess.run(
        [HERACLES, "ltl", "dfa", formula], capture_output=True, text=True, check=False
    )
    assert result.returncode == 2
    assert "is a bug" not in result.stderr
    assert all(char.isprintable() or char == "\n" for char in result.stderr)
