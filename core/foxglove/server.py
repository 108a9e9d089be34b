"""The live view: Foxglove's WebSocket server, serving what is logged on a context's channels
to every Foxglove app connected to it (``ws://HOST:PORT``).

The server speaks the Foxglove WebSocket protocol, subprotocol ``foxglove.sdk.v1`` in this
SDK (0.30; it refuses a client that offers only the older ``foxglove.websocket.v1``, while
the Foxglove app offers both). A viewer receives the messages logged after it subscribed to
a channel; :meth:`LiveServer.on_subscribe` lets the publisher send it the last one at once.
The protocol has no password, so anyone who can reach the port sees the run:
the command line warns of an address beyond loopback.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable

from foxglove import Context, start_server
from foxglove.websocket import ChannelView, Client, ServerListener

from core.errors import UserError

NAME = "heracles"
"""The name the server gives itself to its viewers."""
SDK_LOGGERS = ("foxglove", "tungstenite")
"""The Python loggers the SDK's native code logs to: its own, and its WebSocket library's."""


class _Viewers(ServerListener):
    """Counts the subscriptions the server's viewers hold, for those who wait on them, and
    tells the hooks the topic of each new one (in the server's thread)."""

    def __init__(self) -> None:
        self.changed = threading.Condition()
        self.subscriptions = 0
        self.hooks: list[Callable[[str], object]] = []

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        with self.changed:
            self.subscriptions += 1
            self.changed.notify_all()
        for hook in self.hooks:
            hook(channel.topic)

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        with self.changed:
            self.subscriptions -= 1
            self.changed.notify_all()


class LiveServer:
    """Foxglove's WebSocket server on ``host:port`` (port 0: a free one), serving what is
    logged on ``context``; it listens from construction until :meth:`stop`.

    A port it cannot listen on is a :class:`UserError`. The SDK logs each viewer that leaves
    without closing its connection as an error; those lines say nothing about the run and
    would draw over the console, so the SDK's loggers are silenced.
    """

    def __init__(self, context: Context, host: str, port: int) -> None:
        for name in SDK_LOGGERS:
            logger = logging.getLogger(name)
            logger.propagate = False
            if not logger.handlers:
                logger.addHandler(logging.NullHandler())
        self.host = host
        self._context = context  # the server advertises no channel of a context let go of
        self._viewers = _Viewers()
        try:
            self._server = start_server(
                name=NAME, host=host, port=port, context=context, server_listener=self._viewers
            )
        except RuntimeError as error:
            raise UserError(
                f"{host}:{port}: the live view cannot listen there ({error}); choose another "
                "port, or port 0 for a free one."
            ) from None

    @property
    def port(self) -> int:
        """The port it listens on (the one chosen when it was asked for port 0)."""
        return self._server.port

    @property
    def url(self) -> str:
        """The address a Foxglove app opens a connection to, ``ws://HOST:PORT``."""
        return f"ws://{self.host}:{self.port}"

    def on_subscribe(self, hook: Callable[[str], object]) -> None:
        """Call ``hook`` with the topic of each channel a viewer subscribes to from now on,
        in the server's own thread (to send a late viewer the last message of a channel)."""
        self._viewers.hooks.append(hook)

    def wait_for_viewer(self, subscriptions: int = 1) -> None:
        """Return once the viewers hold ``subscriptions`` subscriptions to channels, by
        default once one viewer subscribed to one (Ctrl-C stops the wait)."""
        self._wait(lambda: self._viewers.subscriptions >= subscriptions)

    def wait_for_no_viewer(self) -> None:
        """Return once no viewer is subscribed to any channel (Ctrl-C stops the wait)."""
        self._wait(lambda: self._viewers.subscriptions <= 0)

    def _wait(self, done: Callable[[], bool]) -> None:
        with self._viewers.changed:
            while not done():
                # A timed wait, so that the main thread sees a Ctrl-C at once.
                self._viewers.changed.wait(0.25)

    def stop(self) -> None:
        """Stop listening; the viewers are disconnected."""
        self._server.stop()
