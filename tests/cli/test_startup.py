"""Start-up (issue 15): commands that load no model import no model, physics or plotting stack.

Each command runs in a fresh interpreter, as a user starts it, under ``python -X importtime``,
which lists every module imported; no timing is asserted (``heracles bench startup`` prints
the times).
"""

from __future__ import annotations

import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from heracles_bench import startup
from heracles_tui.cli import COMMANDS, app, load_command

HEAVY = ("torch", "transformers", "pybullet", "open3d", "matplotlib")
"""Needed only by the commands that load a model, run the physics or draw."""

FAST = ("numpy", "networkx", "pydantic")
"""Not needed to print help or a DFA either; each costs a good part of the 0.3 s budget
(pydantic comes with typer 0.29's argument parsing, hence the pin in pyproject.toml)."""

runner = CliRunner()
ENTRY = "from heracles_tui.cli import main; main()"


def _imported(*arguments: str) -> set[str]:
    result = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", ENTRY, *arguments],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    return {
        line.rsplit("|", 1)[1].strip().split(".")[0]
        for line in result.stderr.splitlines()
        if line.startswith("import time:")
    }


@pytest.mark.parametrize(
    "arguments",
    [
        ("--help",),
        ("ltl", "dfa", "F a"),
        ("ltl", "dfa", "F a & F b", "--json"),
        ("ltl", "next", "F a & F b"),
        *((name, "--help") for name in ("run", "scenario", "world", "bench", "replay")),
    ],
)
def test_help_and_a_dfa_import_nothing_heavy(arguments: tuple[str, ...]) -> None:
    imported = _imported(*arguments)
    assert "core" in imported
    assert not imported & set(HEAVY + FAST), f"heracles {' '.join(arguments)}"


def test_the_help_listing_summarises_each_command_as_its_own_help_does() -> None:
    for name, command in COMMANDS.items():
        real = load_command(name)
        text = inspect.cleandoc(real.short_help or real.help or "").split("\n\n")[0]
        assert command.summary == text.replace("\n", " "), name


def test_the_missions_help_names_every_distribution() -> None:
    from core.truth.distributions import DISTRIBUTIONS

    result = runner.invoke(app, ["scenario", "missions", "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert all(name in result.stdout for name in DISTRIBUTIONS)


def test_every_command_is_listed_and_runs() -> None:
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0, result.output
    for name in COMMANDS:
        assert name in result.stdout
    assert runner.invoke(app, ["ltl", "dfa", "F a"]).exit_code == 0


def test_a_mistyped_command_gets_a_suggestion() -> None:
    result = runner.invoke(app, ["lt"])
    assert result.exit_code == 2
    assert "Did you mean 'ltl'?" in result.output


def test_the_startup_benchmark_times_each_command_and_names_its_heavy_imports() -> None:
    rows = startup.measure(1, (("--help",), ("scenario", "validate", "kitchen")))
    assert [row.command for row in rows] == [
        "heracles --help",
        "heracles scenario validate kitchen",
    ]
    assert all(row.wall_s > 0 and row.cpu_s >= 0 for row in rows)
    assert rows[0].heavy == ()
    assert "pydantic" in rows[1].heavy, "a scenario is read with the scenario model"


def _parse_in_fresh_process(cache_home: str) -> str:
    result = subprocess.run(
        [
            sys.executable,
            "-c",
            "from core.ltl.parser import parse; from core.ltl.printer import to_string;"
            " print(to_string(parse('F a & (!a U b)')))",
        ],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "XDG_CACHE_HOME": cache_home},
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert not result.stderr
    return result.stdout


def test_the_ltl_parser_keeps_its_tables_and_survives_a_damaged_cache(tmp_path: Path) -> None:
    """The first command line writes the parser's tables to the cache directory, a later one
    reads them, and a damaged cache file or a cache directory that cannot be made only costs
    the rebuild, never a wrong parse or an error (lark checks the file against a digest of
    the grammar)."""
    expected = _parse_in_fresh_process(str(tmp_path))
    (cache,) = (tmp_path / "heracles").glob("ltl-parser-*.cache")
    written = cache.read_bytes()
    assert _parse_in_fresh_process(str(tmp_path)) == expected
    for damage in (b"", b"not a digest\n" + written[40:], written[: len(written) // 2]):
        cache.write_bytes(damage)
        assert _parse_in_fresh_process(str(tmp_path)) == expected
    blocked = tmp_path / "not-a-directory"
    blocked.write_text("a file where the cache directory would go\n")
    assert _parse_in_fresh_process(str(blocked)) == expected
