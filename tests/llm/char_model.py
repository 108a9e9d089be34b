"""A stand-in model for ``heracles serve``: one token a character, no weights."""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence

from core.llm.generation import Generation, cut_at_stop
from core.llm.transformers_backend import TokenLogprob


class CharModel:
    """One token per character, logprob -1 each; it writes ``writes`` one character a token,
    then its end of text (a token that adds no character). Each forward pass, and each
    written token, takes ``delay`` seconds, or waits for ``gate`` when one is given."""

    def __init__(
        self,
        delay: float = 0.0,
        gate: threading.Event | None = None,
        context: int = 64,
        writes: str = "x" * 10_000,
    ) -> None:
        self.delay, self.gate, self.context_length, self.writes = delay, gate, context, writes
        self.forwards = 0
        self.generations = 0

    def encode(self, text: str) -> list[int]:
        return [ord(c) for c in text]

    def _forward(self) -> None:
        self.forwards += 1
        if self.gate is not None:
            self.gate.wait(10)
        time.sleep(self.delay)

    def generate(self, prompt: str, *, max_tokens: int, stop: Sequence[str] = ()) -> Generation:
        self.generations += 1
        written, tokens = "", 0
        while tokens < max_tokens and not any(s in written for s in stop):
            self._forward()
            tokens += 1
            if len(written) == len(self.writes):
                break  # the end of text
            written += self.writes[len(written)]
        text, stopped = cut_at_stop(written, stop)
        return Generation(
            text, stopped, max_tokens, tuple(stop), "tiny", 0.0, len(prompt) + tokens - 1
        )

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        self._forward()
        return tuple(TokenLogprob(c, i, None if i == 0 else -1.0) for i, c in enumerate(text))
