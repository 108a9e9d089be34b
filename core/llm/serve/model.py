"""What the server needs of a model."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from core.llm.generation import Generation
    from core.llm.transformers_backend import TokenLogprob


class CompletionModel(Protocol):
    """What the server needs of a model (a loaded :class:`TransformersBackend` has it)."""

    @property
    def context_length(self) -> int:
        """The most tokens the model reads at once."""

    def encode(self, text: str) -> list[int]:
        """The text's token ids."""

    def generate(self, prompt: str, *, max_tokens: int, stop: Sequence[str] = ()) -> Generation:
        """Greedy decoding after ``prompt`` with the key/value cache: at most ``max_tokens``
        (at least 1) new tokens, cut before the first stop string
        (:meth:`core.llm.backend.ScoringBackend.generate`). Its ``tokens_forwarded`` are the
        prompt's tokens and every written token but the last, which no pass reads."""

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        """Every token of ``text`` with its offset and log-probability (one forward pass)."""
