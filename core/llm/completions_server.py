"""A small OpenAI-compatible completions server for a local transformers model.

It answers ``POST /v1/completions`` with ``echo`` and ``logprobs`` (the subset HERACLEs'
OpenAI back end uses) and ``GET /v1/models``, so one machine can serve the embedded model to
consoles elsewhere (``heracles serve``) and the OpenAI back end can be tested against a real
server. Generation is greedy and meant for a few tokens; model calls are serialised.

No client can tie it up or crash it. Every answer that is not a completion is a JSON error in
the OpenAI format (``{"error": {"message", "type", "param", "code"}}``): 400 for a malformed
body (bad UTF-8, lone surrogates, nesting too deep for the parser, wrong fields), 401
``invalid_api_key`` when the server has an API key and the request does not carry it, 404
``model_not_found`` for another model id and for unknown paths, 405 for a wrong method, 408
for a request not sent in time, 411 and 413 for a missing or too large body, 431 for too
many header bytes.

Time. A request holds the model for at most :attr:`Limits.seconds`. A forward pass cannot be
stopped half-way, so the server estimates what each one costs (:class:`ForwardCost`, measured
once at start and kept up to date by every pass it runs) and refuses up front, with 413
``over_time_limit``, a request whose passes would not fit the limit; while a request runs,
a pass that would end past its deadline is not begun (504 ``timeout``). A prompt has at most
:attr:`Limits.prompt_tokens` tokens (413 ``prompt_too_long``) and must fit the model's
context (400 ``context_length_exceeded``).

Connections. One thread (the caller of :meth:`CompletionsServer.serve_forever`) accepts
connections and reads their request line and headers with a selector, so a client that
drips its headers or sends nothing holds no thread; a request whose headers are complete
goes to a worker thread (started when none is free, never more than
:attr:`Limits.connections`). At most that many connections are open at once: the next one
is answered 503 with ``Retry-After`` at once and closed. A client has
:attr:`Limits.read_seconds` from connecting to send its whole request, body included (408
after that). At most :attr:`Limits.queue` requests are admitted to the model at once:
the next one is answered 503 with ``Retry-After`` at once instead of waiting. The listen
backlog holds :attr:`Limits.backlog` connections, so a burst is queued by the kernel, not
reset.
"""

from __future__ import annotations

import contextlib
import hmac
import io
import ipaddress
import json
import math
import queue
import selectors
import socket
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler
from typing import TYPE_CHECKING, Any, Literal, Protocol

if TYPE_CHECKING:
    from core.llm.transformers_backend import TokenLogprob

MAX_NEW_TOKENS = 16
COMPLETIONS, MODELS = "/v1/completions", "/v1/models"
API_KEY_VARIABLE = "HERACLES_API_KEY"
"""The environment variable ``heracles serve`` and the OpenAI back end read the key from."""
_ALLOWED = {COMPLETIONS: "POST", MODELS: "GET"}
_DRAIN_LIMIT = 16 * 1024 * 1024
"""How much of a refused body is still read so that closing the connection does not reset
it before the client has read the answer; beyond this, the connection is simply closed."""
_LINGER_SECONDS = 1.0
"""How long a refused connection is still read (and its input thrown away) after the answer,
so that closing it does not reset it before the client has read the answer."""
_LINGERING = 256
"""Refused connections lingering at once; past this a refused connection is closed at once."""
_PROBE_TOKENS = 256
"""Tokens of the forward pass :func:`measure_cost` times."""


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
    prompt_tokens: int = 4096
    """Tokens in one prompt, generated ones included (memory grows with the square of it)."""
    seconds: float = 60.0
    """Time a request may take from its arrival, waiting for the model included."""
    queue: int = 8
    """Requests admitted at once (one runs, the others wait for the model)."""
    connections: int = 16
    """Connections open at once (and so the most worker threads); the next one gets 503."""
    backlog: int = 128
    """Connections the kernel holds before the server accepts them."""
    read_seconds: float = 10.0
    """Seconds a client has from connecting to the end of its request, body included."""
    header_bytes: int = 64 * 1024
    """Bytes of the request line and headers together."""

    def __post_init__(self) -> None:
        for name in ("body_bytes", "prompts", "prompt_tokens", "queue", "connections"):
            if getattr(self, name) < 1:
                raise ValueError(f"Limits.{name} must be at least 1, not {getattr(self, name)}.")
        for name in ("seconds", "read_seconds"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"Limits.{name} must be a positive number of seconds.")


