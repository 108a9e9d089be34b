"""A fake writer FOR UNIT TESTS ONLY: the deterministic test scorer that also writes text.

It scores as :class:`tests.llm.deterministic.DeterministicTestBackend` does and "generates"
whatever a test's function returns for the prompt, so the generative planners and the cache
can be tested without a model. Its model name says it is the test scorer.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from tests.llm.deterministic import DeterministicTestBackend


class ScriptedWriter(DeterministicTestBackend):
    """Writes ``write(prompt)`` (before the back end's stop strings cut it), a word a token."""

    def __init__(
        self, write: Callable[[str], str], bias: Mapping[str, float] | None = None
    ) -> None:
        super().__init__(bias)
        self._write = write
        self.written: list[str] = []
        """Every prompt it was asked to continue, in order."""

    def _greedy(self, prompt: str, max_tokens: int, stop: tuple[str, ...]) -> tuple[str, int]:
        self.written.append(prompt)
        text = self._write(prompt)
        return text, len(prompt.split()) + len(text.split())
