"""``heracles serve`` refuses what it cannot answer, in the OpenAI error format, and no client
can tie it up: hostile bodies, wrong methods and ids, a full queue, a request past its time.

The model is a stand-in (one token a character), so these tests need no weights; the served
generation equals the local back end's on the embedded model in test_openai_backend.py.
"""

from __future__ import annotations

import http.client
import json
import socket
import threading
import time
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest

from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.serve.cost import ForwardCost, measure_cost
from core.llm.serve.limits import Limits
from core.llm.serve.server import CompletionsServer
from heracles_bench.serve_load import load_test
from tests.llm.char_model import CharModel

MODEL = "tiny"


FAST = ForwardCost(per_token=1e-6, reference=64, step=1e-6)
"""A cost estimate that refuses nothing these tests send (unless they say otherwise)."""


@contextmanager
def _serving(
    model: CharModel,
    limits: Limits | None = None,
    *,
    api_key: str | None = None,
    cost: ForwardCost = FAST,
) -> Iterator[CompletionsServer]:
    server = CompletionsServer(model, MODEL, limits=limits, api_key=api_key, cost=cost)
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
    with _serving(CharModel()) as server:
        status, answer, _ = _ask(server, _request())
    assert status == 200
    (choice,) = answer["choices"]
    assert choice["text"] == "abx"
    assert choice["logprobs"]["tokens"] == ["a", "b", "x"]
    assert choice["finish_reason"] == "length"
    assert answer["usage"] == {"prompt_tokens": 2, "completion_tokens": 1, "total_tokens": 3}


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
        (json.dumps(_request(max_tokens=-1)).encode(), "'max_tokens' must be an integer"),
        (json.dumps(_request(stop=5)).encode(), "'stop' must be a string or a list of up to 4"),
        (json.dumps(_request(stop=["a", 1])).encode(), "'stop' must be a string or a list"),
        (json.dumps(_request(stop=["a"] * 5)).encode(), "holds 5 strings; at most 4"),
        (json.dumps(_request(stop=["\n", ""])).encode(), "'stop' holds an empty string"),
        (b'{"model": "tiny", "prompt": "ab", "stop": "\\ud800"}', "'stop' holds a lone surrogate"),
        (json.dumps(_request(echo="yes")).encode(), "'echo' must be true or false"),
        (json.dumps(_request(model=None)).encode(), "'model' must be the served model's id"),
        (json.dumps(_request(prompt="a" * 64)).encode(), "exceeds the model's context of 64"),
    ],
    ids=lambda value: value[:20] if isinstance(value, bytes) else None,
)
def test_every_malformed_body_is_a_400_json_error(body: bytes, message: str) -> None:
    with _serving(CharModel()) as server:
        status, answer, _ = _ask(server, body)
        assert status == 400 and _is_openai_error(answer)
        assert message in answer["error"]["message"]
        assert _ask(server, _request())[0] == 200, "the server still answers"


def test_an_unknown_model_id_is_404_model_not_found() -> None:
    with _serving(CharModel()) as server:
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
    with _serving(CharModel()) as server:
        got, answer, response = _ask(server, b"{}", method, path)
    assert got == status and _is_openai_error(answer)
    assert response.getheader("Allow") == allow


def test_the_model_list_names_the_one_model() -> None:
    with _serving(CharModel()) as server:
        status, answer, _ = _ask(server, None, "GET", "/v1/models")
    assert status == 200 and answer["data"] == [{"id": MODEL}]


def test_a_body_over_the_limit_is_413_and_one_without_a_length_411() -> None:
    with _serving(CharModel(), Limits(body_bytes=1000)) as server:
        status, answer, _ = _ask(server, json.dumps(_request(prompt="a" * 2000)).encode())
        assert status == 413 and _is_openai_error(answer)
        port = server.server_address[1]
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
        connection.putrequest("POST", "/v1/completions")
        connection.endheaders()
        response = connection.getresponse()
        assert response.status == 411 and _is_openai_error(json.loads(response.read()))
        connection.close()


def _generating(**fields: Any) -> dict[str, Any]:
    return {"model": MODEL, "prompt": "ab", "max_tokens": 8, **fields}