class ForwardCost:
    """An estimate of the seconds one forward pass over ``n`` tokens takes.

    ``per_token`` seconds a token were measured on a pass over ``reference`` tokens. Up to
    that length a pass is taken to cost ``per_token * n`` (the per-token cost of a shorter pass
    is no higher); beyond it ``per_token * n * n / reference``, as if all of the cost grew with
    the square of the length. The real cost grows between linearly (the weights) and with the
    square (attention), so the estimate is high past the measured length, never low.
    :meth:`observe` keeps it current with the passes the server runs: a pass at least half as
    long as the reference replaces the per-token figure (a busier machine shows at once), and
    a longer one becomes the reference.
    """

    def __init__(self, per_token: float, reference: int) -> None:
        if not (math.isfinite(per_token) and per_token >= 0) or reference < 1:
            raise ValueError("ForwardCost needs a per-token time >= 0 and a reference >= 1.")
        self._figures = (per_token, reference)

    @property
    def per_token(self) -> float:
        """Seconds a token at the reference length."""
        return self._figures[0]

    @property
    def reference(self) -> int:
        """The longest pass measured, in tokens."""
        return self._figures[1]

    def seconds(self, tokens: int) -> float:
        """The estimated seconds of one forward pass over ``tokens`` tokens."""
        per_token, reference = self._figures
        return per_token * tokens * max(1.0, tokens / reference)

    def most_tokens(self, seconds: float) -> int:
        """The longest pass (in tokens) estimated to take at most ``seconds``."""
        per_token, reference = self._figures
        if per_token <= 0:
            return sys.maxsize
        linear = seconds / per_token
        if linear <= reference:
            return int(linear)
        return int(math.sqrt(linear * reference))

    def observe(self, tokens: int, seconds: float) -> None:
        """Take in a pass over ``tokens`` tokens that took ``seconds``."""
        reference = self._figures[1]
        if tokens >= reference:
            self._figures = (seconds / tokens, tokens)
        elif 2 * tokens >= reference:
            self._figures = (seconds / tokens, reference)


