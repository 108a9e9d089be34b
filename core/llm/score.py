"""What a scoring call returns: the confidences of every option of one decision.

A :class:`Score` is self-describing: it carries the option texts, the raw log-likelihoods, the
probabilities derived from them, the scoring mode with its parameters, the model, the time it
took and how many token positions the model computed, so a logged score can be understood
without the code that made it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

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
