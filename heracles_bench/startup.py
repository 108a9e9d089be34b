"""How long ``heracles`` takes to start: each command in a fresh interpreter, as a user runs it.

For each command line in :data:`COMMANDS` it reports the median wall-clock and CPU time
(user + system of the child process) over ``repeats`` runs, and which of the heavy
libraries (:data:`HEAVY`) the command imported, read from ``python -X importtime``. The
commands load no model. On a busy machine the wall time is mostly waiting for a core; the
CPU time is inflated less.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass

COMMANDS: tuple[tuple[str, ...], ...] = (
    ("--help",),
    ("--version",),
    ("ltl", "dfa", "F a"),
    ("ltl", "dfa", "F a", "--json"),
    ("ltl", "next", "F a & F b", "--trace", "a"),
    ("ltl", "--help"),
    ("bench", "--help"),
    ("scenario", "--help"),
    ("run", "--help"),
    ("world", "--help"),
    ("demo",),
    ("scenario", "validate", "kitchen"),
)
"""Command lines (after ``heracles``) that need no model; the last reads a scenario file."""

HEAVY = (
    "torch",
    "transformers",
    "pybullet",
    "open3d",
    "matplotlib",
    "numpy",
    "networkx",
    "pydantic",
)
"""Libraries that cost a noticeable part of a second to import."""

_ENTRY = "from heracles_tui.cli import main; main()"


@dataclass(frozen=True, slots=True)
class StartupFigures:
    """Medians over the runs of one command line, in seconds."""

    command: str
    wall_s: float
    cpu_s: float
    heavy: tuple[str, ...]


def measure(
    repeats: int = 5, commands: tuple[tuple[str, ...], ...] = COMMANDS
) -> list[StartupFigures]:
    """The figures of every command line in ``commands``."""
    return [_measure(arguments, repeats) for arguments in commands]


def imported(arguments: tuple[str, ...]) -> frozenset[str]:
    """The top-level packages that ``heracles ARGUMENTS`` imports."""
    result = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", _ENTRY, *arguments],
        capture_output=True,
        text=True,
        check=False,
        env=_environment(),
    )
    names = (
        line.rsplit("|", 1)[1].strip()
        for line in result.stderr.splitlines()
        if line.startswith("import time:")
    )
    return frozenset(name.split(".")[0] for name in names)


def _measure(arguments: tuple[str, ...], repeats: int) -> StartupFigures:
    walls, cpus = [], []
    for _ in range(repeats):
        before = os.times()
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", _ENTRY, *arguments],
            capture_output=True,
            check=False,
            env=_environment(),
        )
        walls.append(time.perf_counter() - start)
        after = os.times()
        cpus.append(
            after.children_user
            - before.children_user
            + after.children_system
            - before.children_system
        )
    loaded = imported(arguments)
    return StartupFigures(
        command="heracles " + " ".join(_quote(a) for a in arguments),
        wall_s=statistics.median(walls),
        cpu_s=statistics.median(cpus),
        heavy=tuple(name for name in HEAVY if name in loaded),
    )


def _environment() -> dict[str, str]:
    """This process's environment with a fixed terminal width, so help pages do not differ."""
    return {**os.environ, "COLUMNS": "100"}


def _quote(argument: str) -> str:
    return f"'{argument}'" if " " in argument else argument
