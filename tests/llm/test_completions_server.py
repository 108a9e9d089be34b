"""``heracles serve`` refuses what it cannot answer, in the OpenAI error format, and no client
can tie it up: hostile bodies, wrong methods and ids, a full queue, a request past its time.

The model is a stand-in (one token a character), so these tests need no weights.
"""

from __future__ import annotations

import http.client
import json
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest

from core.llm.completions_server import CompletionsServer, Limits
from core.llm.transformers_backend import TokenLogprob
from heracles_bench.serve_load import load_test

MODEL = "tiny"


class _CharModel:
    """One token per character; each forward pass takes ``delay`` seconds, or waits for
    ``gate`` when one is given."""

    def __init__(
        self, delay: float = 0.0, gate: threading.Event | None = None, context: int = 64
    ) -> None:
        self.delay, self.gate, self.context_length = delay, gate, context
        self.forwards = 0

    def encode(self, text: str) -> list[int]:
        return [ord(c) for c in text]

    def _forward(self) -> None:
        self.forwards += 1
        if self.gate is not None:
            self.gate.wait(10)
        time.sleep(self.delay)

    def next_token(self, text: str) -> str:
        self._forward()
        return "x"

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        self._forward()
        return tuple(TokenLogprob(c, i, None if i == 0 else -1.0) for i, c in enumerate(text))


@contextmanager
def _serving(model: _CharModel, limits: Limits | None = None) -> Iterator[CompletionsServer]:
    server = CompletionsServer(model, MODEL, limits=limits)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield server
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def _ask(
    server: CompletionsServer,
    body: bytes | dict[str, Any] | None,
    method: str = "POST",
    path: str = "/v1/completions",
    headers: dict[str, str] | None = None,
) -> tuple[int, dict[str, Any], http.client.HTTPResponse]:
    port = server.server_address[1]
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    data = json.dumps(body).encode() if isinstance(body, dict) else body
    try:
        connection.request(method, path, data, headers or {})
        response = connection.getresponse()
        raw = response.read()
    finally:
        connection.close()
    return response.status, json.loads(raw) if raw else {}, response


def _request(**fields: Any) -> dict[str, Any]:
    return {"model": MODEL, "prompt": "ab", "max_tokens": 1, "echo": True, "logprobs": 1, **fields}


def test_a_completion_echoes_the_prompt_with_logprobs() -> None:
    with _serving(_CharModel()) as server:
        status, answer, _ = _ask(server, _request())
    assert status == 200
    (choice,) = answer["choices"]
    assert choice["text"] == "abx"
    assert choice["logprobs"]["tokens"] == ["a", "b", "x"]
    assert answer["usage"]["prompt_tokens"] == 3


def _is_openai_error(answer: dict[str, Any]) -> bool:
    error = answer.get("error")
    return isinstance(error, dict) and set(error) == {"message", "type", "param", "code"}


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (b"\xff\xfe{", "not UTF-8"),
        (b'{"model": "tiny", "prompt": "\\ud800 lone"}', "lone surrogate"),
        (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
        (b'{"model": "tiny", "prompt": ', "not JSON"),
        (b"[1, 2]", "must be a JSON object"),
        (json.dumps(_request(prompt=[1, 2])).encode(), "'prompt' must be a non-empty string"),
        (json.dumps(_request(prompt="")).encode(), "'prompt' must be a non-empty string"),
        (json.dumps(_request(prompt=["a"] * 65)).encode(), "1 to 64 prompts, not 65"),
        (json.dumps(_request(max_tokens=True)).encode(), "'max_tokens' must be an integer"),
        (json.dumps(_request(max_tokens=17)).encode(), "'max_tokens' must be an integer"),
        (json.dumps(_request(echo="yes")).encode(), "'echo' must be true or false"),
        (json.dumps(_request(model=None)).encode(), "'model' must be the served model's id"),
        (json.dumps(_request(prompt="a" * 64)).encode(), "exceeds the model's context of 64"),
    ],
    ids=lambda value: value[:20] if isinstance(value, bytes) else None,
)
def test_every_malformed_body_is_a_400_json_error(body: bytes, message: str) -> None:
    with _serving(_CharModel()) as server:
        status, answer, _ = _ask(server, body)
        assert status == 400 and _is_openai_error(answer)
        assert message in answer["error"]["message"]
        assert _ask(server, _request())[0] == 200, "the server still answers"


