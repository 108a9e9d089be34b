"""Just enough of a WebSocket client (RFC 6455) over the standard library's socket to speak
the Foxglove WebSocket protocol to the live server in a test, as the Foxglove app does: the
handshake offering its subprotocols, the server's JSON messages (serverInfo, advertise), a
subscription, and the binary message-data frames that follow. No package in the lock has a
WebSocket client."""

from __future__ import annotations

import base64
import json
import os
import socket
import struct
import time
from dataclasses import dataclass
from typing import Any

PROTOCOLS = ("foxglove.websocket.v1", "foxglove.sdk.v1")
"""The subprotocols the Foxglove app offers; the SDK's server picks ``foxglove.sdk.v1``."""
TEXT, BINARY, CLOSE, PING, PONG = 0x1, 0x2, 0x8, 0x9, 0xA
MESSAGE_DATA = 0x01
"""The opcode of a binary message-data frame: subscription id, log time, payload."""


@dataclass(frozen=True, slots=True)
class MessageData:
    """One message a subscription received."""

    subscription: int
    log_time: int
    payload: bytes


class FoxgloveClient:
    """A connection to a Foxglove WebSocket server on this machine."""

    def __init__(self, port: int, protocols: tuple[str, ...] = PROTOCOLS) -> None:
        self._socket = socket.create_connection(("127.0.0.1", port), timeout=5)
        self._buffer = b""
        key = base64.b64encode(os.urandom(16)).decode()
        self._socket.sendall(
            (
                f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                f"Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: {', '.join(protocols)}"
                "\r\n\r\n"
            ).encode()
        )
        while b"\r\n\r\n" not in self._buffer:
            self._fill()
        head, self._buffer = self._buffer.split(b"\r\n\r\n", 1)
        status, *lines = head.decode().split("\r\n")
        self.status = int(status.split()[1])
        headers = dict(line.split(": ", 1) for line in lines)
        self.protocol = {k.lower(): v for k, v in headers.items()}.get("sec-websocket-protocol")

    def _fill(self) -> None:
        chunk = self._socket.recv(65536)
        if not chunk:
            raise ConnectionError("the server closed the connection")
        self._buffer += chunk

    def _take(self, count: int) -> bytes:
        while len(self._buffer) < count:
            self._fill()
        taken, self._buffer = self._buffer[:count], self._buffer[count:]
        return taken

    def _frame(self) -> tuple[int, bytes]:
        """The next whole message (fragments joined), answering pings on the way."""
        opcode, payload = 0, b""
        while True:
            first, second = self._take(2)
            length = second & 0x7F
            if length == 126:
                (length,) = struct.unpack(">H", self._take(2))
            elif length == 127:
                (length,) = struct.unpack(">Q", self._take(8))
            data = self._take(length)
            kind = first & 0x0F
            if kind == PING:
                self._send(PONG, data)
                continue
            if kind == CLOSE:
                raise ConnectionError("the server closed the connection")
            opcode = opcode or kind
            payload += data
            if first & 0x80:
                return opcode, payload

    def receive(self) -> dict[str, Any] | MessageData:
        """The next message: a JSON one as a dict, a message-data frame as itself; other
        binary frames (the server's time) are skipped."""
        while True:
            opcode, payload = self._frame()
            if opcode == TEXT:
                received: dict[str, Any] = json.loads(payload)
                return received
            if payload[0] == MESSAGE_DATA:
                subscription, log_time = struct.unpack_from("<IQ", payload, 1)
                return MessageData(subscription, log_time, payload[13:])

    def _send(self, opcode: int, data: bytes) -> None:
        mask = os.urandom(4)
        size = len(data)
        if size < 126:
            header = struct.pack(">BB", 0x80 | opcode, 0x80 | size)
        elif size < 1 << 16:
            header = struct.pack(">BBH", 0x80 | opcode, 0x80 | 126, size)
        else:
            header = struct.pack(">BBQ", 0x80 | opcode, 0x80 | 127, size)
        masked = bytes(byte ^ mask[i % 4] for i, byte in enumerate(data))
        self._socket.sendall(header + mask + masked)

    def send(self, message: dict[str, Any]) -> None:
        """Send a JSON message (a subscription, say)."""
        self._send(TEXT, json.dumps(message).encode())

    def close(self) -> None:
        """Close the connection as a client should: a close frame, then the socket."""
        try:
            self._send(CLOSE, struct.pack(">H", 1000))
        finally:
            self._socket.close()


def released(port: int) -> bool:
    """Whether nothing listens on ``port`` within a second (the SDK's server lets go of its
    port a few milliseconds after it was told to stop)."""
    for _ in range(100):
        with socket.socket() as probe:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                probe.bind(("127.0.0.1", port))
            except OSError:
                time.sleep(0.01)
                continue
            return True
    return False
