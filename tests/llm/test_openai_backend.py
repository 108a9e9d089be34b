"""The OpenAI-compatible back end against real HTTP servers on 127.0.0.1 (ephemeral ports)."""

import json
import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, ClassVar

import pytest

from core.errors import Advice, Setting, UserError
from core.llm.choice import backend_for
from core.llm.letter_mcqa import LetterMcqa
from core.llm.openai_backend import OpenAICompletionsBackend
from core.llm.option_likelihood import OptionLikelihood
from core.llm.serve.api_key import API_KEY_VARIABLE
from core.llm.serve.cost import ForwardCost
from core.llm.serve.limits import Limits
from core.llm.serve.server import CompletionsServer
from core.llm.transformers_backend import TransformersBackend
from tests.llm.char_model import CharModel
from tests.llm.echo_answer import send_echo
from tests.llm.kitchen import OPTIONS, PROMPTS


@contextmanager
def _serving(server: ThreadingHTTPServer | CompletionsServer) -> Iterator[str]:
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        host, port = server.server_address[:2]
        yield f"http://{host!s}:{port}/v1"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


class _ZeroRefusingServer(CompletionsServer):
    """Like servers that insist on generating at least one token."""

    def complete(self, body: dict[str, Any]) -> dict[str, Any]:
        if body.get("max_tokens") == 0:
            raise ValueError("max_tokens must be at least 1")
        return super().complete(body)


def _canned(status: int, payload: object, delay: float = 0.0) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:
            self.rfile.read(int(self.headers.get("Content-Length", "0")))
            time.sleep(delay)
            data = json.dumps(payload).encode()
            try:
                self.send_response(status)
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)
            except OSError:
                return

        def log_message(self, format: str, *args: Any) -> None:
            return

    return Handler


@pytest.mark.slow
def test_scores_through_the_server_equal_local_scores(
    embedded_backend: TransformersBackend,
) -> None:
    options = OPTIONS[:6]
    with _serving(CompletionsServer(embedded_backend, "smollm2")) as url:
        remote = OpenAICompletionsBackend(url, "smollm2", timeout=120.0)
        remote.load()
        for mode in (OptionLikelihood(), LetterMcqa()):
            far = remote.score(PROMPTS[0], options, mode)
            near = embedded_backend.score(PROMPTS[0], options, mode)
            assert far.model == f"smollm2 @ {url}"
            assert far.token_counts == near.token_counts
            for a, b in zip(far.probabilities, near.probabilities, strict=True):
                assert abs(a - b) < 1e-4


GENERATION_COST = ForwardCost(per_token=1e-3, reference=256, step=1e-2)
"""A cost estimate that refuses none of the short generations below (the embedded model is not
timed at start, which would take longer than they do)."""


STEPS = "Step 1: go to the fridge.\nStep 2: open the fridge.\nStep 3: pick up the apple.\nStep 4:"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("stop", "stopped"),
    [((), False), (("\n",), True), ((" the",), True), (("\n", "."), True)],
    ids=["token limit", "newline", "a word", "two stops"],
)
def test_a_served_generation_is_the_local_back_ends(
    embedded_backend: TransformersBackend, stop: tuple[str, ...], stopped: bool
) -> None:
    """The same greedy decoding with the key/value cache: the same text, the same stop, the
    same positions computed (eight tokens at most, so each case takes a second or two)."""
    near = embedded_backend.generate(STEPS, max_tokens=8, stop=stop)
    assert near.stopped == stopped, "the cases cover both ends"
    server = CompletionsServer(embedded_backend, "smollm2", cost=GENERATION_COST)
    with _serving(server) as url:
        remote = OpenAICompletionsBackend(url, "smollm2", timeout=120.0)
        remote.load()
        far = remote.generate(STEPS, max_tokens=8, stop=stop)
    assert (far.text, far.stopped, far.tokens_forwarded) == (
        near.text,
        near.stopped,
        near.tokens_forwarded,
    )
    assert far.model == f"smollm2 @ {url}"


@pytest.mark.slow
def test_a_server_that_refuses_zero_new_tokens_is_asked_for_one(
    embedded_backend: TransformersBackend,
) -> None:
    options = [" open the fridge", " remain idle"]
    with _serving(_ZeroRefusingServer(embedded_backend, "smollm2")) as url:
        remote = OpenAICompletionsBackend(url, "smollm2", timeout=120.0)
        remote.load()
        far = remote.score(PROMPTS[1], options)
    near = embedded_backend.score(PROMPTS[1], options)
    assert far.token_counts == near.token_counts
    assert far.logprobs == pytest.approx(near.logprobs, abs=1e-3)


def test_a_server_that_is_down_is_a_user_error_after_bounded_retries() -> None:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    remote = OpenAICompletionsBackend(f"http://127.0.0.1:{port}/v1", "m", retries=2, backoff=0.01)
    with pytest.raises(UserError, match=r"could not be reached.*3 attempts.*heracles serve"):
        remote.load()
    assert remote.requests_sent == 3