def measure_cost(backend: CompletionModel, tokens: int = _PROBE_TOKENS) -> ForwardCost:
    """Time a forward pass over about ``tokens`` tokens (the faster of two: the first pass
    of a fresh model also pays for warming up)."""
    limit = max(1, min(tokens, backend.context_length // 2))
    text = "the" + " the" * (limit - 1)
    ids = backend.encode(text)
    while len(ids) > limit and len(text) > 3:
        text = text[: max(3, len(text) * limit // len(ids))]
        ids = backend.encode(text)
    best = math.inf
    for _ in range(2):
        began = time.perf_counter()
        backend.token_logprobs(text)
        best = min(best, time.perf_counter() - began)
    return ForwardCost(best / max(1, len(ids)), max(1, len(ids)))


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


def _answer_bytes(error: RequestError, headers: dict[str, str] | None = None) -> bytes:
    """A whole HTTP/1.0 answer carrying ``error``, for the connections the selector refuses."""
    data = json.dumps(error_body(error)).encode()
    lines = [
        f"HTTP/1.0 {error.status} {HTTPStatus(error.status).phrase}",
        "Content-Type: application/json",
        f"Content-Length: {len(data)}",
        "Connection: close",
        *(f"{name}: {value}" for name, value in (headers or {}).items()),
    ]
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + data


def _header_end(data: bytes | bytearray) -> int | None:
    """Where the request line and headers of ``data`` end (after the empty line), if they do."""
    ends = [at + len(mark) for mark in (b"\n\r\n", b"\n\n") if (at := data.find(mark)) >= 0]
    return min(ends) if ends else None


@dataclass(slots=True)
class _Pending:
    """A connection whose request line and headers are still arriving."""

    address: Any
    deadline: float
    data: bytearray = field(default_factory=bytearray)


@dataclass(frozen=True, slots=True)
class _Job:
    """A connection whose headers have arrived, for a worker thread."""

    connection: socket.socket
    address: Any
    prefix: bytes
    deadline: float


_Tag = Literal["listen", "wake", "pending", "closing"]


class CompletionsServer:
    """Serves one loaded model under the model id ``model_id``, within ``limits``.

    With ``api_key`` every request must carry ``Authorization: Bearer <api_key>``. ``cost``
    is the forward-pass estimate to start from; without it the model is timed once here
    (:func:`measure_cost`, two passes over 256 tokens).
    """

    def __init__(
        self,
        backend: CompletionModel,
        model_id: str,
        host: str = "127.0.0.1",
        port: int = 0,
        limits: Limits | None = None,
        *,
        api_key: str | None = None,
        cost: ForwardCost | None = None,
    ) -> None:
        """Bind to ``host:port`` (port 0 picks a free one); ``backend`` must be loaded."""
        self.limits = limits or Limits()
        self.backend = backend
        self.model_id = model_id
        self.api_key = api_key or None
        self.cost = cost or measure_cost(backend)
        self.model_lock = threading.Lock()
        self.admitted = threading.BoundedSemaphore(self.limits.queue)
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        self.socket = socket.socket(family, socket.SOCK_STREAM)
        try:
            self.socket.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self.socket.bind((host, port))
            self.socket.listen(self.limits.backlog)
            self.socket.setblocking(False)
        except BaseException:
            self.socket.close()
            raise
        self.server_address: tuple[Any, ...] = self.socket.getsockname()
        self._open = 0
        self._open_lock = threading.Lock()
        self._jobs: queue.SimpleQueue[_Job | None] = queue.SimpleQueue()
        self._workers: list[threading.Thread] = []
        self._idle = 0
        """Workers waiting for a job and not yet promised one."""
        self._stop = threading.Event()
        self._stopped = threading.Event()
        self._stopped.set()
        self._wake_in, self._wake_out = socket.socketpair()
        self._wake_in.setblocking(False)

    def __enter__(self) -> CompletionsServer:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.server_close()

    @property
    def base_url(self) -> str:
        """The ``/v1`` URL clients use, e.g. ``http://127.0.0.1:8000/v1``."""
        host, port = self.server_address[:2]
        shown = f"[{host}]" if ":" in str(host) else str(host)
        return f"http://{shown}:{port}/v1"

    @property
    def exposure_warning(self) -> str | None:
        """A sentence for stderr when the server listens beyond loopback without an API key."""
        if self.api_key is not None:
            return None
        host = str(self.server_address[0])
        try:
            if ipaddress.ip_address(host).is_loopback:
                return None
        except ValueError:
            pass
        return (
            f"Warning: listening on {host}, beyond this machine, without an API key: anyone "
            f"who can reach port {self.server_address[1]} can use the model. Pass --api-key "
            f"(or set {API_KEY_VARIABLE}) and give clients the same key, or use --host 127.0.0.1."
        )

    @property
    def open_connections(self) -> int:
        """Connections held now (headers arriving, or with a worker)."""
        with self._open_lock:
            return self._open

    def serve_forever(self, poll_interval: float = 0.5) -> None:
        """Accept and answer connections until :meth:`shutdown`."""
        self._stop.clear()
        self._stopped.clear()
        self._workers = [worker for worker in self._workers if worker.is_alive()]
        pending: dict[socket.socket, _Pending] = {}
        closing: dict[socket.socket, float] = {}
        try:
            with selectors.DefaultSelector() as selector:
                selector.register(self.socket, selectors.EVENT_READ, "listen")
                selector.register(self._wake_in, selectors.EVENT_READ, "wake")
                while not self._stop.is_set():
                    now = time.monotonic()
                    soonest = min(
                        [p.deadline for p in pending.values()] + list(closing.values()),
                        default=now + poll_interval,
                    )
                    timeout = max(0.0, min(poll_interval, soonest - now))
                    for key, _ in selector.select(timeout):
                        tag: _Tag = key.data
                        connection = key.fileobj
                        assert isinstance(connection, socket.socket)
                        if tag == "listen":
                            self._accept(selector, pending, closing)
                        elif tag == "wake":
                            self._drain_wake()
                        elif tag == "pending":
                            self._read_headers(selector, pending, closing, connection)
                        else:
                            self._read_away(selector, closing, connection)
                    self._expire(selector, pending, closing)
        finally:
            for connection in [*pending, *closing]:
                connection.close()
            self._release(len(pending))
            for _ in self._workers:
                self._jobs.put(None)
            ends = time.monotonic() + 1.0
            for worker in self._workers:
                worker.join(max(0.0, ends - time.monotonic()))
            self._stopped.set()

    def shutdown(self) -> None:
        """Stop :meth:`serve_forever` and wait until it has returned (requests already with a
        worker finish on their own)."""
        self._stop.set()
        with contextlib.suppress(OSError):
            self._wake_out.send(b"x")
        self._stopped.wait()

    def server_close(self) -> None:
        """Close the listening socket."""
        self.socket.close()
        self._wake_in.close()
        self._wake_out.close()

    def handle_error(self, request: Any, client_address: Any) -> None:
        """One line on stderr instead of a traceback; a client that went away mid-answer is
        no error of the server's and goes unmentioned."""
        error = sys.exc_info()[1]
        if not isinstance(error, ConnectionError | TimeoutError):
            print(
                f"heracles serve: a request from {client_address[0]} failed: {error!r}",
                file=sys.stderr,
            )

    def _drain_wake(self) -> None:
        try:
            while self._wake_in.recv(64):
                pass
        except OSError:
            pass

    def _release(self, count: int = 1) -> None:
        with self._open_lock:
            self._open -= count

    def _accept(
        self,
        selector: selectors.BaseSelector,
        pending: dict[socket.socket, _Pending],
        closing: dict[socket.socket, float],
    ) -> None:
        """Take the connections the kernel holds: each gets a slot, or 503 at once."""
        for _ in range(64):
            try:
                connection, address = self.socket.accept()
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # out of file descriptors: let the backlog hold the rest a while
                time.sleep(0.05)
                return
            connection.setblocking(False)
            with self._open_lock:
                admitted = self._open < self.limits.connections
                if admitted:
                    self._open += 1
            if admitted:
                deadline = time.monotonic() + self.limits.read_seconds
                pending[connection] = _Pending(address, deadline)
                selector.register(connection, selectors.EVENT_READ, "pending")
                continue
            busy = RequestError(
                f"The server has {self.limits.connections} connections open, its limit; "
                "retry shortly.",
                503,
                kind="server_error",
                code="server_busy",
            )
            self._refuse_early(selector, closing, connection, busy, registered=False)

    def _read_headers(
        self,
        selector: selectors.BaseSelector,
        pending: dict[socket.socket, _Pending],
        closing: dict[socket.socket, float],
        connection: socket.socket,
    ) -> None:
        """Read what a connection sent; pass it to a worker once its headers are complete."""
        state = pending[connection]
        try:
            chunk = connection.recv(65536)
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            chunk = b""
        if not chunk:
            selector.unregister(connection)
            del pending[connection]
            connection.close()
            self._release()
            return
        state.data += chunk
        end = _header_end(state.data)
        if (end or len(state.data)) > self.limits.header_bytes:
            del pending[connection]
            self._release()
            too_long = RequestError(
                f"The request line and headers are over {self.limits.header_bytes} bytes.",
                431,
                code="request_header_fields_too_large",
            )
            self._refuse_early(selector, closing, connection, too_long)
            return
        if end is None:
            return
        selector.unregister(connection)
        del pending[connection]
        connection.setblocking(True)
        self._hand(_Job(connection, state.address, bytes(state.data), state.deadline))

    def _hand(self, job: _Job) -> None:
        """Give ``job`` to an idle worker, or to a new one (there are never more workers than
        connections, since each has one)."""
        with self._open_lock:
            idle = self._idle > 0
            if idle:
                self._idle -= 1
        if idle:
            self._jobs.put(job)
            return
        worker = threading.Thread(
            target=self._work,
            args=(job,),
            name=f"heracles-serve-{len(self._workers)}",
            daemon=True,
        )
        self._workers.append(worker)
        worker.start()

    def _expire(
        self,
        selector: selectors.BaseSelector,
        pending: dict[socket.socket, _Pending],
        closing: dict[socket.socket, float],
    ) -> None:
        """408 for connections whose headers did not arrive in time; close lingering ones."""
        now = time.monotonic()
        for connection in [c for c, at in closing.items() if at <= now]:
            selector.unregister(connection)
            del closing[connection]
            connection.close()
        for connection in [c for c, p in pending.items() if p.deadline <= now]:
            del pending[connection]
            self._release()
            late = RequestError(
                f"The request was not sent within {self.limits.read_seconds:g} s of connecting.",
                408,
                code="request_timeout",
            )
            self._refuse_early(selector, closing, connection, late)

    def _refuse_early(
        self,
        selector: selectors.BaseSelector,
        closing: dict[socket.socket, float],
        connection: socket.socket,
        error: RequestError,
        registered: bool = True,
    ) -> None:
        """Answer ``error`` without a worker, then read the connection away for a moment so
        that the answer is not lost to a reset."""
        headers = {"Retry-After": "1"} if error.status == 503 else None
        try:
            connection.send(_answer_bytes(error, headers))
            connection.shutdown(socket.SHUT_WR)
        except OSError:
            pass
        if len(closing) >= _LINGERING:
            if registered:
                selector.unregister(connection)
            connection.close()
            return
        closing[connection] = time.monotonic() + _LINGER_SECONDS
        if registered:
            selector.modify(connection, selectors.EVENT_READ, "closing")
        else:
            selector.register(connection, selectors.EVENT_READ, "closing")

    def _read_away(
        self,
        selector: selectors.BaseSelector,
        closing: dict[socket.socket, float],
        connection: socket.socket,
    ) -> None:
        try:
            if connection.recv(65536):
                return
        except (BlockingIOError, InterruptedError):
            return
        except OSError:
            pass
        selector.unregister(connection)
        del closing[connection]
        connection.close()

    def _work(self, first: _Job) -> None:
        """A worker thread: answer ``first``, then the connections handed to it, one at a
        time, until told to stop."""
        job: _Job | None = first
        while job is not None:
            try:
                CompletionsHandler(job.connection, job.address, self, job.prefix, job.deadline)
            except Exception:
                self.handle_error(job.connection, job.address)
            finally:
                with contextlib.suppress(OSError):
                    job.connection.shutdown(socket.SHUT_WR)
                job.connection.close()
                with self._open_lock:  # at once, so no new worker is started for the slot
                    self._open -= 1
                    self._idle += 1
            job = self._jobs.get()
        with self._open_lock:  # told to stop, not promised a job
            self._idle -= 1

    def complete(self, body: dict[str, Any]) -> dict[str, Any]:
        """The completions answer for a request body; a bad request is a ValueError
        (:class:`RequestError` says which status and code)."""
        start = time.monotonic()
        prompts, max_tokens, echo, want_logprobs = self._checked(body)
        lengths = self._lengths(prompts, max_tokens)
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
                    list(zip(prompts, lengths, strict=True)),
                    max_tokens,
                    echo,
                    want_logprobs,
                    deadline,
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

    def _lengths(self, prompts: Sequence[str], max_tokens: int) -> list[int]:
        """Each prompt's tokens, once each fits the context, the token cap and, with the
        passes of the whole request, the time limit; refused before any forward pass."""
        context, cap = self.backend.context_length, self.limits.prompt_tokens
        lengths = []
        for index, prompt in enumerate(prompts):
            length = len(self.backend.encode(prompt))
            if length + max_tokens > context:
                raise RequestError(
                    f"Prompt {index} has {length} tokens; with max_tokens = {max_tokens} that "
                    f"exceeds the model's context of {context} tokens.",
                    code="context_length_exceeded",
                    param="prompt",
                )
            if length + max_tokens > cap:
                raise RequestError(
                    f"Prompt {index} has {length} tokens; with max_tokens = {max_tokens} that "
                    f"is over this server's limit of {cap} tokens a prompt (--max-prompt-tokens).",
                    413,
                    code="prompt_too_long",
                    param="prompt",
                )
            lengths.append(length)
        estimate = sum(
            self.cost.seconds(length + k) for length in lengths for k in range(max_tokens + 1)
        )
        if estimate > self.limits.seconds:
            fits = self.cost.most_tokens(self.limits.seconds / (max_tokens + 1))
            raise RequestError(
                f"The request's {len(lengths) * (max_tokens + 1)} forward passes over "
                f"{sum(lengths)} prompt tokens would take about {estimate:.0f} s here, over the "
                f"server's time limit of {self.limits.seconds:g} s (--timeout), so it was not "
                f"begun; with max_tokens = {max_tokens}, about {fits} tokens fit in one "
                "request. Send fewer or shorter prompts.",
                413,
                code="over_time_limit",
                param="prompt",
            )
        return lengths

    def _choices(
        self,
        prompts: Sequence[tuple[str, int]],
        max_tokens: int,
        echo: bool,
        want_logprobs: bool,
        deadline: float,
    ) -> tuple[list[dict[str, Any]], int]:
        """Generate and score each prompt (with its length in tokens); a pass that would end
        after ``deadline`` is not begun."""
        choices = []
        processed = 0
        for index, (prompt, length) in enumerate(prompts):
            generated = ""
            for k in range(max_tokens):
                began = self._in_time(deadline, length + k)
                generated += self.backend.next_token(prompt + generated)
                self.cost.observe(length + k, time.monotonic() - began)
            began = self._in_time(deadline, length + max_tokens)
            text = prompt + generated
            tokens = self.backend.token_logprobs(text)
            self.cost.observe(len(tokens), time.monotonic() - began)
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

    def _in_time(self, deadline: float, tokens: int) -> float:
        """The time now, if a pass over ``tokens`` tokens begun now is estimated to end by
        ``deadline``."""
        now = time.monotonic()
        if now + self.cost.seconds(tokens) > deadline:
            raise RequestError(
                f"The request would take longer than the server's limit of "
                f"{self.limits.seconds:g} s and was stopped; send fewer or shorter prompts.",
                504,
                kind="server_error",
                code="timeout",
            )
        return now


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
            _DeadlineReader(self.connection, self._prefix, self._deadline)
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
            raise RequestError(
                f"The request was not sent within {self.server.limits.read_seconds:g} s of "
                "connecting.",
                408,
                code="request_timeout",
            ) from None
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


class _DeadlineReader(io.RawIOBase):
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
