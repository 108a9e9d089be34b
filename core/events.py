"""The typed events a mission run produces, one per thing that happened.

The runner yields these; the CLI prints them, the TUI renders them, and the session log
stores each as one JSON line (``to_record``), so a log says everything the screen showed.
Each event class names its log ``type``; field values are plain JSON types (sets are
written as sorted lists).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, ClassVar

from core.errors import UserError
from core.terminal_text import clip, first_unsafe


class UncReason(StrEnum):
    """Why a sub-task is in Sigma_unc."""

    HALT = "halt"
    """The operator halted: the LLM was unsure. Removed once another sub-task completes."""
    BLOCKED = "blocked"
    """The world prevented it. Kept for the rest of the mission."""


class HelpReason(StrEnum):
    """Why the robot asks for help."""

    AMBIGUOUS = "ambiguous"
    """The prediction set holds more than one decision."""
    EMPTY = "empty"
    """No decision is confident enough to enter the prediction set."""


@dataclass(frozen=True, slots=True)
class Event:
    """Base of all events: ``t`` is the mission's time step (decisions executed so far)."""

    type: ClassVar[str]
    t: int

    def to_record(self) -> dict[str, Any]:
        """The event as a JSON-ready log record, with its ``type``."""
        record: dict[str, Any] = {"type": self.type}
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, frozenset):
                value = sorted(value)
            elif isinstance(value, tuple):
                value = list(value)
            record[field.name] = value
        return record


@dataclass(frozen=True, slots=True)
class SubtaskAssigned(Event):
    """The symbolic planner's (pi_next, Sigma_unsafe) for the current DFA state."""

    type: ClassVar[str] = "subtask"
    next: str
    text: str
    unsafe: frozenset[str]
    candidates: tuple[str, ...]
    dfa_state: str
    distance: int


@dataclass(frozen=True, slots=True)
class PromptBuilt(Event):
    """The exact prompt the LLM scores at step ``k`` of the sub-task."""

    type: ClassVar[str] = "prompt"
    k: int
    prompt: str


@dataclass(frozen=True, slots=True)
class Scored(Event):
    """g(s | l(t)) for every decision, in decision order, with how it was computed."""

    type: ClassVar[str] = "scores"
    k: int
    options: tuple[str, ...]
    probabilities: tuple[float, ...]
    logprobs: tuple[float, ...]
    model: str
    mode: str
    seconds: float


@dataclass(frozen=True, slots=True)
class PredictionSetFormed(Event):
    """C(l(t)): indices into the decisions, best first, and the threshold 1 - q_bar."""

    type: ClassVar[str] = "prediction_set"
    k: int
    members: tuple[int, ...]
    threshold: float


@dataclass(frozen=True, slots=True)
class HelpRequested(Event):
    """The robot asks the help provider: the set is empty or holds several decisions."""

    type: ClassVar[str] = "help_requested"
    k: int
    reason: HelpReason
    members: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class HelpAnswered(Event):
    """The help provider's answer: a decision index, or None for a halt."""

    type: ClassVar[str] = "help_answer"
    k: int
    decision: int | None
    who: str
    seconds: float


@dataclass(frozen=True, slots=True)
class ActionExecuted(Event):
    """A decision was carried out; ``completed`` are the predicates it made true."""

    type: ClassVar[str] = "action"
    k: int
    decision: int
    text: str
    perception: str
    completed: frozenset[str]


@dataclass(frozen=True, slots=True)
class ActionBlocked(Event):
    """The world could not carry the decision out."""

    type: ClassVar[str] = "blocked"
    k: int
    decision: int
    text: str
    reason: str


@dataclass(frozen=True, slots=True)
class DfaTransition(Event):
    """The DFA read the letter of one executed step."""

    type: ClassVar[str] = "dfa"
    source: str
    target: str
    letter: frozenset[str]


@dataclass(frozen=True, slots=True)
class UncChanged(Event):
    """A sub-task entered or left Sigma_unc."""

    type: ClassVar[str] = "unc"
    atom: str
    reason: UncReason
    added: bool