def test_a_slow_server_times_out_into_a_user_error() -> None:
    with _serving(ThreadingHTTPServer(("127.0.0.1", 0), _canned(200, {}, delay=1.0))) as url:
        remote = OpenAICompletionsBackend(url, "m", timeout=0.2, retries=1, backoff=0.01)
        with pytest.raises(
            UserError, match=r"did not answer within 0.2 s.*raise the server's time limit"
        ) as refused:
            remote.load()
        assert refused.value.advice == (Advice(Setting.MODEL), Advice(Setting.SERVER_TIMEOUT))
        assert remote.requests_sent == 2


def test_a_server_without_logprobs_is_a_user_error() -> None:
    payload = {"choices": [{"index": 0, "text": "Robots can open doors", "logprobs": None}]}
    server = ThreadingHTTPServer(("127.0.0.1", 0), _canned(200, payload))
    with _serving(server) as url, pytest.raises(UserError, match="no log-probabilities"):
        OpenAICompletionsBackend(url, "m").load()


def test_a_server_error_is_retried_then_reported() -> None:
    with _serving(ThreadingHTTPServer(("127.0.0.1", 0), _canned(503, {"error": "busy"}))) as url:
        remote = OpenAICompletionsBackend(url, "m", retries=1, backoff=0.01)
        with pytest.raises(UserError, match="answered HTTP 503"):
            remote.load()
        assert remote.requests_sent == 2


def test_a_rejected_request_names_the_model() -> None:
    server = ThreadingHTTPServer(("127.0.0.1", 0), _canned(404, {"error": "nope"}))
    with _serving(server) as url, pytest.raises(UserError, match=r"HTTP 404.*model id \(m\)"):
        OpenAICompletionsBackend(url, "m").load()


def test_option_tokens_are_chosen_by_text_offset_and_the_generated_token_is_ignored() -> None:
    text = "Go to the fridge"
    pieces = ["Go", " to", " the", " fr", "idge", "!"]
    offsets = [0, 2, 5, 9, 12, 16]
    payload = {
        "choices": [
            {
                "index": 0,
                "text": text + "!",
                "logprobs": {
                    "tokens": pieces,
                    "token_logprobs": [None, -1.0, -2.0, -3.0, -4.0, -5.0],
                    "text_offset": offsets,
                },
            }
        ],
        "usage": {"prompt_tokens": 5},
    }
    with _serving(ThreadingHTTPServer(("127.0.0.1", 0), _canned(200, payload))) as url:
        remote = OpenAICompletionsBackend(url, "m")
        remote.load()
        assert remote.echo_logprobs("Go to the", " fridge") == ((-3.0, -4.0), 5)
        assert remote.echo_logprobs("Go to the f", "ridge") == ((-3.0, -4.0), 5)
        assert remote.echo_logprobs("Go to the fr", "idge") == ((-4.0,), 5)


class _InFlight(BaseHTTPRequestHandler):
    """Echoes each character as a token with logprob ``-ord(c)/100``, slowly, and records how
    many requests were being answered at once."""

    lock = threading.Lock()
    now = 0
    most = 0

    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0"))))
        cls = type(self)
        with cls.lock:
            cls.now += 1
            cls.most = max(cls.most, cls.now)
        time.sleep(0.15)
        with cls.lock:
            cls.now -= 1
        text = body["prompt"]
        send_echo(self, text, [None] + [-ord(c) / 100 for c in text[1:]])

    def log_message(self, format: str, *args: Any) -> None:
        return


def _in_flight_handler() -> type[_InFlight]:
    return type("Handler", (_InFlight,), {"lock": threading.Lock(), "now": 0, "most": 0})


def test_a_decisions_requests_are_in_flight_together_and_come_back_in_option_order() -> None:
    options = [" open the fridge", " go to the table", " pick up the cup", " idle", " wait"]
    scores = {}
    for concurrency in (1, 4):
        handler = _in_flight_handler()
        with _serving(ThreadingHTTPServer(("127.0.0.1", 0), handler)) as url:
            remote = OpenAICompletionsBackend(url, "m", concurrency=concurrency)
            remote.load()
            session = remote.open_session("Robot: ")
            scores[concurrency] = session.continuation_logprobs(options)
            forwarded = session.tokens_forwarded
        assert (handler.most > 1) == (concurrency > 1)
        assert handler.most <= concurrency
        assert forwarded == sum(len("Robot: " + o) for o in options)
    assert scores[4] == scores[1]
    assert scores[1][3] == tuple(-ord(c) / 100 for c in " idle")


def test_a_concurrency_below_one_is_a_user_error() -> None:
    with pytest.raises(UserError, match="at least 1"):
        OpenAICompletionsBackend("http://127.0.0.1:1/v1", "m", concurrency=0)


