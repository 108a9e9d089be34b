"""The acceptor: one thread takes connections and reads their request line and headers with
a selector, so a client that drips its headers or sends nothing holds no thread; a connection
whose headers are complete goes to the worker pool. Over the connection cap, over the header
size or past the read time, a connection is answered here and read away for a moment, so
that closing it does not reset it before the client has read the answer."""

from __future__ import annotations

import contextlib
import json
import selectors
import socket
import threading
import time
from dataclasses import dataclass, field
from http import HTTPStatus
from typing import Any, Literal

from core.llm.serve.errors import (
    RequestError,
    error_body,
    error_headers,
    request_timeout,
    server_busy,
)
from core.llm.serve.limits import Limits
from core.llm.serve.workers import Job, WorkerPool

_LINGER_SECONDS = 1.0
"""How long a refused connection is still read (and its input thrown away) after the answer,
so that closing it does not reset it before the client has read the answer."""
_LINGERING = 256
"""Refused connections lingering at once; past this a refused connection is closed at once."""

_Tag = Literal["listen", "wake", "pending", "closing"]


class Acceptor:
    """Takes the connections of ``listener`` (a listening, non-blocking socket) in the thread
    that calls :meth:`run`, within ``limits``, and hands them to ``pool``."""

    def __init__(self, listener: socket.socket, limits: Limits, pool: WorkerPool) -> None:
        self._listener, self._limits, self._pool = listener, limits, pool
        self._wake_in, self._wake_out = socket.socketpair()
        self._wake_in.setblocking(False)

    def run(self, stop: threading.Event, poll_interval: float) -> None:
        """Accept and read connections until ``stop`` is set (and :meth:`wake` called); then
        close the connections not yet with a worker."""
        with selectors.DefaultSelector() as selector:
            connections = _Connections(selector, self._listener, self._limits, self._pool)
            try:
                selector.register(self._listener, selectors.EVENT_READ, "listen")
                selector.register(self._wake_in, selectors.EVENT_READ, "wake")
                while not stop.is_set():
                    for key, _ in selector.select(connections.timeout(poll_interval)):
                        tag: _Tag = key.data
                        connection = key.fileobj
                        assert isinstance(connection, socket.socket)
                        if tag == "listen":
                            connections.accept()
                        elif tag == "wake":
                            self._drain_wake()
                        elif tag == "pending":
                            connections.read_headers(connection)
                        else:
                            connections.read_away(connection)
                    connections.expire()
            finally:
                connections.close()

    def wake(self) -> None:
        """Make :meth:`run` look at its stop event now."""
        with contextlib.suppress(OSError):
            self._wake_out.send(b"x")

    def close(self) -> None:
        """Close the sockets :meth:`wake` uses."""
        self._wake_in.close()
        self._wake_out.close()

    def _drain_wake(self) -> None:
        try:
            while self._wake_in.recv(64):
                pass
        except OSError:
            pass


@dataclass(slots=True)
class _Pending:
    """A connection whose request line and headers are still arriving."""

    address: Any
    deadline: float
    data: bytearray = field(default_factory=bytearray)


