"""What a forward pass costs: an estimate measured once at start and kept current."""

from __future__ import annotations

import math
import sys
import time

from core.llm.serve.model import CompletionModel

_PROBE_TOKENS = 256
"""Tokens of the forward pass :func:`measure_cost` times."""


class ForwardCost:
    """An estimate of the seconds one forward pass over ``n`` tokens takes.

    ``per_token`` seconds a token were measured on a pass over ``reference`` tokens. Up to
    that length a pass is taken to cost ``per_token * n`` (the per-token cost of a shorter pass
    is no higher); beyond it ``per_token * n * n / reference``, as if all of the cost grew with
    the square of the length. The real cost grows between linearly (the weights) and with the
    square (attention), so the estimate is high past the measured length, never low.
    :meth:`observe` keeps it current with the passes the server runs: a pass at least half as
    long as the reference replaces the per-token figure (a busier machine shows at once), and
    a longer one becomes the reference.
    """

    def __init__(self, per_token: float, reference: int) -> None:
        if not (math.isfinite(per_token) and per_token >= 0) or reference < 1:
            raise ValueError("ForwardCost needs a per-token time >= 0 and a reference >= 1.")
        self._figures = (per_token, reference)

    @property
    def per_token(self) -> float:
        """Seconds a token at the reference length."""
        return self._figures[0]

    @property
    def reference(self) -> int:
        """The longest pass measured, in tokens."""
        return self._figures[1]

    def seconds(self, tokens: int) -> float:
        """The estimated seconds of one forward pass over ``tokens`` tokens."""
        per_token, reference = self._figures
        return per_token * tokens * max(1.0, tokens / reference)

    def most_tokens(self, seconds: float) -> int:
        """The longest pass (in tokens) estimated to take at most ``seconds``."""
        per_token, reference = self._figures
        if per_token <= 0:
            return sys.maxsize
        linear = seconds / per_token
        if linear <= reference:
            return int(linear)
        return int(math.sqrt(linear * reference))

    def observe(self, tokens: int, seconds: float) -> None:
        """Take in a pass over ``tokens`` tokens that took ``seconds``."""
        reference = self._figures[1]
        if tokens >= reference:
            self._figures = (seconds / tokens, tokens)
        elif 2 * tokens >= reference:
            self._figures = (seconds / tokens, reference)


def measure_cost(backend: CompletionModel, tokens: int = _PROBE_TOKENS) -> ForwardCost:
    """Time a forward pass over about ``tokens`` tokens (the faster of two: the first pass
    of a fresh model also pays for warming up)."""
    limit = max(1, min(tokens, backend.context_length // 2))
    text = "the" + " the" * (limit - 1)
    ids = backend.encode(text)
    while len(ids) > limit and len(text) > 3:
        text = text[: max(3, len(text) * limit // len(ids))]
        ids = backend.encode(text)
    best = math.inf
    for _ in range(2):
        began = time.perf_counter()
        backend.token_logprobs(text)
        best = min(best, time.perf_counter() - began)
    return ForwardCost(best / max(1, len(ids)), max(1, len(ids)))
