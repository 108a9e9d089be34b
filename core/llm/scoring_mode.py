"""Scoring modes: how continuation log-probabilities become one confidence per option.

:class:`ScoringMode` is the protocol the modes (:mod:`core.llm.option_likelihood`,
:mod:`core.llm.letter_mcqa`) are written against; they ask a :class:`ContinuationScorer`
(a back end's prompt session) for log-probabilities and share :func:`softmax` and
:func:`check_options`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from core.errors import UserError
from core.llm.score import ParamValue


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