class _Resetting(BaseHTTPRequestHandler):
    """Reads the request and closes the connection without an answer, as an overloaded
    server whose listen queue overflowed does."""

    def do_POST(self) -> None:
        self.rfile.read(int(self.headers.get("Content-Length", "0")))
        self.close_connection = True
        self.connection.shutdown(socket.SHUT_RDWR)

    def log_message(self, format: str, *args: Any) -> None:
        return


def test_a_dropped_connection_is_retried_then_reported() -> None:
    with _serving(ThreadingHTTPServer(("127.0.0.1", 0), _Resetting)) as url:
        remote = OpenAICompletionsBackend(url, "m", retries=1, backoff=0.01)
        with pytest.raises(UserError, match=r"dropped the connection.*2 attempts"):
            remote.load()
        assert remote.requests_sent == 2


def test_a_server_that_takes_zero_new_tokens_as_no_limit_is_asked_for_one() -> None:
    """llama-cpp-python generates up to its context for ``max_tokens: 0``."""

    class Unlimited(_InFlight):
        asked: ClassVar[list[int]] = []

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length", "0"))
            body = json.loads(self.rfile.read(length))
            type(self).asked.append(body["max_tokens"])
            generated = 200 if body["max_tokens"] == 0 else 1
            text = body["prompt"]
            payload = {
                "choices": [
                    {
                        "index": 0,
                        "text": text + " and" * generated,
                        "logprobs": {
                            "tokens": list(text),
                            "token_logprobs": [None] + [-1.0] * (len(text) - 1),
                            "text_offset": list(range(len(text))),
                        },
                    }
                ],
                "usage": {"prompt_tokens": len(text), "completion_tokens": generated},
            }
            data = json.dumps(payload).encode()
            self.send_response(200)
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

    with _serving(ThreadingHTTPServer(("127.0.0.1", 0), Unlimited)) as url:
        remote = OpenAICompletionsBackend(url, "m")
        remote.load()
        remote.open_session("Go ").continuation_logprobs([" on"])
    assert Unlimited.asked == [0, 1, 1]


FREE = ForwardCost(per_token=0.0, reference=1, step=0.0)
"""A cost estimate that refuses nothing."""


def _keyed_server() -> CompletionsServer:
    return CompletionsServer(CharModel(context=4096), "tiny", api_key="s3cret", cost=FREE)


def test_the_api_key_reaches_heracles_serve_from_the_environment(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(API_KEY_VARIABLE, "s3cret")
    with _serving(_keyed_server()) as url:
        remote = backend_for(url, server_model="tiny")
        remote.load()
        assert remote.score("Robots", [" go", " stay"]).token_counts == (3, 5)


@pytest.mark.parametrize(("key", "said"), [(None, "none was sent"), ("nope", "not its key")])
def test_a_missing_or_wrong_api_key_is_a_user_error_at_once(key: str | None, said: str) -> None:
    with _serving(_keyed_server()) as url:
        remote = OpenAICompletionsBackend(url, "tiny", api_key=key, backoff=0.0)
        with pytest.raises(UserError) as refused:
            remote.load()
    assert said in str(refused.value) and API_KEY_VARIABLE in str(refused.value)
    assert remote.requests_sent == 1, "a refused key is not retried"


def _long_prompt_refusal(limits: Limits | None = None, context: int = 4096) -> str:
    """What scoring a 40-token prompt through ``heracles serve`` on the letters model (with
    ``context`` tokens of context) says; the 21-token probe fits every server here."""
    server = CompletionsServer(CharModel(context=context), "tiny", limits=limits, cost=FREE)
    with _serving(server) as url:
        remote = OpenAICompletionsBackend(url, "tiny")
        remote.load()
        with pytest.raises(UserError) as refused:
            remote.open_session("a" * 40).continuation_logprobs([" go"])
    return str(refused.value)


def test_a_refused_scoring_request_names_the_servers_message() -> None:
    """The 400 for a prompt past the context is no refusal of ``max_tokens: 0``."""
    said = _long_prompt_refusal(context=32)
    assert "HTTP 400" in said and "exceeds the model's context of 32 tokens" in said
    assert '{"error"' not in said, "the server's message, not its JSON"
    assert "Check that the prompt fits the model's context" in said


def test_a_prompt_over_the_servers_limits_is_told_to_shorten_not_to_check_the_model() -> None:
    said = _long_prompt_refusal(Limits(prompt_tokens=30))
    assert "HTTP 413" in said and "limit of 30 tokens a prompt" in said
    assert "model id" not in said and "echo with logprobs" not in said
    assert "Shorten the prompt" in said and "higher limits on a prompt's tokens" in said


def test_a_probe_refused_for_zero_new_tokens_falls_back_to_one() -> None:
    server = _ZeroRefusingServer(CharModel(context=4096), "tiny", cost=FREE)
    with _serving(server) as url:
        remote = OpenAICompletionsBackend(url, "tiny")
        remote.load()
        assert remote.score("Robots", [" go", " stay"]).token_counts == (3, 5)
        assert remote.requests_sent == 4, "the probe twice, then one request an option"
