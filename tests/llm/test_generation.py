"""Greedy generation through the scoring interface: limits, stop strings, cost and caching."""

from __future__ import annotations

import json
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler
from pathlib import Path
from typing import Any, ClassVar

import pytest

from core.errors import UserError
from core.llm.cached_backend import CachedBackend, ScoreStore, generation_key
from core.llm.generation import cut_at_stop, stop_ending
from core.llm.openai_backend import OpenAICompletionsBackend
from tests.llm.deterministic import DeterministicTestBackend
from tests.llm.echo_answer import send_echo, send_json, serving
from tests.llm.scripted_writer import ScriptedWriter


def test_the_text_is_cut_before_the_earliest_stop_string() -> None:
    assert cut_at_stop(" go to the fridge\nStep 2:", ("Step", "\n")) == (" go to the fridge", True)
    assert cut_at_stop("no stop here", ("\n",)) == ("no stop here", False)
    assert cut_at_stop("anything", ()) == ("anything", False)


def test_the_stop_string_put_back_after_a_cut_text_ends_it_there() -> None:
    """After "xa" was cut, "q" cannot have been the stop: "aq" would have cut at "x"."""
    stop = ("q", "aq", "d")
    ending = stop_ending("xa", stop)
    assert ending in ("aq", "d")
    assert cut_at_stop("xa" + ending, stop) == ("xa", True)
    assert stop_ending("go\n", ("\n",)) is None, "the text already holds it"
    assert stop_ending("go", ()) is None


def test_a_generation_is_timed_counted_and_cut_at_its_stop_string() -> None:
    writer = ScriptedWriter(lambda prompt: " pick up the apple\nStep 3: go to")
    writer.load()
    generation = writer.generate("Step 2:", max_tokens=16, stop=("\n",))
    assert generation.text == " pick up the apple"
    assert generation.stopped
    assert (generation.max_tokens, generation.stop) == (16, ("\n",))
    assert generation.model == writer.model
    assert generation.seconds >= 0.0
    assert generation.tokens_forwarded == 2 + 8


@pytest.mark.parametrize(
    ("max_tokens", "stop", "words"),
    [(0, (), "at least one new token"), (4, ("",), "stop string is empty")],
)
def test_impossible_limits_are_refused_with_a_sentence(
    max_tokens: int, stop: tuple[str, ...], words: str
) -> None:
    writer = ScriptedWriter(lambda prompt: "text")
    with pytest.raises(UserError, match=words):
        writer.generate("Step 1:", max_tokens=max_tokens, stop=stop)


def test_a_back_end_that_only_scores_says_it_cannot_write() -> None:
    backend = DeterministicTestBackend()
    backend.load()
    with pytest.raises(UserError, match="cannot write text"):
        backend.generate("Step 1:", max_tokens=4)


def test_the_cache_returns_a_stored_generation_without_loading_the_model(tmp_path: Path) -> None:
    path = tmp_path / "scores.sqlite"
    writer = ScriptedWriter(lambda prompt: f" {len(prompt)} words\nmore")
    first = CachedBackend(writer, ScoreStore(path))
    made = first.generate("Step 1:", max_tokens=8, stop=("\n",))
    assert (first.hits, first.misses, len(writer.written)) == (0, 1, 1)
    first.store.close()
    again = ScriptedWriter(lambda prompt: "never asked")
    second = CachedBackend(again, ScoreStore(path))
    assert second.generate("Step 1:", max_tokens=8, stop=("\n",)) == made
    assert (second.hits, second.misses, again.written, again.load_seconds) == (1, 0, [], None)
    second.generate("Step 1:", max_tokens=9, stop=("\n",))
    assert second.misses == 1, "another token limit is another key"


def test_the_generation_key_covers_model_prompt_limit_and_stop_strings() -> None:
    base = ("m", "Step 1:", 8, ("\n",))
    variants = [("n", *base[1:]), ("m", "Step 2:", 8, ("\n",)), ("m", "Step 1:", 9, ("\n",))]
    variants.append(("m", "Step 1:", 8, ("\n\n",)))
    keys = {generation_key(*v) for v in [base, *variants]}
    assert len(keys) == 5


class _Writing(BaseHTTPRequestHandler):
    """Answers a generation request with ``choice`` (by default a text that holds the stop
    string, as a server that ignores ``stop`` writes); records the request body; echo
    requests (the probe) get an echo answer."""

    bodies: ClassVar[list[dict[str, Any]]] = []
    choice: ClassVar[dict[str, Any]] = {}

    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0"))))
        if body.get("echo"):
            send_echo(self, body["prompt"], [None] + [-0.5] * (len(body["prompt"]) - 1))
            return
        _Writing.bodies.append(body)
        choice = _Writing.choice or {"text": " open the fridge\nStep 2:"}
        answer = {
            "choices": [{"index": 0, "logprobs": None, **choice}],
            "usage": {"prompt_tokens": 5, "completion_tokens": 6},
        }
        send_json(self, answer)

    def log_message(self, format: str, *args: Any) -> None:
        return


@pytest.fixture()
def server() -> Iterator[str]:
    _Writing.choice = {}
    with serving(_Writing) as url:
        yield url


def test_a_server_is_asked_greedily_and_its_text_is_cut_at_the_stop_string(server: str) -> None:
    backend = OpenAICompletionsBackend(server, "m")
    backend.load()
    generation = backend.generate("Step 1:", max_tokens=16, stop=("\n",))
    assert (generation.text, generation.stopped, generation.tokens_forwarded) == (
        " open the fridge",
        True,
        5 + 6 - 1,
    ), "the prompt's tokens and every written token but the last"
    body = _Writing.bodies[-1]
    assert (body["max_tokens"], body["temperature"], body["stop"]) == (16, 0.0, ["\n"])
    assert "echo" not in body


@pytest.mark.parametrize(
    ("choice", "stopped"),
    [
        ({"finish_reason": "stop", "stop_reason": "\n"}, True),
        ({"finish_reason": "stop", "stop_reason": None}, False),
        ({"finish_reason": "stop"}, True),
        ({"finish_reason": "length"}, False),
        ({"finish_reason": "stop", "stop_reason": "not asked for"}, False),
    ],
    ids=["stop string named", "end of text", "stop without a reason", "length", "unknown"],
)
def test_a_server_that_honours_stop_says_what_ended_the_text(
    server: str, choice: dict[str, Any], stopped: bool
) -> None:
    _Writing.choice = {"text": " open the fridge", **choice}
    backend = OpenAICompletionsBackend(server, "m")
    backend.load()
    generation = backend.generate("Step 1:", max_tokens=16, stop=("Step", "\n"))
    assert (generation.text, generation.stopped) == (" open the fridge", stopped)


def test_more_stop_strings_than_a_server_takes_are_cut_here(server: str) -> None:
    _Writing.choice = {"text": " a\nb;c", "finish_reason": "length"}
    backend = OpenAICompletionsBackend(server, "m")
    backend.load()
    stop = ("1", "2", "3", "4", ";")
    generation = backend.generate("Step 1:", max_tokens=16, stop=stop)
    assert _Writing.bodies[-1]["stop"] == ["1", "2", "3", "4"], "OpenAI's API takes four"
    assert (generation.text, generation.stopped) == (" a\nb", True)
