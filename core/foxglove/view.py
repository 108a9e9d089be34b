"""Where a session's Foxglove view goes: a live server, an MCAP file, or both, opened for a
block and closed with it however it ends."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import AbstractContextManager, ExitStack, contextmanager
from dataclasses import dataclass

from foxglove import Context

from core.foxglove.publisher import SessionChannels
from core.foxglove.recording import mcap_recording
from core.foxglove.request import ViewRequest
from core.foxglove.server import LiveServer


@dataclass(frozen=True, slots=True)
class OpenView:
    """The sinks while they are open, each on channels of its own context: a viewer who
    subscribes late to the live server is sent the last message of a channel again, which
    the recording must not hold twice."""

    server: LiveServer | None
    live: SessionChannels | None
    """The channels the live server serves; None without one."""
    recording: SessionChannels | None
    """The channels the MCAP file records; None without one."""


@contextmanager
def opened_view(
    request: ViewRequest, metadata: dict[str, str], *, keep: bool = False
) -> Iterator[OpenView]:
    """The sinks ``request`` asks for, for the block: the server stops when the block ends,
    and the recording (whose ``session`` metadata is ``metadata``) is finished and moved to
    its path. A block that raises leaves the path as it was, unless ``keep``: then the
    recording of what was logged until then is finished and kept (a live run stopped by
    Ctrl-C, a quit or an error), and the exception goes on."""
    # Each context is held until the block ends: once Python lets go of a context, the SDK's
    # server no longer advertises its channels.
    live_context, recording_context = Context(), Context()
    with ExitStack() as stack:
        server = live = recorded = None
        if request.live is not None:
            live = SessionChannels.on(live_context)
            server = LiveServer(live_context, *request.live)
            stack.callback(server.stop)
        if request.mcap is not None:
            recorded = SessionChannels.on(recording_context)
            recording = mcap_recording(request.mcap, recording_context, metadata)
            stack.enter_context(_finished_anyway(recording) if keep else recording)
        yield OpenView(server, live, recorded)


@contextmanager
def _finished_anyway(recording: AbstractContextManager[None]) -> Iterator[None]:
    """``recording`` around the block, ended as a block that went well even when it raised,
    so that what was logged is kept; then the block's exception goes on."""
    failure: BaseException | None = None
    with recording:
        try:
            yield
        except BaseException as error:  # any end of a run keeps its recording
            failure = error
    if failure is not None:
        raise failure
