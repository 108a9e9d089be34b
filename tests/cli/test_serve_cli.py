"""heracles serve's address: refused with a sentence before the model loads."""

from __future__ import annotations

import socket
from collections.abc import Iterator

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from heracles_tui.cli import app


@pytest.fixture
def never_loaded(monkeypatch: pytest.MonkeyPatch) -> None:
    def local_backend(*_: object) -> None:
        raise AssertionError("the model was loaded before the address was checked")

    monkeypatch.setattr("heracles_tui.cli.serve.local_backend", local_backend)


@pytest.fixture
def taken() -> Iterator[int]:
    """A port another program listens on."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as other:
        other.bind(("127.0.0.1", 0))
        other.listen()
        yield int(other.getsockname()[1])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--port", "99999"], "--port 99999: a port is a number from 1 to 65535"),
        (["--port", "-1"], "--port -1: a port is a number from 1 to 65535"),
        (["--host", "no-such-host.invalid"], "--host no-such-host.invalid: no such host ("),
        (["--host", "::1"], "--host ::1: the server listens on IPv4 addresses only"),
        (["--host", "192.0.2.1"], "--host 192.0.2.1 --port 8000: cannot listen there ("),
        (["--port", "{taken}"], "another program is already listening on 127.0.0.1:{taken}"),
    ],
)
def test_an_address_the_server_cannot_listen_on_is_refused_before_the_model_loads(
    never_loaded: None, taken: int, args: list[str], message: str
) -> None:
    given = [arg.format(taken=taken) for arg in args]
    result = CliRunner().invoke(app, ["serve", *given])
    assert isinstance(result.exception, UserError), (result.output, result.exception)
    assert message.format(taken=taken) in str(result.exception)
