"""A fake scorer FOR UNIT TESTS OF OTHER MODULES ONLY: hash-based numbers, no language model.

It lets tests of the planner loop, conformal calibration or the console run without loading a
model. Its scores mean nothing about the text; it is never a default and must never produce a
reported result. The model name it records, ``"deterministic-test-scorer"``, says so in
every score it makes.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence

from core.llm.backend import ScoringBackend, ScoringSession

NAME = "deterministic-test-scorer"


class DeterministicTestBackend(ScoringBackend):
    """Test-only back end: each word of a continuation gets a log-probability in [-5, -1].

    The value is a hash of the context and the words so far, so it is repeatable and changes
    with the prompt. ``bias`` adds a fixed amount to the log-likelihood of the options whose
    stripped text it names, so a test can make a chosen option likely or unlikely.
    """

    def __init__(self, bias: Mapping[str, float] | None = None) -> None:
        """``bias`` maps stripped option texts to an amount added to their log-likelihood."""
        self._bias = dict(bias or {})
        self._loaded = False

    @property
    def model(self) -> str:
        """Always ``"deterministic-test-scorer"``."""
        return NAME

    @property
    def load_seconds(self) -> float | None:
        """Zero once loaded: there is nothing to load."""
        return 0.0 if self._loaded else None

    def load(self) -> None:
        """Nothing to do; kept for the life cycle."""
        self._loaded = True

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """The same session whether ``cached`` or not."""
        return _DeterministicSession(prompt, self._bias)


def word_logprob(context: str, words: Sequence[str]) -> float:
    """The fake log-probability of the last of ``words`` after ``context`` and the others."""
    key = "\x00".join([context, *words]).encode()
    value = int.from_bytes(hashlib.blake2b(key, digest_size=4).digest(), "big")
    return -1.0 - 4.0 * value / 0xFFFFFFFF


class _DeterministicSession(ScoringSession):
    def __init__(self, prompt: str, bias: Mapping[str, float]) -> None:
        super().__init__(NAME, prompt)
        self._bias = bias
        self._forwarded = len(prompt.split())

    def extend(self, text: str) -> None:
        super().extend(text)
        self._forwarded += len(text.split())

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        context = self._text + suffix
        results = []
        for continuation in continuations:
            words = continuation.split() or [continuation]
            values = [word_logprob(context, words[: i + 1]) for i in range(len(words))]
            values[0] += self._bias.get(continuation.strip(), 0.0)
            self._forwarded += len(words)
            results.append(tuple(values))
        return tuple(results)
