"""The server: binds, runs the acceptor and the workers, and admits requests to the model."""

from __future__ import annotations

import ipaddress
import socket
import sys
import threading
import time
from typing import Any

from core.llm.serve.acceptor import Acceptor
from core.llm.serve.cost import ForwardCost, measure_cost
from core.llm.serve.errors import server_busy
from core.llm.serve.generation import completion_choices
from core.llm.serve.handler import CompletionsHandler
from core.llm.serve.limits import Limits
from core.llm.serve.model import CompletionModel
from core.llm.serve.request import checked_request, prompt_lengths
from core.llm.serve.workers import Job, WorkerPool


class CompletionsServer:
    """Serves one loaded model under the model id ``model_id``, within ``limits``.

    With ``api_key`` every request must carry ``Authorization: Bearer <api_key>``. ``cost``
    is the forward-pass estimate to start from; without it the model is timed once here
    (:func:`measure_cost`: two passes over 256 tokens and a few decoding steps).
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
        self._workers = WorkerPool(self.limits.connections, self._answer)
        self._acceptor = Acceptor(self.socket, self.limits, self._workers)
        self._stop = threading.Event()
        self._stopped = threading.Event()
        self._stopped.set()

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
    def exposed(self) -> bool:
        """Whether the server listens beyond loopback without an API key: anyone who can
        reach its port can use the model."""
        if self.api_key is not None:
            return False
        try:
            return not ipaddress.ip_address(str(self.server_address[0])).is_loopback
        except ValueError:
            return True

    @property
    def open_connections(self) -> int:
        """Connections held now (headers arriving, or with a worker)."""
        return self._workers.open_connections

    def serve_forever(self, poll_interval: float = 0.5) -> None:
        """Accept and answer connections until :meth:`shutdown`."""
        self._stop.clear()
        self._stopped.clear()
        self._workers.forget_ended()
        try:
            self._acceptor.run(self._stop, poll_interval)
        finally:
            self._workers.stop()
            self._stopped.set()

    def shutdown(self) -> None:
        """Stop :meth:`serve_forever` and wait until it has returned (requests already with a
        worker finish on their own)."""
        self._stop.set()
        self._acceptor.wake()
        self._stopped.wait()

    def server_close(self) -> None:
        """Close the listening socket."""
        self.socket.close()
        self._acceptor.close()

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
        (:class:`~core.llm.serve.errors.RequestError` says which status and code)."""
        start = time.monotonic()
        request = checked_request(body, self.model_id, self.limits)
        lengths = prompt_lengths(request, self.backend, self.cost, self.limits)
        if not self.admitted.acquire(blocking=False):
            raise server_busy(
                f"The server is busy with {self.limits.queue} requests; retry shortly."
            )
        try:
            deadline = start + self.limits.seconds
            if not self.model_lock.acquire(timeout=max(0.0, deadline - time.monotonic())):
                raise server_busy(
                    f"The model stayed busy for the whole time limit of "
                    f"{self.limits.seconds:g} s; retry later."
                )
            try:
                choices, usage = completion_choices(
                    request,
                    lengths,
                    model=self.backend,
                    cost=self.cost,
                    limits=self.limits,
                    deadline=deadline,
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
            "usage": usage,
        }

    def _answer(self, job: Job) -> None:
        """Answer one connection, in a worker thread; a failure is one line on stderr."""
        try:
            CompletionsHandler(job.connection, job.address, self, job.prefix, job.deadline)
        except Exception:
            self.handle_error(job.connection, job.address)
