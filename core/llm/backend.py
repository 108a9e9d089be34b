"""The scoring interface: back ends open prompt sessions, sessions score decisions; some
back ends also write text (:meth:`ScoringBackend.generate`) for the generative baselines.

A decision is a prompt l(t) and the option texts S. The planner asks for g(s | l(t)) for every
s, executes a decision, and the next prompt is the old one plus the decision and the perception
feedback: l(t+k+1) = l(t+k) + s(t+k) + p(t+k). A :class:`ScoringSession` mirrors that: it
holds the prompt so far, :meth:`ScoringSession.score` scores the options of the current
decision, and :meth:`ScoringSession.extend` appends text, so a caching back end encodes every
prompt token once per sub-task.

Tokenization boundary (the same in every back end and in cached and naive paths): the tokens of
an option are the tokens of ``prompt + option`` that follow the longest common prefix of
``tokenize(prompt)`` and ``tokenize(prompt + option)``. When an option starts with a space or a
newline after a prompt that ends in neither, that prefix is the whole prompt and the option's
tokens are exactly its own; otherwise a prompt token that merges with the option's first
characters is scored as part of the option.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Sequence
from pathlib import Path

from core.errors import UserError
from core.llm.generation import Generation, cut_at_stop
from core.llm.option_likelihood import OptionLikelihood
from core.llm.score import Score
from core.llm.scoring_mode import ScoringMode

DEFAULT_MODE = OptionLikelihood()
"""Option likelihood, no length normalisation, temperature 1: the paper's released scores."""


class ScoringSession(ABC):
    """A prompt that grows by appending text, scored by one back end.

    Sessions are not thread-safe; use one per worker. They are created by
    :meth:`ScoringBackend.open_session`, never directly. A back end adds to
    ``_forwarded`` the token positions its model computes.
    """

    def __init__(self, model: str, prompt: str) -> None:
        self._model = model
        self._text = prompt
        self._forwarded = 0

    @property
    def model(self) -> str:
        """Name of the model that scores, as recorded in every :class:`Score`."""
        return self._model

    @property
    def text(self) -> str:
        """The prompt so far."""
        return self._text

    @property
    def tokens_forwarded(self) -> int:
        """Token positions the model has computed for this session so far, padding included."""
        return self._forwarded

    def extend(self, text: str) -> None:
        """Append ``text`` to the prompt (a decision, perception feedback, a new line).

        Caching back ends encode only the new tokens, when they next score; the result is the
        same as opening a new session on the whole text, to within float32's rounding (in
        bfloat16 the pieces matter more: :mod:`core.llm.transformers_backend`).
        """
        self._text += text

    @abstractmethod
    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        """Token log-probabilities of each continuation after the prompt plus ``suffix``.

        ``suffix`` is scored as context but not kept: the session's prompt is unchanged after
        the call. Entry ``i`` of the result holds one natural-log probability per token of
        continuation ``i`` (see the module docstring for where its tokens begin).
        """

    def score(self, options: Sequence[str], mode: ScoringMode = DEFAULT_MODE) -> Score:
        """Confidence of every option for the prompt so far, with timing and token counts."""
        forwarded = self.tokens_forwarded
        start = time.perf_counter()
        result = mode.evaluate(self, options)
        return Score(
            options=tuple(options),
            probabilities=result.probabilities,
            logprobs=result.logprobs,
            token_counts=result.token_counts,
            mode=mode.name,
            params=mode.params(),
            model=self.model,
            seconds=time.perf_counter() - start,
            tokens_forwarded=self.tokens_forwarded - forwarded,
        )


class ScoringBackend(ABC):
    """A language model that gives log-probabilities of text, behind a small life cycle.

    Constructing a back end is cheap and touches neither disk nor network, so it can be built
    from settings and shown before anything runs. :meth:`load` does the expensive set-up
    (reading weights, connecting to a server) once; call it from a worker thread, never from
    a UI thread. Then :meth:`open_session` starts a prompt session per sub-task.
    """

    @property
    @abstractmethod
    def model(self) -> str:
        """Human-readable name of the model (a file, a directory or a server model id)."""

    @property
    @abstractmethod
    def load_seconds(self) -> float | None:
        """Wall-clock seconds the last :meth:`load` took, or ``None`` before loading."""

    @property
    def templates(self) -> Path | None:
        """The prompt-template directory this model is meant to be prompted with.

        None means the shipped templates; a model trained with templates of its own (an
        adapted model, :mod:`core.llm.adapter`) names them, and runs, calibration and
        benchmarks build its prompts from them.
        """
        return None

    @abstractmethod
    def load(self) -> None:
        """Do the expensive set-up; a second call returns at once.

        Raises :class:`core.errors.UserError` when the model cannot be found or reached, with
        a message that says how to fix it.
        """

    @abstractmethod
    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """Start a session on ``prompt``; :meth:`load` must have been called.

        With ``cached=False`` the session is the naive reference: every continuation is
        scored by one full forward pass over prompt, suffix and continuation, with no reuse.
        Back ends that cannot cache return the same kind of session either way.
        """

    def score(self, prompt: str, options: Sequence[str], mode: ScoringMode = DEFAULT_MODE) -> Score:
        """One decision on a fresh session: the options' confidences after ``prompt``."""
        return self.open_session(prompt).score(options, mode)

    def generate(self, prompt: str, *, max_tokens: int, stop: Sequence[str] = ()) -> Generation:
        """Greedy decoding after ``prompt``: at most ``max_tokens`` new tokens, cut before the
        first of the ``stop`` strings; deterministic, timed like a score.

        :meth:`load` must have been called. Raises :class:`core.errors.UserError` on a back
        end that cannot write text.
        """
        if max_tokens < 1:
            raise UserError(
                f"Generation needs at least one new token; got max_tokens {max_tokens}."
            )
        if not prompt:
            raise UserError("The prompt is empty; generation needs some context to continue.")
        if any(not s for s in stop):
            raise UserError("A stop string is empty; every stop string needs some text.")
        start = time.perf_counter()
        written, forwarded = self._greedy(prompt, max_tokens, tuple(stop))
        text, stopped = cut_at_stop(written, stop)
        return Generation(
            text=text,
            stopped=stopped,
            max_tokens=max_tokens,
            stop=tuple(stop),
            model=self.model,
            seconds=time.perf_counter() - start,
            tokens_forwarded=forwarded,
        )

    def _greedy(self, prompt: str, max_tokens: int, stop: tuple[str, ...]) -> tuple[str, int]:
        """The text greedy decoding writes (a stop string may be left in it, cut by the
        caller), and the token positions computed; back ends that can write override it."""
        raise UserError(
            f"The model {self.model} only scores given options; it cannot write text, which "
            "the generative baselines (CMAS, ProgPrompt) need. Use a local model or an "
            "OpenAI-compatible completions server."
        )
