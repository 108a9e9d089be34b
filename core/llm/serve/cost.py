"""What the model's work costs: full forward passes and cached decoding steps, estimated
from passes measured once at start and kept current."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

from core.llm.serve.model import CompletionModel

_PROBE_TOKENS = 256
"""Tokens of the forward pass :func:`measure_cost` times."""
_PROBE_STEPS = 8
"""Cached decoding steps :func:`measure_cost` times."""


class ForwardCost:
    """An estimate of the seconds one forward pass over ``n`` tokens takes, and one cached
    decoding step.

    ``per_token`` seconds a token were measured on a pass over ``reference`` tokens. Up to
    that length a pass is taken to cost ``per_token * n`` (the per-token cost of a shorter pass
    is no higher); beyond it ``per_token * n * n / reference``, as if all of the cost grew with
    the square of the length. The real cost grows between linearly (the weights) and with the
    square (attention), so the estimate is high past the measured length, never low.
    :meth:`observe` keeps it current with the passes the server runs: a pass at least half as
    long as the reference replaces the per-token figure (a busier machine shows at once), and
    a longer one becomes the reference.

    Generation reads the prompt in one pass, then writes each further token in a step that
    forwards one token over the key/value cache. A step costs far less than a pass over the
    whole text but far more than ``per_token`` (its time goes to fixed costs, not to
    arithmetic): ``step`` seconds, measured after a short prompt, plus, past the reference
    length, the extra per-token cost the pass estimate gives a token at that length (the
    attention over a longer cache). :meth:`observe_generation` keeps ``step`` current.
    """

    def __init__(self, per_token: float, reference: int, step: float) -> None:
        if not all(math.isfinite(x) and x >= 0 for x in (per_token, step)) or reference < 1:
            raise ValueError(
                "ForwardCost needs a per-token and a step time >= 0 and a reference >= 1."
            )
        self._figures = (per_token, reference, step)

    @property
    def per_token(self) -> float:
        """Seconds a token at the reference length."""
        return self._figures[0]

    @property
    def reference(self) -> int:
        """The longest pass measured, in tokens."""
        return self._figures[1]

    @property
    def step(self) -> float:
        """Seconds of one cached decoding step within the reference length."""
        return self._figures[2]

    def seconds(self, tokens: int) -> float:
        """The estimated seconds of one forward pass over ``tokens`` tokens."""
        per_token, reference, _ = self._figures
        return per_token * tokens * max(1.0, tokens / reference)

    def generation_seconds(self, prompt: int, new: int) -> float:
        """The estimated seconds of writing ``new`` tokens (at least 1) after a prompt of
        ``prompt`` tokens: the pass over the prompt, then ``new - 1`` cached steps."""
        per_token, reference, step = self._figures
        low, high = max(prompt + 1, reference + 1), prompt + new - 1  # caches past reference
        past = (low + high - 2 * reference) * (high - low + 1) / 2 if high >= low else 0.0
        return self.seconds(prompt) + step * (new - 1) + per_token * past / reference

    def most_tokens(self, seconds: float) -> int:
        """The longest pass (in tokens) estimated to take at most ``seconds``."""
        per_token, reference, _ = self._figures
        if per_token <= 0:
            return sys.maxsize
        linear = seconds / per_token
        if linear <= reference:
            return int(linear)
        return int(math.sqrt(linear * reference))

    def observe(self, tokens: int, seconds: float) -> None:
        """Take in a pass over ``tokens`` tokens that took ``seconds``."""
        _, reference, step = self._figures
        if tokens >= reference:
            self._figures = (seconds / tokens, tokens, step)
        elif 2 * tokens >= reference:
            self._figures = (seconds / tokens, reference, step)

    def observe_generation(self, prompt: int, new: int, seconds: float) -> None:
        """Take in a generation of ``new`` tokens after ``prompt`` tokens that took
        ``seconds``: within the reference length, its steps replace the step figure (the
        prompt's pass taken at its estimate); past it, where the estimate of the pass is
        high, it says too little and is left out."""
        per_token, reference, _ = self._figures
        if new >= 2 and prompt + new <= reference:
            step = max(0.0, seconds - self.seconds(prompt)) / (new - 1)
            self._figures = (per_token, reference, step)


def measure_cost(backend: CompletionModel, tokens: int = _PROBE_TOKENS) -> ForwardCost:
    """Time a forward pass over about ``tokens`` tokens (the faster of two: the first pass
    of a fresh model also pays for warming up), then a few cached decoding steps after a
    short prompt (a generation of one token against one of nine)."""
    limit = max(1, min(tokens, backend.context_length // 2))
    text = "the" + " the" * (limit - 1)
    ids = backend.encode(text)
    while len(ids) > limit and len(text) > 3:
        text = text[: max(3, len(text) * limit // len(ids))]
        ids = backend.encode(text)
    per_token = _fastest(lambda: backend.token_logprobs(text)) / max(1, len(ids))
    short = "the" + " the" * 7
    began = time.perf_counter()
    backend.generate(short, max_tokens=1)
    one = time.perf_counter() - began
    began = time.perf_counter()
    written = backend.generate(short, max_tokens=1 + _PROBE_STEPS)
    many = time.perf_counter() - began
    steps = written.tokens_forwarded - len(backend.encode(short))
    step = max(many - one, 0.0) / steps if steps > 0 else 0.0
    return ForwardCost(per_token, max(1, len(ids)), max(step, per_token))


def _fastest(work: Callable[[], object]) -> float:
    """The seconds of the faster of two runs of ``work``."""
    best = math.inf
    for _ in range(2):
        began = time.perf_counter()
        work()
        best = min(best, time.perf_counter() - began)
    return best
