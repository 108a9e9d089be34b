"""What a scoring call returns, and the small protocols the scoring modes are written against.

A :class:`Score` is self-describing: it carries the option texts, the raw log-likelihoods, the
probabilities derived from them, the scoring mode with its parameters, the model, the time it
took and how many token positions the model computed, so a logged score can be understood
without the code that made it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from core.errors import UserError

ParamValue = float | int | bool | str
"""A scoring-mode parameter as recorded with every score."""

_SUM_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Score:
    """Confidence scores g(s | l) for every option s of one decision.

    ``logprobs[i]`` is the raw log-likelihood of option ``i`` under the mode (the sum of its token
    log-probabilities, or the log-probability of its letter); ``probabilities`` are the
    mode's normalised confidences and sum to 1. ``token_counts[i]`` is the number of tokens
    option ``i`` was scored over. ``tokens_forwarded`` counts the token positions the model
    computed for this call, padding and re-encoded prompt tokens included.
    """

    options: tuple[str, ...]
    probabilities: tuple[float, ...]
    logprobs: tuple[float, ...]
    token_counts: tuple[int, ...]
    mode: str
    params: Mapping[str, ParamValue]
    model: str
    seconds: float
    tokens_forwarded: int

    def __post_init__(self) -> None:
        sizes = {len(self.options), len(self.probabilities), len(self.logprobs)}
        sizes.add(len(self.token_counts))
        if len(sizes) != 1:
            raise ValueError(f"Score fields disagree on the number of options: {sorted(sizes)}.")
        if not self.options:
            raise ValueError("A score needs at least one option.")
        if any(not 0.0 <= p <= 1.0 for p in self.probabilities):
            raise ValueError(f"Probabilities must lie in [0, 1]: {self.probabilities}.")
        if abs(math.fsum(self.probabilities) - 1.0) > _SUM_TOLERANCE:
            raise ValueError(f"Probabilities must sum to 1, not {math.fsum(self.probabilities)}.")

    @property
    def best(self) -> int:
        """Index of the most probable option (the first one on ties)."""
        return max(range(len(self.options)), key=lambda i: (self.probabilities[i], -i))

    def to_json(self) -> dict[str, object]:
        """A plain JSON-ready record of this score, for logs."""
        return {
            "options": list(self.options),
            "probabilities": list(self.probabilities),
            "logprobs": list(self.logprobs),
            "token_counts": list(self.token_counts),
            "mode": self.mode,
            "params": dict(self.params),
            "model": self.model,
            "seconds": self.seconds,
            "tokens_forwarded": self.tokens_forwarded,
        }


class ContinuationScorer(Protocol):
    """Anything that gives the token log-probabilities of continuations of a prompt."""

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        """Token log-probabilities of each continuation after the prompt followed by ``suffix``."""
        ...


@dataclass(frozen=True)
class ModeResult:
    """What a scoring mode computed, before timing and model are attached."""

    logprobs: tuple[float, ...]
    probabilities: tuple[float, ...]
    token_counts: tuple[int, ...]


class ScoringMode(Protocol):
    """A way of turning continuation log-probabilities into one confidence per option."""

    @property
    def name(self) -> str:
        """Short stable name recorded with every score, e.g. ``"option_likelihood"``."""
        ...

    def params(self) -> Mapping[str, ParamValue]:
        """The mode's parameters, recorded with every score."""
        ...

    def evaluate(self, scorer: ContinuationScorer, options: Sequence[str]) -> ModeResult:
        """Score ``options`` through ``scorer``."""
        ...


def softmax(values: Sequence[float], temperature: float = 1.0) -> tuple[float, ...]:
    """Numerically stable softmax of ``values / temperature``."""
    if temperature <= 0.0:
        raise UserError(f"The scoring temperature must be positive; got {temperature}.")
    top = max(values)
    weights = [math.exp((v - top) / temperature) for v in values]
    total = math.fsum(weights)
    return tuple(w / total for w in weights)


def check_options(options: Sequence[str]) -> None:
    """Reject option lists no mode can score: empty, blank or repeated options."""
    if not options:
        raise UserError("There are no options to score; give at least one decision.")
    for index, option in enumerate(options):
        if not option.strip():
            raise UserError(f"Option {index + 1} is empty; every decision needs some text.")
    seen: set[str] = set()
    for option in options:
        if option in seen:
            raise UserError(f"The option {option!r} appears twice; options must be distinct.")
        seen.add(option)