@pytest.mark.parametrize(
    ("writes", "stop", "text", "finish", "stop_reason", "tokens"),
    [
        ("go on\nnext", "\n", "go on", "stop", "\n", 6),
        ("go on\nnext", ["on\n", "\n"], "go ", "stop", "on\n", 6),
        ("go on and on", ["\n"], "go on an", "length", None, 8),
        ("go", None, "go", "stop", None, 3),
    ],
    ids=["stop string", "earliest of two", "token limit", "end of text"],
)
def test_generation_stops_before_the_stop_string_and_says_what_ended_it(
    *,
    writes: str,
    stop: str | list[str] | None,
    text: str,
    finish: str,
    stop_reason: str | None,
    tokens: int,
) -> None:
    model = CharModel(writes=writes)
    with _serving(model) as server:
        status, answer, _ = _ask(server, _generating(stop=stop))
    assert status == 200
    (choice,) = answer["choices"]
    assert (choice["text"], choice["finish_reason"], choice["stop_reason"]) == (
        text,
        finish,
        stop_reason,
    )
    assert choice["logprobs"] is None, "none asked for"
    assert model.forwards == tokens, "the model stopped writing at the stop string"
    usage = {"prompt_tokens": 2, "completion_tokens": tokens, "total_tokens": 2 + tokens}
    assert answer["usage"] == usage


def test_a_generation_with_echo_and_logprobs_scores_the_prompt_and_the_text() -> None:
    with _serving(CharModel(writes="xy\nz")) as server:
        status, answer, _ = _ask(server, _request(max_tokens=8, stop="\n"))
    assert status == 200
    (choice,) = answer["choices"]
    assert choice["text"] == "abxy"
    assert choice["logprobs"]["tokens"] == ["a", "b", "x", "y"]


def test_max_tokens_past_the_servers_new_token_cap_is_refused_before_any_work() -> None:
    model = CharModel(context=8192)
    with _serving(model, Limits(new_tokens=8)) as server:
        status, answer, _ = _ask(server, _generating(max_tokens=9))
        fits = _ask(server, _generating(max_tokens=8))[0]
    assert status == 400 and _is_openai_error(answer)
    assert answer["error"]["param"] == "max_tokens"
    assert (
        "this server writes at most 8 new tokens a prompt (--max-new-tokens)"
        in (answer["error"]["message"])
    )
    assert fits == 200 and model.generations == 1


def test_the_new_token_cap_is_bounded_by_the_prompt_token_cap() -> None:
    assert Limits(prompt_tokens=100).most_new_tokens == 100
    assert Limits(prompt_tokens=100, new_tokens=30).most_new_tokens == 30
    with pytest.raises(ValueError, match="new_tokens must be at least 0"):
        Limits(new_tokens=-1)


def test_a_generation_too_slow_for_the_time_limit_is_refused_before_it_begins() -> None:
    """A cached step estimated at 0.1 s: 8 new tokens fit a 1 s limit, 16 do not."""
    model = CharModel()
    slow = ForwardCost(per_token=1e-4, reference=64, step=0.1)
    with _serving(model, Limits(seconds=1.0), cost=slow) as server:
        status, answer, _ = _ask(server, _generating(max_tokens=16))
        fits = _ask(server, _generating(max_tokens=8))[0]
    assert status == 413 and answer["error"]["code"] == "over_time_limit"
    assert "The request's 1 prompt of 2 tokens, with max_tokens = 16" in answer["error"]["message"]
    assert "no prompt fits. Ask for fewer tokens." in answer["error"]["message"]
    assert fits == 200 and model.generations == 1


def test_a_generation_whose_time_ran_out_waiting_for_the_model_is_not_begun() -> None:
    """The first request holds the model past the second's time; a generation cannot be
    stopped half-way, so the second is refused 504 instead of begun late."""
    gate = threading.Event()
    model = CharModel(gate=gate)
    estimate = ForwardCost(per_token=1e-4, reference=64, step=0.05)
    with _serving(model, Limits(seconds=0.5), cost=estimate) as server:
        first: list[int] = []
        busy = threading.Thread(target=lambda: first.append(_ask(server, _request())[0]))
        busy.start()
        while not model.forwards:  # until the first request holds the model
            time.sleep(0.01)
        timer = threading.Timer(0.4, gate.set)
        timer.start()
        status, answer, _ = _ask(server, _generating(max_tokens=4))
        busy.join()
        timer.join()
    assert status == 504 and answer["error"]["code"] == "timeout"
    assert first == [200]
    assert model.generations == 1, "only the first request's one token was written"


