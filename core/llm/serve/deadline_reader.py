"""A connection's bytes as a raw stream that ends in TimeoutError at a deadline."""

from __future__ import annotations

import io
import socket
import time
from typing import Any


class DeadlineReader(io.RawIOBase):
    """A connection's bytes: first those already read, then the socket's until a deadline
    (after it, reads raise TimeoutError), so no client holds a worker longer."""

    def __init__(self, connection: socket.socket, prefix: bytes, deadline: float) -> None:
        super().__init__()
        self._connection, self._prefix, self._deadline = connection, memoryview(prefix), deadline

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        view = memoryview(buffer).cast("B")
        if self._prefix:
            count = min(len(view), len(self._prefix))
            view[:count] = self._prefix[:count]
            self._prefix = self._prefix[count:]
            return count
        left = self._deadline - time.monotonic()
        if left <= 0:
            raise TimeoutError("the request did not arrive in time")
        self._connection.settimeout(left)
        return self._connection.recv_into(view)
