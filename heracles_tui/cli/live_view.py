"""``--foxglove [HOST:]PORT`` and ``--mcap FILE``: a session's Foxglove view (docs/foxglove.md).

On ``heracles run`` the view follows the live run: the run's publisher is one more
subscriber of the driver (:class:`~core.foxglove.live.RunObserver`), whichever front end
drives it, and the recording is finished and kept however the run ends. On ``heracles
replay`` a recorded session plays to the live server once a viewer subscribes. The address
and the recording's folder are checked before anything loads.
"""

from __future__ import annotations

import ipaddress
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

if TYPE_CHECKING:
    from core.foxglove.request import ViewRequest
    from core.foxglove.server import LiveServer
    from core.operation.driver import MissionSession
    from core.operation.timeline import Timeline
    from core.simulation.snapshot import WorldPicture

FoxgloveOption = Annotated[
    str | None,
    typer.Option(
        "--foxglove",
        metavar="[HOST:]PORT",
        help="Serve a live view to the Foxglove app at ws://HOST:PORT (HOST: 127.0.0.1 unless "
        "given; docs/foxglove.md).",
    ),
]


def view_request(foxglove: str | None, mcap: Path | None) -> ViewRequest:
    """The view ``--foxglove`` and ``--mcap`` ask for, refused with a sentence when the
    address cannot be listened on or the file cannot be written; a warning for an address
    beyond this machine."""
    from core import atomic_file
    from core.foxglove.request import ViewRequest
    from heracles_tui.cli.address import listen_address

    live = None
    if foxglove is not None:
        host, port, address = listen_address(foxglove, "--foxglove")
        if not ipaddress.ip_address(address).is_loopback:
            typer.echo(
                f"heracles: warning: the live view listens on {address}, beyond this machine, "
                "and Foxglove's WebSocket protocol has no password: anyone who can reach port "
                f"{port} sees the run (the world, the mission, its prediction sets). Listen on "
                "127.0.0.1 and forward the port over SSH instead (docs/foxglove.md), unless "
                "the network is yours.",
                err=True,
            )
        live = (host, port)
    if mcap is not None:
        atomic_file.check_folder(mcap, "recording")
    return ViewRequest(live, mcap)


@contextmanager
def watched(session: MissionSession, request: ViewRequest) -> Iterator[MissionSession]:
    """``session`` followed by the view ``request`` asks for (as it is, for no view), for
    the block; the server stops and the recording is kept when the block ends, however."""
    if not request:
        yield session
        return
    from core.foxglove.live import RunObserver
    from core.foxglove.view import opened_view
    from core.session_header import STARTED_FORMAT

    config = session.config
    metadata = {
        "log": session.log.name,
        "scenario": config.scenario.name,
        "mission": config.mission.id,
        "formula": config.mission.formula,
        "planner": str(config.planner),
        "model": session.scorer.model,
        "started": time.strftime(STARTED_FORMAT),
    }
    with opened_view(request, metadata, keep=True) as view:
        if view.server is not None:
            _announce(view.server)
        if request.mcap is not None:
            typer.echo(f"Recording to {request.mcap} (written when the run ends).", err=True)
        yield replace(session, observers=(*session.observers, RunObserver(view)))


def play_live(
    timeline: Timeline, pictures: Iterator[WorldPicture], live: tuple[str, int], speed: float
) -> None:
    """Play the recorded session (with the world's ``pictures``) to a live server on
    ``live`` (host, port), once a viewer subscribes, ``speed`` times as fast as recorded;
    return when the last viewer leaves."""
    from foxglove import Context

    from core.foxglove.live import play
    from core.foxglove.publisher import SessionChannels, SessionPublisher
    from core.foxglove.recording import recorded_happenings, start_time
    from core.foxglove.server import LiveServer

    context = Context()
    publisher = SessionPublisher(SessionChannels.on(context))
    server = LiveServer(context, *live)
    server.on_subscribe(publisher.repeat)
    try:
        _announce(server)
        typer.echo("The session plays once a viewer subscribes; Ctrl-C stops.", err=True)
        server.wait_for_viewer()
        start = start_time(timeline.header.started)
        happenings = recorded_happenings(timeline.events, pictures, start)
        play(happenings, publisher, speed)
        typer.echo(
            f"Played {timeline.size} events; the server stops when the last viewer leaves "
            "(Ctrl-C stops it now).",
            err=True,
        )
        server.wait_for_no_viewer()
    finally:
        server.stop()


def _announce(server: LiveServer) -> None:
    """Say on stderr where the live view is served."""
    typer.echo(
        f"Live view: {server.url} (in the Foxglove app: Open connection, Foxglove WebSocket).",
        err=True,
    )
