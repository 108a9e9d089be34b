"""What the server needs of a model."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from core.llm.transformers_backend import TokenLogprob


class CompletionModel(Protocol):
    """What the server needs of a model (a loaded :class:`TransformersBackend` has it)."""

    @property
    def context_length(self) -> int:
        """The most tokens the model reads at once."""

    def encode(self, text: str) -> list[int]:
        """The text's token ids."""

    def next_token(self, text: str) -> str:
        """The most likely next token after ``text``, as text (one forward pass)."""

    def token_logprobs(self, text: str) -> tuple[TokenLogprob, ...]:
        """Every token of ``text`` with its offset and log-probability (one forward pass)."""
