"""``heracles sessions [--dir DIR] [--json]``: the session logs in the state folder, newest
first, each with its mission, progress and whether ``heracles run --resume`` continues it.

A thin shell over :mod:`core.session_list`. The text is one line a log, the path last and
whole so that it can be copied, and a damaged or unresumable log's reason indented under it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from core.terminal_text import printable

if TYPE_CHECKING:
    from core.session_list import SessionSummary

COLUMNS = ("started", "scenario", "mission", "steps", "help", "state", "log")


def sessions(
    folder: Annotated[
        Path | None,
        typer.Option(
            "--dir",
            metavar="DIR",
            help="The folder of session logs (default: the state folder runs write to, "
            "$XDG_STATE_HOME/heracles/sessions or ~/.local/state/heracles/sessions).",
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of text.")] = False,
) -> None:
    """List session logs, newest first: scenario, mission, start, steps, help requests and
    whether the run finished or can be resumed."""
    from core.session_list import list_sessions
    from core.session_log import sessions_folder

    found = list_sessions(folder)
    if as_json:
        typer.echo(json.dumps([_json(summary) for summary in found], indent=2))
        return
    if not found:
        typer.echo(f"No session logs in {printable(str(folder or sessions_folder()))}.")
        return
    rows = [COLUMNS, *(_cells(summary) for summary in found)]
    notes = ["", *(summary.note for summary in found)]
    widths = [max(len(row[i]) for row in rows) for i in range(len(COLUMNS) - 1)]
    for row, note in zip(rows, notes, strict=True):
        cells = [cell.ljust(width) for cell, width in zip(row[:-1], widths, strict=True)]
        typer.echo("  ".join([*cells, row[-1]]))
        if note:
            typer.echo(f"    {printable(note)}")


def _cells(summary: SessionSummary) -> tuple[str, ...]:
    """A log's row as text, a dash where the log cannot tell."""

    def shown(value: object) -> str:
        return "-" if value is None else printable(str(value))

    return (
        shown(summary.started),
        shown(summary.scenario),
        shown(summary.mission),
        shown(summary.steps),
        shown(summary.help_requests),
        summary.state.value,
        printable(str(summary.path)),
    )


def _json(summary: SessionSummary) -> dict[str, object]:
    return {
        "path": str(summary.path),
        "state": summary.state.value,
        "scenario": summary.scenario,
        "mission": summary.mission,
        "started": summary.started,
        "steps": summary.steps,
        "help_requests": summary.help_requests,
        "note": summary.note,
    }
