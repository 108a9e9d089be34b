"""A bounded load test of ``heracles serve``: a burst of concurrent completions requests.

``clients`` threads each open a fresh connection per request and, released together by a
barrier, send ``requests`` in all to a server on 127.0.0.1 (never anywhere else), each with
a per-request timeout, so the test stops by itself. Every request must end in an HTTP answer
(200, a 4xx refusal, or 503 with Retry-After when the queue is full); a connection the
server resets or drops without an answer is counted as such.

``python -m heracles_bench.serve_load`` serves the embedded model in this process, with the
default limits, and prints the figures (docs/reliability.md).
"""

from __future__ import annotations

import http.client
import json
import statistics
import threading
import time
from collections import Counter
from dataclasses import dataclass
from urllib.parse import urlsplit

MAX_REQUESTS = 200
"""The most requests one load test sends."""
PROMPT = "The robot is in the kitchen. Task: deliver the apple to location A. Next, the robot"


@dataclass(frozen=True, slots=True)
class Answer:
    """What one request got: an HTTP status (None: no answer) and how long it took."""

    status: int | None
    seconds: float
    retry_after: str | None
    failure: str | None
    """Why there was no answer (a reset, a closed connection, a timeout); None if answered."""


@dataclass(frozen=True, slots=True)
class LoadFigures:
    """A load test's outcome."""

    answers: tuple[Answer, ...]
    seconds: float

    @property
    def statuses(self) -> Counter[int]:
        """How many requests got each HTTP status."""
        return Counter(a.status for a in self.answers if a.status is not None)

    @property
    def unanswered(self) -> tuple[Answer, ...]:
        """The requests that got no HTTP answer at all."""
        return tuple(a for a in self.answers if a.status is None)

    @property
    def resets(self) -> int:
        """Requests whose connection the server reset."""
        return sum(1 for a in self.unanswered if a.failure == "reset")

    def latency(self, status: int) -> tuple[float, float] | None:
        """Median and worst seconds of the requests answered with ``status``."""
        times = [a.seconds for a in self.answers if a.status == status]
        return (statistics.median(times), max(times)) if times else None

    def lines(self) -> list[str]:
        """The figures as lines of text."""
        counts = ", ".join(f"{n} x {status}" for status, n in sorted(self.statuses.items()))
        found = [
            f"{len(self.answers)} requests in {self.seconds:.1f} s: answered {counts}; "
            f"{len(self.unanswered)} unanswered, of them {self.resets} reset.",
        ]
        for status in sorted(self.statuses):
            median, worst = self.latency(status) or (0.0, 0.0)
            found.append(f"  {status}: median {median * 1000:.0f} ms, worst {worst * 1000:.0f} ms")
        retry = {a.retry_after for a in self.answers if a.status == 503}
        if retry:
            found.append(f"  503 answers carried Retry-After: {', '.join(sorted(map(str, retry)))}")
        return found


def load_test(
    base_url: str,
    model_id: str,
    *,
    requests: int = MAX_REQUESTS,
    clients: int = 50,
    timeout: float = 120.0,
    max_tokens: int = 1,
) -> LoadFigures:
    """Send ``requests`` completions requests from ``clients`` concurrent clients."""
    parts = urlsplit(base_url)
    if parts.hostname != "127.0.0.1" or parts.port is None:
        raise ValueError(f"the load test only runs against 127.0.0.1:PORT, not {base_url}")
    if not 1 <= requests <= MAX_REQUESTS:
        raise ValueError(f"a load test sends 1 to {MAX_REQUESTS} requests")
    body = json.dumps(
        {
            "model": model_id,
            "prompt": PROMPT,
            "max_tokens": max_tokens,
            "echo": True,
            "logprobs": 1,
        }
    ).encode()
    path = f"{parts.path.rstrip('/')}/completions"
    answers: list[Answer] = []
    lock = threading.Lock()
    start = threading.Barrier(clients)
    counts = [requests // clients + (i < requests % clients) for i in range(clients)]

    def client(count: int) -> None:
        start.wait()
        for _ in range(count):
            answer = _one(parts.port or 0, path, body, timeout)
            with lock:
                answers.append(answer)

    began = time.perf_counter()
    threads = [threading.Thread(target=client, args=(n,), daemon=True) for n in counts]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return LoadFigures(tuple(answers), time.perf_counter() - began)


def _one(port: int, path: str, body: bytes, timeout: float) -> Answer:
    """One request on a fresh connection."""
    began = time.perf_counter()
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        connection.request("POST", path, body, {"Content-Type": "application/json"})
        response = connection.getresponse()
        response.read()
        return Answer(
            response.status, time.perf_counter() - began, response.getheader("Retry-After"), None
        )
    except ConnectionResetError:
        failure = "reset"
    except (http.client.RemoteDisconnected, BrokenPipeError):
        failure = "closed"
    except TimeoutError:
        failure = "timeout"
    finally:
        connection.close()
    return Answer(None, time.perf_counter() - began, None, failure)


def main() -> None:
    """Serve the embedded model on 127.0.0.1 and load-test it with the default limits."""
    from core.llm.serve.server import CompletionsServer
    from core.llm.transformers_backend import TransformersBackend

    backend = TransformersBackend(threads=1)
    backend.load()
    with CompletionsServer(backend, "heracles") as server:
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        try:
            figures = load_test(server.base_url, "heracles")
        finally:
            server.shutdown()
            thread.join()
    limits = server.limits
    print(
        f"heracles serve with {backend.model} (1 torch thread), queue {limits.queue}, "
        f"{limits.connections} connections, time limit {limits.seconds:g} s, backlog "
        f"{limits.backlog}; 50 clients at once."
    )
    for line in figures.lines():
        print(line)


if __name__ == "__main__":
    main()
