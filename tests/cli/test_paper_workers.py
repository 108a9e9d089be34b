"""``heracles bench paper --workers``: the cases do not depend on how many missions run at once.

The server here is a stub for this test only: it echoes each character of the prompt as a
token with a log-probability hashed from the text before it, so its numbers mean nothing
about language; they only have to be the same whichever thread asks.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from core.errors import UserError
from core.llm.cached_backend import CachedBackend, ScoreStore
from core.llm.openai_backend import OpenAICompletionsBackend
from core.scenario.loader import load
from heracles_bench.paper.protocol import Bench, Case, kitchen_missions
from heracles_tui.cli import app
from tests.llm.echo_answer import send_echo, serving


def _logprob(prefix: str) -> float:
    digest = hashlib.blake2b(prefix.encode(), digest_size=4).digest()
    return -0.05 - 0.5 * int.from_bytes(digest, "big") / 0xFFFFFFFF


class _HashedEcho(BaseHTTPRequestHandler):
    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0"))))
        text = body["prompt"]
        send_echo(self, text, [None] + [_logprob(text[: i + 1]) for i in range(1, len(text))])

    def log_message(self, format: str, *args: Any) -> None:
        return


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    request_queue_size = 64
    """Room for 3 workers' 8 requests each in the listen queue."""


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    with serving(_HashedEcho, _Server) as url:
        yield url


def _cases(url: str, root: Path, workers: int) -> tuple[list[Case], int]:
    kitchen = load("kitchen")
    missions = kitchen_missions(kitchen, {"easy": 3, "medium": 1}, 2000)
    store = ScoreStore(root / f"cache{workers}" / "scores.sqlite")
    scorer = CachedBackend(OpenAICompletionsBackend(url, "m"), store)
    cases = Bench(kitchen, scorer, workers=workers).cases(missions, ("heracles",))
    store.close()
    return cases, scorer.misses


def test_three_workers_score_the_cases_of_one(server: str, tmp_path: Path) -> None:
    one, three = _cases(server, tmp_path, 1), _cases(server, tmp_path, 3)
    assert one[1] > 0
    assert three == one


def test_workers_with_a_local_model_are_refused_with_a_reason(tmp_path: Path) -> None:
    arguments = ["bench", "paper", "--quick", "--workers", "2", "--out", str(tmp_path)]
    result = CliRunner().invoke(app, arguments)
    assert isinstance(result.exception, UserError)
    assert "--workers 2 needs a server --model" in result.exception.message
    assert not (tmp_path / "results.json").exists()
