"""Option likelihood (SayCan style), the default mode: how likely the model finds each option.

An option's raw score is the sum of its token log-probabilities after the prompt, optionally
divided by its number of tokens (length normalisation, so long options are not penalised for
their length); the confidences are the softmax of the raw scores at a temperature.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.llm.score import ParamValue
from core.llm.scoring_mode import ContinuationScorer, ModeResult, check_options, softmax


@dataclass(frozen=True)
class OptionLikelihood:
    """Score each option by its (optionally length-normalised) log-likelihood after the prompt."""

    length_normalised: bool = False
    temperature: float = 1.0

    def __post_init__(self) -> None:
        if self.temperature <= 0.0:
            raise UserError(f"The scoring temperature must be positive; got {self.temperature}.")

    @property
    def name(self) -> str:
        """Recorded as ``"option_likelihood"``."""
        return "option_likelihood"

    def params(self) -> Mapping[str, ParamValue]:
        """Length normalisation and temperature."""
        return {"length_normalised": self.length_normalised, "temperature": self.temperature}

    def evaluate(self, scorer: ContinuationScorer, options: Sequence[str]) -> ModeResult:
        """One continuation per option; the prompt is exactly the scorer's prompt."""
        check_options(options)
        token_logprobs = scorer.continuation_logprobs(options)
        sums = tuple(sum(lps) for lps in token_logprobs)
        counts = tuple(len(lps) for lps in token_logprobs)
        raw = (
            tuple(s / max(n, 1) for s, n in zip(sums, counts, strict=True))
            if self.length_normalised
            else sums
        )
        return ModeResult(
            logprobs=sums, probabilities=softmax(raw, self.temperature), token_counts=counts
        )
