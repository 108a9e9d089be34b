"""Letter multiple-choice (KnowNo style): the options are listed with letters, the model answers.

The prompt is followed by the lettered list and an answer cue; each option's raw score is the
log-probability of its letter (with a leading space, e.g. ``" B"``) as the next token, and the
confidences are the softmax over the letters at a temperature. The list and cue are a
temporary suffix: they are not added to the prompt session, so the session can be extended
with the chosen action afterwards.
"""

from __future__ import annotations

import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.llm.score import ParamValue
from core.llm.scoring_mode import ContinuationScorer, ModeResult, check_options, softmax

LETTERS = string.ascii_uppercase


@dataclass(frozen=True)
class LetterMcqa:
    """Score each option by the next-token log-probability of its letter."""

    temperature: float = 1.0
    header: str = "\nOptions:\n"
    cue: str = "Answer:"

    def __post_init__(self) -> None:
        if self.temperature <= 0.0:
            raise UserError(f"The scoring temperature must be positive; got {self.temperature}.")

    @property
    def name(self) -> str:
        """Recorded as ``"letter_mcqa"``."""
        return "letter_mcqa"

    def params(self) -> Mapping[str, ParamValue]:
        """Temperature, list header and answer cue."""
        return {"temperature": self.temperature, "header": self.header, "cue": self.cue}

    def listing(self, options: Sequence[str]) -> str:
        """The text appended to the prompt: header, ``"A. option"`` lines, then the cue."""
        if len(options) > len(LETTERS):
            raise UserError(
                f"Letter scoring labels options A to Z, so it takes at most {len(LETTERS)} "
                f"options; got {len(options)}. Use option-likelihood scoring instead."
            )
        lines = (f"{LETTERS[i]}. {option.strip()}" for i, option in enumerate(options))
        return self.header + "\n".join(lines) + "\n" + self.cue

    def evaluate(self, scorer: ContinuationScorer, options: Sequence[str]) -> ModeResult:
        """The letters ``" A"``, ``" B"``, ... scored after the prompt and the listing."""
        check_options(options)
        listing = self.listing(options)
        letters = [f" {LETTERS[i]}" for i in range(len(options))]
        token_logprobs = scorer.continuation_logprobs(letters, suffix=listing)
        logprobs = tuple(sum(lps) for lps in token_logprobs)
        counts = tuple(len(lps) for lps in token_logprobs)
        probabilities = softmax(logprobs, self.temperature)
        return ModeResult(logprobs=logprobs, probabilities=probabilities, token_counts=counts)
