"""Addresses a command listens on (``serve --host --port``, ``--foxglove [HOST:]PORT``),
refused with a sentence before any model loads when nothing could listen there."""

from __future__ import annotations

import errno
import socket

from core.errors import UserError

LOOPBACK = "127.0.0.1"
"""Where a listener binds unless told otherwise: this machine only."""


def check_address(host: str, port: int, given: str | None = None) -> str:
    """Refuse, before the model loads, an address a server could not listen on: a port
    outside 0-65535, a host name that does not resolve or is not this machine's, a port that
    is taken. The port is bound and released at once (as the server binds it, with address
    reuse), so what it finds is what the server would meet a few seconds later. Returns the
    IPv4 address ``host`` names. The sentences name the option as ``given`` on the command
    line (``--foxglove 0.0.0.0:8765``); by default as ``--host HOST`` and ``--port PORT``."""
    host_option = given or f"--host {host}"
    port_option = given or f"--port {port}"
    if not 0 <= port <= 65535:
        raise UserError(
            f"{port_option}: a port is a number from 1 to 65535 (0: any free port); choose one "
            "in that range, such as 8000."
        )
    if ":" in host:
        raise UserError(
            f"{host_option}: the server listens on IPv4 addresses only; give one, such as "
            "127.0.0.1 (this machine only) or 0.0.0.0 (every interface)."
        )
    try:
        found = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_STREAM)
    except (socket.gaierror, UnicodeError) as error:
        reason = error.strerror if isinstance(error, socket.gaierror) else str(error)
        raise UserError(
            f"{host_option}: no such host ({reason}); give an IPv4 address of this machine or "
            "a name that resolves to one, such as 127.0.0.1 (this machine only) or 0.0.0.0 "
            "(every interface)."
        ) from None
    address = found[0][4]
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(address)
        except OSError as error:
            if error.errno == errno.EADDRINUSE:
                raise UserError(
                    f"{port_option}: another program is already listening on {host}:{port}; "
                    "stop it, or choose another port (port 0 picks a free one)."
                ) from None
            raise UserError(
                f"{given or f'--host {host} --port {port}'}: cannot listen there "
                f"({error.strerror}); give an address of this machine (127.0.0.1, 0.0.0.0) and "
                "a port above 1023 unless running as root."
            ) from None
    return str(address[0])


def listen_address(given: str, option: str) -> tuple[str, int, str]:
    """The host and port of ``[HOST:]PORT`` as given to ``option`` (the host is
    :data:`LOOPBACK` when left out), checked with :func:`check_address`, and the IPv4
    address the host names."""
    host, colon, port = given.rpartition(":")
    if not colon:
        host = LOOPBACK
    written = f"{option} {given}"
    if not host or not port.strip().isdigit():
        raise UserError(
            f"{written}: give a port, or HOST:PORT, such as 8765 (this machine only) or "
            "0.0.0.0:8765 (every interface)."
        )
    number = int(port)
    return host, number, check_address(host, number, written)
