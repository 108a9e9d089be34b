"""The server's refusals: an HTTP status with the fields of an OpenAI error."""

from __future__ import annotations

from typing import Any


class RequestError(ValueError):
    """A request the server does not answer with a completion: the HTTP status and the
    OpenAI error fields."""

    def __init__(
        self,
        message: str,
        status: int = 400,
        *,
        kind: str = "invalid_request_error",
        code: str | None = None,
        param: str | None = None,
    ) -> None:
        super().__init__(message)
        self.status, self.kind, self.code, self.param = status, kind, code, param


def error_body(error: RequestError) -> dict[str, Any]:
    """The OpenAI error object for ``error``."""
    return {
        "error": {
            "message": str(error),
            "type": error.kind,
            "param": error.param,
            "code": error.code,
        }
    }


def error_headers(error: RequestError) -> dict[str, str]:
    """The headers every answer carrying ``error`` has: ``Retry-After`` on a 503."""
    return {"Retry-After": "1"} if error.status == 503 else {}


def server_busy(message: str) -> RequestError:
    """503 ``server_busy``: a connection or request over a limit, told to retry."""
    return RequestError(message, 503, kind="server_error", code="server_busy")


def request_timeout(read_seconds: float) -> RequestError:
    """408 ``request_timeout``: the request did not arrive within ``read_seconds``."""
    return RequestError(
        f"The request was not sent within {read_seconds:g} s of connecting.",
        408,
        code="request_timeout",
    )