def test_a_full_queue_is_answered_503_with_retry_after_at_once() -> None:
    gate = threading.Event()
    model = CharModel(gate=gate)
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
    with _serving(CharModel(delay=0.002, context=8192), Limits(queue=4)) as server:
        figures = load_test(server.base_url, MODEL, requests=200, clients=50, timeout=60)
        workers = [t for t in threading.enumerate() if t.name.startswith("heracles-serve-")]
    assert len(workers) <= Limits().connections
    assert len(figures.answers) == 200
    assert not figures.unanswered, figures.lines()
    assert set(figures.statuses) <= {200, 503}
    assert figures.statuses[200] >= 1


class _Loaded(CharModel):
    model, load_seconds = "tiny-model", 0.0

    def load(self) -> None:
        return None


def _serve_command(
    monkeypatch: pytest.MonkeyPatch, *arguments: str
) -> tuple[str, list[CompletionsServer]]:
    """``heracles serve ARGUMENTS`` on the stand-in model, returning at once: its output and
    the server it would have served with."""
    from typer.testing import CliRunner

    from heracles_tui.cli import app

    served: list[CompletionsServer] = []
    monkeypatch.setattr("heracles_tui.cli.serve.local_backend", lambda *_: _Loaded())

    def record(self: CompletionsServer) -> None:  # a builtin's bound method would not bind
        served.append(self)

    monkeypatch.setattr(CompletionsServer, "serve_forever", record)
    result = CliRunner().invoke(app, ["serve", "--port", "0", *arguments])
    assert result.exit_code == 0, result.output
    return result.output, served


