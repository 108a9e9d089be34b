"""The OpenAI back end against llama-cpp-python's server, serving the embedded GGUF file.

Optional: skipped unless ``llama_cpp`` (PyPI ``llama-cpp-python[server]``, which compiles
llama.cpp on install) is in the environment. It pins what this engine does: it answers the
protocol (echo with ``text_offset``, ``max_tokens: 0`` taken as "no limit", so the back end
asks for one token), tokenises as transformers does, but its echoed log-probabilities are
shifted by one token (abetlen/llama-cpp-python issue 1983), so its scores are far from the
embedded model's and it is not a supported engine. If this test fails on the last assertion,
the bug is fixed: compare the scores and list the engine in docs/reliability.md.
"""

from __future__ import annotations

import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator

import pytest

from core.llm import embedded
from core.llm.openai_backend import OpenAICompletionsBackend
from core.llm.transformers_backend import TransformersBackend
from tests.llm.kitchen import OPTIONS, PROMPTS

pytest.importorskip("llama_cpp.server", reason="llama-cpp-python[server] is not installed")
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    command = [sys.executable, "-m", "llama_cpp.server", "--model"]
    command += [str(embedded.embedded_model_path()), "--logits_all", "true", "--n_threads", "1"]
    command += ["--port", str(port), "--n_ctx", "2048", "--model_alias", "smollm2"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}/v1"
    try:
        for _ in range(120):
            try:
                urllib.request.urlopen(url + "/models", timeout=1).close()
                break
            except OSError:
                time.sleep(0.5)
        yield url
    finally:
        process.terminate()
        process.wait(timeout=30)


def test_llama_cpp_python_answers_the_protocol_but_its_echoed_logprobs_are_shifted(
    server: str,
) -> None:
    local = TransformersBackend(None, threads=1)
    local.load()
    remote = OpenAICompletionsBackend(server, "smollm2", timeout=300.0)
    remote.load()
    far = remote.score(PROMPTS[0], OPTIONS[:4])
    near = local.score(PROMPTS[0], OPTIONS[:4])
    assert far.token_counts == near.token_counts
    assert all(f < n - 10.0 for f, n in zip(far.logprobs, near.logprobs, strict=True))