class _Connections:
    """The connections one :meth:`Acceptor.run` holds: those whose headers are arriving
    (each with a slot of the pool) and refused ones lingering until a time."""

    def __init__(
        self,
        selector: selectors.BaseSelector,
        listener: socket.socket,
        limits: Limits,
        pool: WorkerPool,
    ) -> None:
        self._selector, self._listener, self._limits, self._pool = selector, listener, limits, pool
        self._pending: dict[socket.socket, _Pending] = {}
        self._closing: dict[socket.socket, float] = {}

    def timeout(self, poll_interval: float) -> float:
        """How long the selector may wait: until the next deadline, at most ``poll_interval``."""
        now = time.monotonic()
        soonest = min(
            [p.deadline for p in self._pending.values()] + list(self._closing.values()),
            default=now + poll_interval,
        )
        return max(0.0, min(poll_interval, soonest - now))

    def accept(self) -> None:
        """Take the connections the kernel holds: each gets a slot, or 503 at once."""
        for _ in range(64):
            try:
                connection, address = self._listener.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # out of file descriptors: let the backlog hold the rest a while
                time.sleep(0.05)
                return
            connection.setblocking(False)
            if self._pool.reserve():
                deadline = time.monotonic() + self._limits.read_seconds
                self._pending[connection] = _Pending(address, deadline)
                self._selector.register(connection, selectors.EVENT_READ, "pending")
                continue
            busy = server_busy(
                f"The server has {self._limits.connections} connections open, its limit; "
                "retry shortly."
            )
            self._refuse(connection, busy, registered=False)

    def read_headers(self, connection: socket.socket) -> None:
        """Read what a connection sent; pass it to a worker once its headers are complete."""
        state = self._pending[connection]
        try:
            chunk = connection.recv(65536)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            chunk = b""
        if not chunk:
            self._selector.unregister(connection)
            del self._pending[connection]
            connection.close()
            self._pool.release()
            return
        state.data += chunk
        end = _header_end(state.data)
        if (end or len(state.data)) > self._limits.header_bytes:
            del self._pending[connection]
            self._pool.release()
            too_long = RequestError(
                f"The request line and headers are over {self._limits.header_bytes} bytes.",
                431,
                code="request_header_fields_too_large",
            )
            self._refuse(connection, too_long)
            return
        if end is None:
            return
        self._selector.unregister(connection)
        del self._pending[connection]
        connection.setblocking(True)
        self._pool.hand(Job(connection, state.address, bytes(state.data), state.deadline))

    def read_away(self, connection: socket.socket) -> None:
        """Throw away what a refused connection sends; close it once the client has."""
        try:
            if connection.recv(65536):
                return
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            pass
        self._close_lingering(connection)

    def expire(self) -> None:
        """408 for connections whose headers did not arrive in time; close lingering ones."""
        now = time.monotonic()
        for connection in [c for c, at in self._closing.items() if at <= now]:
            self._close_lingering(connection)
        for connection in [c for c, p in self._pending.items() if p.deadline <= now]:
            del self._pending[connection]
            self._pool.release()
            self._refuse(connection, request_timeout(self._limits.read_seconds))

    def close(self) -> None:
        """Close every connection held and free the slots of those whose headers arrive."""
        for connection in [*self._pending, *self._closing]:
            connection.close()
        self._pool.release(len(self._pending))

    def _refuse(
        self, connection: socket.socket, error: RequestError, registered: bool = True
    ) -> None:
        """Answer ``error`` without a worker, then read the connection away for a moment so
        that the answer is not lost to a reset."""
        try:
            connection.send(_answer(error))
            connection.shutdown(socket.SHUT_WR)
        except OSError:
            pass
        if len(self._closing) >= _LINGERING:
            if registered:
                self._selector.unregister(connection)
            connection.close()
            return
        self._closing[connection] = time.monotonic() + _LINGER_SECONDS
        if registered:
            self._selector.modify(connection, selectors.EVENT_READ, "closing")
        else:
            self._selector.register(connection, selectors.EVENT_READ, "closing")

    def _close_lingering(self, connection: socket.socket) -> None:
        self._selector.unregister(connection)
        del self._closing[connection]
        connection.close()


def _answer(error: RequestError) -> bytes:
    """A whole HTTP/1.0 answer carrying ``error``."""
    data = json.dumps(error_body(error)).encode()
    lines = [
        f"HTTP/1.0 {error.status} {HTTPStatus(error.status).phrase}",
        "Content-Type: application/json",
        f"Content-Length: {len(data)}",
        "Connection: close",
        *(f"{name}: {value}" for name, value in error_headers(error).items()),
    ]
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + data


def _header_end(data: bytes | bytearray) -> int | None:
    """Where the request line and headers of ``data`` end (after the empty line), if they do."""
    ends = [at + len(mark) for mark in (b"\n\r\n", b"\n\n") if (at := data.find(mark)) >= 0]
    return min(ends) if ends else None
