"""``heracles replay LOG``: step through a recorded session on the operator screen.

No model is loaded; the map of a session in the physical world is rebuilt from the log.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def replay(
    log: Annotated[Path, typer.Argument(help="A session log written by heracles run.")],
    scenario: Annotated[
        Path | None,
        typer.Option(
            "--scenario",
            help="The scenario file the session ran in, for its map (default: the shipped "
            "scenario the log names).",
        ),
    ] = None,
) -> None:
    """Replay a session log on the operator screen: → ← one event, n p one decision."""
    from core.world.quiet import terminal_reserved
    from heracles_tui.replay_app import replay_app

    app = replay_app(log, scenario)
    with terminal_reserved():
        app.run()
