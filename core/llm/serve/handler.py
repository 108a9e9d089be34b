"""The HTTP front: one request on one connection, every refusal an OpenAI JSON error."""

from __future__ import annotations

import hmac
import io
import json
import math
import socket
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler
from typing import TYPE_CHECKING, Any

from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.serve.deadline_reader import DeadlineReader
from core.llm.serve.errors import RequestError, error_body, error_headers, request_timeout

if TYPE_CHECKING:
    from core.llm.serve.server import CompletionsServer

COMPLETIONS, MODELS = "/v1/completions", "/v1/models"
_ALLOWED = {COMPLETIONS: "POST", MODELS: "GET"}
_DRAIN_LIMIT = 16 * 1024 * 1024
"""How much of a refused body is still read so that closing the connection does not reset
it before the client has read the answer; beyond this, the connection is simply closed."""


class CompletionsHandler(BaseHTTPRequestHandler):
    """HTTP front of :class:`CompletionsServer`; every error is an OpenAI JSON error."""

    server: CompletionsServer  # type: ignore[assignment]  # not a socketserver.BaseServer

    def __init__(
        self,
        request: socket.socket,
        client_address: Any,
        server: CompletionsServer,
        prefix: bytes = b"",
        deadline: float = math.inf,
    ) -> None:
        """Answer the request on ``request``, whose first bytes (``prefix``, the request line
        and headers at least) were already read; the rest must arrive by ``deadline``."""
        self._prefix, self._deadline = prefix, deadline
        super().__init__(request, client_address, server)  # type: ignore[arg-type]

    def setup(self) -> None:
        """Read from the bytes already read, then from the socket until the deadline."""
        self.connection = self.request
        self.connection.settimeout(self.server.limits.read_seconds)
        self.rfile = io.BufferedReader(
            DeadlineReader(self.connection, self._prefix, self._deadline)
        )
        self.wfile = self.connection.makefile("wb")

    def do_GET(self) -> None:
        """``/v1/models`` lists the one model."""
        if self._route("GET"):
            self._reply(200, {"object": "list", "data": [{"id": self.server.model_id}]})

    def do_POST(self) -> None:
        """``/v1/completions``."""
        if not self._route("POST"):
            return
        try:
            self._reply(200, self.server.complete(self._body()))
        except RequestError as error:
            self._refuse(error)
        except ValueError as error:
            self._refuse(RequestError(str(error)))
        except Exception as error:
            self._refuse(
                RequestError(
                    f"The server failed on this request ({error!r}).", 500, kind="server_error"
                )
            )
            raise

    def do_PUT(self) -> None:
        """No route takes PUT."""
        self._route("PUT")

    def do_DELETE(self) -> None:
        """No route takes DELETE."""
        self._route("DELETE")

    def do_PATCH(self) -> None:
        """No route takes PATCH."""
        self._route("PATCH")

    def do_HEAD(self) -> None:
        """No route takes HEAD."""
        self._route("HEAD")

    def do_OPTIONS(self) -> None:
        """No route takes OPTIONS."""
        self._route("OPTIONS")

    def send_error(self, code: int, message: str | None = None, explain: str | None = None) -> None:
        """The server's own refusals (bad request line, unknown method ...) as JSON too."""
        self.close_connection = True
        phrase = message or HTTPStatus(code).phrase
        self._refuse(RequestError(f"{phrase}.", code, code=HTTPStatus(code).name.lower()))

    def _route(self, method: str) -> bool:
        """Whether the request carries the API key (if the server has one) and its path takes
        ``method``; answers 401, 404 or 405 if not."""
        if not self._authorised():
            return False
        path = self.path.split("?", 1)[0].rstrip("/")
        allowed = _ALLOWED.get(path)
        if allowed is None:
            self._refuse(
                RequestError(f"No route {self.path[:200]!r}.", 404, code="not_found"), drain=True
            )
        elif allowed != method:
            self._refuse(
                RequestError(
                    f"{path} takes {allowed}, not {method}.", 405, code="method_not_allowed"
                ),
                headers={"Allow": allowed},
                drain=True,
            )
        return allowed == method

    def _authorised(self) -> bool:
        """Whether the request may go on; answers 401 (as OpenAI's servers do) if not."""
        key = self.server.api_key
        if key is None:
            return True
        scheme, _, token = self.headers.get("Authorization", "").strip().partition(" ")
        if scheme.lower() == "bearer" and hmac.compare_digest(
            token.strip().encode("utf-8", "surrogateescape"),
            key.encode("utf-8", "surrogateescape"),
        ):
            return True
        message = (
            "The API key given is not this server's."
            if token
            else "This server needs an API key: send it as 'Authorization: Bearer KEY'."
        )
        self._refuse(
            RequestError(
                f"{message} It is the key `heracles serve` was started with (--api-key or "
                f"{API_KEY_VARIABLE}); HERACLEs clients send {API_KEY_VARIABLE}.",
                401,
                code="invalid_api_key",
            ),
            headers={"WWW-Authenticate": "Bearer"},
            drain=True,
        )
        return False

    def _body(self) -> dict[str, Any]:
        """The request body as a JSON object, within the size limit."""
        if "chunked" in self.headers.get("Transfer-Encoding", "").lower():
            raise RequestError("Send the body with a Content-Length, not chunked.", 411)
        given = self.headers.get("Content-Length")
        if given is None:
            raise RequestError("A Content-Length header is required.", 411)
        try:
            length = int(given)
        except ValueError:
            length = -1
        if length < 0:
            raise RequestError(f"Content-Length {given[:40]!r} is not a byte count.")
        if length > self.server.limits.body_bytes:
            self._drain(length)
            raise RequestError(
                f"The body has {length} bytes; this server takes at most "
                f"{self.server.limits.body_bytes}.",
                413,
            )
        try:
            raw = self.rfile.read(length)
        except TimeoutError:
            raise request_timeout(self.server.limits.read_seconds) from None
        try:
            body = json.loads(raw.decode("utf-8"))
        except UnicodeDecodeError as error:
            raise RequestError(
                f"The body is not UTF-8 ({error.reason} at byte {error.start})."
            ) from None
        except json.JSONDecodeError as error:
            raise RequestError(
                f"The body is not JSON ({error.msg} at character {error.pos})."
            ) from None
        except RecursionError:
            raise RequestError("The body's JSON is nested too deeply.") from None
        if not isinstance(body, dict):
            raise RequestError("The request body must be a JSON object.")
        return body

    def _drain(self, length: int) -> None:
        """Read a body the server refuses, up to a limit, so the refusal reaches the client."""
        left = min(length, _DRAIN_LIMIT)
        try:
            while left > 0 and (chunk := self.rfile.read(min(left, 1 << 16))):
                left -= len(chunk)
        except OSError:
            pass
        if length > _DRAIN_LIMIT:
            self.close_connection = True

    def _refuse(
        self, error: RequestError, headers: dict[str, str] | None = None, drain: bool = False
    ) -> None:
        if drain and self.command in ("POST", "PUT", "PATCH"):
            given = self.headers.get("Content-Length", "0")
            self._drain(int(given) if given.isdigit() else 0)
        self._reply(error.status, error_body(error), {**(headers or {}), **error_headers(error)})

    def _reply(
        self, status: int, payload: dict[str, Any], headers: dict[str, str] | None = None
    ) -> None:
        data = json.dumps(payload).encode()
        try:
            self.connection.settimeout(self.server.limits.read_seconds)
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            for name, value in (headers or {}).items():
                self.send_header(name, value)
            self.end_headers()
            if self.command != "HEAD":
                self.wfile.write(data)
        except (ConnectionError, TimeoutError):
            self.close_connection = True

    def log_message(self, format: str, *args: Any) -> None:
        """Quiet: no access log on stderr."""
