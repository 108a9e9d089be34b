"""Re-run a recorded mission and check that every event is the one the log recorded.

The run is rebuilt from the log's header, its help answers are the recorded ones, and the
scorer is either the real model (does the model still give these scores?) or the recorded
scores themselves (does this program still make the same run of them?). Timings are
ignored; probabilities, log-probabilities and thresholds may differ by :data:`TOLERANCE`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Generator
from dataclasses import dataclass, replace
from typing import Any

from core.events import Event
from core.help import HelpProvider, ReplayHelp
from core.llm.backend import ScoringBackend
from core.replay.difference import text_difference
from core.replay.recording import Recording
from core.replay.scorer import DivergenceError
from core.runner import Setup
from core.session import build_setup, planned_events
from core.world.executor import Executor

TOLERANCE = 1e-4
"""How far a recorded and a re-run number may differ (float noise across machines)."""

IGNORED = frozenset({"seconds"})
"""Fields that are timings, which no re-run repeats."""


@dataclass(frozen=True, slots=True)
class Verdict:
    """What a verification found: how many events matched, and the first divergence."""

    checked: int
    divergence: str | None
    """None: every recorded event was re-run identically."""
    truncated_tail: bool
    finished: bool
    """Whether the log reaches the mission's end (a killed run's does not)."""

    @property
    def matches(self) -> bool:
        """Whether the re-run matched the whole log."""
        return self.divergence is None


def replay_setup(
    recording: Recording, scorer: ScoringBackend, helper: HelpProvider, executor: Executor
) -> Setup:
    """The runner's inputs rebuilt from a recording, with the given scorer, helper and world;
    prompts are built from the recorded templates, whatever templates the scorer names."""
    setup = build_setup(
        recording.config, scorer, helper, None, executor, templates=recording.templates
    )
    return replace(setup, calibration=recording.calibration)


def rerun(recording: Recording, setup: Setup) -> Generator[tuple[int, Event], None, None]:
    """The re-run's events, those the log recorded checked against their records.

    Yields ``(index, event)`` and goes on past the recording (a resume continues live);
    raises :class:`DivergenceError` at the first event that differs from its record.
    """
    events = planned_events(recording.config, setup)
    count = len(recording.records)
    try:
        for index, event in enumerate(events):
            if index < count:
                difference = compare(recording.records[index], event)
                if difference is not None:
                    raise DivergenceError(
                        f"{recording.path}, line {recording.line(index)}: {difference}"
                    )
            yield index, event
    finally:
        if isinstance(events, Generator):
            events.close()


def verify(recording: Recording, scorer: ScoringBackend, executor: Executor) -> Verdict:
    """Re-run the recorded mission with ``scorer`` and the recorded help answers."""
    setup = replay_setup(recording, scorer, ReplayHelp(recording.help_answers()), executor)
    count = len(recording.records)
    checked = 0
    divergence = None
    if count:
        events = rerun(recording, setup)
        try:
            for index, _ in events:
                checked = index + 1
                if checked == count:
                    break
        except DivergenceError as error:
            divergence = str(error)
        finally:
            events.close()
    if divergence is None and checked < count:
        divergence = (
            f"{recording.path}, line {recording.line(checked)}: the re-run ended, but the log "
            f"goes on with a {recording.records[checked]['type']!r} event."
        )
    return Verdict(checked, divergence, recording.truncated_tail, recording.finished)


def compare(recorded: dict[str, Any], event: Event) -> str | None:
    """How a re-run event differs from its recorded record, as a sentence; None if it doesn't."""
    fresh = json.loads(json.dumps(event.to_record()))
    if recorded["type"] != fresh["type"]:
        return f"the log has a {recorded['type']!r} event, the re-run a {fresh['type']!r} event."
    for key in sorted(set(recorded) | set(fresh)):
        if key in IGNORED:
            continue
        field, mine, theirs = key, recorded.get(key), fresh.get(key)
        if isinstance(mine, list) and isinstance(theirs, list) and len(mine) == len(theirs):
            pairs = enumerate(zip(mine, theirs, strict=True))
            at = next((i for i, (a, b) in pairs if not _same(a, b)), None)
            if at is not None:
                field, mine, theirs = f"{key}[{at}]", mine[at], theirs[at]
        if not _same(mine, theirs):
            where = f"the re-run's {fresh['type']!r} event differs in {field!r}"
            if isinstance(mine, str) and isinstance(theirs, str):
                return f"{where}: {text_difference(mine, theirs)}."
            return f"{where}: the log has {_short(mine)}, the re-run {_short(theirs)}."
    return None


def _same(a: Any, b: Any) -> bool:
    """Equal, with numbers within :data:`TOLERANCE` and lists compared item by item."""
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, int | float) and isinstance(b, int | float):
        return math.isclose(a, b, rel_tol=0.0, abs_tol=TOLERANCE)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def _short(value: Any, limit: int = 80) -> str:
    """A value that is not a text (a list, a number) as JSON, cut to ``limit`` characters."""
    text = json.dumps(value, ensure_ascii=False)
    return text if len(text) <= limit else text[: limit - 3] + "..."