@dataclass(frozen=True, slots=True)
class MissionEnded(Event):
    """The run is over: accepted by the DFA, or failed and why."""

    type: ClassVar[str] = "mission_end"
    success: bool
    steps: int
    help_requests: int
    reason: str


EVENT_TYPES: dict[str, type[Event]] = {
    kind.type: kind
    for kind in (
        SubtaskAssigned,
        PromptBuilt,
        Scored,
        PredictionSetFormed,
        HelpRequested,
        HelpAnswered,
        ActionExecuted,
        ActionBlocked,
        DfaTransition,
        UncChanged,
        MissionEnded,
    )
}
"""Every event class by its log ``type``."""


def mission_step(event: Event) -> int:
    """The mission step ``event`` belongs to, numbered as the plan numbers its steps.

    An event's ``t`` counts the decisions carried out before it, so the events deciding a
    step carry its number minus one, and its execution, the DFA's move and the mission's
    end, counted after it, its number.
    """
    if isinstance(event, ActionExecuted | DfaTransition | MissionEnded):
        return event.t
    return event.t + 1


def reaches_end(events: Sequence[Event]) -> bool:
    """Whether a run's events go on to the mission's end (its last event is MissionEnded),
    so there is nothing left to resume."""
    return bool(events) and isinstance(events[-1], MissionEnded)


def event_from_record(record: Mapping[str, Any]) -> Event:
    """The event a log record (from :meth:`Event.to_record`) describes.

    Raises :class:`UserError` for an unknown type, a missing field or a field of the wrong
    JSON type (a decision written as the string ``"1"``), so a damaged log is reported, not
    crashed on or misread.
    """
    kind = EVENT_TYPES.get(str(record.get("type")))
    if kind is None:
        raise UserError(f"Unknown event type {clip(str(record.get('type')))!r} in the session log.")
    hints = typing.get_type_hints(kind)
    values = {}
    for field in dataclasses.fields(kind):
        if field.name not in record:
            raise UserError(f"A {kind.type!r} event in the session log lacks {field.name!r}.")
        value = record[field.name]
        try:
            values[field.name] = _typed(hints[field.name], value)
        except _MistypedError as error:
            raise UserError(
                f"A {kind.type!r} event's {field.name!r} is {clip(repr(value), 40)}, where "
                f"{error.expected} is expected; the log was edited or damaged there."
            ) from None
    return kind(**values)


class _MistypedError(Exception):
    """A JSON value of the wrong type for its field; ``expected`` says what fits, in words."""

    def __init__(self, expected: str) -> None:
        super().__init__(expected)
        self.expected = expected


_SCALARS: dict[type, tuple[tuple[type, ...], str]] = {
    bool: ((bool,), "true or false"),
    int: ((int,), "a whole number"),
    float: ((int, float), "a number"),
    str: ((str,), "a string"),
}


def _typed(hint: Any, value: Any) -> Any:
    """A JSON value back in the field's type (sets, tuples and enums were written as JSON),
    checked to be of that type: a bool is not a number, a string not a decision index, and a
    text may not hold what would act on a terminal (only line breaks and tabs)."""
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        (inner,) = (arg for arg in args if arg is not type(None))
        try:
            return _typed(inner, value)
        except _MistypedError as error:
            raise _MistypedError(f"{error.expected} or null") from None
    if origin in (frozenset, tuple):
        if not isinstance(value, list):
            raise _MistypedError("a list")
        items = [_typed(args[0], item) for item in value]
        return frozenset(items) if origin is frozenset else tuple(items)
    if isinstance(hint, type) and issubclass(hint, StrEnum):
        if value not in {member.value for member in hint}:
            raise _MistypedError("one of " + ", ".join(repr(m.value) for m in hint))
        return hint(value)
    accepted, words = _SCALARS[hint]
    if not isinstance(value, accepted) or (hint is not bool and isinstance(value, bool)):
        raise _MistypedError(words)
    if isinstance(value, str) and first_unsafe(value, allowed="\n\t") is not None:
        raise _MistypedError("text without control characters or bidirectional overrides")
    return value