def test_heracles_serve_starts_with_its_limits(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(API_KEY_VARIABLE, raising=False)
    output, served = _serve_command(monkeypatch, "--queue", "3")
    assert [server.limits for server in served] == [Limits(queue=3)]
    assert "context 64 tokens, 3 requests at once, 60 s each, prompts up to" in output
    assert "Warning" not in output and served[0].api_key is None


def test_heracles_serve_takes_its_new_limits_and_a_larger_queue_raises_the_connections(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    (server,) = _serve_command(
        monkeypatch, "--max-connections", "5", "--max-prompt-tokens", "100", "--timeout", "9"
    )[1]
    assert server.limits == Limits(seconds=9, connections=5, prompt_tokens=100)
    (server,) = _serve_command(monkeypatch, "--queue", "40")[1]
    assert server.limits.connections == 40


def test_heracles_serve_takes_a_new_token_cap_bounded_by_the_prompt_cap(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    output, (server,) = _serve_command(
        monkeypatch, "--max-new-tokens", "200", "--max-prompt-tokens", "100"
    )
    assert (server.limits.new_tokens, server.limits.most_new_tokens) == (200, 100)
    assert "up to 100 new" in output
    output, (server,) = _serve_command(monkeypatch)
    assert server.limits.new_tokens == 1024 and "up to 1024 new" in output


def test_heracles_serve_warns_beyond_loopback_without_a_key_and_takes_one_from_the_environment(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv(API_KEY_VARIABLE, raising=False)
    output, _ = _serve_command(monkeypatch, "--host", "0.0.0.0")
    assert "Warning: listening on 0.0.0.0, beyond this machine, without an API key" in output
    assert "Pass --api-key" in output and "or use --host 127.0.0.1." in output
    monkeypatch.setenv(API_KEY_VARIABLE, "s3cret")
    output, (server,) = _serve_command(monkeypatch, "--host", "0.0.0.0")
    assert server.api_key == "s3cret"
    assert "Warning" not in output and "API key required" in output
    assert "s3cret" not in output


def _connect(server: CompletionsServer, timeout: float = 10) -> socket.socket:
    return socket.create_connection(("127.0.0.1", server.server_address[1]), timeout=timeout)


def _answer_of(connection: socket.socket) -> tuple[int, dict[str, Any], dict[str, str]]:
    """Read a whole answer (the server closes after it): status, JSON body, headers."""
    raw = b""
    while chunk := connection.recv(65536):
        raw += chunk
    head, _, body = raw.partition(b"\r\n\r\n")
    status_line, *header_lines = head.decode("latin-1").split("\r\n")
    headers = dict(line.split(": ", 1) for line in header_lines)
    return int(status_line.split()[1]), json.loads(body), headers


def test_extra_connections_get_503_with_retry_after_at_once() -> None:
    with _serving(CharModel(), Limits(connections=2, queue=2)) as server:
        idle = [_connect(server) for _ in range(2)]
        while server.open_connections < 2:
            time.sleep(0.01)
        began = time.perf_counter()
        status, answer, headers = _answer_of(_connect(server))
        waited = time.perf_counter() - began
        for connection in idle:
            connection.close()
        while server.open_connections:
            time.sleep(0.01)
        assert _ask(server, _request())[0] == 200, "a slot is free again"
    assert status == 503 and _is_openai_error(answer)
    assert answer["error"]["code"] == "server_busy"
    assert "2 connections open" in answer["error"]["message"]
    assert headers["Retry-After"] == "1"
    assert waited < 2


def test_300_clients_dripping_headers_hold_no_threads_and_get_408() -> None:
    """Slowloris: each client sends its request line and then a header line now and then.
    The server reads them all from one thread, and answers 408 at the read time limit."""
    before = threading.active_count()
    limits = Limits(connections=300, queue=2, read_seconds=1.5)
    with _serving(CharModel(), limits) as server:
        drippers = [_connect(server) for _ in range(300)]
        for connection in drippers:
            connection.sendall(b"POST /v1/completions HTTP/1.1\r\nHost: x\r\n")
        most = 0
        for n in range(4):
            time.sleep(0.2)
            for connection in drippers:
                connection.sendall(f"X-Drip-{n}: {n}\r\n".encode())
            most = max(most, threading.active_count())
        while server.open_connections:
            time.sleep(0.05)
        statuses = [_answer_of(connection)[0] for connection in drippers]
        for connection in drippers:
            connection.close()
        assert _ask(server, _request())[0] == 200, "the server still answers"
    assert most <= before + 1, "the serving thread alone, no thread per dripping client"
    assert statuses == [408] * 300


def test_2000_idle_connections_leave_the_thread_count_alone() -> None:
    before = threading.active_count()
    with _serving(CharModel(), Limits(read_seconds=0.5)) as server:
        idle = [_connect(server) for _ in range(2000)]
        during = threading.active_count()
        while server.open_connections:
            time.sleep(0.05)
        assert _ask(server, _request())[0] == 200, "the server still answers"
        statuses = Counter(_answer_of(connection)[0] for connection in idle)
        for connection in idle:
            connection.close()
    assert during <= before + 1, "the serving thread alone"
    assert set(statuses) == {408, 503} and statuses.total() == 2000, "each got an answer"
    assert statuses[408] >= Limits().connections


def test_headers_over_the_limit_are_431() -> None:
    with _serving(CharModel(), Limits(header_bytes=1000)) as server:
        connection = _connect(server)
        connection.sendall(b"GET /v1/models HTTP/1.1\r\nX-Big: " + b"a" * 2000 + b"\r\n\r\n")
        status, answer, _ = _answer_of(connection)
        connection.close()
    assert status == 431 and _is_openai_error(answer)


def test_a_body_dripped_past_the_read_time_is_408_and_frees_its_worker() -> None:
    with _serving(CharModel(), Limits(connections=1, read_seconds=0.5)) as server:
        connection = _connect(server)
        connection.sendall(
            b"POST /v1/completions HTTP/1.1\r\nContent-Length: 100\r\n\r\n" + b"{" * 10
        )
        began = time.perf_counter()
        status, answer, _ = _answer_of(connection)
        waited = time.perf_counter() - began
        connection.close()
        while server.open_connections:
            time.sleep(0.01)
        assert _ask(server, _request())[0] == 200
    assert status == 408 and answer["error"]["code"] == "request_timeout"
    assert waited < 2


def test_an_api_key_is_required_as_a_bearer_token() -> None:
    with _serving(CharModel(), api_key="s3cret") as server:
        missing = _ask(server, _request())
        wrong = _ask(server, _request(), headers={"Authorization": "Bearer nope"})
        models = _ask(server, None, "GET", "/v1/models")
        right = _ask(server, _request(), headers={"Authorization": "Bearer s3cret"})
        scheme = _ask(server, _request(), headers={"Authorization": "bearer s3cret"})
    for status, answer, response in (missing, wrong, models):
        assert status == 401 and _is_openai_error(answer)
        assert answer["error"]["code"] == "invalid_api_key"
        assert response.getheader("WWW-Authenticate") == "Bearer"
        assert "s3cret" not in json.dumps(answer)
    assert "needs an API key" in missing[1]["error"]["message"]
    assert "not this server's" in wrong[1]["error"]["message"]
    assert right[0] == 200 and scheme[0] == 200


def test_without_an_api_key_the_authorization_header_is_ignored() -> None:
    with _serving(CharModel()) as server:
        assert _ask(server, _request(), headers={"Authorization": "Bearer any"})[0] == 200


def test_a_prompt_too_slow_for_the_time_limit_is_refused_before_any_pass() -> None:
    """The 8,160-token prompt that ran 160 s past a 20 s limit, in small: 10 ms a token
    measured at 16 tokens, a 1 s limit, a 60-token prompt (estimated 2.3 s)."""
    model = CharModel(delay=0.05)
    slow = ForwardCost(per_token=0.01, reference=16, step=0.01)
    with _serving(model, Limits(seconds=1.0), cost=slow) as server:
        began = time.perf_counter()
        status, answer, _ = _ask(server, _request(prompt="a" * 60, max_tokens=0))
        waited = time.perf_counter() - began
        short = _ask(server, _request(prompt="a" * 5, max_tokens=0))[0]
    assert status == 413 and answer["error"]["code"] == "over_time_limit"
    assert "time limit of 1 s (--timeout)" in answer["error"]["message"]
    assert "about 40 prompt tokens fit" in answer["error"]["message"]
    assert waited < 1 and model.forwards == 1, "only the short prompt ran"
    assert short == 200


def test_a_prompt_over_the_token_cap_is_413() -> None:
    model = CharModel()
    with _serving(model, Limits(prompt_tokens=10)) as server:
        status, answer, _ = _ask(server, _request(prompt="a" * 10, max_tokens=1))
    assert status == 413 and answer["error"]["code"] == "prompt_too_long"
    assert "limit of 10 tokens a prompt" in answer["error"]["message"]
    assert model.forwards == 0


def test_the_cost_is_measured_at_start_and_follows_the_passes() -> None:
    cost = measure_cost(CharModel(delay=0.02, context=64))
    assert cost.reference == 32  # half the context; " the" is four tokens of one character
    assert 0.02 / 32 <= cost.per_token < 0.1 / 32
    assert cost.seconds(64) == pytest.approx(cost.per_token * 64 * 2)
    assert cost.most_tokens(cost.seconds(64)) in (63, 64)
    cost.observe(8, 1.0)  # too short to say anything about the reference length
    assert cost.reference == 32 and cost.per_token < 0.1 / 32
    cost.observe(20, 2.0)  # a busier machine
    assert cost.per_token == 0.1 and cost.reference == 32
    cost.observe(100, 1.0)
    assert (cost.per_token, cost.reference) == (0.01, 100)


def test_the_step_cost_is_measured_at_start_and_follows_the_generations() -> None:
    cost = measure_cost(CharModel(delay=0.02, context=64))
    assert 0.02 <= cost.step < 0.1, "one written token a step"
    cost.observe_generation(10, 11, 10 * cost.per_token + 5.0)  # a busier machine
    assert cost.step == pytest.approx(0.5)
    cost.observe_generation(10, 30, 100.0)  # past the reference: the pass estimate is high
    assert cost.step == pytest.approx(0.5)


def test_a_generation_is_estimated_as_a_pass_over_the_prompt_then_cached_steps() -> None:
    cost = ForwardCost(per_token=0.01, reference=100, step=0.1)
    assert cost.generation_seconds(50, 1) == pytest.approx(0.5), "the prompt's pass alone"
    assert cost.generation_seconds(50, 11) == pytest.approx(0.5 + 1.0)
    # Steps over caches of 101 and 102 tokens cost a little more, as a longer pass does.
    extra = 0.01 * (1 + 2) / 100
    assert cost.generation_seconds(90, 13) == pytest.approx(0.9 + 1.2 + extra)
    assert cost.generation_seconds(50, 11) < 11 * cost.seconds(61), "far below full passes"


@pytest.mark.parametrize(
    ("host", "key", "warned"),
    [("127.0.0.1", None, False), ("0.0.0.0", None, True), ("0.0.0.0", "k", False)],
)
def test_a_warning_when_listening_beyond_loopback_without_a_key(
    host: str, key: str | None, warned: bool
) -> None:
    with CompletionsServer(CharModel(), MODEL, host, api_key=key, cost=FAST) as server:
        assert server.exposed == warned
