"""``heracles bench``: benchmarks that print figures; the logic lives in ``benchmarks/``."""

from __future__ import annotations

import dataclasses
import json

import typer

from benchmarks.world import measure as measure_world
from benchmarks.world import render as render_world

bench_app = typer.Typer(
    name="bench", help="Benchmarks (medians over repeats).", no_args_is_help=True
)

AS_JSON = typer.Option(False, "--json", help="Print JSON instead of a table.")
REPEATS = typer.Option(3, "--repeats", min=1, help="Runs of each whole plan.")
SCANS = typer.Option(36, "--scans", min=1, help="Depth scans timed per scenario.")


@bench_app.command("world")
def world_bench(as_json: bool = AS_JSON, repeats: int = REPEATS, scans: int = SCANS) -> None:
    """Depth scan, map integration, "go to" and whole-plan times in the kitchen and city."""
    rows = measure_world(repeats=repeats, scans=scans)
    if as_json:
        typer.echo(json.dumps([dataclasses.asdict(row) for row in rows]))
        return
    typer.echo(render_world(rows))
