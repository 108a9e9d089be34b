"""A scoring back end that gives back the scores a session log recorded, in order.

Each scoring call must ask about the recorded prompt and the recorded options; otherwise the
re-run has left the recorded one, and :class:`DivergenceError` names the log line. With a live
back end behind it, calls past the last recorded score go to that back end, on the same
growing prompt: a resumed run replays what it logged, then scores live.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from core.errors import UserError
from core.events import PromptBuilt, Scored
from core.llm.backend import DEFAULT_MODE, ScoringBackend, ScoringSession
from core.llm.score import Score
from core.llm.scoring_mode import ScoringMode
from core.replay.difference import text_difference
from core.replay.recording import Recording


class DivergenceError(Exception):
    """A re-run did something the log did not record; the message is a sentence naming the
    log line."""


@dataclass(frozen=True, slots=True)
class RecordedScore:
    """One recorded scoring call: the prompt, the scores, and the log line of the scores."""

    line: int
    prompt: str
    score: Scored


def recorded_scores(recording: Recording) -> tuple[RecordedScore, ...]:
    """The recording's scoring calls: each ``scores`` event with the prompt logged before it."""
    found = []
    prompt: str | None = None
    for index, event in enumerate(recording.events):
        if isinstance(event, PromptBuilt):
            prompt = event.prompt
        elif isinstance(event, Scored) and prompt is not None:
            found.append(RecordedScore(recording.line(index), prompt, event))
            prompt = None
    return tuple(found)


class RecordedScorer(ScoringBackend):
    """Serves the recorded scores in order; past them, ``live`` scores (or it diverges)."""

    def __init__(self, recording: Recording, live: ScoringBackend | None = None) -> None:
        self._recording = recording
        self._scores = list(recorded_scores(recording))
        self._next = 0
        self._live = live

    @property
    def model(self) -> str:
        """The recorded model's name: the scores are that model's."""
        return self._recording.model

    @property
    def load_seconds(self) -> float | None:
        """Nothing to load but the live back end, if any."""
        return 0.0 if self._live is None else self._live.load_seconds

    def load(self) -> None:
        """Load the live back end, if there is one; the recorded scores need nothing."""
        if self._live is not None:
            self._live.load()

    def open_session(self, prompt: str, *, cached: bool = True) -> ScoringSession:
        """A session whose scores come from the log while it lasts."""
        return _RecordedSession(self, prompt)

    def take(self, prompt: str, options: Sequence[str], mode: ScoringMode) -> Score | None:
        """The next recorded score, checked against what is asked; None once they are used up."""
        if self._next >= len(self._scores):
            return None
        recorded = self._scores[self._next]
        self._next += 1
        where = f"{self._recording.path}, line {recorded.line}"
        if prompt != recorded.prompt:
            raise DivergenceError(
                f"{where}: the re-run scores another prompt than the log recorded "
                f"({text_difference(recorded.prompt, prompt)})."
            )
        asked = tuple(option.strip() for option in options)
        if asked != recorded.score.options:
            raise DivergenceError(
                f"{where}: the re-run scores other options than the log recorded."
            )
        if mode.name != recorded.score.mode:
            raise DivergenceError(
                f"{where}: the re-run scores in mode {mode.name!r}, the log in "
                f"{recorded.score.mode!r}."
            )
        s = recorded.score
        try:
            return Score(
                options=tuple(options),
                probabilities=s.probabilities,
                logprobs=s.logprobs,
                token_counts=(0,) * len(options),
                mode=s.mode,
                params=mode.params(),
                model=s.model,
                seconds=s.seconds,
                tokens_forwarded=0,
            )
        except ValueError as error:
            raise UserError(f"{where}: the recorded scores are damaged ({error})") from None

    def live_session(self, prompt: str) -> ScoringSession:
        """A live session on ``prompt``, once the recorded scores are used up."""
        if self._live is None:
            raise DivergenceError(
                f"{self._recording.path}: the re-run asks for a score after the last one the "
                "log recorded."
            )
        return self._live.open_session(prompt)


class _RecordedSession(ScoringSession):
    """Recorded scores first; then a live session brought to where the recorded run's was.

    Going live, the session's recorded decisions are scored again on the live session, from
    its first prompt, before the new one: a cached session's state depends on the pieces its
    prompt was encoded in, and bfloat16 scores move with it (:mod:`core.llm.transformers_backend`),
    so a resumed run encodes the prompt as the uninterrupted run did.
    """

    def __init__(self, backend: RecordedScorer, prompt: str) -> None:
        super().__init__(backend.model, prompt)
        self._backend = backend
        self._live: ScoringSession | None = None
        self._opened = prompt
        self._served: list[tuple[str, tuple[str, ...], ScoringMode]] = []

    def extend(self, text: str) -> None:
        super().extend(text)
        if self._live is not None:
            self._live.extend(text)

    def score(self, options: Sequence[str], mode: ScoringMode = DEFAULT_MODE) -> Score:
        if self._live is None:
            recorded = self._backend.take(self.text, options, mode)
            if recorded is not None:
                self._served.append((self.text, tuple(options), mode))
                return recorded
        return self._live_session().score(options, mode)

    def continuation_logprobs(
        self, continuations: Sequence[str], *, suffix: str = ""
    ) -> tuple[tuple[float, ...], ...]:
        """Only a live back end has token log-probabilities; the log holds option scores."""
        return self._live_session().continuation_logprobs(continuations, suffix=suffix)

    def _live_session(self) -> ScoringSession:
        if self._live is None:
            live = self._backend.live_session(self._opened)
            for text, options, mode in self._served:
                live.extend(text[len(live.text) :])
                live.score(options, mode)
            live.extend(self.text[len(live.text) :])
            self._live = live
        return self._live
