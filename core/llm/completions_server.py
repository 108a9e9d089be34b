"""A small OpenAI-compatible completions server for a local transformers model.

It answers ``POST /v1/completions`` with ``echo`` and ``logprobs`` (the subset HERACLEs'
OpenAI back end uses) and ``GET /v1/models``, so one machine can serve the embedded model to
consoles elsewhere (``heracles serve``) and the OpenAI back end can be tested against a real
server. Generation is greedy and meant for a few tokens; model calls are serialised.

No client can tie it up or crash it. Every answer that is not a completion is a JSON error in
the OpenAI format (``{"error": {"message", "type", "param", "code"}}``): 400 for a malformed
body (bad UTF-8, lone surrogates, nesting too deep for the parser, wrong fields), 404
``model_not_found`` for another model id and for unknown paths, 405 for a wrong method, 411
and 413 for a missing or too large body. A request holds the model for at most
:attr:`Limits.seconds` (the work stops at the next forward pass after that, 504), its prompts
must fit the model's context, and at most :attr:`Limits.queue` requests are admitted at once:
the next one is answered 503 with ``Retry-After`` at once instead of waiting. The listen
backlog holds :attr:`Limits.backlog` connections, so a burst is queued by the kernel, not
reset; a client that stalls mid-request is dropped after :attr:`Limits.idle` seconds.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from core.llm.transformers_backend import TokenLogprob

MAX_NEW_TOKENS = 16
COMPLETIONS, MODELS = "/v1/completions", "/v1/models"
_ALLOWED = {COMPLETIONS: "POST", MODELS: "GET"}
_DRAIN_LIMIT = 16 * 1024 * 1024
"""How much of a refused body is still read so that closing the connection does not reset
it before the client has read the answer; beyond this, the connection is simply closed."""


class CompletionModel(Protocol):
    """What the server needs of a model (a loaded :class:`TransformersBackend` has it)."""

    @property
    def context_length(self) -> int:
        """The most tokens the model reads at once."""

    def encode(self, text: str) -> list[int]:
        """The text's token ids."""

    def next_token(self, text: str) -> str:
        """The most likely next token after ``text``, as text (one forward pass)."""

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        """Every token of ``text`` with its offset and log-probability (one forward pass)."""


@dataclass(frozen=True, slots=True)
class Limits:
    """How much one request and all of them together may ask of the server."""

    body_bytes: int = 4 * 1024 * 1024
    prompts: int = 64
    """Prompts in one request (HERACLEs' OpenAI back end sends one)."""
    seconds: float = 60.0
    """Time a request may take from its arrival, waiting for the model included."""
    queue: int = 8
    """Requests admitted at once (one runs, the others wait for the model)."""
    backlog: int = 128
    """Connections the kernel holds before the server accepts them."""
    idle: float = 30.0
    """Seconds a connection may stall while sending its request."""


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


