"""``heracles world``: build a scenario's physical world and picture the robot's map of it."""

from __future__ import annotations

from pathlib import Path

import typer

from heracles_tui.cli.options import ScenarioArgument

SNAPSHOT = typer.Option(
    ..., "--snapshot", help="Write a top-down PNG of the world and the robot's map here."
)
EXPLORE = typer.Option(False, "--explore", help="Drive to every location first, so the map grows.")


def world(scenario: ScenarioArgument, snapshot: Path = SNAPSHOT, explore: bool = EXPLORE) -> None:
    """Simulate a scenario headless and draw locations, objects, obstacles, robot and map."""
    # Imported here: the physics and mapping libraries take a second to load.
    from core.scenario.loader import load
    from core.simulation.grid import FREE, OCCUPIED, UNKNOWN
    from core.simulation.physical import PhysicalWorld
    from core.simulation.snapshot import check_snapshot_path, draw_png
    from core.world.outcome import Blocked

    check_snapshot_path(snapshot)
    with PhysicalWorld(load(scenario)) as physical:
        if explore:
            for location, result in physical.explore():
                verdict = f"blocked: {result.reason}" if isinstance(result, Blocked) else "reached"
                typer.echo(f"go to {location}: {verdict}")
        picture = physical.picture()
    draw_png(picture, snapshot)
    cells = picture.grid.cells
    states = {"free": FREE, "occupied": OCCUPIED, "unknown": UNKNOWN}
    share = {name: 100.0 * float((cells == value).mean()) for name, value in states.items()}
    typer.echo(
        f"wrote {snapshot}: {picture.scans} depth scans; map "
        + ", ".join(f"{value:.0f}% {name}" for name, value in share.items())
    )
