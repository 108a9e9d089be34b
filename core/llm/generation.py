"""What a generation call returns: the text a model wrote after a prompt, greedily.

The generative baselines (CMAS, ProgPrompt) do not score a fixed set of options; the model
writes its next action, or its whole program, as new tokens. A :class:`Generation` is as
self-describing as a :class:`~core.llm.score.Score`: the model, the limits it was asked for,
the text up to the first stop string, whether a stop string or the limit ended it, the time
it took and the token positions the model computed, so its cost is measured like scoring.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Generation:
    """The greedy continuation of a prompt, cut before the first of its stop strings."""

    text: str
    """What the model wrote, without the stop string that ended it."""
    stopped: bool
    """True when a stop string ended it; False when the token limit or the model's end of
    text did."""
    max_tokens: int
    stop: tuple[str, ...]
    model: str
    seconds: float
    tokens_forwarded: int
    """Token positions the model computed: the prompt's and each written token's."""

    def to_json(self) -> dict[str, object]:
        """A plain JSON-ready record of this generation, for caches and logs."""
        return {
            "text": self.text,
            "stopped": self.stopped,
            "max_tokens": self.max_tokens,
            "stop": list(self.stop),
            "model": self.model,
            "seconds": self.seconds,
            "tokens_forwarded": self.tokens_forwarded,
        }


def cut_at_stop(text: str, stop: Sequence[str]) -> tuple[str, bool]:
    """``text`` up to the earliest occurrence of any stop string, and whether one occurred.

    Back ends differ in whether the stop string is part of what they return (transformers
    keeps it, OpenAI-compatible servers drop it, and the OpenAI back end puts back the one
    the server cut off, :func:`stop_ending`), so every back end's text is cut here, the same
    way.
    """
    found = [i for i in (text.find(s) for s in stop) if i >= 0]
    return (text[: min(found)], True) if found else (text, False)


def stop_ending(text: str, stop: Sequence[str]) -> str | None:
    """A stop string that, written after ``text``, is the first stop string of the whole:
    what a server that cut ``text`` before a stop string may have cut off (``None`` if no
    stop string does). Every such string gives ``text`` back from :func:`cut_at_stop`."""
    return next((s for s in stop if cut_at_stop(text + s, stop) == (text, True)), None)