class CompletionsServer(ThreadingHTTPServer):
    """Serves one loaded model under the model id ``model_id``, within ``limits``."""

    daemon_threads = True

    def __init__(
        self,
        backend: CompletionModel,
        model_id: str,
        host: str = "127.0.0.1",
        port: int = 0,
        limits: Limits | None = None,
    ) -> None:
        """Bind to ``host:port`` (port 0 picks a free one); ``backend`` must be loaded."""
        self.limits = limits or Limits()
        self.request_queue_size = self.limits.backlog
        super().__init__((host, port), CompletionsHandler)
        self.backend = backend
        self.model_id = model_id
        self.model_lock = threading.Lock()
        self.admitted = threading.BoundedSemaphore(self.limits.queue)

    @property
    def base_url(self) -> str:
        """The ``/v1`` URL clients use, e.g. ``http://127.0.0.1:8000/v1``."""
        host, port = self.server_address[:2]
        return f"http://{host!s}:{port}/v1"

    def handle_error(self, request: Any, client_address: Any) -> None:
        """One line on stderr instead of a traceback; a client that went away mid-answer is
        no error of the server's and goes unmentioned."""
        error = sys.exc_info()[1]
        if not isinstance(error, ConnectionError | TimeoutError):
            print(
                f"heracles serve: a request from {client_address[0]} failed: {error!r}",
                file=sys.stderr,
            )

    def complete(self, body: dict[str, Any]) -> dict[str, Any]:
        """The completions answer for a request body; a bad request is a ValueError
        (:class:`RequestError` says which status and code)."""
        start = time.monotonic()
        prompts, max_tokens, echo, want_logprobs = self._checked(body)
        if not self.admitted.acquire(blocking=False):
            raise RequestError(
                f"The server is busy with {self.limits.queue} requests; retry shortly.",
                503,
                kind="server_error",
                code="server_busy",
            )
        try:
            deadline = start + self.limits.seconds
            if not self.model_lock.acquire(timeout=max(0.0, deadline - time.monotonic())):
                raise RequestError(
                    f"The model stayed busy for the whole time limit of "
                    f"{self.limits.seconds:g} s; retry later.",
                    503,
                    kind="server_error",
                    code="server_busy",
                )
            try:
                choices, processed = self._choices(
                    prompts, max_tokens, echo, want_logprobs, deadline
                )
            finally:
                self.model_lock.release()
        finally:
            self.admitted.release()
        return {
            "id": f"cmpl-{time.time_ns()}",
            "object": "text_completion",
            "created": int(time.time()),
            "model": self.model_id,
            "choices": choices,
            "usage": {"prompt_tokens": processed, "completion_tokens": 0},
        }

    def _checked(self, body: dict[str, Any]) -> tuple[list[str], int, bool, bool]:
        """The request's prompts, max_tokens, echo and whether it wants logprobs."""
        model = body.get("model")
        if not isinstance(model, str):
            raise RequestError("'model' must be the served model's id.", param="model")
        if model != self.model_id:
            raise RequestError(
                f"The model {model[:100]!r} does not exist; this server serves {self.model_id!r}.",
                404,
                code="model_not_found",
                param="model",
            )
        prompts = body.get("prompt")
        if isinstance(prompts, str):
            prompts = [prompts]
        if not isinstance(prompts, list) or not all(isinstance(p, str) and p for p in prompts):
            raise RequestError(
                "'prompt' must be a non-empty string or a list of them", param="prompt"
            )
        if not prompts or len(prompts) > self.limits.prompts:
            raise RequestError(
                f"'prompt' must hold 1 to {self.limits.prompts} prompts, not {len(prompts)}.",
                param="prompt",
            )
        for prompt in prompts:
            try:
                prompt.encode("utf-8")
            except UnicodeEncodeError:
                raise RequestError(
                    "'prompt' holds a lone surrogate (\\ud800-\\udfff), which is no text.",
                    param="prompt",
                ) from None
        max_tokens = body.get("max_tokens", MAX_NEW_TOKENS)
        if (
            isinstance(max_tokens, bool)
            or not isinstance(max_tokens, int)
            or not 0 <= max_tokens <= MAX_NEW_TOKENS
        ):
            raise RequestError(
                f"'max_tokens' must be an integer from 0 to {MAX_NEW_TOKENS}", param="max_tokens"
            )
        echo = body.get("echo", False)
        if not isinstance(echo, bool):
            raise RequestError("'echo' must be true or false.", param="echo")
        return prompts, max_tokens, echo, body.get("logprobs") is not None

    def _choices(
        self,
        prompts: Sequence[str],
        max_tokens: int,
        echo: bool,
        want_logprobs: bool,
        deadline: float,
    ) -> tuple[list[dict[str, Any]], int]:
        """Generate and score each prompt, stopping once ``deadline`` has passed."""
        context = self.backend.context_length
        for index, prompt in enumerate(prompts):
            self._in_time(deadline)
            length = len(self.backend.encode(prompt))
            if length + max_tokens > context:
                raise RequestError(
                    f"Prompt {index} has {length} tokens; with max_tokens = {max_tokens} that "
                    f"exceeds the model's context of {context} tokens.",
                    code="context_length_exceeded",
                    param="prompt",
                )
        choices = []
        processed = 0
        for index, prompt in enumerate(prompts):
            generated = ""
            for _ in range(max_tokens):
                self._in_time(deadline)
                generated += self.backend.next_token(prompt + generated)
            self._in_time(deadline)
            text = prompt + generated
            tokens = self.backend.token_logprobs(text)
            processed += len(tokens)
            shown = tokens if echo else [t for t in tokens if t.offset >= len(prompt)]
            logprobs = {
                "tokens": [t.text for t in shown],
                "token_logprobs": [t.logprob for t in shown],
                "text_offset": [t.offset for t in shown],
                "top_logprobs": None,
            }
            choices.append(
                {
                    "index": index,
                    "text": text if echo else generated,
                    "logprobs": logprobs if want_logprobs else None,
                    "finish_reason": "length",
                }
            )
        return choices, processed

    def _in_time(self, deadline: float) -> None:
        if time.monotonic() > deadline:
            raise RequestError(
                f"The request took longer than the server's limit of {self.limits.seconds:g} s "
                "and was stopped; send fewer or shorter prompts.",
                504,
                kind="server_error",
                code="timeout",
            )


class CompletionsHandler(BaseHTTPRequestHandler):
    """HTTP front of :class:`CompletionsServer`; every error is an OpenAI JSON error."""

    server: CompletionsServer

    def setup(self) -> None:
        """Bound how long a stalled client can hold its connection."""
        super().setup()
        self.connection.settimeout(self.server.limits.idle)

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
        """Whether the request's path takes ``method``; answers 404 or 405 if not."""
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
        raw = self.rfile.read(length)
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
        extra = dict(headers or {})
        if error.status == 503:
            extra["Retry-After"] = "1"
        self._reply(error.status, error_body(error), extra)

    def _reply(
        self, status: int, payload: dict[str, Any], headers: dict[str, str] | None = None
    ) -> None:
        data = json.dumps(payload).encode()
        try:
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