def test_an_unknown_model_id_is_404_model_not_found() -> None:
    with _serving(_CharModel()) as server:
        status, answer, _ = _ask(server, _request(model="gpt-4"))
    assert status == 404 and _is_openai_error(answer)
    assert answer["error"]["code"] == "model_not_found"
    assert "'gpt-4' does not exist; this server serves 'tiny'" in answer["error"]["message"]


@pytest.mark.parametrize(
    ("method", "path", "status", "allow"),
    [
        ("GET", "/v1/completions", 405, "POST"),
        ("PUT", "/v1/completions", 405, "POST"),
        ("DELETE", "/v1/completions", 405, "POST"),
        ("POST", "/v1/models", 405, "GET"),
        ("GET", "/v1/chat/completions", 404, None),
        ("BREW", "/v1/completions", 501, None),
    ],
)
def test_wrong_methods_and_paths_are_json_errors(
    method: str, path: str, status: int, allow: str | None
) -> None:
    with _serving(_CharModel()) as server:
        got, answer, response = _ask(server, b"{}", method, path)
    assert got == status and _is_openai_error(answer)
    assert response.getheader("Allow") == allow


def test_the_model_list_names_the_one_model() -> None:
    with _serving(_CharModel()) as server:
        status, answer, _ = _ask(server, None, "GET", "/v1/models")
    assert status == 200 and answer["data"] == [{"id": MODEL}]


def test_a_body_over_the_limit_is_413_and_one_without_a_length_411() -> None:
    with _serving(_CharModel(), Limits(body_bytes=1000)) as server:
        status, answer, _ = _ask(server, json.dumps(_request(prompt="a" * 2000)).encode())
        assert status == 413 and _is_openai_error(answer)
        port = server.server_address[1]
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
        connection.putrequest("POST", "/v1/completions")
        connection.endheaders()
        response = connection.getresponse()
        assert response.status == 411 and _is_openai_error(json.loads(response.read()))
        connection.close()


def test_a_request_past_its_time_limit_stops_its_work_with_504() -> None:
    model = _CharModel(delay=0.05)
    with _serving(model, Limits(seconds=0.2)) as server:
        status, answer, _ = _ask(server, _request(max_tokens=16))
    assert status == 504 and answer["error"]["code"] == "timeout"
    assert model.forwards < 16, "the work stopped at the time limit"


def test_a_full_queue_is_answered_503_with_retry_after_at_once() -> None:
    gate = threading.Event()
    model = _CharModel(gate=gate)
    with _serving(model, Limits(queue=1)) as server:
        first: list[int] = []
        busy = threading.Thread(target=lambda: first.append(_ask(server, _request())[0]))
        busy.start()
        while not model.forwards:  # until the first request holds the model
            time.sleep(0.01)
        began = time.perf_counter()
        status, answer, response = _ask(server, _request())
        waited = time.perf_counter() - began
        gate.set()
        busy.join()
    assert status == 503 and answer["error"]["code"] == "server_busy"
    assert response.getheader("Retry-After") == "1"
    assert first == [200]
    assert waited < 5, "the refusal did not wait for the model"


def test_a_burst_of_200_requests_is_answered_without_a_reset() -> None:
    """The load test (heracles_bench/serve_load.py) on the stand-in model: 50 clients at once
    against the default backlog and a queue of 4. Every request gets 200 or 503."""
    with _serving(_CharModel(delay=0.002, context=8192), Limits(queue=4)) as server:
        figures = load_test(server.base_url, MODEL, requests=200, clients=50, timeout=60)
    assert len(figures.answers) == 200
    assert not figures.unanswered, figures.lines()
    assert set(figures.statuses) <= {200, 503}
    assert figures.statuses[200] >= 1


def test_heracles_serve_starts_with_its_limits(monkeypatch: pytest.MonkeyPatch) -> None:
    from typer.testing import CliRunner

    from heracles_tui.cli import app

    class Loaded(_CharModel):
        model, load_seconds = "tiny-model", 0.0

        def load(self) -> None:
            return None

    served: list[Limits] = []
    monkeypatch.setattr("heracles_tui.cli.serve.local_backend", lambda *_: Loaded())
    monkeypatch.setattr(CompletionsServer, "serve_forever", lambda self: served.append(self.limits))
    result = CliRunner().invoke(app, ["serve", "--port", "0", "--queue", "3"])
    assert result.exit_code == 0, result.output
    assert served == [Limits(queue=3)]
    assert "context 64 tokens, 3 requests at once, 60 s each" in result.output
